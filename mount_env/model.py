"""The linear hydraulic mount of paper Eqs. (1)-(9).

Signals (SI): ``x`` engine displacement [m] (input), ``F_air`` actuator force on slug 2 [N]
(input), ``F_T`` force transmitted to the chassis [N] (output), ``P`` upper-chamber pressure
[Pa], ``x_p`` primary-rubber displacement [m], ``x_1, x_2`` slug displacements [m].

Eliminating ``x_p`` and ``P`` from Eqs. (1)-(5)::

    P   = (k_p/A_p) x - (k_p/A_p^2)(A_1 x_1 + A_2 x_2)
    m_1 x1'' = -k_1 x_1 - c_1 x1' + A_1 P
    m_2 x2'' = -k_2 x_2 - c_2 x2' + A_2 P - F_air
    F_T = (k_r + k_p) x - (k_p/A_p)(A_1 x_1 + A_2 x_2)

State ``z = [x_1, x_1', x_2, x_2']``, input ``[x, F_air]``.

Sign convention of B (docs/model.md)
------------------------------------
This package writes ``F_T(s) = A(s) X(s) + B(s) F_air(s)``, with ``F_air`` acting on slug 2 as
in Eq. (5). With that sign ``B(s) = (d_0 s^2 + d_1 s + d_2)/(s^4 + ...)`` has the paper's
coefficients of Eq. (9) and is positive at s = 0. The paper's Eq. (6) prints ``- B(s)``; that
minus belongs to the opposite sign of ``F_air`` and is not used here.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .params import MountParams

__all__ = [
    "LinearMount",
    "coefficients",
    "transfer_A",
    "transfer_B",
    "closed_form_A",
    "closed_form_B",
    "dynamic_stiffness",
    "static_stiffness",
]


@dataclass(frozen=True)
class LinearMount:
    """Continuous state space of the mount, ``z' = A z + B u``, ``u = [x, F_air]``.

    Attributes:
        A: (4, 4) state matrix.
        B: (4, 2) input matrix; column 0 for ``x`` [m], column 1 for ``F_air`` [N].
        C, D: (1, 4), (1, 2): output ``F_T`` [N].
        C_P, D_P: (1, 4), (1, 2): upper-chamber pressure ``P`` [Pa].
        C_xp, D_xp: (1, 4), (1, 2): primary-rubber displacement ``x_p`` [m].
        B_force: (4, 2): how a force [N] on slug 1 (column 0) or slug 2 (column 1) enters;
            used for the nonlinear orifice loss of the plant.
    """

    params: MountParams
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    C_P: np.ndarray
    D_P: np.ndarray
    C_xp: np.ndarray
    D_xp: np.ndarray
    B_force: np.ndarray

    @classmethod
    def from_params(cls, p: MountParams) -> LinearMount:
        kp, Ap, A1, A2 = p.k_p, p.A_p, p.A_1, p.A_2
        # P = g_x x - g_1 x_1 - g_2 x_2
        g_x = kp / Ap
        g_1 = kp * A1 / Ap**2
        g_2 = kp * A2 / Ap**2
        A = np.array(
            [
                [0.0, 1.0, 0.0, 0.0],
                [(-p.k_1 - A1 * g_1) / p.m_1, -p.c_1 / p.m_1, -A1 * g_2 / p.m_1, 0.0],
                [0.0, 0.0, 0.0, 1.0],
                [-A2 * g_1 / p.m_2, 0.0, (-p.k_2 - A2 * g_2) / p.m_2, -p.c_2 / p.m_2],
            ]
        )
        B = np.array(
            [
                [0.0, 0.0],
                [A1 * g_x / p.m_1, 0.0],
                [0.0, 0.0],
                [A2 * g_x / p.m_2, -1.0 / p.m_2],
            ]
        )
        C = np.array([[-kp * A1 / Ap, 0.0, -kp * A2 / Ap, 0.0]])
        D = np.array([[p.k_r + kp, 0.0]])
        C_P = np.array([[-g_1, 0.0, -g_2, 0.0]])
        D_P = np.array([[g_x, 0.0]])
        C_xp = np.array([[A1 / Ap, 0.0, A2 / Ap, 0.0]])
        D_xp = np.zeros((1, 2))
        B_force = np.array([[0.0, 0.0], [1.0 / p.m_1, 0.0], [0.0, 0.0], [0.0, 1.0 / p.m_2]])
        return cls(p, A, B, C, D, C_P, D_P, C_xp, D_xp, B_force)

    def frequency_response(self, f: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``A(j 2 pi f)`` and ``B(j 2 pi f)`` from the state space.

        Arguments:
            f: frequencies [Hz], any shape.

        Returns:
            Complex arrays of the shape of ``f``: F_T/x [N/m] and F_T/F_air [1].
        """
        f = np.asarray(f, dtype=float)
        s = 2j * np.pi * f.ravel()
        eye = np.eye(4)
        # (s I - A)^-1 B for every s at once: (n, 4, 4) solve (n, 4, 2).
        M = s[:, None, None] * eye - self.A
        X = np.linalg.solve(M, np.broadcast_to(self.B, (s.size, 4, 2)))
        H = (self.C @ X)[:, 0, :] + self.D[0]
        return H[:, 0].reshape(f.shape), H[:, 1].reshape(f.shape)


