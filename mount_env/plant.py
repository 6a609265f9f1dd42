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

The cost of :meth:`Plant.simulate` is one fixed-size step per sample: linear in the length.
``x`` here is the dynamic displacement about the static equilibrium; the preload is added
by the virtual rig (:mod:`mount_env.rig`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import expm

from .actuator import PneumaticActuator, air_force
from .errors import ConfigError
from .model import LinearMount
from .params import ActuatorParams, MountParams, NonlinearParams

__all__ = ["Discretisation", "Plant", "Trajectory"]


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

    def step(self, z: np.ndarray, u0: np.ndarray, u1: np.ndarray, w: np.ndarray | None = None):
        """Advance states ``z`` of shape (..., 4) with inputs ``u0, u1`` of shape (..., 2).

        Valid for one plant (shape (4,)) and for a batch (shape (N, 4)) alike.
        """
        z1 = z @ self.Phi.T + u0 @ self.G0.T + u1 @ self.G1.T
        if w is not None:
            z1 = z1 + w @ self.Gw.T
        return z1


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
        nl = self.nonlinear
        self._c_q = (
            np.array([nl.c_q1, nl.c_q2]) if nl.orifice_turbulence and (nl.c_q1 or nl.c_q2) else None
        )
        self._beta = nl.beta if nl.rubber_stiffening and nl.beta > 0 else 0.0

    # ----------------------------------------------------------------- pieces of a step

    def slug_forces(self, z: np.ndarray) -> np.ndarray | None:
        """Turbulent orifice loss on slugs 1 and 2 [N], shape (..., 2); None when off."""
        if self._c_q is None:
            return None
        v = z[..., 1::2]
        return -self._c_q * np.abs(v) * v

    def outputs(self, z: np.ndarray, x: np.ndarray, F_air: np.ndarray):
        """``F_T`` [N], ``P`` [Pa], ``x_p`` [m] from states (..., 4) and inputs (...)."""
        lm = self.linear
        u = np.stack([x, F_air], axis=-1)
        F_T = z @ lm.C[0] + u @ lm.D[0]
        if self._beta:
            F_T = F_T + self.mount.k_r * self._beta * x**3
        P = z @ lm.C_P[0] + u @ lm.D_P[0]
        x_p = z @ lm.C_xp[0]
        return F_T, P, x_p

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
            u: (T,) valve command in [0, 1] held over each step, or None (valve at rest, 0).
                Needs an actuator.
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
        p_a, valve, u_arr = self._run_actuator(u, T)
        F_air = air_force(p_a, self.actuator) if self.actuator is not None else np.zeros(T)

        U = np.stack([x, F_air], axis=1)
        # The input part of every step is known in advance (one-way coupling): precompute it.
        drive = U[:-1] @ self.disc.G0.T + U[1:] @ self.disc.G1.T
        Z = np.empty((T, 4))
        Z[0] = 0.0 if z0 is None else np.asarray(z0, dtype=float)
        Phi_T = self.disc.Phi.T
        if self._c_q is None:
            for k in range(T - 1):
                Z[k + 1] = Z[k] @ Phi_T + drive[k]
        else:
            Gw_T = self.disc.Gw.T
            for k in range(T - 1):
                Z[k + 1] = Z[k] @ Phi_T + drive[k] + self.slug_forces(Z[k]) @ Gw_T
        F_T, P, x_p = self.outputs(Z, x, F_air)
        t = np.arange(T) * self.dt
        return Trajectory(t, x, F_T, Z, P, x_p, F_air, p_a, u_arr, valve)

    def _run_actuator(self, u: np.ndarray | None, T: int):
        if u is None:
            zeros = np.zeros(T)
            p_atm = self.actuator.p_atm if self.actuator is not None else np.nan
            return np.full(T, p_atm), zeros, zeros
        if self.actuator is None:
            raise ConfigError("Plant.simulate: a valve command 'u' needs an actuator")
        u = np.asarray(u, dtype=float)
        if u.shape != (T,):
            raise ValueError(f"u: expected shape ({T},) like x, got {u.shape}")
        act = PneumaticActuator(self.actuator, self.dt)
        act.reset()
        p0, s0 = float(act.p_a), float(act.s)
        # Command u[k] acts over the step k -> k+1; sample 0 is the state at rest.
        p_next, s_next = act.simulate(u[:-1])
        p_a = np.concatenate([[p0], p_next])
        valve = np.concatenate([[s0], s_next])
        return p_a, valve, u
