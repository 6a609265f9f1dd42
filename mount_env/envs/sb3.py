"""stable-baselines3 on the batched environment: a ``VecEnv`` adapter.

SB3 resets a finished env within the same step and hands the last observation over in
``infos[i]["terminal_observation"]``; the batched env does exactly that in its
``SAME_STEP`` autoreset mode, so the adapter only reshapes what it returns. ``VecMonitor``
(applied by :func:`make_sb3_vec_env`) adds the episode statistics SB3 logs.

    from mount_env.envs.sb3 import make_sb3_vec_env
    venv = make_sb3_vec_env("mount_env/HydroMount-v0", n_envs=64, seed=0)
    model = stable_baselines3.PPO("MlpPolicy", venv).learn(100_000)
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode
from stable_baselines3.common.vec_env import VecEnv, VecMonitor

from ..errors import ConfigError
from ..validation import check_value, integer, shown
from .vector import HydroMountVectorEnv

__all__ = ["SB3VecEnvAdapter", "make_sb3_vec_env"]


class SB3VecEnvAdapter(VecEnv):
    """An SB3 ``VecEnv`` over a :class:`HydroMountVectorEnv` in ``SAME_STEP`` mode."""

    def __init__(self, venv: HydroMountVectorEnv | gym.vector.VectorWrapper):
        if venv.autoreset_mode != AutoresetMode.SAME_STEP:
            raise ValueError("SB3VecEnvAdapter needs the batched env in AutoresetMode.SAME_STEP")
        self.venv = venv
        super().__init__(venv.num_envs, venv.single_observation_space, venv.single_action_space)
        self._actions: np.ndarray | None = None

    def reset(self) -> np.ndarray:
        seeds = None if all(s is None for s in self._seeds) else list(self._seeds)
        obs, _ = self.venv.reset(seed=seeds, options=_batched_options(self._options))
        self._reset_seeds()
        self._reset_options()
        return obs

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = actions

    def step_wait(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[dict[str, Any]]]:
        obs, rewards, terminated, truncated, info = self.venv.step(self._actions)
        dones = terminated | truncated
        infos: list[dict[str, Any]] = [{} for _ in range(self.num_envs)]
        for i in np.nonzero(dones)[0]:
            infos[i]["terminal_observation"] = info["final_obs"][i]
            infos[i]["TimeLimit.truncated"] = bool(truncated[i] and not terminated[i])
            if "fault" in info and info["_fault"][i]:
                infos[i]["fault"] = info["fault"][i]
        return obs, rewards.astype(np.float32), dones, infos

    def close(self) -> None:
        self.venv.close()

    def get_attr(self, attr_name: str, indices: Any = None) -> list[Any]:
        return [getattr(self.venv, attr_name)] * len(self._indices(indices))

    def set_attr(self, attr_name: str, value: Any, indices: Any = None) -> None:
        setattr(self.venv, attr_name, value)

    def env_method(self, method_name: str, *args: Any, indices: Any = None, **kwargs: Any) -> list[Any]:
        return [getattr(self.venv, method_name)(*args, **kwargs)] * len(self._indices(indices))

    def env_is_wrapped(self, wrapper_class: type, indices: Any = None) -> list[bool]:
        return [False] * len(self._indices(indices))

    def _indices(self, indices) -> Sequence[int]:
        if indices is None:
            return range(self.num_envs)
        return [indices] if isinstance(indices, int) else list(indices)


def _batched_options(per_env: list[dict]) -> dict | None:
    """SB3's per-env options (``VecEnv.set_options``) as the batched env's: ``{key: [value
    per env]}`` (``None`` where a sub-env has no such key); ``None`` when none has any."""
    keys = sorted({k for o in per_env for k in (o or {})})
    if not keys:
        return None
    return {k: [(o or {}).get(k) for o in per_env] for k in keys}


def _batched_env_ids() -> list[str]:
    """The registered ids whose vector entry point is :class:`HydroMountVectorEnv` (mount_env's
    own, and any registered with it): the ids the adapter can drive. Another id's env lacks the
    batched env's arguments (``autoreset_mode``) and its ``SAME_STEP`` ``final_obs``."""
    from gymnasium.envs.registration import registry

    entry = f"{HydroMountVectorEnv.__module__}:{HydroMountVectorEnv.__qualname__}"
    return sorted(k for k, spec in registry.items()
                  if spec.vector_entry_point is HydroMountVectorEnv or spec.vector_entry_point == entry)


def make_sb3_vec_env(env_id: str, n_envs: int, seed: int | None = None, monitor: bool = True,
                     wrap: Callable[[gym.vector.VectorEnv], gym.vector.VectorEnv] | None = None, **kwargs) -> VecEnv:
    """The batched env of ``env_id`` with ``n_envs`` sub-envs, ready for stable-baselines3.

    ``kwargs`` are the environment's arguments (``scenario=...``, ...). ``wrap``: a Gymnasium
    vector wrapper put between the batched env and the adapter (it must keep ``SAME_STEP``
    autoreset and its ``final_obs``), e.g. a residual policy's base controller.
    """
    import mount_env  # noqa: F401  (registers the ids)

    ids = _batched_env_ids()
    if not isinstance(env_id, str) or env_id not in ids:
        raise ConfigError(f"make_sb3_vec_env: argument 'env_id': got {shown(env_id)}, expected an id of the batched "
                          f"env: {', '.join(ids)}")
    n_envs = check_value("make_sb3_vec_env", "n_envs", n_envs, integer("1", "sub-envs", low=1))
    if not isinstance(monitor, (bool, np.bool_)):
        raise ConfigError(f"make_sb3_vec_env: argument 'monitor': got {shown(monitor)}, expected True or False")
    if wrap is not None and not callable(wrap):
        raise ConfigError(f"make_sb3_vec_env: argument 'wrap': got {shown(wrap)}, expected a function of the "
                          "batched env (a vector wrapper) or None")
    venv = gym.make_vec(
        env_id, num_envs=n_envs, vectorization_mode="vector_entry_point",
        autoreset_mode=AutoresetMode.SAME_STEP, **kwargs,
    )
    raw = venv.unwrapped if hasattr(venv, "unwrapped") else venv
    adapter = SB3VecEnvAdapter(wrap(raw) if wrap is not None else raw)
    if seed is not None:
        adapter.seed(seed)
    return VecMonitor(adapter) if monitor else adapter
