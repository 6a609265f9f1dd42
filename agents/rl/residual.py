"""Residual policies: a learned correction added to a classical controller's command.

A residual policy does not command the valve alone: a classical controller (the *base*:
FxLMS, or phase switching) runs beside it, and the valve gets

    a = clip(b + scale * a_policy, -1, 1)

where ``b`` is the base's action for the same observation and ``a_policy`` the policy's (in
[-1, 1], as SB3 clips it). Over FxLMS on the on/off valve (``HydroMountOnOff-v0``) that
corrected command is played through a sigma-delta modulator (:mod:`agents.modulator`, one per
env, reset with the base), as ``fxlms-onoff`` plays FxLMS's own. With phase switching as the
base (on ``HydroMountOnOff-v0`` or the continuous valve) the policy corrects the pulse instead of
the command: two numbers, ``duty + scale * a[0]`` and ``offset + scale * a[1]`` (of a
period), so that a small action moves the pulse's edges a little rather than flipping the
valve (a residual that flipped the base's decision where its action exceeded a threshold
never flipped in 300,000 steps: its evaluations stayed phase switching's to the last digit).
The policy sees ``b`` (phase switching's pulse as -1/+1) as one more observation row, after
the env's rows. This is residual policy learning (Silver et al. 2018, Johannink et al. 2019):
the policy starts where the base is (SB3 initialises the action mean near 0, so the first
rollouts play the base plus exploration noise) and has to learn only what the base lacks,
instead of rebuilding an adaptive feedforward from a memoryless observation, which is where
the plain policies stop (docs/control.md, "Why the learned policies stop short of FxLMS").

Why a base may be ``fxlms`` or ``phase`` only: in the batched env's ``SAME_STEP`` autoreset
the info handed back with a new episode's first observation is the old episode's last, and
the base's first action of an episode is computed from it. FxLMS adapts only from its second
step and phase switching never reads the force, so neither uses that info; PID's first
action reads the measured force (scaled by ``info["F_ref"]``, the old episode's), so it is
not offered. A test checks that a residual env with a zero policy plays the base's episodes
exactly, across an autoreset.

=========================== ==============================================================
name                        what it is
=========================== ==============================================================
:class:`ResidualSpec`       which base and what scale (the hyperparameter ``residual``)
:class:`Residual`           one env's base and the combination: what a played policy runs
:class:`ResidualVectorEnv`  the batched env with the base running in each sub-env, for
                            training (a Gymnasium ``VectorWrapper``)
=========================== ==============================================================

The base sees, in ``info``, only ``F_ref`` (the force scale of the observation's force row):
that is all FxLMS and phase switching read of it.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import gymnasium as gym
import numpy as np

from mount_env.errors import ConfigError
from mount_env.validation import check_value, number

from ..base import Controller
from ..fxlms import FxLMSController
from ..modulator import SigmaDelta
from ..phase import PhaseController

__all__ = ["BASES", "Residual", "ResidualSpec", "ResidualVectorEnv", "policy_space", "residual_spaces"]

#: The classical controllers a residual policy may run on (see the module docstring for why
#: these two). Each runs on either valve: FxLMS's command reaches the on/off valve through the
#: sigma-delta modulator.
BASES: dict[str, Callable[[], Controller]] = {"fxlms": FxLMSController, "phase": PhaseController}
#: The residual's reach: ``scale`` 1 lets the policy move the command across half the valve's range.
SCALE = number("1", "the residual's scale (the policy's action times it is added to the base's)",
               low=0.0, high=2.0, low_open=True)


@dataclass(frozen=True)
class ResidualSpec:
    """The hyperparameter ``residual``: ``{base: fxlms, scale: 0.5}``.

    ======= ===============================================================================
    key     meaning
    ======= ===============================================================================
    base    the classical controller the policy corrects (:data:`BASES`); required
    scale   the policy's action is multiplied by it before it is added, in (0, 2]; default 0.5
            (to the command for FxLMS, to the duty and the offset for phase switching)
    ======= ===============================================================================
    """

    base: str
    scale: float = 0.5

    @classmethod
    def of(cls, value: Any, where: str) -> ResidualSpec | None:
        """``value`` (a mapping, or ``None``/``False``: no residual) checked; anything else is a
        ConfigError naming ``where`` and the key."""
        if value is None or value is False:
            return None
        if not isinstance(value, Mapping):
            raise ConfigError(f"{where}: key 'residual': got {value!r}, expected a mapping such as "
                              "{base: fxlms, scale: 0.5}")
        unknown = sorted(map(str, set(value) - {"base", "scale"}))
        if unknown:
            raise ConfigError(f"{where}: key 'residual': unknown key {unknown[0]!r}, expected base and scale")
        if "base" not in value:  # no silent default: which controller runs beside the policy is the point
            raise ConfigError(f"{where}: key 'residual': no 'base', expected one of {', '.join(BASES)} "
                              "(and optionally scale, default 0.5)")
        base = value["base"]
        if not isinstance(base, str) or base not in BASES:
            raise ConfigError(f"{where}: key 'residual.base': got {base!r}, expected one of {', '.join(BASES)}")
        scale = check_value(where, "residual.scale", value.get("scale", cls.scale), SCALE, label="key")
        return cls(base, float(scale))

    def record(self) -> dict[str, Any]:
        """As ``run.yaml`` keeps it."""
        return {"base": self.base, "scale": self.scale}


def policy_space(spec: ResidualSpec) -> gym.spaces.Box:
    """The policy's actions: one number in [-1, 1] (FxLMS's command correction), or two (the
    phase pulse's duty and offset corrections)."""
    return gym.spaces.Box(-1.0, 1.0, (2 if spec.base == "phase" else 1,), np.float32)


def residual_spaces(space: gym.spaces.Box, action_space: gym.Space, spec: ResidualSpec) -> gym.spaces.Box:
    """The policy's observation space: the env's ``space`` with the base's action appended
    (one row in [-1, 1]); an env the residual cannot act in is a ConfigError. The policy's
    actions are :func:`policy_space`'s."""
    continuous = isinstance(action_space, gym.spaces.Box) and action_space.shape == (1,)
    onoff = isinstance(action_space, gym.spaces.Discrete) and action_space.n == 2
    if not (continuous or onoff):
        raise ConfigError(f"residual: the env's actions are {action_space}, expected the per-step valve command "
                          "Box(-1, 1, (1,)) of mount_env/HydroMount-v0 or the on/off valve Discrete(2) of "
                          "mount_env/HydroMountOnOff-v0")
    low = np.concatenate([space.low, [-1.0]]).astype(space.dtype)
    high = np.concatenate([space.high, [1.0]]).astype(space.dtype)
    return gym.spaces.Box(low, high, dtype=space.dtype)


class Residual:
    """One env's base controller and the combination, for a policy played one step at a time.

    ``reset(env, info)`` resets the base; ``observe(obs, info)`` asks the base for its action
    and gives the policy's observation (``obs`` and that action); ``act(policy_action)`` gives
    the valve's action.

    Parameters
    ----------
    spec
        Which base, what scale.
    action_space
        The env's action space: ``Box(-1, 1, (1,))`` or ``Discrete(2)``.
    """

    def __init__(self, spec: ResidualSpec, action_space: gym.Space):
        self.spec = spec
        self.onoff = isinstance(action_space, gym.spaces.Discrete)
        self.base = BASES[spec.base]()
        #: phase switching is corrected in its pulse's timing, FxLMS in its command
        self.timed = isinstance(self.base, PhaseController)
        #: FxLMS's corrected command on the on/off valve goes through a sigma-delta modulator
        self.modulator = SigmaDelta() if self.onoff and not self.timed else None
        self._b: np.ndarray | None = None
        self._timing: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def reset(self, env: Any, info: dict[str, Any]) -> None:
        self.base.reset(env, info)
        if self.modulator is not None:
            self.modulator.reset()
        self._b = None

    def observe(self, obs: np.ndarray, info: dict[str, Any]) -> np.ndarray:
        if self.timed:
            self._timing = self.base.timing(obs)
            self._b = np.array([2.0 * self.base.pulse(*self._timing) - 1.0], dtype=np.float32)
        else:
            self._b = np.asarray(self.base.act(obs, {"F_ref": info["F_ref"]}), dtype=np.float32).reshape(-1)
        return np.concatenate([np.asarray(obs, dtype=np.float32), self._b])

    def act(self, policy_action: np.ndarray) -> Any:
        """The valve's action: ``clip(b + scale a, -1, 1)`` on FxLMS's command (on the on/off
        valve that command, as ``u = (c + 1) / 2``, through the sigma-delta modulator); for phase
        switching its pulse with ``duty + scale a[0]`` (within [0, 1]) and ``offset + scale a[1]``
        (periods), as the env takes it (0/1 on the on/off valve)."""
        if self._b is None:
            raise RuntimeError("Residual: act() before observe()")
        a = np.clip(np.asarray(policy_action, dtype=np.float32).reshape(-1), -1.0, 1.0)
        s = self.spec.scale
        if self.timed:
            phase, duty, offset = self._timing
            u = self.base.pulse(phase, min(max(duty + s * float(a[0]), 0.0), 1.0), offset + s * float(a[1]))
            return int(u) if self.onoff else np.array([2.0 * u - 1.0], dtype=np.float32)
        c = np.clip(self._b + np.float32(s) * a, -1.0, 1.0).astype(np.float32)
        return c if self.modulator is None else self.modulator.step_action(c)


class ResidualVectorEnv(gym.vector.VectorWrapper):
    """The batched env with a base controller in every sub-env (see the module docstring).

    Observations gain the base's action row; ``step`` takes the policy's actions and steps
    the env with their combination with the base's (:meth:`Residual.act`). The base of a
    sub-env whose episode ended is reset and acts on the new episode's first observation
    (``SAME_STEP`` autoreset, as SB3 uses it); ``info["final_obs"]`` gains the base's action
    on the final observation, so that SB3 can bootstrap the value of a truncated episode in
    the policy's own observation space.

    Parameters
    ----------
    env
        A :class:`~mount_env.envs.vector.HydroMountVectorEnv` with the continuous or the on/off valve.
    spec
        Which base, what scale.
    """

    def __init__(self, env: gym.vector.VectorEnv, spec: ResidualSpec):
        super().__init__(env)
        self.residual = spec
        self.single_observation_space = residual_spaces(env.single_observation_space, env.single_action_space, spec)
        self.observation_space = gym.vector.utils.batch_space(self.single_observation_space, env.num_envs)
        self.single_action_space = policy_space(spec)
        self.action_space = gym.vector.utils.batch_space(self.single_action_space, env.num_envs)
        self._residuals = [Residual(spec, env.single_action_space) for _ in range(env.num_envs)]
        self._last_obs: np.ndarray | None = None

    def reset(self, *, seed: Any = None, options: dict[str, Any] | None = None) -> tuple[np.ndarray, dict[str, Any]]:
        obs, info = self.env.reset(seed=seed, options=options)
        mask = (options or {}).get("reset_mask")
        fresh = np.ones(self.num_envs, dtype=bool) if mask is None or self._last_obs is None else np.asarray(mask)
        for i in np.nonzero(fresh)[0]:
            self._residuals[i].reset(self.env.unwrapped, {})
        # a sub-env left out of a partial reset keeps its observation (its base must not act twice)
        out = (self._last_obs.copy() if self._last_obs is not None
               else np.zeros(self.observation_space.shape, np.float32))
        for i in np.nonzero(fresh)[0]:
            out[i] = self._residuals[i].observe(obs[i], _sub(info, i))
        self._last_obs = out
        return out.copy(), info

    def step(self, actions: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        policy = np.asarray(actions, dtype=np.float32).reshape(self.num_envs, -1)
        env_actions = np.stack([r.act(a) for r, a in zip(self._residuals, policy, strict=True)])  # (n, 1) or (n,)
        obs, reward, terminated, truncated, info = self.env.step(env_actions)
        done = np.nonzero(terminated | truncated)[0]
        if done.size and "final_obs" in info:
            final = np.zeros((self.num_envs, self.single_observation_space.shape[0]), dtype=np.float32)
            for i in done:
                final[i] = self._residuals[i].observe(info["final_obs"][i], _sub(info, i))
            info["final_obs"] = final
        for i in done:
            self._residuals[i].reset(self.env.unwrapped, {})
        self._last_obs = np.stack([r.observe(o, _sub(info, i))
                                   for i, (r, o) in enumerate(zip(self._residuals, obs, strict=True))])
        return self._last_obs.copy(), reward, terminated, truncated, info

    @property
    def autoreset_mode(self) -> Any:
        """The wrapped env's (SB3's adapter checks it)."""
        return self.env.unwrapped.autoreset_mode


def _sub(info: dict[str, Any], i: int) -> dict[str, Any]:
    """What a base reads of sub-env ``i``'s info."""
    return {"F_ref": float(info["F_ref"][i])}
