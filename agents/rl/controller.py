"""The controller that plays a trained policy: :class:`RLController`."""

from __future__ import annotations

import os
from typing import Any

import numpy as np

from mount_env.errors import ConfigError

from ..base import Controller
from .residual import Residual, policy_space, residual_spaces
from .run_folder import RunFolder

__all__ = ["RLController"]


class RLController(Controller):
    """A saved SB3 policy acting deterministically, with its saved normalisation.

    Parameters
    ----------
    run_dir
        A folder written by ``mount-env train`` or an RL Zoo run folder
        (``logs/ppo/mount_env-HydroMount-v0_1``; see :mod:`agents.rl.run_folder`).

    Attributes
    ----------
    algo, name
        The algorithm (``ppo``, ``sac``); the benchmark relabels a folder by its path.
    env_id
        The registered env it was trained in, and acts in.
    trained_env_kwargs
        The environment arguments it was trained with, for the record: the benchmark scores
        every controller in the standard env.
    meta
        The run's record (``run.yaml``).
    model
        The SB3 model.
    """

    def __init__(self, run_dir: str | os.PathLike):
        run = RunFolder.read(run_dir)
        self.run_dir = run.path
        self.meta = run.meta
        self.algo = self.name = run.algo
        self.env_id = run.env_id
        self.trained_env_kwargs = {k: v for k, v in run.env_kwargs.items() if k not in ("scenario", "render_mode")}
        #: what the standard env it is scored in must share with its training env: the
        #: observer, which shapes the observation (``observer="joint"`` adds parameter rows)
        self.scoring_env_kwargs = {k: v for k, v in self.trained_env_kwargs.items() if k in ("observer",)}
        self.model = run.load_model()
        self._norm = run.load_normalization(self.model)
        self.frame_stack = run.frame_stack
        #: a residual policy's base and scale (its base runs beside the policy), or None
        self.residual = run.residual
        self._residual: Residual | None = None
        self._frames: np.ndarray | None = None

    def reset(self, env: Any, info: dict[str, Any]) -> None:
        """Refuse an env whose spaces are not the model's (a ConfigError with both); a new
        episode starts with an empty frame stack (zeros, as ``VecFrameStack`` starts)."""
        frame = RunFolder.frame_space_of(self.model.observation_space, self.frame_stack)
        want = tuple(frame.shape)
        have, acts = tuple(env.observation_space.shape), env.action_space
        if self.residual is not None:  # the policy sees the base's action too, and acts on it
            have = tuple(residual_spaces(env.observation_space, acts, self.residual).shape)
            acts = policy_space(self.residual)
        if want != have or type(self.model.action_space) is not type(acts):
            raise ConfigError(
                f"{self.run_dir}: the model expects observations of shape {want} and actions "
                f"{self.model.action_space}, the env has {have} and {env.action_space}"
                + (" (with its residual base's action)" if self.residual is not None else "")
            )
        if self.residual is not None:
            self._residual = Residual(self.residual, env.action_space)
            self._residual.reset(env, info)

        self._frames = np.zeros((1, *self.model.observation_space.shape), dtype=np.float32)

    def act(self, obs: np.ndarray, info: dict[str, Any]) -> np.ndarray:
        """The policy's deterministic action for ``obs``, normalised with the saved statistics
        (and stacked with the episode's previous ones, newest last, if it was trained so); a
        residual policy's observation has its base's action too, and its action is added to
        the base's."""
        if self.residual is not None:
            if self._residual is None:
                raise RuntimeError("RLController: act() before reset()")
            obs = self._residual.observe(obs, info)
        o = np.asarray(obs, dtype=np.float32)[None]
        if self._norm is not None:
            o = self._norm.normalize_obs(o)
        if self.frame_stack > 1:
            if self._frames is None:
                raise RuntimeError("RLController: act() before reset()")
            n = o.shape[-1]
            self._frames[..., :-n] = self._frames[..., n:]
            self._frames[..., -n:] = o
            o = self._frames
        action, _ = self.model.predict(o, deterministic=True)
        return action[0] if self._residual is None else self._residual.act(action[0])
