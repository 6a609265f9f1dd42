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
    valve command [1] and time [s] of every simulation sample; the summed reward and the
    number of control steps."""

    F_T: np.ndarray
    phase: np.ndarray
    u: np.ndarray
    reward: float
    steps: int
    t: np.ndarray


def run_episode(controller: Controller, seed: int, **env_kwargs) -> Episode:
    """Run ``controller`` for one episode of its env (seeded), collecting every sample."""
    env = gym.make(controller.env_id, **env_kwargs)
    obs, info = env.reset(seed=seed)
    controller.reset(env.unwrapped, info)
    F, phase, u_all, t = [], [], [], []
    total = 0.0
    steps = 0
    done = False
    while not done:
        action = controller.act(obs, info)
        obs, r, terminated, truncated, info = env.step(action)
        F.append(info["F_T"][: info["n_sub"]])
        phase.append(info["phase_sim"][: info["n_sub"]])
        t.append(info["t_sim"][: info["n_sub"]])
        u_all.append(np.full(info["n_sub"], info["u"]))
        total += r
        steps += 1
        done = terminated or truncated
        if terminated:
            raise RuntimeError(f"{controller.name}: episode terminated ({info.get('fault')})")
    env.close()
    return Episode(
        np.concatenate(F), np.concatenate(phase), np.concatenate(u_all), total, steps, np.concatenate(t)
    )
