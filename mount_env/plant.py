"""The plant: mount + pneumatic actuator + nonlinear aspects, advanced in time.

The engine displacement ``x(t)`` is prescribed (an engine or a shaker drives it), sampled
every ``dt``. The linear mount is discretised exactly (matrix exponential) for inputs that
are linear between samples (first-order hold), which is what :func:`scipy.signal.lsim`
assumes too, so the two agree to rounding. The actuator drives the mount one way (its
chamber volume is held constant, see :mod:`mount_env.actuator`), so each step first advances
the actuator, then the mount with the air force at both ends of the step.

Nonlinear aspects (:class:`~mount_env.params.NonlinearParams`), each off by default:

- turbulent orifice loss, a force ``-c_qi |x_i'| x_i'`` on slug i, held over the step from its
  start (exponential Euler: exact linear part, explicit nonlinear force);
- rubber stiffening, ``k_r x -> k_r x (1 + beta x^2)`` in ``F_T``; it does not act on the
  slugs (``k_r x`` carries no fluid).

With both off, the step is the exact linear one and nothing else is added.

One compiled step, :func:`plant_step`, advances one of N plants by one sample; its data travel
in three named bundles (:class:`MountMatrices`, :class:`~mount_env.actuator.ActuatorConsts`,
:class:`PlantState`). :class:`Plant` (and so the virtual rig) drives it over a record, the
environments drive it sample by sample inside their own compiled step: one physics code.
The cost of :meth:`Plant.simulate` is one fixed-size step per sample: linear in the length.
``x`` here is the dynamic displacement about the static equilibrium; the preload is added
by the virtual rig (:mod:`mount_env.rig`).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numba import njit
from scipy.linalg import expm

from .actuator import ActuatorConsts, ActuatorState, actuator_step, air_force, reset_actuator
from .errors import ConfigError
from .model import LinearMount
from .params import ActuatorParams, MountParams, NonlinearParams

__all__ = ["Discretisation", "MountMatrices", "PlantState", "plant_step", "output_force", "Plant", "Trajectory"]


@dataclass(frozen=True)
class Discretisation:
    """Exact discretisation of ``z' = A z + B u + B_force w`` over one step ``dt``.

    ``u = [x, F_air]`` is taken linear between samples (first-order hold), ``w`` (forces on
    the slugs) constant over the step (zero-order hold)::

        z[k+1] = Phi z[k] + G0 u[k] + G1 u[k+1] + Gw w[k]

    Shapes: ``Phi`` (4, 4), ``G0, G1, Gw`` (4, 2).
    """

    dt: float
    Phi: np.ndarray
    G0: np.ndarray
    G1: np.ndarray
    Gw: np.ndarray

    @classmethod
    def of(cls, lm: LinearMount, dt: float) -> Discretisation:
        n, m = 4, 4  # states; inputs: [x, F_air] then the two slug forces
        Bfull = np.hstack([lm.B, lm.B_force])
        M = np.zeros((n + 2 * m, n + 2 * m))
        M[:n, :n] = lm.A
        M[:n, n : n + m] = Bfull
        M[n : n + m, n + m :] = np.eye(m)
        E = expm(M * dt)
        Phi = E[:n, :n]
        Gamma1 = E[:n, n : n + m]  # integral of e^{A s} ds B: response to a held input
        Gamma2 = E[:n, n + m :] / dt  # response to a unit ramp, per unit change over dt
        G0 = (Gamma1 - Gamma2)[:, :2]
        G1 = Gamma2[:, :2]
        Gw = Gamma1[:, 2:]
        return cls(float(dt), Phi, G0, G1, Gw)

    def step(self, z: np.ndarray, u0: np.ndarray, u1: np.ndarray, w: np.ndarray | None = None) -> np.ndarray:
        """Advance states ``z`` of shape (..., 4) with inputs ``u0, u1`` of shape (..., 2).

        Valid for one plant (shape (4,)) and for a batch (shape (N, 4)) alike.
        """
        z1 = z @ self.Phi.T + u0 @ self.G0.T + u1 @ self.G1.T
        if w is not None:
            z1 = z1 + w @ self.Gw.T
        return z1


#: Mounts per block of ``MountMatrices.lanes``: the environments' batched step holds that
#: many envs in its SIMD lanes (mount_env.envs.core; 16: measured against 8, 32 and 64 at
#: N = 1024, more lanes spend more Newton iterations on lanes that have converged, fewer
#: more overhead per env).
LANES = 16
#: Rows of a block of ``MountMatrices.lanes``: Phi (16, row-major), G0, G1, Gw (8 each,
#: (r, c) at 2 r + c), C (4), D (2), c_q (2), k_r beta (1).
COEF_PHI, COEF_G0, COEF_G1, COEF_GW, COEF_C, COEF_D, COEF_CQ, COEF_KRB, N_COEF = 0, 16, 24, 32, 40, 44, 46, 48, 49


class MountMatrices(NamedTuple):
    """N mounts as the compiled step sees them (leading axis N), filled by :meth:`set`.

    ``Phi, G0, G1, Gw`` the exact discretisation (:class:`Discretisation`), ``C`` (N, 4) and
    ``D`` (N, 2) the output ``F_T = C z + D [x, F_air]``, ``c_q`` (N, 2) the turbulent
    orifice-loss coefficients [N s^2/m^2] (0: off), ``k_r_beta`` (N,) the rubber stiffening
    ``k_r beta`` [N/m^3] (0: off); ``lanes`` (ceil(N / LANES), N_COEF, LANES) the same
    numbers as the environments' batched step reads them: mount ``i`` in block
    ``i // LANES``, column ``i % LANES``, a row per number (rows ``COEF_*``), so that a
    block's are one contiguous piece of memory, copied into the step's scratch at once
    (gathering them from the arrays above cost more per step than the mount's arithmetic).
    """

    Phi: np.ndarray
    G0: np.ndarray
    G1: np.ndarray
    Gw: np.ndarray
    C: np.ndarray
    D: np.ndarray
    c_q: np.ndarray
    k_r_beta: np.ndarray
    lanes: np.ndarray

    @classmethod
    def zeros(cls, n: int) -> MountMatrices:
        return cls(
            np.zeros((n, 4, 4)), np.zeros((n, 4, 2)), np.zeros((n, 4, 2)), np.zeros((n, 4, 2)),
            np.zeros((n, 4)), np.zeros((n, 2)), np.zeros((n, 2)), np.zeros(n),
            np.zeros(((n + LANES - 1) // LANES, N_COEF, LANES)),
        )

    def set(self, i: int, mount: MountParams, nonlinear: NonlinearParams, dt: float) -> None:
        """Mount ``i``: ``mount`` with ``nonlinear``'s aspects, discretised over ``dt`` (the
        numbers of :func:`mount_column`, which keeps the last mounts it computed: the
        episodes of a batch that are not randomised share one mount, and its matrix
        exponential cost more than the rest of a reset but the excitation)."""
        col = mount_column(mount, nonlinear, float(dt))
        self.Phi[i] = col[COEF_PHI:COEF_G0].reshape(4, 4)
        self.G0[i] = col[COEF_G0:COEF_G1].reshape(4, 2)
        self.G1[i] = col[COEF_G1:COEF_GW].reshape(4, 2)
        self.Gw[i] = col[COEF_GW:COEF_C].reshape(4, 2)
        self.C[i], self.D[i], self.c_q[i] = col[COEF_C:COEF_D], col[COEF_D:COEF_CQ], col[COEF_CQ:COEF_KRB]
        self.k_r_beta[i] = col[COEF_KRB]
        self.lanes[i // LANES, :, i % LANES] = col


def mount_column(mount: MountParams, nonlinear: NonlinearParams, dt: float) -> np.ndarray:
    """One mount's numbers as :class:`MountMatrices` holds them, in the rows ``COEF_*`` of a
    block of ``MountMatrices.lanes`` (N_COEF,): ``mount`` with ``nonlinear``'s aspects,
    discretised over ``dt``. Kept for the last 256 (mount, aspects, step)s asked (the array is
    read-only: it is shared).

    Raises:
        ConfigError: ``mount`` is no MountParams, ``nonlinear`` no NonlinearParams, or ``dt``
            no positive finite step.
    """
    if not isinstance(mount, MountParams) or not isinstance(nonlinear, NonlinearParams):
        raise ConfigError(f"mount_column: got {type(mount).__name__} and {type(nonlinear).__name__}, expected "
                          "MountParams and NonlinearParams")
    if not (isinstance(dt, float) and math.isfinite(dt) and dt > 0.0):
        raise ConfigError(f"mount_column: argument 'dt': got {dt!r}, expected a positive finite step (s)")
    return _mount_column(mount, nonlinear, dt)


@functools.lru_cache(maxsize=256)
def _mount_column(mount: MountParams, nonlinear: NonlinearParams, dt: float) -> np.ndarray:
    lm = LinearMount.from_params(mount)
    d = Discretisation.of(lm, dt)
    nl = nonlinear
    c_q = [nl.c_q1, nl.c_q2] if nl.orifice_turbulence else [0.0, 0.0]
    k_r_beta = mount.k_r * nl.beta if nl.rubber_stiffening else 0.0
    col = np.concatenate([d.Phi.ravel(), d.G0.ravel(), d.G1.ravel(), d.Gw.ravel(), lm.C[0], lm.D[0], c_q, [k_r_beta]])
    col.flags.writeable = False
    return col


class PlantState(NamedTuple):
    """State of N plants, updated in place by :func:`plant_step`: the slug states ``z``
    (N, 4) ``[x_1 m, x_1' m/s, x_2 m, x_2' m/s]`` and the actuators' (the fields of
    :class:`~mount_env.actuator.ActuatorState`, flat: numba's parallel loops refuse nested
    bundles)."""

    z: np.ndarray
    p_a: np.ndarray
    valve: np.ndarray
    pending: np.ndarray
    head: np.ndarray
    p_vac: np.ndarray
    speed: np.ndarray
    lag: np.ndarray

    @classmethod
    def zeros(cls, n: int, ac: ActuatorConsts) -> PlantState:
        """N plants at rest."""
        return cls(np.zeros((n, 4)), *ActuatorState.zeros(n, ac))

    def reset(self, i: int, p_atm: float) -> None:
        """Plant ``i`` at rest."""
        self.z[i] = 0.0
        reset_actuator(self, i, p_atm)


@njit(cache=True, inline="always")
def output_force(i: int, z: np.ndarray, x: float, f_air: float, mm: MountMatrices) -> float:
    """Transmitted force [N] of mount ``i`` at slug state ``z`` (4,), displacement ``x`` [m]
    and air force ``f_air`` [N], rubber stiffening included."""
    return transmitted(mm.D[i, 0], mm.D[i, 1], mm.k_r_beta[i], mm.C[i, 0], mm.C[i, 1], mm.C[i, 2], mm.C[i, 3],
                       x, f_air, z[0], z[1], z[2], z[3])


# The step's formulas on scalars, so that the environments' batched step (which holds its
# envs' numbers in SIMD lanes, mount_env.envs.core) computes them as this module does, in
# the same order of operations: bit for bit the same numbers.


@njit(cache=True, inline="always")
def transmitted(d0: float, d1: float, k_r_beta: float, c0: float, c1: float, c2: float, c3: float,
                x: float, f_air: float, z0: float, z1: float, z2: float, z3: float) -> float:
    """``F_T = C z + D [x, F_air] + k_r beta x^3`` from the coefficients as scalars."""
    F = d0 * x + d1 * f_air + k_r_beta * x * x * x
    F += c0 * z0
    F += c1 * z1
    F += c2 * z2
    F += c3 * z3
    return F


@njit(cache=True, inline="always")
def orifice_force(c_q: float, v: float) -> float:
    """Turbulent orifice loss ``-c_q |v| v`` on a slug of velocity ``v``."""
    return -c_q * abs(v) * v


@njit(cache=True, inline="always")
def mount_row(g0x: float, g0f: float, g1x: float, g1f: float, gw0: float, gw1: float,
              phi0: float, phi1: float, phi2: float, phi3: float,
              x0: float, f0: float, x1: float, f1: float, w0: float, w1: float,
              z0: float, z1: float, z2: float, z3: float) -> float:
    """One row of ``z[k+1] = Phi z[k] + G0 u[k] + G1 u[k+1] + Gw w[k]`` from the row's
    coefficients (``u = [x, F_air]``)."""
    v = g0x * x0 + g0f * f0 + g1x * x1 + g1f * f1
    v += gw0 * w0 + gw1 * w1
    v += phi0 * z0 + phi1 * z1 + phi2 * z2 + phi3 * z3
    return v


@njit(cache=True, inline="always")
def plant_step(i: int, u: float, x0: float, x1: float, mm: MountMatrices, ac: ActuatorConsts, st: PlantState) -> float:
    """Advance plant ``i`` by one step ``ac.dt``: command ``u`` held, engine displacement
    linear from ``x0`` to ``x1`` [m]. Returns ``F_T`` [N] at the step's end.

    The actuator first (:func:`~mount_env.actuator.actuator_step`: dead time, valve lag,
    backward-Euler chamber), then the mount with the air force linear between the step's
    ends, the orifice loss held from the step's start. Allocation-free."""
    z = st.z[i]
    f0 = ac.A_a * (ac.p_atm - st.p_a[i])
    p1 = actuator_step(i, u, ac, st)
    f1 = ac.A_a * (ac.p_atm - p1)
    w0 = orifice_force(mm.c_q[i, 0], z[1])
    w1 = orifice_force(mm.c_q[i, 1], z[3])
    z0, z1, z2, z3 = z[0], z[1], z[2], z[3]
    for r in range(4):
        z[r] = mount_row(mm.G0[i, r, 0], mm.G0[i, r, 1], mm.G1[i, r, 0], mm.G1[i, r, 1], mm.Gw[i, r, 0],
                         mm.Gw[i, r, 1], mm.Phi[i, r, 0], mm.Phi[i, r, 1], mm.Phi[i, r, 2], mm.Phi[i, r, 3],
                         x0, f0, x1, f1, w0, w1, z0, z1, z2, z3)
    return output_force(i, z, x1, f1, mm)


