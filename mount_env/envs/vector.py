"""N mounts stepped together in NumPy/numba: a native Gymnasium ``VectorEnv``.

Reached through ``gymnasium.make_vec("mount_env/HydroMount-v0", num_envs=N,
vectorization_mode="vector_entry_point")``. Sub-env ``i`` is the single
:class:`~mount_env.envs.hydromount.HydroMountEnv` seeded with ``seed + i`` (as
``SyncVectorEnv`` seeds its envs): same kernel, same random streams, same results.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium.error import ResetNeeded
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from ..errors import ConfigError, ConfigTypeError
from ..validation import check_value, integer
from .config import EnvConfig
from .core import (
    FAULTS,
    TAB_EKF_ERROR,
    TAB_F2,
    TAB_P_A,
    TAB_PHASE,
    TAB_RESETS,
    TAB_T,
    TAB_U,
    TAB_VALVE,
    TAB_Z_TRUE,
    Episode,
    MountBatch,
)
from .hydromount import action_space_for, observation_space_for, validate_actions
from .options import episodes_from_options, options_mapping, plain_seed
from .render import EpisodeTrace, FrameRenderer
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
    an episode terminated; ``z_true``, ``ekf_error`` (N, 4); with ``observer="joint"``,
    ``observer_resets`` (N,) the joint observer's restarts in each sub-env's episode. Every key
    ``k`` has its mask ``_k`` as Gymnasium's vector envs give it. At reset: ``rpm``, ``F_ref``,
    ``scenario``, and ``params`` (the drawn parameters, a dict per sub-env) under randomisation.
    ``model``, ``actuator_params``, ``control_rate``, ``sim_rate`` are the single env's (the
    same for every sub-env); ``n_steps``, ``scenario`` and ``scenario_name`` sub-env 0's.
    What a step returns (observations, rewards, ``info``'s arrays) is that step's own: no later
    step writes it, so it can be kept without a copy (several of ``info``'s arrays are views
    of one block the step wrote).

    As ``SyncVectorEnv``: ``call(name)`` and ``get_attr(name)`` give a tuple with one value per
    sub-env (of the names in :data:`SUB_ENV_ATTRIBUTES`); ``reset(options={"reset_mask":
    mask})`` resets the sub-envs where ``mask`` is True only; ``render_mode="rgb_array"`` keeps
    each sub-env's episode and ``render()`` gives a frame per sub-env. ``set_attr`` is refused:
    the sub-envs share one compiled configuration (``reset(options=...)`` changes episodes).
    ``step`` while a sub-env has never been reset (no ``reset`` yet, or a first ``reset`` whose
    ``reset_mask`` left it out) raises ``gymnasium.error.ResetNeeded``.
    """

    def __init__(
        self,
        num_envs: int = 1,
        max_episode_steps: int | None = None,
        autoreset_mode: AutoresetMode | str = AutoresetMode.NEXT_STEP,
        render_mode: str | None = None,
        **kwargs: Any,
    ):
        num_envs = check_value("HydroMountVector", "num_envs", num_envs, integer("1", "sub-envs", low=1))
        max_episode_steps = check_value("HydroMountVector", "max_episode_steps", max_episode_steps,
                                        integer("1", "control steps before truncation", low=1, optional=True))
        try:
            self.autoreset_mode = AutoresetMode(autoreset_mode)
        except ValueError:
            raise ConfigError(f"HydroMountVector: argument 'autoreset_mode': got {autoreset_mode!r}, expected one of "
                              f"{', '.join(repr(m.value) for m in AutoresetMode)}") from None
        if self.autoreset_mode == AutoresetMode.DISABLED:
            raise ConfigError("HydroMountVector: argument 'autoreset_mode': DISABLED is not supported")
        if render_mode not in (None, "rgb_array"):
            raise ConfigError(f"HydroMountVector: argument 'render_mode': got {render_mode!r}, expected None or "
                              "'rgb_array' (a window per sub-env is not offered: 'human' is the single env's)")
        self.config = EnvConfig.of(kwargs, "HydroMountVector")
        self.num_envs = num_envs
        self.core = MountBatch(self.config, num_envs)
        self.max_episode_steps = max_episode_steps
        self.single_action_space = action_space_for(self.config.action_type)
        self.single_observation_space = observation_space_for(self.core.out.obs.shape[1])
        self.action_space = batch_space(self.single_action_space, num_envs)
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        # render_fps: as the single env's (a frame per step, 30 / control_rate x real time)
        self.metadata = {"autoreset_mode": self.autoreset_mode, "render_modes": ["rgb_array"], "render_fps": 30}
        self.render_mode = render_mode
        self._traces = [EpisodeTrace() for _ in range(num_envs)] if render_mode is not None else None
        self._renderer: FrameRenderer | None = None
        self._rngs = [seeding.np_random(None)[0] for _ in range(num_envs)]
        self._steps = np.zeros(num_envs, dtype=np.int64)
        self._needs_reset = np.ones(num_envs, dtype=bool)
        #: sub-envs never reset (by reset(), or left out of every reset_mask): step() refuses them
        self._never_reset = np.ones(num_envs, dtype=bool)

    def _reset_envs(self, mask: np.ndarray, episodes: list[Episode | None] | None = None) -> None:
        """New episodes for the sub-envs where ``mask`` is True (together: their pre-rolls run
        as one batch), each from its own generator."""
        idx = np.nonzero(mask)[0]
        self.core.reset_many(idx, [self._rngs[i] for i in idx],
                             episodes=None if episodes is None else [episodes[i] for i in idx])
        if self._traces is not None:
            for i in idx:
                self._traces[i].clear()
        self._steps[idx] = 0
        self._needs_reset[idx] = False
        self._never_reset[idx] = False

    def reset(
        self, *, seed: int | list[int | None] | None = None, options: dict | None = None
    ) -> tuple[np.ndarray, dict]:
        options = options_mapping(options, "HydroMountVector")
        mask = _reset_mask(options.pop("reset_mask", None), self.num_envs)
        episodes = episodes_from_options(self.core, options, self.num_envs, "HydroMountVector")
        seed = plain_seed(seed)
        if seed is None:
            seeds = [None] * self.num_envs
        elif isinstance(seed, int):
            seeds = [seed + i for i in range(self.num_envs)]
        else:
            seeds = [plain_seed(s) for s in seed]
            if len(seeds) != self.num_envs:
                raise ValueError(f"seed: got {len(seeds)} seeds, expected num_envs = {self.num_envs}")
        if not hasattr(self, "_seeded"):
            self._rngs = [seeding.np_random(s)[0] for s in seeds]
            self._seeded = True
        elif seed is not None:
            for i in np.nonzero(mask)[0]:
                self._rngs[i] = seeding.np_random(seeds[i])[0]
        self._reset_envs(mask, episodes)  # (which clears their _needs_reset)
        c = self.core
        info = {"rpm": c.rpm.copy(), "F_ref": c.state.F_ref.copy(), "scenario": self.scenario_names()}
        # the others keep the observation they have: their state's, which their last step or
        # reset observed and nothing has changed since (zeros for a sub-env never reset)
        obs = c.observe()
        if not mask.all():
            obs[self._never_reset] = 0.0
            info = {k: np.where(mask, v, None) if v.dtype == object else v for k, v in info.items()}
        # the drawn parameters as SyncVectorEnv gathers the single env's dicts: one array per key
        keys = sorted({k for i in np.nonzero(mask)[0] for k in c.drawn[i]})
        params = {k: np.array([c.drawn[i].get(k, 0.0) if mask[i] else 0.0 for i in range(self.num_envs)])
                  for k in keys}
        info["params"] = _with_masks(params, mask)
        return obs, _with_masks(info, mask)

    def step(self, actions: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict]:
        if self._never_reset.any():
            self._refuse_step_before_reset()
        actions = validate_actions(actions, self.config.action_type, self.num_envs, out=self.core.actions, batched=True)
        c = self.core
        resetting = self._needs_reset
        any_reset = bool(resetting.any())
        if any_reset:
            resetting = resetting.copy()
            self._reset_envs(resetting)
        out = c.step(actions, None if not any_reset else ~resetting, fresh=True)  # arrays of this step's own
        obs, reward = out.obs, out.reward.copy()  # (a row of the table: kept alone, not the whole table)
        terminated, truncated = out.terminated, out.truncated
        self._steps += 1 if not any_reset else ~resetting
        if self.max_episode_steps is not None:
            truncated |= (self._steps >= self.max_episode_steps) & ~terminated
        info = self._info(out, terminated)
        if self._traces is not None:  # before a SAME_STEP reset, which starts the next episode's trace
            self._record(info)
        done = terminated | truncated
        if self.autoreset_mode == AutoresetMode.NEXT_STEP:
            self._needs_reset = done
        elif done.any():  # SAME_STEP: reset now, hand the final observation over in info
            info["final_obs"] = np.where(done[:, None], obs, 0.0).astype(np.float32)
            info["_final_obs"] = done.copy()
            self._reset_envs(done)
            obs = np.where(done[:, None], c.observe(), obs).astype(np.float32)
        return obs, reward, terminated, truncated, _with_masks(info, np.ones(self.num_envs, dtype=bool))

    def _refuse_step_before_reset(self) -> None:
        """``ResetNeeded`` (as Gymnasium's ``OrderEnforcing`` raises it) for a step while a
        sub-env was never reset: autoresetting it would start an episode from an unseeded
        random stream whose first observation the caller never saw."""
        if not hasattr(self, "_seeded"):
            raise ResetNeeded("HydroMountVector: step() was called before reset(); call reset() first")
        never = np.nonzero(self._never_reset)[0]
        shown_ids = ", ".join(str(int(i)) for i in never[:10])
        if never.size > 10:
            shown_ids += f", ... ({never.size} in all)"
        raise ResetNeeded(f"HydroMountVector: step() was called before reset() of sub-env(s) {shown_ids}: never reset "
                          "(left out of every options['reset_mask']); reset them first")

    # ------------------------------------------------------------------ SyncVectorEnv's API

    def call(self, name: str, *args: Any, **kwargs: Any) -> tuple[Any, ...]:
        """One value per sub-env of attribute or method ``name`` (one of
        :data:`SUB_ENV_ATTRIBUTES`; a method is called with ``args``, ``kwargs``)."""
        c = self.core
        if name not in SUB_ENV_ATTRIBUTES:
            raise AttributeError(f"HydroMountVector: call/get_attr: {name!r} is not a sub-env attribute here; "
                                 f"available: {', '.join(SUB_ENV_ATTRIBUTES)}")
        n = self.num_envs
        per_env = {
            "n_steps": lambda: tuple(c.n_ctrl_of(i) for i in range(n)),
            "scenario_name": lambda: tuple(self.scenario_names()),
            "scenario": lambda: tuple(c.scenarios[j][1] for j in c.current),
            "observation": lambda: tuple(c.observe()),
            "np_random": lambda: tuple(self._rngs),
        }
        if name in per_env:
            if args or kwargs:
                raise TypeError(f"HydroMountVector: {name!r} takes no arguments")
            return per_env[name]()
        value = getattr(self, name)
        return tuple(value(*args, **kwargs) if callable(value) else value for _ in range(n))

    def get_attr(self, name: str) -> tuple[Any, ...]:
        """:meth:`call` for an attribute."""
        return self.call(name)

    def set_attr(self, name: str, values: Any) -> None:
        """Refused: the sub-envs share one compiled configuration."""
        raise AttributeError(
            f"HydroMountVector: set_attr({name!r}): the sub-envs share one compiled configuration; make the env "
            "with the arguments wanted, or fix an episode's scenario or plant with reset(options=...)"
        )

    def render(self) -> tuple[np.ndarray, ...] | None:
        """A frame per sub-env of its episode now (``render_mode="rgb_array"``): each as the
        single env's ``render()`` gives it, ``(384, 512, 3)`` uint8, the last 0.2 s of
        simulated time. None without a render mode."""
        if self._traces is None:
            return None
        if self._renderer is None:
            self._renderer = FrameRenderer((self.actuator_params.p_vac, self.actuator_params.p_atm))
        F_ref = self.core.state.F_ref
        return tuple(self._renderer.frame(tr, float(F_ref[i])) for i, tr in enumerate(self._traces))

    def _record(self, info: dict) -> None:
        for i, trace in enumerate(self._traces):
            k = int(info["n_sub"][i])
            if k:
                trace.add_step(info["t_sim"][i, :k], info["F_T"][i, :k], float(info["t"][i]), float(info["p_a"][i]))

    def scenario_names(self) -> np.ndarray:
        """The scenario of each sub-env's current episode (names, an object array)."""
        names = [nm for nm, _ in self.core.scenarios]
        return np.array([names[j] for j in self.core.current], dtype=object)

    def _info(self, out, terminated: np.ndarray) -> dict:
        """The step's ``info``: views of ``out``, which is this step's own (``fresh``: no
        later step writes it) and which the kernel wrote whole."""
        c = self.core
        tab = out.table
        n_sub = out.n_sub
        width = int(n_sub.max()) if self.num_envs else 0
        info = {
            "F_T": out.F[:, :width],
            "t_sim": out.t[:, :width],
            "phase_sim": out.phase[:, :width],
            "n_sub": n_sub,
            "u": tab[TAB_U],
            "valve": tab[TAB_VALVE],
            "p_a": tab[TAB_P_A],
            "t": tab[TAB_T],
            "f2": tab[TAB_F2],
            "phase": tab[TAB_PHASE],
            "F_ref": c.state.F_ref.copy(),
            # (N, 4) views of the table's rows (a row per env, not contiguous: a copy of the two
            # cost 57 us a step at N = 4096, 4 % of the step)
            "z_true": tab[TAB_Z_TRUE:TAB_EKF_ERROR].T,
            "ekf_error": tab[TAB_EKF_ERROR:TAB_RESETS].T,
        }
        if self.config.observer == "joint":
            info["observer_resets"] = tab[TAB_RESETS].astype(np.int64)
        if terminated.any():
            info["fault"] = np.array([FAULTS.get(int(f), "") for f in c.state.fault], dtype=object)
            info["_fault"] = terminated.copy()
        return info


