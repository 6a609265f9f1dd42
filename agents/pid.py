"""PID feedback on the measured dynamic transmitted force, with anti-windup.

``u = u0 + Kp e + Ki I + Kd de/dt`` with ``e = -F_T`` measured (observation row 5 times
``F_ref``), clipped to [0, 1]; the integrator is frozen while the command is saturated in the
direction it would push (conditional integration). Tuning procedure (documented and run by
:func:`tune_pid`): on the identified model at idle, a grid over ``Kp`` (log-spaced, both
signs), then
``Ki`` and ``Kd`` around the best, keeping the gains with the smallest RMS force over the
second half of a 1 s run. Feedback must fight the actuator's lag (valve 2 ms, chamber ~ms)
at 25 Hz, so PID is the baseline that shows what feedback alone can do.
"""

from __future__ import annotations

import functools
from typing import Any

import numpy as np

from .base import Controller, design_items, measured_force, u_to_action
from .passive import PassiveController
from .rollout import run_episode
from .signals import rms_db

__all__ = ["PIDController", "tune_pid"]


class PIDController(Controller):
    """PID on the measured force; gains in 1/N, 1/(N s), s/N."""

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
def tune_pid(env_items: tuple = ()) -> tuple[float, float, float]:
    """Gains by grid search on the model at idle (see the module docstring); ``env_items``
    the design env's arguments (:func:`agents.base.design_items`; default: the shipped model)."""
    kw = dict(env_items)
    control_rate = kw.get("control_rate", 1000.0)
    passive = run_episode(PassiveController(), seed=0, **kw)
    half = passive.F_T.size // 2

    def score(kp, ki, kd):
        ep = run_episode(PIDController(kp, ki, kd), seed=0, **kw)
        return rms_db(passive.F_T[half:], ep.F_T[half:])

    best = (0.0, 0.0, 0.0)
    best_db = score(*best)
    # Both signs: at 25 Hz the secondary path lags by about 110 degrees, so which sign
    # damps depends on the frequency; the search decides.
    for kp in np.concatenate([np.geomspace(1e-3, 0.1, 7), -np.geomspace(1e-3, 0.1, 7)]):
        db = score(kp, 0.0, 0.0)
        if db > best_db:
            best, best_db = (kp, 0.0, 0.0), db
    kp = best[0]
    for ki in (0.0, 0.1 * kp * control_rate / 25, kp * control_rate / 25):
        for kd in (0.0, kp / (2 * np.pi * 250), kp / (2 * np.pi * 25)):
            db = score(kp, ki, kd)
            if db > best_db:
                best, best_db = (kp, ki, kd), db
    return tuple(float(v) for v in best)
