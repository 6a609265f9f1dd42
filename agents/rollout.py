"""Episodes of a controller in an environment, with the signals the benchmark scores."""

from __future__ import annotations

from dataclasses import dataclass

import gymnasium as gym
import numpy as np

import mount_env  # noqa: F401  (registers the ids)

from .base import Controller

__all__ = ["Episode", "run_episode"]


@dataclass
class Episode:
    """One episode at the simulation rate: transmitted force [N], 2nd-order phase [rad],
    valve command [1], and the summed reward."""

    F_T: np.ndarray
    phase: np.ndarray
    u: np.ndarray
    reward: float
    steps: int


def run_episode(controller: Controller, seed: int, **env_kwargs) -> Episode:
    """Run ``controller`` for one episode of its env (seeded), collecting every sample."""
    env = gym.make(controller.env_id, **env_kwargs)
    obs, info = env.reset(seed=seed)
    raw = env.unwrapped
    controller.reset(raw, info)
    core = raw.core
    F, u_all = [], []
    k_start = int(core.k_sim[0])
    total = 0.0
    steps = 0
    done = False
    while not done:
        action = controller.act(obs, info)
        obs, r, terminated, truncated, info = env.step(action)
        F.append(info["F_T"].copy())
        u_all.append(np.full(info["F_T"].size, info["u"]))
        total += r
        steps += 1
        done = terminated or truncated
        if terminated:
            raise RuntimeError(f"{controller.name}: episode terminated ({info.get('fault')})")
    F = np.concatenate(F)
    phase = core.phase[0, k_start + 1 : k_start + 1 + F.size].copy()
    env.close()
    return Episode(F, phase, np.concatenate(u_all), total, steps)