def coefficients(p: MountParams) -> dict[str, float]:
    """The coefficients ``a_1..a_4, b_0..b_4, d_0..d_2`` of paper Eq. (9), as printed."""
    m1, m2, c1, c2, k1, k2 = p.m_1, p.m_2, p.c_1, p.c_2, p.k_1, p.k_2
    kr, kp, Ap, A1, A2 = p.k_r, p.k_p, p.A_p, p.A_1, p.A_2
    mm = m1 * m2
    mmA = mm * Ap**2
    return {
        "a1": (m1 * c2 + m2 * c1) / mm,
        "a2": (m1 * (k2 * Ap**2 + kp * A2**2) + m2 * (k1 * Ap**2 + kp * A1**2) + c1 * c2 * Ap**2)
        / mmA,
        "a3": (c1 * (k2 * Ap**2 + kp * A2**2) + c2 * (k1 * Ap**2 + kp * A1**2)) / mmA,
        "a4": (k1 * k2 * Ap**2 + kp * k2 * A1**2 + kp * k1 * A2**2) / mmA,
        "b0": kr + kp,
        "b1": (kr + kp) * (m1 * c2 + m2 * c1) / mm,
        "b2": (Ap**2 * (kr + kp) * (m1 * k2 + m2 * k1 + c1 * c2) + kr * kp * (m1 * A2**2 + m2 * A1**2))
        / mmA,
        "b3": (Ap**2 * (kr + kp) * (c1 * k2 + c2 * k1) + kp * kr * (c1 * A2**2 + c2 * A1**2)) / mmA,
        "b4": (Ap**2 * k1 * k2 * (kr + kp) + kp * kr * (A1**2 * k2 + A2**2 * k1)) / mmA,
        "d0": A2 * kp / (m2 * Ap),
        "d1": A2 * kp * c1 / (mm * Ap),
        "d2": A2 * kp * k1 / (mm * Ap),
    }


def _s_of(f: np.ndarray) -> np.ndarray:
    return 2j * np.pi * np.asarray(f, dtype=float)


def _denominator(c: dict[str, float], s: np.ndarray) -> np.ndarray:
    return s**4 + c["a1"] * s**3 + c["a2"] * s**2 + c["a3"] * s + c["a4"]


def transfer_A(p: MountParams, f: np.ndarray) -> np.ndarray:
    """``A(j 2 pi f)`` [N/m] in the coefficient form of Eqs. (7) and (9)."""
    c = coefficients(p)
    s = _s_of(f)
    num = c["b0"] * s**4 + c["b1"] * s**3 + c["b2"] * s**2 + c["b3"] * s + c["b4"]
    return num / _denominator(c, s)


def transfer_B(p: MountParams, f: np.ndarray) -> np.ndarray:
    """``B(j 2 pi f)`` [1] in the coefficient form of Eqs. (8) and (9), sign as in this module."""
    c = coefficients(p)
    s = _s_of(f)
    return (c["d0"] * s**2 + c["d1"] * s + c["d2"]) / _denominator(c, s)


def _closed_form_parts(p: MountParams, f: np.ndarray):
    s = _s_of(f)
    D1 = p.m_1 * s**2 + p.c_1 * s + p.k_1
    D2 = p.m_2 * s**2 + p.c_2 * s + p.k_2
    den = p.A_p**2 * D1 * D2 + p.k_p * (p.A_1**2 * D2 + p.A_2**2 * D1)
    return D1, D2, den


def closed_form_A(p: MountParams, f: np.ndarray) -> np.ndarray:
    """``A = k_r + k_p A_p^2 D_1 D_2 / den`` (docs/model.md), an independent check of Eq. (9)."""
    D1, D2, den = _closed_form_parts(p, f)
    return p.k_r + p.k_p * p.A_p**2 * D1 * D2 / den


def closed_form_B(p: MountParams, f: np.ndarray) -> np.ndarray:
    """``B = k_p A_p A_2 D_1 / den`` (docs/model.md)."""
    D1, _, den = _closed_form_parts(p, f)
    return p.k_p * p.A_p * p.A_2 * D1 / den


def dynamic_stiffness(p: MountParams, f: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Dynamic stiffness ``|A(j 2 pi f)|`` [N/m] and loss angle ``arg A`` [deg] (paper Fig. 9)."""
    H = transfer_A(p, f)
    return np.abs(H), np.degrees(np.angle(H))


def static_stiffness(p: MountParams) -> float:
    """``A(0)`` [N/m]: the stiffness that carries the static preload."""
    return float(np.real(transfer_A(p, np.array(0.0))))
