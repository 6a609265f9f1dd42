"""PID feedback on the measured dynamic transmitted force, with anti-windup, tuned by
numerical optimisation on the model.

``u = u0 + Kp e + Ki I + Kd de/dt`` with ``e = -F_T`` measured (observation row 5 times
``F_ref``), clipped to [0, 1]; the integrator is frozen while the command is saturated in the
direction it would push (conditional integration).

Tuning (:func:`tune_pid`): Nelder-Mead over the three gains on the design env (the model,
:func:`agents.base.design_items`) at idle, maximising the RMS reduction in dB against the
passive mount over the scored half of the episode, every trial on the same seed (common
random numbers: the objective is deterministic). The gains are scaled by the secondary path
at the scenario's 2nd order ``S(f0)`` (:mod:`agents.secondary_path`), so the search runs on
dimensionless loop gains ``x = |S| (Kp, Ki / w0, Kd w0)``; at ``w0`` the controller is the
complex gain ``Kp + j (Kd w0 - Ki / w0) = (x0 + j (x2 - x1)) / |S|``. The starts put the loop
gain ``S C`` at ``w0`` on the positive real axis (the phase that best opposes the 2nd order),
with magnitudes 0.5 and 1, the imaginary part carried by ``Kd`` or shared with ``Ki``; the
best of the polished starts is kept. The gains are not scheduled on the engine speed: gains
tuned at 600, 750 and 900 rpm and interpolated gained 0.3-0.6 dB on idle-random for three
times the tuning: the optimum jumps between modes from one speed to the next, and
interpolated gains can amplify the 4th order. A linear feedback cannot do much more here:
the path lags by 108 degrees at 25 Hz and by 200 at 50 Hz (docs/control.md, "Why feedback
is limited").
"""

from __future__ import annotations

import functools
import math
from typing import Any

import numpy as np
from scipy.optimize import minimize

from .base import Controller, design_items, measured_force, u_to_action
from .passive import PassiveController
from .rollout import run_episode
from .secondary_path import secondary_path
from .signals import rms_db

__all__ = ["PIDController", "tune_pid", "TUNE_SEED", "pid_score"]

#: The seed every tuning trial runs on (common random numbers); tests score on others.
TUNE_SEED = 0
#: The 2nd-order frequency of the tuning scenario (idle, 750 rpm), Hz.
TUNE_F2 = 25.0


class PIDController(Controller):
    """PID on the measured force; gains in 1/N, 1/(N s), s/N (``kp=None``: tuned on the
    design env at reset, :func:`tune_pid`)."""

    name = "pid"

    def __init__(self, kp: float | None = None, ki: float = 0.0, kd: float = 0.0, u0: float = 0.5):
        self.kp, self.ki, self.kd, self.u0 = kp, ki, kd, u0

    def reset(self, env: Any, info: dict[str, Any]) -> None:
        if self.kp is None:
            self.kp, self.ki, self.kd = tune_pid(design_items(env))
        self.dt = 1.0 / env.control_rate
        self.integral = 0.0
        self.e_prev = None

    def act(self, obs: np.ndarray, info: dict[str, Any]) -> np.ndarray:
        e = -measured_force(obs, info)
        de = 0.0 if self.e_prev is None else (e - self.e_prev) / self.dt
        self.e_prev = e
        u_free = self.u0 + self.kp * e + self.ki * self.integral + self.kd * de
        saturated_high = u_free >= 1.0 and e > 0
        saturated_low = u_free <= 0.0 and e < 0
        if not (saturated_high or saturated_low):  # anti-windup: conditional integration
            self.integral += e * self.dt
        return u_to_action(u_free)


@functools.cache
def _passive(env_items: tuple, scenario: Any, seed: int) -> np.ndarray:
    ep = run_episode(PassiveController(), seed=seed, scenario=scenario, **dict(env_items))
    return ep.F_T[ep.F_T.size // 2 :]


def pid_score(gains: tuple[float, float, float], env_items: tuple = (), scenario: Any = "idle",
              seed: int = TUNE_SEED) -> float:
    """RMS reduction [dB] of ``PIDController(*gains)`` against passive over the scored half
    of one episode of the env of ``env_items`` (the tuning objective)."""
    ep = run_episode(PIDController(*gains), seed=seed, scenario=scenario, **dict(env_items))
    return rms_db(_passive(env_items, scenario, seed), ep.F_T[ep.F_T.size // 2 :])


def _starts(phase: float) -> list[np.ndarray]:
    """Scaled starting gains whose loop gain at ``w0`` is ``rho`` on the positive real axis
    (``phase = -arg S``)."""
    c, s = math.cos(phase), math.sin(phase)
    return [np.array([0.5 * c, 0.0, 0.5 * s]), np.array([c, 0.0, s]), np.array([0.5 * c, -0.25 * s, 0.25 * s])]


@functools.cache
def tune_pid(env_items: tuple = (), scenario: Any = "idle", f0: float = TUNE_F2, start: tuple | None = None,
             maxfev: int = 120) -> tuple[float, float, float]:
    """``(Kp, Ki, Kd)`` maximising :func:`pid_score` on the env of ``env_items`` (the design
    env's arguments, :func:`agents.base.design_items`; default: the shipped model) and
    ``scenario`` (2nd order near ``f0`` Hz), by Nelder-Mead from three starts (the module
    docstring), or from the gains ``start`` alone. About 12 s on one core (three starts)."""
    S = secondary_path(float(f0), **dict(env_items))
    w0 = 2.0 * math.pi * f0
    scale = np.array([1.0, w0, 1.0 / w0]) / abs(S)

    def cost(x: np.ndarray) -> float:
        return -pid_score(tuple(float(v) for v in x * scale), env_items, scenario)

    starts = _starts(-float(np.angle(S))) if start is None else [np.asarray(start) / scale]
    best_x, best_cost = np.zeros(3), cost(np.zeros(3))
    for x0 in starts:
        simplex = np.vstack([x0, x0 + np.diag([0.2, 0.2, 0.2])])
        r = minimize(cost, x0, method="Nelder-Mead",
                     options={"initial_simplex": simplex, "xatol": 2e-3, "fatol": 5e-3, "maxfev": maxfev})
        if r.fun < best_cost:
            best_x, best_cost = r.x, float(r.fun)
    return tuple(float(v) for v in best_x * scale)