#: What ``call`` and ``get_attr`` give per sub-env.
SUB_ENV_ATTRIBUTES = ("model", "actuator_params", "control_rate", "sim_rate", "n_steps", "scenario", "scenario_name",
                      "config", "observation", "np_random", "spec", "render_mode")


def _reset_mask(mask: Any, n: int) -> np.ndarray:
    """``options["reset_mask"]`` checked as ``SyncVectorEnv`` checks it (all True if absent),
    with its wording and its exception types, each a :class:`ConfigError` too: a wrong shape a
    ``ConfigError`` (a ``ValueError``), a wrong type or dtype a :class:`ConfigTypeError` (a
    ``TypeError``). An all-False mask is accepted, as there (it resets nothing)."""
    if mask is None:
        return np.ones(n, dtype=bool)
    if not isinstance(mask, np.ndarray):
        raise ConfigTypeError(f"`options['reset_mask']` must be a numpy array, got {type(mask)}")
    if mask.shape != (n,):
        raise ConfigError(f"`options['reset_mask']` must have shape `({n},)`, got {mask.shape}")
    if mask.dtype != np.bool_:
        raise ConfigTypeError(f"`options['reset_mask']` must have `dtype=np.bool_`, got {mask.dtype}")
    return mask


def _with_masks(info: dict, valid: np.ndarray) -> dict:
    """Each key ``k`` with Gymnasium's ``_k`` mask (where the value holds): ``valid`` unless
    the key has its own (``_fault``). Each mask is an array of its own (rows of one block,
    which costs one allocation instead of one per key)."""
    keys = [k for k in info if not k.startswith("_") and "_" + k not in info]
    masks = np.empty((len(keys), valid.size), dtype=np.bool_)
    masks[:] = valid
    for k, mask in zip(keys, masks, strict=True):
        info["_" + k] = mask
    return info