@njit(cache=True)
def _simulate(x, u, mm, ac, st, F, Z, p, s):
    """Plant 0 over a record: sample k is the state at ``t = k dt`` (0 is the initial)."""
    Z[0] = st.z[0]
    p[0] = st.p_a[0]
    s[0] = st.valve[0]
    F[0] = output_force(0, st.z[0], x[0], ac.A_a * (ac.p_atm - p[0]), mm)
    for k in range(x.size - 1):
        F[k + 1] = plant_step(0, u[k], x[k], x[k + 1], mm, ac, st)
        Z[k + 1] = st.z[0]
        p[k + 1] = st.p_a[0]
        s[k + 1] = st.valve[0]
        if not (math.isfinite(F[k + 1]) and math.isfinite(p[k + 1])):
            F[k + 1 :] = np.nan
            Z[k + 1 :] = np.nan
            p[k + 1 :] = np.nan
            s[k + 1 :] = np.nan
            break


@dataclass
class Trajectory:
    """What :meth:`Plant.simulate` returns; arrays of length T (states (T, 4)), SI units.

    ``x`` and ``F_T`` are dynamic parts, about the static equilibrium.
    """

    t: np.ndarray  # s
    x: np.ndarray  # m, engine displacement
    F_T: np.ndarray  # N, transmitted force
    z: np.ndarray  # [x_1 m, x_1' m/s, x_2 m, x_2' m/s]
    P: np.ndarray  # Pa, upper-chamber pressure (dynamic)
    x_p: np.ndarray  # m, primary-rubber displacement
    F_air: np.ndarray  # N, actuator force on slug 2
    p_a: np.ndarray  # Pa, air-chamber pressure (absolute)
    u: np.ndarray  # valve command in [0, 1]
    valve: np.ndarray  # valve position in [0, 1]

    @property
    def x_1(self) -> np.ndarray:
        return self.z[:, 0]

    @property
    def x_2(self) -> np.ndarray:
        return self.z[:, 2]


