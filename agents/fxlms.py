"""FxLMS: adaptive feedforward on the engine-order references.

The valve command is ``u = u0 + sum_k w_s,k sin(k phase) + w_c,k cos(k phase)`` (k = 1: the
2nd engine order, k = 2: the 4th) with the 2nd-order engine phase from the crank signal
(observation rows ``OBS_SIN2``, ``OBS_COS2``, half a control step ahead, since the
command is held over the step). The weights follow the filtered-x LMS rule

    w_k <- w_k - mu_k e r_k,   r_k = |S_k| [sin(k phase + arg S_k), cos(k phase + arg S_k)]

with ``e`` the measured dynamic transmitted force (observation row 5 times ``F_ref``) and
``S_k`` the secondary path at ``k`` times the current engine frequency, estimated on the identified model
with the actuator linearised about ``u0`` (:mod:`agents.secondary_path`), interpolated over
a grid of frequencies. Tuning: ``mu_k = mu0 / |S_k|^2`` sets the convergence time to about
``2 / mu0`` control steps (``mu0 = 0.02``: 0.1 s at 1 kHz), fast against the idle drift and
slow against the noise; the weights are clipped to keep ``u`` in [0, 1].
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .base import Controller, design_items, engine_order, measured_force, u_to_action
from .secondary_path import secondary_path

__all__ = ["FxLMSController"]


class FxLMSController(Controller):
    """Adaptive feedforward on the engine orders (see the module docstring).

    Arguments:
        mu0: normalised step size (per control step).
        u0: mean valve command the actuator is linearised about.
        f_grid: engine (2nd-order) frequencies [Hz] at which ``S`` is estimated.
        orders: harmonics of the 2nd-order phase to cancel (1: the 2nd engine order,
            2: the 4th), each with its own two weights and secondary path.
    """

    name = "fxlms"

    def __init__(
        self, mu0: float = 0.02, u0: float = 0.5, f_grid=(18.0, 22.0, 25.0, 28.0, 32.0), orders=(1, 2)
    ):
        self.mu0, self.u0 = mu0, u0
        self.f_grid = np.asarray(f_grid, dtype=float)
        self.orders = tuple(orders)
        self._S = None

    def reset(self, env: Any, info: dict[str, Any]) -> None:
        if self._S is None:
            kw = dict(design_items(env))
            self._S = np.array(
                [[secondary_path(float(f), self.u0, order=k, **kw) for f in self.f_grid] for k in self.orders]
            )
        self.dt = 1.0 / env.control_rate
        self.w = np.zeros((len(self.orders), 2))
        self._ph_prev = None

    def _S_at(self, f2: float) -> np.ndarray:
        re = [np.interp(f2, self.f_grid, S.real) for S in self._S]
        im = [np.interp(f2, self.f_grid, S.imag) for S in self._S]
        return np.array(re) + 1j * np.array(im)

    def act(self, obs: np.ndarray, info: dict[str, Any]) -> np.ndarray:
        lead, f2 = (float(v) for v in engine_order(obs, self.dt))
        ph = lead - np.pi * f2 * self.dt  # the phase now, at the step's start
        S = self._S_at(f2)
        if self._ph_prev is not None:
            # Adapt on the error just measured, against the references that produced it.
            e = measured_force(obs, info)
            for i, k in enumerate(self.orders):
                p = k * self._ph_prev + np.angle(S[i])
                r = abs(S[i]) * np.array([np.sin(p), np.cos(p)])
                self.w[i] -= self.mu0 / abs(S[i]) ** 2 * e * r
            limit = min(self.u0, 1.0 - self.u0)
            total = np.hypot(self.w[:, 0], self.w[:, 1]).sum()
            if total > limit:  # keep u within [0, 1]
                self.w *= limit / total
        self._ph_prev = ph
        u = self.u0
        for i, k in enumerate(self.orders):
            u += self.w[i, 0] * np.sin(k * lead) + self.w[i, 1] * np.cos(k * lead)
        return u_to_action(u)
