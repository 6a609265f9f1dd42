"""Phase-synchronised switching: the production scheme of pneumatic active mounts.

Once per period of the 2nd engine order the valve opens to vacuum for a fraction ``duty``
of the period, starting ``offset`` of a period after the crank signal's zero; ``(duty,
offset)`` come from a map over engine frequency. The map is filled by search on the
identified model (the env's default plant): for each frequency of the grid, a batched run
tries a coarse grid of (duty, offset) pairs, then a finer grid around the best, and keeps
the pair with the smallest 2nd-order force over the second half of the run (the chamber's
mean pressure settles in the first). At run time the map is interpolated at the measured
engine frequency. The command is the pulse train sampled at the control rate (mid-step).
"""

from __future__ import annotations

import functools
from typing import Any

import gymnasium as gym
import numpy as np

from .base import Controller, design_items, engine_order, u_to_action
from .secondary_path import fixed_rpm_scenario

__all__ = ["PhaseController", "tune_phase_map"]


def _pulse(phase: np.ndarray, duty, offset) -> np.ndarray:
    frac = np.mod(phase / (2 * np.pi) - offset, 1.0)
    return (frac < duty).astype(float)


def _score(duties: np.ndarray, offsets: np.ndarray, f2: float, env_kwargs: dict) -> np.ndarray:
    """2nd-order force amplitude [N] over the second half of a run, per (duty, offset)."""
    from .signals import order_amplitude

    n = duties.size
    venv = gym.make_vec(
        "mount_env/HydroMount-v0", num_envs=n, vectorization_mode="vector_entry_point",
        scenario=fixed_rpm_scenario("idle", 30.0 * f2), **env_kwargs,
    )
    obs, _ = venv.reset(seed=0)
    raw = venv.unwrapped
    n_steps = raw.n_steps
    F, P = [], []
    for step in range(n_steps):
        ph, _ = engine_order(obs, 1.0 / raw.control_rate)
        u = _pulse(ph, duties, offsets)
        obs, _, term, trunc, info = venv.step((2.0 * u - 1.0)[:, None].astype(np.float32))
        if step >= n_steps // 2:
            F.append(info["F_T"])
            P.append(info["phase_sim"])
    F = np.concatenate(F, axis=1)
    P = np.concatenate(P, axis=1)
    venv.close()
    return np.array([abs(order_amplitude(F[i], P[i])) for i in range(n)])


@functools.cache
def tune_phase_map(f_grid: tuple[float, ...], env_items: tuple = ()) -> np.ndarray:
    """(len(f_grid), 2) best (duty, offset) per frequency; see the module docstring."""
    env_kwargs = dict(env_items)
    out = []
    for f2 in f_grid:
        d, o = np.meshgrid(np.linspace(0.2, 0.8, 7), np.arange(12) / 12.0, indexing="ij")
        s = _score(d.ravel(), o.ravel(), f2, env_kwargs)
        d0, o0 = d.ravel()[np.argmin(s)], o.ravel()[np.argmin(s)]
        d, o = np.meshgrid(d0 + np.linspace(-0.08, 0.08, 5), o0 + np.linspace(-0.06, 0.06, 7), indexing="ij")
        d = np.clip(d, 0.05, 0.95)
        s = _score(d.ravel(), o.ravel(), f2, env_kwargs)
        out.append((d.ravel()[np.argmin(s)], np.mod(o.ravel()[np.argmin(s)], 1.0)))
    return np.array(out)


class PhaseController(Controller):
    """Valve pulses synchronised to the crank signal, (duty, offset) from a map over rpm.

    Arguments:
        f_grid: 2nd-order frequencies [Hz] of the map (idle: 600-960 rpm).
    """

    name = "phase"

    def __init__(self, f_grid=(20.0, 25.0, 30.0)):
        self.f_grid = tuple(float(f) for f in f_grid)
        self._map = None

    def reset(self, env: Any, info: dict[str, Any]) -> None:
        if self._map is None:
            self._map = tune_phase_map(self.f_grid, design_items(env))
        self.dt = 1.0 / env.control_rate

    def timing(self, obs: np.ndarray) -> tuple[float, float, float]:
        """``(phase, duty, offset)`` for observation ``obs``: the 2nd-order phase the command is
        held at (mid-step) and the map's pulse at the measured engine frequency."""
        lead, f2 = engine_order(obs, self.dt)
        f2 = float(f2)
        duty = np.interp(f2, self.f_grid, self._map[:, 0])
        # offsets wrap around: interpolate on the unit circle
        z = np.exp(2j * np.pi * self._map[:, 1])
        offset = np.angle(complex(np.interp(f2, self.f_grid, z.real), np.interp(f2, self.f_grid, z.imag))) / (2 * np.pi)
        return float(lead), float(duty), float(offset)

    @staticmethod
    def pulse(phase: float, duty: float, offset: float) -> float:
        """The valve command (0 or 1) of a pulse of ``duty`` starting ``offset`` of a period
        after the crank signal's zero, at 2nd-order ``phase``."""
        return float(_pulse(np.array(phase), duty, offset))

    def act(self, obs: np.ndarray, info: dict[str, Any]) -> np.ndarray:
        return u_to_action(self.pulse(*self.timing(obs)))