class Plant:
    """Mount, optional pneumatic actuator and nonlinear aspects, advanced at a fixed ``dt``.

    Arguments:

    ============  ======================  ===================================================
    name          type                    meaning
    ============  ======================  ===================================================
    mount         MountParams             the mount (paper Eqs. 1-5)
    dt            float                   step [s], positive
    actuator      ActuatorParams or None  the pneumatic actuator; None: ``F_air = 0``
    nonlinear     NonlinearParams or None nonlinear aspects; None: all off
    ============  ======================  ===================================================

    A driver of the compiled :func:`plant_step` (the environments' physics too).
    """

    def __init__(
        self,
        mount: MountParams,
        dt: float,
        actuator: ActuatorParams | None = None,
        nonlinear: NonlinearParams | None = None,
    ):
        if not (isinstance(dt, (int, float)) and np.isfinite(dt) and dt > 0):
            raise ConfigError(f"Plant: argument 'dt': got {dt!r}, expected a positive finite step (s)")
        self.mount = mount
        self.dt = float(dt)
        self.actuator = actuator
        self.nonlinear = nonlinear if nonlinear is not None else NonlinearParams()
        self.linear = LinearMount.from_params(mount)
        self.disc = Discretisation.of(self.linear, self.dt)
        self.matrices = MountMatrices.zeros(1)
        self.matrices.set(0, mount, self.nonlinear, self.dt)
        # Without an actuator the compiled step still runs one, with no area to push through
        # (F_air = 0) and the valve at rest (the chamber stays at atmosphere).
        self.actuator_consts = ActuatorConsts.of(
            actuator if actuator is not None else ActuatorParams.from_yaml("pneumatic"), self.dt
        )
        if actuator is None:
            self.actuator_consts = self.actuator_consts._replace(A_a=0.0)

    # ----------------------------------------------------------------- pieces of a step

    def outputs(self, z: np.ndarray, x: np.ndarray, F_air: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``F_T`` [N], ``P`` [Pa], ``x_p`` [m] from states (..., 4) and inputs (...)."""
        lm = self.linear
        F_T = z @ lm.C[0] + np.stack([x, F_air], axis=-1) @ lm.D[0]
        k_r_beta = self.matrices.k_r_beta[0]
        if k_r_beta:
            F_T = F_T + k_r_beta * x**3
        return (F_T, *self._pressure_and_xp(z, x, F_air))

    def _pressure_and_xp(self, z: np.ndarray, x: np.ndarray, F_air: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``P`` [Pa] and ``x_p`` [m]: the outputs the compiled step does not give."""
        lm = self.linear
        return z @ lm.C_P[0] + np.stack([x, F_air], axis=-1) @ lm.D_P[0], z @ lm.C_xp[0]

    # ----------------------------------------------------------------- whole records

    def simulate(
        self,
        x: np.ndarray,
        u: np.ndarray | None = None,
        z0: np.ndarray | None = None,
    ) -> Trajectory:
        """Simulate a record.

        Arguments:
            x: (T,) engine displacement [m] at ``t = k dt``, about the static equilibrium.
            u: (T,) valve command in [0, 1] held over each step (``u[k]`` over ``k -> k+1``),
                or None (valve at rest, 0). Needs an actuator.
            z0: (4,) initial slug state; default at rest.

        Returns:
            A :class:`Trajectory` of length T; sample k is the state at ``t = k dt``.
        """
        x = np.asarray(x, dtype=float)
        if x.ndim != 1 or x.size < 1:
            raise ValueError(f"x: expected a 1-D array with at least one sample, got shape {x.shape}")
        if not np.all(np.isfinite(x)):
            raise ValueError("x: contains non-finite values")
        T = x.size
        u_arr = self._commands(u, T)
        st = PlantState.zeros(1, self.actuator_consts)
        if z0 is not None:
            st.z[0] = np.asarray(z0, dtype=float)
        F_T, Z, p_a, valve = np.empty(T), np.empty((T, 4)), np.empty(T), np.empty(T)
        _simulate(x, u_arr, self.matrices, self.actuator_consts, st, F_T, Z, p_a, valve)
        if self.actuator is None:
            F_air, p_a = np.zeros(T), np.full(T, np.nan)
        else:
            F_air = air_force(p_a, self.actuator)
        P, x_p = self._pressure_and_xp(Z, x, F_air)  # F_T is the compiled step's
        t = np.arange(T) * self.dt
        return Trajectory(t, x, F_T, Z, P, x_p, F_air, p_a, u_arr, valve)

    def _commands(self, u: np.ndarray | None, T: int) -> np.ndarray:
        if u is None:
            return np.zeros(T)
        if self.actuator is None:
            raise ConfigError("Plant.simulate: a valve command 'u' needs an actuator")
        u = np.asarray(u, dtype=float)
        if u.shape != (T,):
            raise ValueError(f"u: expected shape ({T},) like x, got {u.shape}")
        if not np.all(np.isfinite(u)):
            raise ValueError("u: contains non-finite values")
        return u
