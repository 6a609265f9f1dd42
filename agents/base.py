"""One controller interface for classical and learned valve controllers alike.

A controller acts in one of the registered environments (``env_id``); the benchmark
(:mod:`agents.benchmark`) treats every controller the same way:

    ctrl.reset(env, info)            # at each episode start; env is the unwrapped env
    action = ctrl.act(obs, info)     # every step; info is the previous step's (or reset's)

Model-based controllers read the model from ``env`` (``env.model``, the mount the observer
knows: the identified one, and ``env.control_rate``, ``env.sim_rate``, ``env.n_steps``), as
controlgym's envs expose their matrices, and never the plant's true parameters. Everything a
controller reads of an env is its documented surface (``HydroMountEnv``'s "Methods and
attributes for controllers" and ``info``), never its internals. Learned controllers add
``learn``, ``save`` and ``load``.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import Any

import numpy as np

from mount_env.envs.observation import F2_SCALE, OBS_COS2, OBS_F2, OBS_F_T, OBS_SIN2

__all__ = ["Controller", "u_to_action", "engine_order", "measured_force", "design_items"]


def u_to_action(u: float) -> np.ndarray:
    """Valve command ``u`` in [0, 1] as the continuous env's action ``2u - 1``."""
    return np.array([2.0 * min(max(u, 0.0), 1.0) - 1.0], dtype=np.float32)


def engine_order(obs: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """``(phase, f2)`` of the 2nd engine order from observation(s) ``obs`` (last axis the
    rows): the crank phase half a control step ``dt`` ahead (the middle of the step the next
    command is held over), rad, and the frequency, Hz."""
    f2 = obs[..., OBS_F2] * F2_SCALE
    return np.arctan2(obs[..., OBS_SIN2], obs[..., OBS_COS2]) + np.pi * f2 * dt, f2


def design_items(env: Any) -> tuple[tuple[str, object], ...]:
    """The arguments (as sorted, hashable items) of the env a model-based controller is
    designed, tuned or measured in: the model ``env`` knows as the plant, at ``env``'s rates.
    Never the plant's own parameters."""
    return tuple(sorted({"model": env.model, "control_rate": env.control_rate,
                         "sim_multiple": env.config.sim_multiple}.items()))


def measured_force(obs: np.ndarray, info: dict[str, Any]) -> float:
    """The measured dynamic transmitted force in the observation, N."""
    return float(obs[OBS_F_T]) * info["F_ref"]


class Controller(ABC):
    """A valve controller.

    Attributes:
        name: short name used by the benchmark (``passive``, ``pid``, ...).
        env_id: the registered environment it acts in.
    """

    name: str = "controller"
    env_id: str = "mount_env/HydroMount-v0"

    def reset(self, env: Any, info: dict[str, Any]) -> None:  # noqa: B027 - optional hook, no-op by default
        """Prepare for an episode of ``env`` (the unwrapped env, for its model and rates)."""

    @abstractmethod
    def act(self, obs: np.ndarray, info: dict[str, Any]) -> np.ndarray:
        """The action for observation ``obs``; ``info`` is the last step's info."""

    def learn(self, *args: Any, **kwargs: Any) -> Any:  # pragma: no cover - classical controllers
        raise NotImplementedError(f"{self.name} does not learn")

    def save(self, path: Any) -> None:  # pragma: no cover
        raise NotImplementedError(f"{self.name} has nothing to save")

    def load(self, path: Any) -> Controller:  # pragma: no cover
        raise NotImplementedError(f"{self.name} has nothing to load")
