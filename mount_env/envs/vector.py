"""N mounts stepped together in NumPy/numba: a native Gymnasium ``VectorEnv``.

Reached through ``gymnasium.make_vec("mount_env/HydroMount-v0", num_envs=N,
vectorization_mode="vector_entry_point")``. Sub-env ``i`` is the single
:class:`~mount_env.envs.hydromount.HydroMountEnv` seeded with ``seed + i`` (as
``SyncVectorEnv`` seeds its envs): same kernel, same random streams, same results.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from ..errors import ConfigError
from .config import EnvConfig
from .core import FAULTS, TAB_F2, TAB_K_SIM, TAB_P_A, TAB_PHASE, TAB_RESETS, TAB_U, TAB_VALVE, Episode, MountBatch
from .hydromount import action_space_for, observation_space_for, validate_actions
from .options import episodes_from_options
from .surface import ControllerSurface

__all__ = ["HydroMountVectorEnv"]


class HydroMountVectorEnv(ControllerSurface, VectorEnv):
    """The batched environment; see :class:`~mount_env.envs.hydromount.HydroMountEnv` for the
    spaces, rewards and arguments, which are the same per sub-env.

    Extra arguments:

    =================  ==========  =================================================
    name               default     meaning
    =================  ==========  =================================================
    num_envs           1           number of sub-envs
    max_episode_steps  None        truncate after this many steps (registration's)
    autoreset_mode     NEXT_STEP   ``AutoresetMode.NEXT_STEP`` (Gymnasium's default)
                                   or ``SAME_STEP`` (final obs in ``info``)
    =================  ==========  =================================================

    ``info`` holds arrays over the sub-envs: ``F_T`` (N, S) transmitted force at each
    simulation sample of the step, ``t_sim`` and ``phase_sim`` (N, S) the time and 2nd-order
    phase of those samples (``n_sub`` (N,) valid per row), ``u`` (mean valve command of the
    step), ``valve``, ``p_a``, ``t``, ``f2``, ``phase``, ``F_ref``; ``fault`` (strings) where
    an episode terminated; with ``observer="joint"``, ``observer_resets`` (N,) the joint
    observer's restarts in each sub-env's episode. ``model``, ``actuator_params``, ``control_rate``, ``sim_rate`` and
    ``n_steps`` are the single env's (the same for every sub-env).
    """

    def __init__(
        self,
        num_envs: int = 1,
        max_episode_steps: int | None = None,
        autoreset_mode: AutoresetMode | str = AutoresetMode.NEXT_STEP,
        render_mode: str | None = None,
        **kwargs: Any,
    ):
        if isinstance(num_envs, bool) or not isinstance(num_envs, int) or num_envs < 1:
            raise ConfigError(f"HydroMountVector: argument 'num_envs': got {num_envs!r}, expected a whole number >= 1")
        self.autoreset_mode = AutoresetMode(autoreset_mode)
        if self.autoreset_mode == AutoresetMode.DISABLED:
            raise ConfigError("HydroMountVector: argument 'autoreset_mode': DISABLED is not supported")
        if render_mode is not None:
            raise ConfigError("HydroMountVector: rendering is offered by the single env only")
        self.config = EnvConfig(**kwargs)
        self.num_envs = num_envs
        self.core = MountBatch(self.config, num_envs)
        self.max_episode_steps = max_episode_steps
        self.single_action_space = action_space_for(self.config.action_type)
        self.single_observation_space = observation_space_for(self.core.out.obs.shape[1])
        self.action_space = batch_space(self.single_action_space, num_envs)
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.metadata = {"autoreset_mode": self.autoreset_mode}
        self.render_mode = None
        self._rngs = [seeding.np_random(None)[0] for _ in range(num_envs)]
        self._steps = np.zeros(num_envs, dtype=np.int64)
        self._needs_reset = np.ones(num_envs, dtype=bool)


    def _reset_env(self, i: int, episode: Episode | None = None) -> None:
        self.core.reset_one(i, self._rngs[i], episode=episode)
        self._steps[i] = 0
        self._needs_reset[i] = False

    def reset(
        self, *, seed: int | list[int | None] | None = None, options: dict | None = None
    ) -> tuple[np.ndarray, dict]:
        episodes = episodes_from_options(self.core, options, self.num_envs, "HydroMountVector")
        if seed is None:
            seeds = [None] * self.num_envs
        elif isinstance(seed, int):
            seeds = [seed + i for i in range(self.num_envs)]
        else:
            seeds = list(seed)
            if len(seeds) != self.num_envs:
                raise ValueError(f"seed: got {len(seeds)} seeds, expected num_envs = {self.num_envs}")
        if seed is not None or not hasattr(self, "_seeded"):
            self._rngs = [seeding.np_random(s)[0] for s in seeds]
            self._seeded = True
        for i in range(self.num_envs):
            self._reset_env(i, episodes[i])
        c = self.core
        info = {"rpm": c.rpm.copy(), "F_ref": c.state.F_ref.copy(), "scenario": self.scenario_names()}
        return c.observe(), info

    def step(self, actions: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict]:
        actions = validate_actions(actions, self.config.action_type, self.num_envs, out=self.core.actions)
        c = self.core
        resetting = self._needs_reset
        any_reset = bool(resetting.any())
        if any_reset:
            resetting = resetting.copy()
            for i in np.nonzero(resetting)[0]:
                self._reset_env(int(i))
        k0 = c.state.k_sim.copy()
        out = c.step(actions, None if not any_reset else ~resetting)
        obs, reward = out.obs.copy(), out.reward.copy()
        terminated, truncated = out.terminated, out.truncated
        self._steps += 1 if not any_reset else ~resetting
        if self.max_episode_steps is not None:
            truncated |= (self._steps >= self.max_episode_steps) & ~terminated
        info = self._info(out, k0, terminated)
        done = terminated | truncated
        if self.autoreset_mode == AutoresetMode.NEXT_STEP:
            self._needs_reset = done
        elif done.any():  # SAME_STEP: reset now, hand the final observation over in info
            info["final_obs"] = np.where(done[:, None], obs, 0.0).astype(np.float32)
            info["_final_obs"] = done.copy()
            for i in np.nonzero(done)[0]:
                self._reset_env(int(i))
            obs = np.where(done[:, None], c.observe(), obs).astype(np.float32)
        return obs, reward, terminated, truncated, info

    def scenario_names(self) -> np.ndarray:
        """The scenario of each sub-env's current episode (names, an object array)."""
        names = [nm for nm, _ in self.core.scenarios]
        return np.array([names[j] for j in self.core.current], dtype=object)

    def _info(self, out, k0: np.ndarray, terminated: np.ndarray) -> dict:
        c = self.core
        tab = out.table
        n_sub = out.n_sub
        width = int(n_sub.max()) if self.num_envs else 0
        valid = np.arange(width)[None, :] < n_sub[:, None]
        samples = np.minimum(k0[:, None] + 1 + np.arange(width)[None, :], c.T)
        info = {
            "F_T": np.where(valid, out.F[:, :width], 0.0),
            "t_sim": c.t_sim[samples],
            "phase_sim": np.take_along_axis(c.drive.phase, samples, axis=1),
            "n_sub": n_sub,
            "u": tab[:, TAB_U].copy(),
            "valve": tab[:, TAB_VALVE].copy(),
            "p_a": tab[:, TAB_P_A].copy(),
            "t": c.t_sim[tab[:, TAB_K_SIM].astype(np.int64)],
            "f2": tab[:, TAB_F2].copy(),
            "phase": tab[:, TAB_PHASE].copy(),
            "F_ref": c.state.F_ref.copy(),
        }
        if self.config.observer == "joint":
            info["observer_resets"] = tab[:, TAB_RESETS].astype(np.int64)
        if terminated.any():
            info["fault"] = np.array([FAULTS.get(int(f), "") for f in c.state.fault], dtype=object)
            info["_fault"] = terminated.copy()
        return info
