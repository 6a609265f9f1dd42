"""The oracle: the best periodic valve command, found with full knowledge of the episode.

At reset the oracle copies the environment (plant, excitation, noise: everything the episode
will be), and on those copies it finds the command

    u = u0 + a1 sin(phase) + b1 cos(phase) + a2 sin(2 phase) + b2 cos(2 phase)

(2nd and 4th engine orders, phase-locked to the crank) that cancels both orders over the
scored window (second half): it measures each order's secondary path on the copy by small
modulations, then takes Newton steps ``W_k <- W_k - A_k / S_k`` on the residual amplitudes
``A_k`` of trial runs. It is the bound the other rows are read against: no real controller
knows the episode in advance. It acts in the continuous env.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .base import Controller, engine_order, u_to_action
from .signals import order_amplitude

__all__ = ["OracleController"]


def _command(ph: float, u0: float, W: np.ndarray) -> float:
    return (u0 + W[0].real * np.sin(ph) + W[0].imag * np.cos(ph)
            + W[1].real * np.sin(2 * ph) + W[1].imag * np.cos(2 * ph))


def _trial(env, obs, u0: float, W: np.ndarray) -> tuple[complex, complex]:
    """Run a copy of ``env`` to the end with command ``W``; 2nd/4th-order force amplitudes
    over the second half."""
    e = env.clone()
    dt = 1.0 / e.control_rate
    F, phase = [], []
    done = False
    o = obs
    while not done:
        ph = float(engine_order(o, dt)[0])
        o, _, term, trunc, info = e.step(u_to_action(_command(ph, u0, W)))
        F.append(info["F_T"])
        phase.append(info["phase_sim"])
        done = term or trunc
    F, phase = np.concatenate(F), np.concatenate(phase)
    h = F.size // 2
    return order_amplitude(F[h:], phase[h:], 1), order_amplitude(F[h:], phase[h:], 2)


class OracleController(Controller):
    """Periodic command tuned on copies of the very episode it plays (see module docs)."""

    name = "oracle"

    def __init__(self, u0: float = 0.5, probe: float = 0.05, iterations: int = 5):
        self.u0, self.probe, self.iterations = u0, probe, iterations

    def reset(self, env: Any, info: dict[str, Any]) -> None:
        obs = env.observation()
        self.dt = 1.0 / env.control_rate
        W = np.zeros(2, dtype=complex)
        A0 = np.array(_trial(env, obs, self.u0, W))
        S = np.zeros(2, dtype=complex)
        for k in range(2):
            Wk = W.copy()
            Wk[k] = self.probe
            S[k] = (np.array(_trial(env, obs, self.u0, Wk))[k] - A0[k]) / self.probe
        A = A0
        for _ in range(self.iterations):
            W = W - A / S
            scale = min(1.0, min(self.u0, 1 - self.u0) / max(np.abs(W).sum(), 1e-12))
            W = W * scale  # keep u within [0, 1]
            A = np.array(_trial(env, obs, self.u0, W))
        self.W = W

    def act(self, obs: np.ndarray, info: dict[str, Any]) -> np.ndarray:
        ph = float(engine_order(obs, self.dt)[0])
        return u_to_action(_command(ph, self.u0, self.W))
