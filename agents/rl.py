"""Learned valve controllers: stable-baselines3 training on the batched env, and loading.

Hyperparameters live in RL-Zoo-style YAML (``configs/hyperparams/<algo>.yml``, top-level keys
are env ids), so the same env and file also work with ``python -m rl_zoo3.train``. Training
uses the batched environment through the SB3 adapter, with ``VecNormalize`` when the file asks
for it; the normalisation statistics are saved beside the model, and :class:`RLController`
applies them when acting.

A saved run is a folder: ``model.zip``, ``vecnormalize.pkl`` (if normalised) and
``run.yaml`` (algo, env id, scenario, timesteps, the hyperparameters, the spaces, the command
that made it). Each file is written whole or not at all.

Keys of the YAML beyond the algorithm's own arguments, as in RL Zoo: ``n_envs``,
``n_timesteps``, ``policy``, ``normalize`` (VecNormalize's arguments) and ``env_kwargs``
(the environment's arguments, e.g. ``reward_tau``).
"""

from __future__ import annotations

import ast
import contextlib
import copy
import math
import shlex
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from mount_env.errors import ConfigError
from mount_env.files import atomic_path
from mount_env.params import config_dir, load_yaml_mapping, yaml_text

from .base import Controller

__all__ = ["ALGOS", "RLController", "is_run_folder", "load_hyperparams", "parse_overrides", "train"]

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
    for key in ("policy_kwargs", "normalize", "env_kwargs"):
        if isinstance(hp.get(key), str):
            hp[key] = _literal(hp[key], path, key)
    return hp


def parse_overrides(items) -> dict[str, Any]:
    """``["gamma=0.99", "policy_kwargs=dict(net_arch=[32])"]`` -> a dict of literals (RL
    Zoo's ``-params``); a value that is not a literal stays a string."""
    out: dict[str, Any] = {}
    for item in items or ():
        key, sep, text = item.partition("=")
        if not sep or not key.strip():
            raise ConfigError(f"--hyperparams: got {item!r}, expected KEY=VALUE")
        try:
            out[key.strip()] = _literal(text, "--hyperparams", key.strip())
        except ConfigError:
            out[key.strip()] = text
    return out


def _literal(text: str, path, key):
    """RL-Zoo writes dicts as ``"dict(a=1)"`` or ``"{'a': 1}"``, nested, with ``nn.ReLU``-like
    activation names; read them without eval."""
    try:
        return _node(ast.parse(text.strip(), mode="eval").body)
    except (ValueError, SyntaxError, TypeError, RecursionError, MemoryError):  # TypeError: {[1]: 2}
        raise ConfigError(f"{path}: key {key!r}: cannot read {text!r} as a literal") from None


def _node(node):
    if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id == "dict" and not node.args:
        if any(kw.arg is None for kw in node.keywords):
            raise ValueError("dict(**...)")
        return {kw.arg: _node(kw.value) for kw in node.keywords}
    if isinstance(node, ast.Dict):
        return {_node(k): _node(v) for k, v in zip(node.keys, node.values)}
    if isinstance(node, (ast.List, ast.Tuple)):
        items = [_node(v) for v in node.elts]
        return items if isinstance(node, ast.List) else tuple(items)
    if isinstance(node, ast.Attribute) and ast.unparse(node.value) in ("nn", "th.nn", "torch.nn"):
        import torch.nn

        cls = getattr(torch.nn, node.attr, None)
        if isinstance(cls, type) and issubclass(cls, torch.nn.Module):
            return cls
        raise ValueError(node.attr)
    return ast.literal_eval(node)


def _check_types(hp: dict, algo: str, env_id: str, timesteps) -> None:
    """The RL-Zoo keys this module reads itself have the right types (else ConfigError)."""
    where = f"hyperparameters of {algo} for {env_id}"
    for key in ("n_envs", "n_steps", "batch_size"):
        v = hp.get(key)
        if v is not None and (isinstance(v, bool) or not isinstance(v, int) or v < 1):
            raise ConfigError(f"{where}: {key!r}: got {v!r}, expected a whole number >= 1")
    v = hp.get("n_timesteps")
    if timesteps is None and (isinstance(v, bool) or not isinstance(v, (int, float)) or not v >= 1):
        raise ConfigError(f"{where}: 'n_timesteps': got {v!r}, expected a number of steps (or pass --timesteps)")
    for key in ("env_kwargs", "policy_kwargs"):
        if hp.get(key) is not None and not isinstance(hp[key], dict):
            raise ConfigError(f"{where}: {key!r}: got {hp[key]!r}, expected a mapping")
    if not isinstance(hp.get("normalize", False), (bool, dict)):
        raise ConfigError(f"{where}: 'normalize': got {hp['normalize']!r}, expected true/false or a mapping")


