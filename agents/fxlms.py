"""FxLMS: adaptive feedforward on the engine-order reference.

The valve command is ``u = u0 + w_s sin(phase) + w_c cos(phase)`` with the 2nd-order engine
phase from the crank signal (observation rows 7-8, half a control step ahead, since the
command is held over the step). The weights follow the filtered-x LMS rule

    w <- w - mu e r_f,   r_f = |S| [sin(phase + arg S), cos(phase + arg S)]

with ``e`` the measured dynamic transmitted force (observation row 5 times ``F_ref``) and
``S`` the secondary path at the current engine frequency, estimated on the identified model
with the actuator linearised about ``u0`` (:mod:`agents.secondary_path`), interpolated over
a grid of frequencies. Tuning: ``mu = mu0 / |S|^2`` sets the convergence time to about
``2 / mu0`` control steps (``mu0 = 0.02``: 0.1 s at 1 kHz), fast against the idle drift and
slow against the noise; the weights are clipped to keep ``u`` in [0, 1].
"""

from __future__ import annotations

import numpy as np

from .base import Controller, u_to_action
from .secondary_path import secondary_path

__all__ = ["FxLMSController"]


class FxLMSController(Controller):
    """Adaptive 2nd-order feedforward (see the module docstring).

    Arguments:
        mu0: normalised step size (per control step).
        u0: mean valve command the actuator is linearised about.
        f_grid: engine (2nd-order) frequencies [Hz] at which ``S`` is estimated.
    """

    name = "fxlms"

    def __init__(self, mu0: float = 0.02, u0: float = 0.5, f_grid=(18.0, 22.0, 25.0, 28.0, 32.0)):
        self.mu0, self.u0 = mu0, u0
        self.f_grid = np.asarray(f_grid, dtype=float)
        self._S = None

    def reset(self, env, info):
        cfg = env.config
        if self._S is None:
            kw = dict(control_rate=cfg.control_rate, sim_multiple=cfg.sim_multiple)
            if cfg.params is not None:
                kw["params"] = cfg.params
            self._S = np.array([secondary_path(float(f), self.u0, **kw) for f in self.f_grid])
        self.dt = 1.0 / cfg.control_rate
        self.w = np.zeros(2)
        self._ph_prev = None

    def _S_at(self, f2: float) -> complex:
        re = np.interp(f2, self.f_grid, self._S.real)
        im = np.interp(f2, self.f_grid, self._S.imag)
        return complex(re, im)

    def act(self, obs, info):
        f2 = float(obs[9]) * 100.0
        ph = float(np.arctan2(obs[7], obs[8]))
        S = self._S_at(f2)
        if self._ph_prev is not None:
            # Adapt on the error just measured, against the reference that produced it.
            e = float(obs[5]) * info["F_ref"]
            p = self._ph_prev
            r = abs(S) * np.array([np.sin(p + np.angle(S)), np.cos(p + np.angle(S))])
            self.w -= self.mu0 / abs(S) ** 2 * e * r
            limit = min(self.u0, 1.0 - self.u0)
            norm = np.hypot(*self.w)
            if norm > limit:
                self.w *= limit / norm
        self._ph_prev = ph
        lead = ph + np.pi * f2 * self.dt  # the middle of the step the command is held over
        return u_to_action(self.u0 + self.w[0] * np.sin(lead) + self.w[1] * np.cos(lead))
