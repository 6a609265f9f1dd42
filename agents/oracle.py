"""The oracle: the best phase-locked valve command, found with full knowledge of the episode.

At reset the oracle copies the environment (``env.clone()``: plant, excitation, noise,
everything the episode will be), and on those copies it finds the command

    u(t) = u0 + sum_k Re w_k(t) sin(k phase) + Im w_k(t) cos(k phase),     k = 1, 2

(2nd and 4th engine orders, phase-locked to the crank signal) whose weights ``w_k(t)`` move
with time, so that it follows a run-up, a load step or a drifting speed, which one set of
coefficients for the whole episode could not.

Windows and knots. The oracle measures the orders in the windows of the benchmark's own order
tracker (:func:`agents.signals.order_windows`: Hann-tapered Fourier fits over
``cycles_per_window`` = 8 whole cycles, a window every 4 cycles), anchored where the
scenario's scored window starts (``score_from``) and extended back to the episode's start,
so the windows it cancels in are the very windows ``score: orders`` scores. Window ``j``'s
centre ``t_j`` is a knot (every 4 cycles: 0.16 s at 25 Hz, 0.08 s at 50 Hz); between two
knots the weights pass from one knot's ``W_j`` to the next's by ``cos^2`` (a smooth partition
of unity, :func:`knot_weights`), and hold the end knots' values beyond them.

How the weights are found, on copies only:

1. ``A_jk``: the residual order amplitudes of a trial run in window ``j``.
2. The secondary path per window and order, ``S_jk``: one small-modulation run per order
   (``probe`` on every knot), ``S_jk = (A_jk(probe) - A_jk(0)) / probe``.
3. Newton steps: with ``G_ji = sum_t c_j b_i / sum_t c_j`` (``c_j`` window ``j``'s taper,
   ``b_i`` knot ``i``'s weight: how much of knot ``i`` window ``j`` sees), the model
   ``A_k = A0_k + diag(S_k) G W_k`` gives the step ``W_k <- W_k - (diag(S_k) G)^-1 A_k``.
   Each knot's weights are limited so that ``u`` stays in [0, 1] at every phase, the 2nd
   order served first; a new trial measures the residual; the best trial's weights are kept.

It acts only through the env's public surface (``clone``, ``observation``, ``step`` and
``info``; ``control_rate``, ``n_steps``, and the scenario it was made with, ``config``). It
is the bound the other rows are read against: no real controller knows the episode in
advance. It acts in the continuous env.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .base import Controller, engine_order, u_to_action
from .signals import CYCLES_PER_WINDOW, order_fit, order_windows

__all__ = ["OracleController", "knot_weights"]


def knot_weights(t: np.ndarray, knots: np.ndarray) -> np.ndarray:
    """Weights ``b_j(t)`` (len(t), len(knots)) of the increasing ``knots`` [s]: between knots
    ``j`` and ``j + 1``, ``cos^2`` and ``sin^2`` of ``(pi / 2)`` times the fraction of the way;
    before the first knot and after the last, that knot's weight 1. Each row sums to 1."""
    t = np.asarray(t, dtype=float)
    B = np.zeros((t.size, knots.size))
    if knots.size == 1:
        B[:, 0] = 1.0
        return B
    j = np.clip(np.searchsorted(knots, t, side="right") - 1, 0, knots.size - 2)
    frac = np.clip((t - knots[j]) / (knots[j + 1] - knots[j]), 0.0, 1.0)
    c = np.cos(0.5 * np.pi * frac) ** 2
    rows = np.arange(t.size)
    B[rows, j] = c
    B[rows, j + 1] = 1.0 - c
    return B


def _within(W: np.ndarray, limit: float, orders: tuple[int, ...] = (1, 2)) -> np.ndarray:
    """``W`` (n_knots, n_orders) limited so that each knot's modulation
    ``sum_k Re W_k sin(k phase) + Im W_k cos(k phase)`` stays within ``+/- limit`` at every
    phase (so ``u`` stays in [0, 1]): the orders have the room in turn, the 2nd first, each
    scaled by the largest factor (in steps of 1/32) that keeps the peak within the limit.
    The 4th order at a high speed, which the valve cannot reach, asks for a large weight; it
    must not take the 2nd order's room."""
    ph = np.linspace(0.0, 2.0 * np.pi, 256, endpoint=False)
    s = np.linspace(0.0, 1.0, 33)
    W = W.copy()
    v = np.zeros((W.shape[0], ph.size))  # the modulation of the orders already placed
    for k, order in enumerate(orders):
        wave = W[:, k].real[:, None] * np.sin(order * ph) + W[:, k].imag[:, None] * np.cos(order * ph)
        peak = np.abs(v[:, None, :] + s[None, :, None] * wave[:, None, :]).max(axis=2)  # (knots, s)
        ok = peak <= limit
        best = np.where(ok.any(axis=1), s[np.argmax(np.where(ok, s[None, :], -1.0), axis=1)], 0.0)
        W[:, k] *= best
        v += best[:, None] * wave
    return W