def _schedule(text: str, key: str):
    """RL Zoo's ``lin_<value>``: from ``value`` down to 0 over the training (SB3 passes the
    progress remaining, 1 -> 0)."""
    try:
        if not text.startswith("lin_"):
            raise ValueError(text)
        start = float(text[4:])
    except ValueError:
        raise ConfigError(f"hyperparameter {key!r}: got {text!r}, expected a number or 'lin_<number>'") from None

    def linear(progress_remaining: float) -> float:
        return progress_remaining * start

    return linear


def _bar(fraction: float, width: int = 20) -> str:
    n = int(round(min(max(fraction, 0.0), 1.0) * width))
    return "[" + "#" * n + "." * (width - n) + "]"


class _Progress:
    """SB3 callback printing a progress bar line (percent, fps, time left) every 5 %: lines,
    not a redrawn bar, so that logs of unattended runs read the same as a terminal."""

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
                    say(f"{_bar(done)} {min(percent, 100):3d}%  {self.num_timesteps:,} steps  "
                        f"{self.num_timesteps / el:,.0f} fps  "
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
    overrides: dict[str, Any] | None = None,
    eval_every: int | None = None,
    eval_episodes: int = 4,
) -> Path:
    """Train and save; returns the run folder. See the module docstring.

    ``overrides`` replace keys of the YAML's entry (``--hyperparams KEY=VALUE``). Every
    ``eval_every`` steps (default: 20 times a run, at most every 50,000 steps; 0: never) the
    policy plays ``eval_episodes`` deterministic episodes of the training env's configuration
    and the best one so far is what the folder holds (RL Zoo keeps its best model too).
    """
    from stable_baselines3.common.vec_env import VecNormalize

    from mount_env.envs.sb3 import make_sb3_vec_env

    say = progress or (lambda m: None)
    hp = load_hyperparams(algo, env_id)
    hp.update(overrides or {})
    _check_types(hp, algo, env_id, timesteps)
    used = copy.deepcopy(hp)  # SB3 adds keys to the dicts it is given
    for key in ("learning_rate", "clip_range"):
        if isinstance(hp.get(key), str):
            hp[key] = _schedule(hp[key], key)
    n_envs = int(n_envs or hp.pop("n_envs", 16))
    hp.pop("n_envs", None)
    total = int(timesteps or hp.pop("n_timesteps"))
    hp.pop("n_timesteps", None)
    normalize = hp.pop("normalize", False)
    policy = hp.pop("policy", "MlpPolicy")
    if algo == "ppo":  # fewer envs than the YAML's: a mini-batch cannot exceed the rollout
        rollout = int(hp.get("n_steps", 2048)) * n_envs
        if int(hp.get("batch_size", 64)) > rollout:
            say(f"batch_size {hp['batch_size']} is more than a rollout of {n_envs} envs x {hp.get('n_steps', 2048)} "
                f"steps; using {rollout}")
            hp["batch_size"] = used["batch_size"] = rollout
    env_kwargs = dict(hp.pop("env_kwargs", None) or {})
    env_kwargs["scenario"] = scenario  # --scenario wins over the YAML
    try:
        venv = make_sb3_vec_env(env_id, n_envs=n_envs, seed=seed, **env_kwargs)
    except TypeError as exc:  # an argument the env does not take
        raise ConfigError(f"env_kwargs of {algo} for {env_id}: {exc}") from None
    if algo == "sac" and not hasattr(venv.action_space, "low"):
        raise ConfigError(f"--algo sac needs a continuous action space; {env_id} has {venv.action_space}")
    if normalize:
        kw = normalize if isinstance(normalize, dict) else {}
        try:
            venv = VecNormalize(venv, **kw)
        except TypeError as exc:
            raise ConfigError(f"normalize of {algo} for {env_id}: {exc}") from None
    try:
        import tensorboard  # noqa: F401

        tb = str(Path(out_dir) / "tb")
    except ImportError:
        tb = None
    try:
        model = _algo_class(algo)(policy, venv, seed=seed, device="cpu", tensorboard_log=tb, verbose=0, **hp)
    except TypeError as exc:  # a key the algorithm does not take
        raise ConfigError(f"hyperparameters of {algo} for {env_id}: {exc}") from None
    out = Path(out_dir)
    meta = {
        "algo": algo, "env_id": env_id, "scenario": scenario, "timesteps": total,
        "n_envs": n_envs, "seed": seed, "hyperparams": used,
        "env_kwargs": {k: v for k, v in env_kwargs.items() if k != "scenario"},
        "observation_shape": list(venv.observation_space.shape),
        "action": str(venv.action_space),
        "command": shlex.join(["mount-env"] + sys.argv[1:]) if sys.argv and "mount-env" in sys.argv[0] else "",
    }

    def save(extra: dict) -> None:
        # All three files are written first and renamed into place together (on leaving the
        # with block), so a model never sits beside another model's statistics for long.
        with contextlib.ExitStack() as stack:
            model.save(stack.enter_context(atomic_path(out / "model.zip")))
            if normalize:
                venv.save(str(stack.enter_context(atomic_path(out / "vecnormalize.pkl"))))
            elif (out / "vecnormalize.pkl").exists():  # an earlier run's, which would mislead
                (out / "vecnormalize.pkl").unlink()
            text = yaml_text({**meta, **extra}, header="A trained valve controller (mount-env train).")
            stack.enter_context(atomic_path(out / "run.yaml")).write_text(text, encoding="utf-8")
        saved.append(extra)

    saved: list[dict] = []

    if eval_every is None:
        eval_every = max(total // 20, 50_000)
    callbacks = [_Progress(total, say).callback]
    evaluator = None
    if eval_every > 0:
        evaluator = _Evaluator(env_id, env_kwargs, eval_episodes, seed, venv if normalize else None, save, say)
        callbacks.append(evaluator.callback(eval_every))
    say(f"training {algo} on {env_id} ({scenario}), {n_envs} envs, {total} steps"
        + (f"; TensorBoard logs in {tb}" if tb else " (TensorBoard not installed: no logs)")
        + (f"; evaluating every {eval_every} steps on {eval_episodes} episodes, keeping the best" if evaluator else ""))
    model.learn(total, callback=callbacks)
    if evaluator is None:
        save({})
    else:
        evaluator.evaluate(model, model.num_timesteps, "final policy")  # it competes too
        if saved:
            say(f"kept the policy of step {evaluator.best_step} (mean episode reward {evaluator.best:.2f})")
        else:  # no evaluation gave a finite score: keep the final policy, and say so
            save({"eval_reward": None})
            say("no evaluation gave a finite reward; kept the final policy")
    say(f"saved to {out}")
    return out


class _Evaluator:
    """Deterministic episodes of the training env's configuration (seeds apart from the
    training ones) with the current normalisation; the best policy so far is saved, so the
    run's model is the best evaluated one and an interrupted run keeps it."""

    def __init__(self, env_id, env_kwargs, episodes, seed, norm, save, say):
        import gymnasium as gym

        self.venv = gym.make_vec(env_id, num_envs=episodes, vectorization_mode="vector_entry_point", **env_kwargs)
        self.seeds = [10_000 + seed * episodes + k for k in range(episodes)]
        self.norm, self.save, self.say = norm, save, say
        self.best, self.best_step = -math.inf, 0

    def play(self, model) -> float:
        """Mean episode reward of ``model`` (deterministic) over the evaluation episodes."""
        obs, _ = self.venv.reset(seed=self.seeds)
        total = np.zeros(len(self.seeds))
        running = np.ones(len(self.seeds), dtype=bool)
        while running.any():
            o = self.norm.normalize_obs(obs) if self.norm is not None else obs
            action, _ = model.predict(o, deterministic=True)
            obs, r, term, trunc, _ = self.venv.step(action)
            total += np.where(running, r, 0.0)
            running &= ~(term | trunc)
        return float(total.mean())

    def evaluate(self, model, step: int, what: str = "evaluation") -> float:
        """Play the episodes; save the policy if it is the best so far."""
        score = self.play(model)
        better = score > self.best
        if better:
            self.best, self.best_step = score, step
            self.save({"selected_at_step": int(step), "eval_episodes": len(self.seeds), "eval_reward": score})
        self.say(f"{what} at step {step:,}: mean episode reward {score:.2f}" + ("  (best so far: saved)" if better else ""))
        return score

    def callback(self, every: int):
        from stable_baselines3.common.callbacks import BaseCallback

        outer = self

        class CB(BaseCallback):
            def _on_training_start(self):
                self.next = every

            def _on_step(self):
                if self.num_timesteps >= self.next:
                    outer.evaluate(self.model, self.num_timesteps)
                    self.next += every
                return True

        return CB()


def _zoo_model(folder: Path) -> Path | None:
    """The model of an RL Zoo run folder (``<env>.zip`` beside ``<env>/args.yml``), if any."""
    return next((p for p in sorted(folder.glob("*.zip")) if (folder / p.stem / "args.yml").is_file()), None)


def is_run_folder(folder) -> bool:
    """Is ``folder`` a trained policy's folder (``mount-env train`` or RL Zoo)?"""
    p = Path(folder)
    return p.is_dir() and ((p / "model.zip").is_file() or _zoo_model(p) is not None)


def _zoo_run(folder: Path):
    """``(meta, model path, normalisation path, env kwargs)`` of an RL Zoo run folder."""
    import yaml

    model_path = _zoo_model(folder)
    if model_path is None:
        raise ConfigError(
            f"{folder}: no model.zip (a folder written by mount-env train) and no RL Zoo run "
            f"(<env>.zip beside <env>/args.yml)"
        )

    class Loader(yaml.SafeLoader):
        pass

    # RL Zoo writes its arguments as an OrderedDict (and tuples as Python tuples); read them as
    # plain data, not as Python objects.
    Loader.add_constructor(
        "tag:yaml.org,2002:python/object/apply:collections.OrderedDict",
        lambda loader, node: dict(loader.construct_sequence(node, deep=True)[0]),
    )
    Loader.add_constructor(
        "tag:yaml.org,2002:python/tuple", lambda loader, node: tuple(loader.construct_sequence(node, deep=True))
    )

    def read(name: str) -> dict:
        path = folder / model_path.stem / name
        if not path.is_file():
            return {}
        try:
            with open(path, encoding="utf-8") as fh:
                data = yaml.load(fh, Loader=Loader)  # noqa: S506 - a SafeLoader subclass
        except yaml.YAMLError as exc:
            raise ConfigError(f"{path}: not an RL Zoo file this package can read ({exc})") from None
        return data if isinstance(data, dict) else {}

    args, config = read("args.yml"), read("config.yml")
    meta = {"algo": args.get("algo"), "env_id": args.get("env"), "source": "rl_zoo3"}
    # the YAML's env_kwargs land in config.yml, the command line's in args.yml (which win)
    env_kwargs = {**(config.get("env_kwargs") or {}), **(args.get("env_kwargs") or {})}
    return meta, model_path, folder / model_path.stem / "vecnormalize.pkl", env_kwargs


class RLController(Controller):
    """A saved SB3 policy acting deterministically, with its saved normalisation.

    ``run_dir`` is a folder written by ``mount-env train`` or an RL Zoo run folder
    (``logs/ppo/mount_env-HydroMount-v0_1``: ``<env>.zip``, ``<env>/vecnormalize.pkl``,
    ``<env>/args.yml``). ``trained_env_kwargs`` are the environment arguments it was trained
    with (for the record: the benchmark scores every controller in the standard env).
    """

    def __init__(self, run_dir):
        self.run_dir = Path(run_dir)
        if (self.run_dir / "model.zip").is_file():
            meta = load_yaml_mapping(self.run_dir / "run.yaml")
            model_path, norm_path = self.run_dir / "model.zip", self.run_dir / "vecnormalize.pkl"
            env_kwargs = meta.get("env_kwargs") or {}
        else:
            meta, model_path, norm_path, env_kwargs = _zoo_run(self.run_dir)
        self.algo = meta["algo"]
        if self.algo not in ALGOS:
            raise ConfigError(f"{self.run_dir}: algorithm {self.algo!r} is not one of {', '.join(ALGOS)}")
        self.name = self.algo
        self.env_id = meta["env_id"]
        self.trained_env_kwargs = {k: v for k, v in env_kwargs.items() if k not in ("scenario", "render_mode")}
        self.meta = meta
        self.model = _algo_class(self.algo).load(model_path, device="cpu")
        self._norm = None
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
