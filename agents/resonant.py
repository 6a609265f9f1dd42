"""Resonant (internal-model) feedback at the engine orders, scheduled on the engine speed.

Feedback from the measured force alone: for each order ``k`` (1: the 2nd engine order, 2:
the 4th) an oscillator of its own, ``theta_k <- theta_k + 2 pi k f2 dt`` with ``f2`` the
current 2nd-order frequency (observation row ``OBS_F2``; the crank phase rows are not
read), and a resonator in the frame of that oscillator,

    W_k <- W_k + 2 mu e exp(-j theta_k)            (e the measured dynamic force, N)
    u    = u0 + sum_k Re(U_k exp(j (theta_k + k w2 dt / 2))),   U_k = -W_k / S_k(f2)

``W_k`` integrates the force's content at ``k f2``: from ``e`` to ``u`` this is the linear
resonator with poles at ``exp(+-j k w2 dt)`` (an internal model of the order, so the loop's
gain there is unbounded and the order is driven to zero), followed by the inverse of the
model's secondary path ``S_k`` at that frequency (:mod:`agents.secondary_path`, measured on
the design env, interpolated between grid points) and half a step of lead for the held
command, ``S``'s own convention. With ``U_k = -W_k / S_k`` the order's phasor obeys
``dW_k/dn = mu (A_k - W_k)`` while the frequency holds: a first-order loop in the rotating
frame whose time constant is ``1 / mu`` steps whatever ``|S|``, and which stays stable while
the model's phase of ``S`` is within 90 degrees of the plant's. Faster is not better: the
resonators' gain away from the orders, ``mu / (dt |w - k w2|)``, meets the mount's own
resonance near 10 Hz, where ``|S|`` is three times its 25 Hz value. ``mu = 0.01`` (a
100 ms time constant at 1 kHz) is the largest gain whose loop on the model keeps the
sensitivity peak below 6 dB (modulus margin 0.5; +4.4 dB at 8 Hz), and the best of a scan
in simulation (``benchmarks/feedback_limits.py``; 0.02 keeps 20 dB of the 2nd order's 59,
0.03 loses both orders). The
``W_k`` are scaled down together when their commands would leave [0, 1] (anti-windup).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .base import Controller, design_items, engine_order, measured_force, u_to_action
from .secondary_path import secondary_path

__all__ = ["ResonantController"]


class ResonantController(Controller):
    """Resonators at the engine orders on the measured force (see the module docstring).

    Arguments:
        mu: loop gain per control step (the inverse of the time constant in steps).
        u0: mean valve command, about which ``S`` is measured.
        orders: harmonics of the 2nd-order frequency to resonate at (1: the 2nd engine
            order, 2: the 4th).
        f_grid: 2nd-order frequencies [Hz] at which ``S`` is measured on the design env.
    """

    name = "resonant"

    def __init__(self, mu: float = 0.01, u0: float = 0.5, orders: tuple[int, ...] = (1, 2),
                 f_grid: tuple[float, ...] = (18.0, 20.0, 22.0, 24.0, 26.0, 28.0, 30.0, 32.0)):
        self.mu, self.u0 = mu, u0
        self.orders = tuple(orders)
        self.f_grid = np.asarray(f_grid, dtype=float)
        self._S: np.ndarray | None = None
        self._items: tuple | None = None

    def reset(self, env: Any, info: dict[str, Any]) -> None:
        items = design_items(env)
        if self._S is None or items != self._items:
            kw = dict(items)
            self._S = np.array(
                [[secondary_path(float(f), self.u0, order=k, **kw) for f in self.f_grid] for k in self.orders]
            )
            self._items = items
        self.dt = 1.0 / env.control_rate
        self.k = np.array(self.orders, dtype=float)
        self.W = np.zeros(len(self.orders), dtype=complex)
        self.theta = np.zeros(len(self.orders))

    def _S_at(self, f2: float) -> np.ndarray:
        return np.array([np.interp(f2, self.f_grid, S.real) + 1j * np.interp(f2, self.f_grid, S.imag)
                         for S in self._S])

    def act(self, obs: np.ndarray, info: dict[str, Any]) -> np.ndarray:
        _, f2 = engine_order(obs, self.dt)
        w = 2.0 * math.pi * float(f2) * self.k  # rad/s of each order
        e = measured_force(obs, info)
        self.W += 2.0 * self.mu * e * np.exp(-1j * self.theta)
        U = -self.W / self._S_at(float(f2))
        limit = min(self.u0, 1.0 - self.u0)
        total = float(np.abs(U).sum())
        if total > limit:  # keep u within [0, 1]: the resonators' states scaled back
            self.W *= limit / total
            U *= limit / total
        u = self.u0 + float(np.real(U * np.exp(1j * (self.theta + w * self.dt / 2.0))).sum())
        self.theta = np.mod(self.theta + w * self.dt, 2.0 * math.pi)
        return u_to_action(u)