class OracleController(Controller):
    """Phase-locked command with time-varying weights, tuned on copies of the very episode it
    plays (see the module docs).

    Arguments:
        u0: mean valve command.
        probe: weight of the modulation runs that measure the secondary paths.
        iterations: Newton steps (each one trial run of a copy).
        cycles_per_window: whole 2nd-order cycles per window (the benchmark's tracker's).
        periodic: one set of weights for the whole episode, fitted over the whole cycles of the
            scored window without a taper: the oracle as it was before the suite had
            time-varying scenarios (the bound of the issue's "80 % of the oracle" target on idle).
    """

    name = "oracle"
    orders = (1, 2)

    def __init__(self, u0: float = 0.5, probe: float = 0.05, iterations: int = 5,
                 cycles_per_window: int = CYCLES_PER_WINDOW, periodic: bool = False):
        self.u0, self.probe, self.iterations = u0, probe, iterations
        self.cycles_per_window, self.periodic = cycles_per_window, periodic

    # ------------------------------------------------------------------ the command

    def _u(self, obs: np.ndarray, w: np.ndarray) -> float:
        ph = float(engine_order(obs, self.dt)[0])
        u = self.u0
        for k, wk in zip(self.orders, w, strict=True):
            u += wk.real * math.sin(k * ph) + wk.imag * math.cos(k * ph)
        return u

    def _trial(self, env: Any, obs: np.ndarray, W: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """A copy of ``env`` run to its end with knot weights ``W``: ``F_T``, phase and time of
        every sample."""
        e = env.clone()
        plan = self._B_ctrl @ W
        F, phase, t = [], [], []
        o, step, done = obs, 0, False
        while not done:
            o, _, term, trunc, info = e.step(u_to_action(self._u(o, plan[min(step, len(plan) - 1)])))
            F.append(info["F_T"][: info["n_sub"]])
            phase.append(info["phase_sim"][: info["n_sub"]])
            t.append(info["t_sim"][: info["n_sub"]])
            step += 1
            done = term or trunc
        return np.concatenate(F), np.concatenate(phase), np.concatenate(t)

    def _setup(self, run: tuple[np.ndarray, np.ndarray, np.ndarray], score_from: float, n_steps: int) -> None:
        """Windows, knots and the matrix ``G`` from the samples of a first run."""
        _, phase, t = run
        anchor = int(min(np.searchsorted(t, score_from), t.size - 1))  # the first scored sample, as score_window
        if self.periodic:
            rel = (phase - phase[anchor]) / (2 * np.pi)
            hi = int(np.searchsorted(rel, np.floor(rel[-1])))  # whole cycles from the anchor on
            self._windows = [(anchor, hi, np.ones(hi - anchor))]
        else:
            self._windows = [wd for wd in order_windows(phase, self.cycles_per_window, anchor) if wd[1] - wd[0] > 10]
        self.knots = np.array([t[(lo + hi) // 2] for lo, hi, _ in self._windows])
        B = knot_weights(t, self.knots)
        self._G = np.array([w @ B[lo:hi] / w.sum() for lo, hi, w in self._windows])
        self._B_ctrl = knot_weights((np.arange(n_steps) + 0.5) * self.dt, self.knots)

    def _residual(self, run: tuple[np.ndarray, np.ndarray, np.ndarray]) -> np.ndarray:
        """``A_jk`` (n_windows, n_orders): the orders' amplitudes in each window."""
        F, phase, _ = run
        idx = np.asarray(self.orders) - 1
        return np.array([order_fit(F[lo:hi], phase[lo:hi], w, n_orders=4)[idx] for lo, hi, w in self._windows])

    # ------------------------------------------------------------------ controller

    def reset(self, env: Any, info: dict[str, Any]) -> None:
        obs = env.observation()
        self.dt = 1.0 / env.control_rate
        score_from = env.scenario.score_from
        n_ord = len(self.orders)
        self._B_ctrl = np.ones((env.n_steps, 1))
        run0 = self._trial(env, obs, np.zeros((1, n_ord), dtype=complex))
        self._setup(run0, score_from, env.n_steps)
        W = np.zeros((self.knots.size, n_ord), dtype=complex)
        A0 = self._residual(run0)
        S = np.zeros_like(A0)
        for k in range(n_ord):
            Wk = W.copy()
            Wk[:, k] = self.probe
            S[:, k] = (self._residual(self._trial(env, obs, Wk))[:, k] - A0[:, k]) / self.probe
        limit = 0.999 * min(self.u0, 1.0 - self.u0)
        A, best = A0, (float(np.sum(np.abs(A0) ** 2)), W)
        for _ in range(self.iterations):
            W = W.copy()
            for k in range(n_ord):
                W[:, k] -= np.linalg.solve(S[:, k, None] * self._G, A[:, k])
            W = _within(W, limit, self.orders)
            A = self._residual(self._trial(env, obs, W))
            err = float(np.sum(np.abs(A) ** 2))
            if err < best[0]:
                best = (err, W)
        self.W = best[1]
        self._plan_steps = self._B_ctrl @ self.W
        self._step = 0

    def act(self, obs: np.ndarray, info: dict[str, Any]) -> np.ndarray:
        w = self._plan_steps[min(self._step, len(self._plan_steps) - 1)]
        self._step += 1
        return u_to_action(self._u(obs, w))
