"""Learned valve controllers: stable-baselines3 training on the batched env, and loading.

Hyperparameters live in RL-Zoo-style YAML (``configs/hyperparams/<algo>.yml``, top-level keys
are env ids), so the same env and file also work with ``python -m rl_zoo3.train``. Training
uses the batched environment through the SB3 adapter, with ``VecNormalize`` when the file asks
for it; the normalisation statistics are saved beside the model, and :class:`RLController`
applies them when acting.

A saved run is a folder: ``model.zip``, ``vecnormalize.pkl`` (if normalised) and
``run.yaml`` (algo, env id, scenario, timesteps, the spaces, the command that made it).
"""

from __future__ import annotations

import ast
import sys
import time
from pathlib import Path
from typing import Any, Callable

import numpy as np

from mount_env.errors import ConfigError
from mount_env.params import config_dir, load_yaml_mapping, write_yaml_atomic

from .base import Controller

__all__ = ["ALGOS", "load_hyperparams", "train", "RLController"]

ALGOS = ("ppo", "sac")


def _algo_class(algo: str):
    import stable_baselines3 as sb3

    return {"ppo": sb3.PPO, "sac": sb3.SAC}[algo]


def load_hyperparams(algo: str, env_id: str) -> dict[str, Any]:
    """The hyperparameters of ``algo`` for ``env_id`` from ``configs/hyperparams/<algo>.yml``."""
    if algo not in ALGOS:
        raise ConfigError(f"--algo: unknown algorithm {algo!r}; available: {', '.join(ALGOS)}")
    path = config_dir() / "hyperparams" / f"{algo}.yml"
    data = load_yaml_mapping(path)
    if env_id not in data:
        raise ConfigError(
            f"{path}: no hyperparameters for env {env_id!r}; it has: {', '.join(data)}"
        )
    hp = dict(data[env_id])
    for key in ("policy_kwargs", "normalize"):
        if isinstance(hp.get(key), str):
            hp[key] = _literal(hp[key], path, key)
    return hp


def _literal(text: str, path, key):
    """RL-Zoo writes dicts as ``"dict(a=1)"`` or ``"{'a': 1}"``; read them without eval."""
    src = text.strip()
    try:
        if src.startswith("dict(") and src.endswith(")"):
            call = ast.parse(src, mode="eval").body
            return {kw.arg: ast.literal_eval(kw.value) for kw in call.keywords}
        return ast.literal_eval(src)
    except (ValueError, SyntaxError):
        raise ConfigError(f"{path}: key {key!r}: cannot read {text!r} as a literal") from None


class _Progress:
    """SB3 callback printing progress (percent, fps, time left) about every 5 %."""

    def __init__(self, total: int, say: Callable[[str], None]):
        from stable_baselines3.common.callbacks import BaseCallback

        outer = self

        class CB(BaseCallback):
            def _on_training_start(self):
                outer.t0 = time.perf_counter()
                outer.next = 5  # percent

            def _on_step(self):
                percent = 100 * self.num_timesteps // total
                if percent >= outer.next:
                    done = self.num_timesteps / total
                    el = time.perf_counter() - outer.t0
                    say(f"{min(percent, 100):3d}%  {self.num_timesteps} steps  {self.num_timesteps / el:,.0f} fps  "
                        f"{max(el * (1 - done) / max(done, 1e-9), 0.0):.0f} s left")
                    outer.next = 5 * (percent // 5 + 1)
                return True

        self.callback = CB()


def train(
    algo: str,
    env_id: str,
    timesteps: int | None,
    out_dir,
    scenario: str = "idle",
    n_envs: int | None = None,
    seed: int = 0,
    progress: Callable[[str], None] | None = None,
) -> Path:
    """Train and save; returns the run folder. See the module docstring."""
    from stable_baselines3.common.vec_env import VecNormalize

    from mount_env.envs.sb3 import make_sb3_vec_env

    say = progress or (lambda m: None)
    hp = load_hyperparams(algo, env_id)
    n_envs = int(n_envs or hp.pop("n_envs", 16))
    hp.pop("n_envs", None)
    total = int(timesteps or hp.pop("n_timesteps"))
    hp.pop("n_timesteps", None)
    normalize = hp.pop("normalize", False)
    policy = hp.pop("policy", "MlpPolicy")
    venv = make_sb3_vec_env(env_id, n_envs=n_envs, seed=seed, scenario=scenario)
    if algo == "sac" and not hasattr(venv.action_space, "low"):
        raise ConfigError(f"--algo sac needs a continuous action space; {env_id} has {venv.action_space}")
    if normalize:
        kw = normalize if isinstance(normalize, dict) else {}
        venv = VecNormalize(venv, **kw)
    try:
        import tensorboard  # noqa: F401

        tb = str(Path(out_dir) / "tb")
    except ImportError:
        tb = None
    model = _algo_class(algo)(policy, venv, seed=seed, device="cpu", tensorboard_log=tb, verbose=0, **hp)
    say(f"training {algo} on {env_id} ({scenario}), {n_envs} envs, {total} steps"
        + ("" if tb else " (TensorBoard not installed: no logs)"))
    model.learn(total, callback=_Progress(total, say).callback)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    model.save(out / "model.zip")
    if normalize:
        venv.save(str(out / "vecnormalize.pkl"))
    obs_space, act_space = venv.observation_space, venv.action_space
    write_yaml_atomic(out / "run.yaml", {
        "algo": algo, "env_id": env_id, "scenario": scenario, "timesteps": total,
        "n_envs": n_envs, "seed": seed,
        "observation_shape": list(obs_space.shape),
        "action": str(act_space),
        "command": " ".join(["mount-env"] + sys.argv[1:]) if sys.argv and "mount-env" in sys.argv[0] else "",
    }, header="A trained valve controller (mount-env train).")
    say(f"saved to {out}")
    return out


class RLController(Controller):
    """A saved SB3 policy acting deterministically, with its saved normalisation."""

    def __init__(self, run_dir):
        self.run_dir = Path(run_dir)
        if not (self.run_dir / "model.zip").is_file():
            raise ConfigError(f"{self.run_dir}: no model.zip (a folder written by mount-env train)")
        meta = load_yaml_mapping(self.run_dir / "run.yaml")
        self.algo = meta["algo"]
        self.name = self.algo
        self.env_id = meta["env_id"]
        self.meta = meta
        self.model = _algo_class(self.algo).load(self.run_dir / "model.zip", device="cpu")
        self._norm = None
        norm_path = self.run_dir / "vecnormalize.pkl"
        if norm_path.is_file():
            import pickle

            with open(norm_path, "rb") as fh:
                self._norm = pickle.load(fh)

    def reset(self, env, info):
        want = tuple(self.model.observation_space.shape)
        have = tuple(env.observation_space.shape)
        if want != have or type(self.model.action_space) is not type(env.action_space):
            raise ConfigError(
                f"{self.run_dir}: the model expects observations of shape {want} and actions "
                f"{self.model.action_space}, the env has {have} and {env.action_space}"
            )

    def act(self, obs, info):
        o = np.asarray(obs, dtype=np.float32)[None]
        if self._norm is not None:
            o = self._norm.normalize_obs(o)
        action, _ = self.model.predict(o, deterministic=True)
        return action[0]
