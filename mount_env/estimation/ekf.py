"""The joint extended Kalman filter: slug states and the five unknown parameters at once.

Only what a rig measures is used: the engine displacement ``x`` is the input, the transmitted
force ``F_T`` the measurement. Augmented state (9,)::

    xi = [x_1, x_1', x_2, x_2', th_c1, th_k1, th_c2, th_k2, th_kp],   p_j = p0_j exp(th_j)

The log-parameters keep every parameter positive and put them on one scale (values span
0.05 ... 2e4 in SI). Continuous dynamics are paper Eqs. (1)-(5) with ``P`` eliminated (see
:mod:`mount_env.model`); the parameters are constant (random walk with ``Q = 0`` unless
configured). Prediction is one classical RK4 step with ``x`` linear between samples; its
Jacobian ``F`` is propagated through the four stages (exact derivative of the RK4 map).
The update is the Joseph form, as filterpy's ``ExtendedKalmanFilter.update``; ``P`` is kept
exactly symmetric.

The model constants travel as one named bundle, :class:`JointConsts` (a ``NamedTuple`` of
floats, which the compiled kernels take as it is and read by field name).

What is here:

- :class:`JointEKF`: the joint filter, compiled with numba (one predict+update per sample,
  or a whole record in one compiled loop), used by :mod:`.identify`. Usable online.
- the environments' observer: the same filter with the parameters held, reduced to what it
  then is, a linear Kalman filter with a data-independent gain sequence
  (:func:`observer_matrices`, :func:`observer_gains`, :func:`gain_observer_step`).

The implementations these are proved equal to (the filter on filterpy, the slug-only and
linear-map observers) are in :mod:`.reference`, and ``tests/test_ekf.py`` holds the chain.

Shapes: state (9,), covariance (9, 9), measurement scalar [N], input scalar [m].
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numba import njit

from ..params import MountParams

__all__ = [
    "N_STATE",
    "N_SLUG",
    "PARAM_NAMES",
    "KNOWN_NAMES",
    "JointConsts",
    "JointModel",
    "JointEKF",
    "EKFHistory",
    "rk4_step",
    "measurement",
    "observer_matrices",
    "observer_gains",
    "gain_observer_step",
]

N_STATE = 9
N_SLUG = 4
#: Order of the log-parameters in the state, after the four slug states.
PARAM_NAMES = ("c_1", "k_1", "c_2", "k_2", "k_p")
#: The mount's known parameters, as :class:`JointConsts` starts.
KNOWN_NAMES = ("k_r", "A_p", "A_1", "A_2", "m_1", "m_2")


class JointConsts(NamedTuple):
    """Constants of the joint model, by name; SI units as in :class:`MountParams`.

    The six known parameters, then the reference value ``p0`` of each unknown: its value at
    ``theta = 0``, the scale of its log-parameter (``p = p0 exp(theta)``). The compiled
    kernels take the bundle as it is (numba compiles a field read to a load).
    """

    k_r: float  #: main rubber spring [N/m]
    A_p: float  #: piston area [m^2]
    A_1: float  #: orifice 1 area [m^2]
    A_2: float  #: orifice 2 area [m^2]
    m_1: float  #: slug 1 mass [kg]
    m_2: float  #: slug 2 mass [kg]
    c_1: float  #: reference c_1 [N s/m]
    k_1: float  #: reference k_1 [N/m]
    c_2: float  #: reference c_2 [N s/m]
    k_2: float  #: reference k_2 [N/m]
    k_p: float  #: reference k_p [N/m]

    @classmethod
    def of(cls, known: MountParams, reference: MountParams | None = None) -> JointConsts:
        """The known parameters of ``known``; the unknowns of ``reference`` (default:
        ``known``'s own) as the scales ``p0``."""
        ref = reference or known
        values = [getattr(known, n) for n in KNOWN_NAMES] + [getattr(ref, n) for n in PARAM_NAMES]
        return cls(*(float(v) for v in values))

    def scales(self) -> np.ndarray:
        """(5,) the scales ``p0`` in :data:`PARAM_NAMES` order (for vector operations)."""
        return np.array([getattr(self, n) for n in PARAM_NAMES])


@dataclass(frozen=True)
class JointModel:
    """Known constants of the joint model and the scale of the log-parameters.

    Attributes:
        consts: the named constants (:class:`JointConsts`), what the kernels take.
    """

    consts: JointConsts

    @classmethod
    def of(cls, known: MountParams, reference: MountParams | None = None) -> JointModel:
        """From the known parameters of ``known`` and the unknowns of ``reference``
        (default: ``known``'s own) as the scale ``p0``."""
        return cls(JointConsts.of(known, reference))

    def params(self, theta: np.ndarray) -> dict[str, float]:
        """Unknown parameters ``p0 exp(theta)`` by name; ``theta`` (5,) log-parameters."""
        c = self.consts
        return {n: float(getattr(c, n) * math.exp(theta[i])) for i, n in enumerate(PARAM_NAMES)}

    def values(self, theta: np.ndarray) -> np.ndarray:
        """``p0 exp(theta)`` elementwise: ``theta`` (..., 5) -> (..., 5), :data:`PARAM_NAMES` order."""
        return self.consts.scales() * np.exp(np.asarray(theta, dtype=float))

    def mount(self, theta: np.ndarray) -> MountParams:
        """A full :class:`MountParams` with the known values and ``p0 exp(theta)``."""
        known = {n: getattr(self.consts, n) for n in KNOWN_NAMES}
        return MountParams.from_mapping({**known, **self.params(theta)}, "JointModel.mount")


# ----------------------------------------------------------------- compiled model pieces


@njit(cache=True, inline="always")
def _unknowns(xi, c):
    """``(c_1, k_1, c_2, k_2, k_p)`` values from the log-parameters ``xi[4:9]``."""
    return (
        c.c_1 * math.exp(xi[4]),
        c.k_1 * math.exp(xi[5]),
        c.c_2 * math.exp(xi[6]),
        c.k_2 * math.exp(xi[7]),
        c.k_p * math.exp(xi[8]),
    )


@njit(cache=True, inline="always")
def _slug_jacobian(par, c):
    """The six entries of ``d rates / d z`` (4, 4) that are neither 0 nor 1, constant over
    a step (the slugs are linear in z): ``(J10, J11, J12, J30, J32, J33)``; besides them
    ``J01 = J23 = 1``."""
    Ap, A1, A2, m1, m2 = c.A_p, c.A_1, c.A_2, c.m_1, c.m_2
    c1, k1, c2, k2, kp = par
    dP1 = -kp * A1 / (Ap * Ap)
    dP2 = -kp * A2 / (Ap * Ap)
    return ((-k1 + A1 * dP1) / m1, -c1 / m1, A1 * dP2 / m1, A2 * dP1 / m2, (-k2 + A2 * dP2) / m2, -c2 / m2)


@njit(cache=True, inline="always")
def _stage(xi, x, fa, a, first, weight, par, c, jz, sv, D, dk, M):
    """One RK4 stage, and its derivative in ``xi`` (forward mode), added into the step.

    The stage state is ``z = xi[:4] + a f`` with ``D = d z / d xi = [I 0] + a dk``, from the
    previous stage's rate ``f = sv[1]`` and its derivative ``dk`` (4, 9) (``first``:
    ``z = xi[:4]``, ``D = [I 0]``). ``x`` engine displacement [m], ``fa`` air force on slug
    2 [N] (paper Eq. 5), ``par`` the unknowns' values, ``jz`` from :func:`_slug_jacobian`.

    Overwrites ``sv[0] = z``, ``sv[1] = f`` (slug rates at ``z``) and
    ``dk = (d f / d z) D + [0, d f / d theta]``, using the sparsity of ``d f / d z`` (rows 0
    and 2 pick a velocity) and of ``d f / d theta`` (rows 1 and 3 only, kept in ``sv[3],
    sv[4]``); adds ``weight * f`` to ``sv[2]`` and ``weight * dk`` to ``M`` (4, 9).
    ``D`` (4, 9) is scratch. (No array views here: each costs reference counting.)
    """
    Ap, A1, A2, m1, m2 = c.A_p, c.A_1, c.A_2, c.m_1, c.m_2
    c1, k1, c2, k2, kp = par
    j10, j11, j12, j30, j32, j33 = jz
    for i in range(N_SLUG):
        sv[0, i] = xi[i] if first else xi[i] + a * sv[1, i]
    z0, z1, z2, z3 = sv[0, 0], sv[0, 1], sv[0, 2], sv[0, 3]
    P = kp * (x / Ap - (A1 * z0 + A2 * z2) / (Ap * Ap))
    sv[1, 0] = z1
    sv[1, 1] = (-k1 * z0 - c1 * z1 + A1 * P) / m1
    sv[1, 2] = z3
    sv[1, 3] = (-k2 * z2 - c2 * z3 + A2 * P - fa) / m2
    for i in range(N_SLUG):
        sv[2, i] += weight * sv[1, i]
    # d f / d theta_j = p_j d f / d p_j (log-parameters), rows 1 and 3
    sv[3, 0], sv[3, 1], sv[3, 2], sv[3, 3], sv[3, 4] = -c1 * z1 / m1, -k1 * z0 / m1, 0.0, 0.0, A1 * P / m1
    sv[4, 0], sv[4, 1], sv[4, 2], sv[4, 3], sv[4, 4] = 0.0, 0.0, -c2 * z3 / m2, -k2 * z2 / m2, A2 * P / m2
    if first:
        D[:, :] = 0.0
    else:
        for i in range(N_SLUG):
            for j in range(N_STATE):
                D[i, j] = a * dk[i, j]
    for i in range(N_SLUG):
        D[i, i] += 1.0
    for j in range(N_STATE):
        dk[0, j] = D[1, j]
        dk[1, j] = j10 * D[0, j] + j11 * D[1, j] + j12 * D[2, j]
        dk[2, j] = D[3, j]
        dk[3, j] = j30 * D[0, j] + j32 * D[2, j] + j33 * D[3, j]
    for j in range(N_STATE - N_SLUG):
        dk[1, N_SLUG + j] += sv[3, j]
        dk[3, N_SLUG + j] += sv[4, j]
    for i in range(N_SLUG):
        for j in range(N_STATE):
            M[i, j] += weight * dk[i, j]


@njit(cache=True)
def _rk4(xi, x0, x1, f0, f1, dt, c, out, M, D, dk, sv):
    """One RK4 step ``xi -> out`` with inputs linear from ``(x0, f0)`` to ``(x1, f1)``
    (engine displacement [m], air force [N]); ``out`` may be ``xi`` itself.

    ``M`` (4, 9) receives rows 0-3 of the step's Jacobian ``F = d out / d xi``; rows 4-8 of
    ``F`` are those of the identity (the parameters are constant), so only ``M`` is formed.
    Each stage's derivative is propagated exactly (forward mode through the four stages).
    ``D, dk`` (4, 9) and ``sv`` (5, 5) are scratch. Returns the unknowns' values (5-tuple).
    """
    par = _unknowns(xi, c)
    jz = _slug_jacobian(par, c)
    xm = 0.5 * (x0 + x1)
    fm = 0.5 * (f0 + f1)
    sv[2, :] = 0.0
    M[:, :] = 0.0  # accumulates the stages' weighted dk
    _stage(xi, x0, f0, 0.0, True, 1.0, par, c, jz, sv, D, dk, M)
    _stage(xi, xm, fm, 0.5 * dt, False, 2.0, par, c, jz, sv, D, dk, M)
    _stage(xi, xm, fm, 0.5 * dt, False, 2.0, par, c, jz, sv, D, dk, M)
    _stage(xi, x1, f1, 1.0 * dt, False, 1.0, par, c, jz, sv, D, dk, M)
    h6 = dt / 6.0
    for i in range(N_SLUG):
        out[i] = xi[i] + h6 * sv[2, i]
        for j in range(N_STATE):
            M[i, j] = h6 * M[i, j]
        M[i, i] += 1.0
    for j in range(N_SLUG, N_STATE):
        out[j] = xi[j]
    return par


@njit(cache=True, inline="always")
def _measurement_row(xi, x, kp, c):
    """``F_T = (k_r + k_p) x - (k_p/A_p)(A_1 x_1 + A_2 x_2)`` [N] and the three non-zeros of
    its row Jacobian, ``(F_T, H_0, H_2, H_8)``; ``kp`` is the value of ``k_p``."""
    kr, Ap, A1, A2 = c.k_r, c.A_p, c.A_1, c.A_2
    S = A1 * xi[0] + A2 * xi[2]
    return (kr + kp) * x - kp * S / Ap, -kp * A1 / Ap, -kp * A2 / Ap, kp * (x - S / Ap)


@njit(cache=True)
def _measurement(xi, x, c, H):
    """:func:`_measurement_row` with ``H`` (9,) filled; returns ``F_T`` [N]."""
    h, H0, H2, H8 = _measurement_row(xi, x, c.k_p * math.exp(xi[8]), c)
    H[:] = 0.0
    H[0] = H0
    H[2] = H2
    H[8] = H8
    return h


@njit(cache=True)
def _symmetrize(P):
    """Make ``P`` exactly symmetric in place (the mean of it and its transpose)."""
    n = P.shape[0]
    for i in range(n):
        for j in range(i + 1, n):
            v = 0.5 * (P[i, j] + P[j, i])
            P[i, j] = v
            P[j, i] = v


# ----------------------------------------------------------------- the joint filter's step


class _Work(NamedTuple):
    """Scratch arrays of the joint filter's step (nothing in them outlives a step)."""

    M: np.ndarray  # (4, 9) slug rows of the step's Jacobian
    D: np.ndarray  # (4, 9) d(stage slug state)/d xi
    dk: np.ndarray  # (4, 9) d(stage rate)/d xi
    MP: np.ndarray  # (4, 9) M P
    sv: np.ndarray  # (5, 5) stage state, stage rate, weighted sum of rates, d(rate)/d theta rows 1, 3
    gain: np.ndarray  # (2, 9) P H^T and the gain K


def _work() -> _Work:
    n = N_STATE
    return _Work(np.empty((4, n)), np.empty((4, n)), np.empty((4, n)), np.empty((4, n)), np.empty((5, 5)),
                 np.empty((2, n)))


@njit(cache=True)
def _predict_covariance(P, M, MP, Q):
    """``P <- F P F^T + Q`` in place, ``F = [[M], [0 I]]`` (rows 4-8 of the identity).

    Only the slug rows and columns change; the slug block is formed on and above the
    diagonal and mirrored, so ``P`` stays exactly symmetric (``P`` and ``Q`` symmetric).
    Exact symmetry matters: a rounding asymmetry left alone grows step by step on long
    records (by 1e-3 relative within 7,000 samples of a sweep) until ``P`` is indefinite.
    """
    n = N_STATE
    for i in range(N_SLUG):  # MP = M P, row by row
        for j in range(n):
            MP[i, j] = 0.0
        for m in range(n):
            a = M[i, m]
            for j in range(n):
                MP[i, j] += a * P[m, j]
    for i in range(N_SLUG):
        for j in range(i, N_SLUG):
            v = 0.0
            for m in range(n):
                v += MP[i, m] * M[j, m]
            P[i, j] = v
            P[j, i] = v
        for j in range(N_SLUG, n):
            P[i, j] = MP[i, j]
            P[j, i] = MP[i, j]
    for i in range(n):
        for j in range(n):
            P[i, j] += Q[i, j]


@njit(cache=True)
def _joseph_update(xi, P, innov, H0, H2, H8, R, g):
    """Kalman update of ``xi`` and ``P`` (symmetric) in place with the measurement row
    ``H`` (non-zero at 0, 2, 8) and variance ``R`` [N^2]. Returns ``S`` [N^2].

    The Joseph form ``(I - K H) P (I - K H)^T + K R K^T``, expanded with ``b = P H^T`` and
    ``S = H b + R`` to ``P - K b^T - b K^T + S K K^T`` (the same algebra as filterpy's
    products) and formed on and above the diagonal only, then mirrored. ``g`` (2, 9)
    receives ``b`` and the gain ``K``.
    """
    n = N_STATE
    for i in range(n):
        g[0, i] = P[i, 0] * H0 + P[i, 2] * H2 + P[i, 8] * H8
    S = g[0, 0] * H0 + g[0, 2] * H2 + g[0, 8] * H8 + R
    for i in range(n):
        g[1, i] = g[0, i] / S
        xi[i] += g[1, i] * innov
    for i in range(n):
        Ki, bi, SKi = g[1, i], g[0, i], S * g[1, i]
        for j in range(i, n):
            v = P[i, j] - Ki * g[0, j] - bi * g[1, j] + SKi * g[1, j]
            P[i, j] = v
            P[j, i] = v
    return S


@njit(cache=True)
def _ekf_step(xi, P, x0, x1, f0, f1, y, dt, c, Q, R, M, D, dk, MP, sv, g):
    """Predict over ``[x0, x1]`` (air force ``f0 -> f1``) and update with ``y``, in place.

    ``M ... g`` are the scratch arrays (:class:`_Work`, passed one by one: a field read
    costs reference counting). Returns (innovation [N], S [N^2]).

    Exactly the textbook EKF with the Joseph update (as filterpy's), computed with the
    structure of ``F`` (identity below row 4) and ``H`` (three non-zeros), and the symmetry
    of ``P``.
    """
    par = _rk4(xi, x0, x1, f0, f1, dt, c, xi, M, D, dk, sv)
    _predict_covariance(P, M, MP, Q)
    # The prediction leaves the parameters (and so k_p = par[4]) where they were.
    h, H0, H2, H8 = _measurement_row(xi, x1, par[4], c)
    innov = y - h
    S = _joseph_update(xi, P, innov, H0, H2, H8, R, g)
    return innov, S


@njit(cache=True)
def _healthy(xi, P, innov, S):
    """No fault: finite innovation, positive ``S``, finite state, finite non-negative variances."""
    ok = math.isfinite(innov) and S > 0.0
    for i in range(xi.size):
        if not (math.isfinite(xi[i]) and P[i, i] >= 0.0 and math.isfinite(P[i, i])):
            ok = False
    return ok


@njit(cache=True)
def _ekf_run(xi, P, xs, ys, dt, c, Q, R, w, hist_xi, hist_sd, hist_innov, hist_S):
    """Run the filter over a record; sample 0 only sets the start. Stops at a fault.

    Returns the number of samples processed (``len(xs)`` unless the filter diverged).
    """
    T = xs.size
    n = xi.size
    M, D, dk, MP, sv, g = w
    hist_xi[0, :] = xi
    for i in range(n):
        hist_sd[0, i] = math.sqrt(max(P[i, i], 0.0))
    hist_innov[0] = 0.0
    hist_S[0] = 0.0
    for k in range(1, T):
        innov, S = _ekf_step(xi, P, xs[k - 1], xs[k], 0.0, 0.0, ys[k], dt, c, Q, R, M, D, dk, MP, sv, g)
        for i in range(n):
            hist_xi[k, i] = xi[i]
            hist_sd[k, i] = math.sqrt(max(P[i, i], 0.0))
        hist_innov[k] = innov
        hist_S[k] = S
        if not _healthy(xi, P, innov, S):
            return k + 1
    return T


def rk4_step(
    xi: np.ndarray, x0: float, x1: float, dt: float, consts: JointConsts, f0: float = 0.0, f1: float = 0.0
) -> tuple[np.ndarray, np.ndarray]:
    """Python entry to the compiled RK4 step of the joint model.

    ``xi`` (9,) state, inputs linear over the step ``x0 -> x1`` [m] (engine) and ``f0 -> f1``
    [N] (air force on slug 2), ``dt`` [s]. Returns ``(xi_next, F)``: (9,) and the step's
    Jacobian (9, 9).
    """
    out = np.empty(N_STATE)
    w = _work()
    _rk4(np.asarray(xi, dtype=float), float(x0), float(x1), float(f0), float(f1), float(dt), consts, out,
         w.M, w.D, w.dk, w.sv)
    F = np.eye(N_STATE)
    F[:N_SLUG] = w.M
    return out, F


def measurement(xi: np.ndarray, x: float, consts: JointConsts) -> tuple[float, np.ndarray]:
    """Python entry to the compiled measurement: ``(F_T [N], H (9,))`` at state ``xi`` (9,)
    and engine displacement ``x`` [m]."""
    H = np.empty(N_STATE)
    h = _measurement(np.asarray(xi, dtype=float), float(x), consts, H)
    return float(h), H


# ----------------------------------------------------------------- the environments' observer


def observer_matrices(consts: JointConsts, dt: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The RK4 step of the joint filter with its parameters held, as the linear map it is.

    With known parameters (those of ``consts``, ``theta = 0``) the slug dynamics are linear,
    so the RK4 step of :func:`rk4_step` over ``dt`` [s] is ``z' = Fz z + G [x0, x1, f0, f1]``
    exactly; this evaluates ``Fz`` (4, 4) and ``G`` (4, 4) from it (on unit vectors) and the
    measurement row: ``F_T = h_x x + H4 . z``. Returns ``(Fz, G, HH)`` with
    ``HH = [h_x, H4...]`` (5,).
    """
    Fz = np.empty((4, 4))
    G = np.empty((4, 4))
    zero = np.zeros(N_STATE)
    for j in range(4):
        e = zero.copy()
        e[j] = 1.0
        Fz[:, j] = rk4_step(e, 0.0, 0.0, dt, consts)[0][:4]
    for j, (x0, x1, f0, f1) in enumerate(np.eye(4)):
        G[:, j] = rk4_step(zero, x0, x1, dt, consts, f0, f1)[0][:4]
    h0, H = measurement(zero, 1.0, consts)
    return Fz, G, np.array([h0, H[0], H[1], H[2], H[3]])


@njit(cache=True)
def _observer_predict_covariance(P4, Fz, Q4, T, Pp):
    """``Pp = Fz P4 Fz^T + Q4`` (4, 4); ``T`` (4, 4) scratch (receives ``Fz P4``)."""
    for i in range(4):
        for j in range(4):
            v = 0.0
            for m in range(4):
                v += Fz[i, m] * P4[m, j]
            T[i, j] = v
    for i in range(4):
        for j in range(4):
            v = Q4[i, j]
            for m in range(4):
                v += T[i, m] * Fz[j, m]
            Pp[i, j] = v


@njit(cache=True)
def _observer_joseph(P4, Pp, HH, R, PHt, K, HP, T, AH):
    """Joseph update of the observer's covariance from the prediction ``Pp``, into ``P4``.

    ``HH[1:]`` is the measurement row on the slug state, ``R`` [N^2] its noise. Writes the
    gain ``K`` (4,); ``PHt, HP, AH`` (4,) and ``T`` (4, 4) are scratch. Returns ``S`` [N^2].
    """
    S = R
    for i in range(4):
        v = 0.0
        for j in range(4):
            v += Pp[i, j] * HH[1 + j]
        PHt[i] = v
        S += HH[1 + i] * v
    for i in range(4):
        K[i] = PHt[i] / S
    for j in range(4):
        v = 0.0
        for m in range(4):
            v += HH[1 + m] * Pp[m, j]
        HP[j] = v
    for i in range(4):  # A Pp = Pp - K (H Pp), kept in T
        for j in range(4):
            T[i, j] = Pp[i, j] - K[i] * HP[j]
    for i in range(4):
        v = 0.0
        for m in range(4):
            v += T[i, m] * HH[1 + m]
        AH[i] = v
    for i in range(4):
        for j in range(4):
            P4[i, j] = T[i, j] - AH[i] * K[j] + R * K[i] * K[j]
    _symmetrize(P4)
    return S


@njit(cache=True)
def _observer_riccati(P4, Fz, HH, Q4, R, w):
    """One covariance step (predict, Joseph update) of the held-parameter observer, in place.

    ``P4`` (4, 4); ``w`` (4, 13) workspace laid out as :func:`mount_env.estimation.reference.
    linear_observer_step` reads it: ``w[:, 1:5]`` the predicted covariance, ``w[:, 10]`` the
    gain. Returns ``S`` [N^2]. The recursion does not depend on the data.
    """
    Pp = w[:, 1:5]
    T = w[:, 5:9]
    _observer_predict_covariance(P4, Fz, Q4, T, Pp)
    return _observer_joseph(P4, Pp, HH, R, w[:, 9], w[:, 10], w[:, 12], T, w[:, 11])


@njit(cache=True)
def _gain_table(P4, Fz, HH, Q4, R, w, K, S):
    for t in range(S.size):
        S[t] = _observer_riccati(P4, Fz, HH, Q4, R, w)
        for i in range(4):
            K[t, i] = w[i, 10]


def observer_gains(
    Fz: np.ndarray, G: np.ndarray, HH: np.ndarray, Q4: np.ndarray, R: float, P0: np.ndarray, n: int
) -> tuple[np.ndarray, np.ndarray]:
    """Kalman gains (n, 4) and innovation variances (n,) [N^2] of the first ``n`` updates.

    ``Fz, G, HH`` from :func:`observer_matrices` (``G`` is not needed: the covariance does
    not see the inputs), ``Q4`` (4, 4) process noise per step, ``R`` [N^2] measurement noise,
    ``P0`` (4, 4) initial covariance. With the parameters held the observer is a linear
    Kalman filter whose covariance recursion does not depend on the data, so every env
    started from ``P0`` has the same sequence of gains: :func:`gain_observer_step` with
    these is the same filter as running the full update
    (:func:`mount_env.estimation.reference.linear_observer_step`, ``tests/test_ekf.py``).
    """
    P = np.array(P0, dtype=float)
    w = np.empty((4, 13))
    K = np.empty((n, 4))
    S = np.empty(n)
    _gain_table(P, np.ascontiguousarray(Fz, dtype=float), np.ascontiguousarray(HH, dtype=float),
                np.ascontiguousarray(Q4, dtype=float), float(R), w, K, S)
    return K, S


@njit(cache=True)
def gain_observer_step(
    z: np.ndarray, x0: float, x1: float, f0: float, f1: float, y: float,
    Fz: np.ndarray, G: np.ndarray, HH: np.ndarray, K: np.ndarray,
) -> float:
    """One observer update with a precomputed gain ``K`` (4,) (see :func:`observer_gains`).

    ``z`` (4,) slug state [m, m/s, m, m/s], updated in place; inputs linear over the step
    ``x0 -> x1`` [m] and ``f0 -> f1`` [N], ``y`` measured ``F_T`` [N]. Returns the
    innovation [N]. Allocation-free.
    """
    z0, z1, z2, z3 = z[0], z[1], z[2], z[3]
    for i in range(4):
        z[i] = (
            G[i, 0] * x0 + G[i, 1] * x1 + G[i, 2] * f0 + G[i, 3] * f1
            + Fz[i, 0] * z0 + Fz[i, 1] * z1 + Fz[i, 2] * z2 + Fz[i, 3] * z3
        )
    h = HH[0] * x1 + HH[1] * z[0] + HH[2] * z[1] + HH[3] * z[2] + HH[4] * z[3]
    innov = y - h
    for i in range(4):
        z[i] += K[i] * innov
    return innov


# ----------------------------------------------------------------- the filter


@dataclass
class EKFHistory:
    """What a run over a record leaves: per sample (T rows; sample 0 is the start).

    Attributes:
        xi: (T, 9) state estimates.
        sd: (T, 9) their standard deviations (sqrt of the covariance diagonal).
        innovation: (T,) ``F_T`` measured minus predicted [N].
        S: (T,) innovation variance [N^2].
        n_ok: samples processed before a fault (``T`` when none).
    """

    xi: np.ndarray
    sd: np.ndarray
    innovation: np.ndarray
    S: np.ndarray
    n_ok: int


def _symmetric(A, shape: tuple[int, int]) -> np.ndarray:
    """``A`` as a float array of ``shape``, made exactly symmetric (a no-op on a symmetric one)."""
    A = np.array(A, dtype=float).reshape(shape)
    return np.ascontiguousarray(0.5 * (A + A.T))


class JointEKF:
    """The joint EKF, compiled: ``step`` for online use, ``run`` for a whole record.

    Arguments:

    ========  ===========  ============================================================
    name      shape        meaning
    ========  ===========  ============================================================
    model     JointModel   known constants and the scale of the log-parameters
    dt        scalar       sample interval [s]
    xi0       (9,)         initial state
    P0        (9, 9)       initial covariance (symmetric)
    Q         (9, 9)       process noise per step (symmetric)
    R         scalar       measurement noise variance [N^2]
    ========  ===========  ============================================================
    """

    def __init__(self, model: JointModel, dt: float, xi0: np.ndarray, P0: np.ndarray, Q: np.ndarray, R: float):
        self.model = model
        self.dt = float(dt)
        self.xi = np.array(xi0, dtype=float).reshape(N_STATE)
        self.P = _symmetric(P0, (N_STATE, N_STATE))
        self.Q = _symmetric(Q, (N_STATE, N_STATE))
        self.R = float(R)
        self._w = _work()

    def set_covariance(self, P: np.ndarray) -> None:
        """Replace the covariance (9, 9) (e.g. to release parameters held during a burn-in)."""
        self.P[:, :] = _symmetric(P, (N_STATE, N_STATE))

    def step(
        self, x_prev: float, x_now: float, y_now: float, f_prev: float = 0.0, f_now: float = 0.0
    ) -> float:
        """One predict (inputs linear ``x_prev -> x_now`` [m] and air force ``f_prev ->
        f_now`` [N]) and update with the measured ``F_T`` ``y_now`` [N].

        Returns the innovation [N].
        """
        innov, _ = _ekf_step(
            self.xi, self.P, float(x_prev), float(x_now), float(f_prev), float(f_now),
            float(y_now), self.dt, self.model.consts, self.Q, self.R, *self._w,
        )
        return innov

    def run(self, x: np.ndarray, y: np.ndarray) -> EKFHistory:
        """Filter a whole record (input ``x`` [m], measurement ``y`` [N], both (T,))."""
        x = np.ascontiguousarray(x, dtype=float)
        y = np.ascontiguousarray(y, dtype=float)
        T = x.size
        hist = EKFHistory(np.zeros((T, N_STATE)), np.zeros((T, N_STATE)), np.zeros(T), np.zeros(T), T)
        hist.n_ok = int(
            _ekf_run(self.xi, self.P, x, y, self.dt, self.model.consts, self.Q, self.R, self._w,
                     hist.xi, hist.sd, hist.innovation, hist.S)
        )
        return hist
