"""RL-Zoo-format hyperparameters: reading ``configs/hyperparams/<algo>.yml``, overrides, schedules.

The files are RL Zoo's own format (top-level keys are env ids), so the same file also works
with ``python -m rl_zoo3.train --conf-file``. Besides the algorithm's own arguments an entry
may hold RL Zoo's keys:

============== ======================================================================
key            meaning
============== ======================================================================
``n_envs``     number of sub-envs of the training env (default 16)
``n_timesteps`` length of the training, env steps (``--timesteps`` wins)
``policy``     SB3 policy name (default ``MlpPolicy``)
``normalize``  ``true`` or ``VecNormalize``'s arguments (a mapping or its RL Zoo string)
``env_kwargs`` the environment's arguments, e.g. ``reward_tau``
``frame_stack`` the policy sees the last k observations (``VecFrameStack`` over the
               normalised ones; default 1, no stacking)
============== ======================================================================

An entry is looked up by env id in ``configs/hyperparams/<algo>.yml``, or in another file
(``conf``: a name in ``configs/hyperparams/`` or a path), e.g. ``ppo-suite.yml``.

RL Zoo writes mappings as strings (``"dict(net_arch=[64, 64])"``, ``"{'norm_obs': True}"``)
with ``nn.ReLU``-like activation names; :func:`parse_literal` reads them without ``eval``.
``learning_rate`` and ``clip_range`` may be RL Zoo's ``lin_<value>`` schedules.

Nothing here imports torch or stable-baselines3 until it is needed (the benchmark's workers
fork after importing the :mod:`agents.rl` package).
"""

from __future__ import annotations

import ast
import copy
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from mount_env.errors import ConfigError
from mount_env.params import config_dir, load_yaml_mapping
from mount_env.validation import Spec, check_value, integer, nonnegative, number, positive

__all__ = [
    "ALGOS",
    "TrainingHyperparams",
    "algo_class",
    "linear_schedule",
    "load_hyperparams",
    "parse_literal",
    "parse_overrides",
    "training_hyperparams",
]

#: The stable-baselines3 algorithms ``mount-env train`` runs and :class:`~agents.rl.RLController` plays.
ALGOS = ("ppo", "sac")

# The RL Zoo keys read here; the rest of an entry goes to the algorithm's class.
_ZOO_KEYS = ("n_envs", "n_timesteps", "policy", "normalize", "env_kwargs", "frame_stack")


#: the most training envs one process takes (the batched env allocates per env)
N_ENVS_MAX = 16384


def algo_class(algo: str) -> type:
    """The stable-baselines3 class of ``algo`` (one of :data:`ALGOS`)."""
    import stable_baselines3 as sb3

    return {"ppo": sb3.PPO, "sac": sb3.SAC}[algo]


def load_hyperparams(algo: str, env_id: str, conf: str | None = None) -> dict[str, Any]:
    """The hyperparameters of ``algo`` for ``env_id`` from ``configs/hyperparams/<algo>.yml``
    (or ``conf``: a name there, ``ppo-suite``, or a YAML path).

    RL Zoo's string-written mappings (``policy_kwargs``, ``normalize``, ``env_kwargs``) are
    read as mappings; an unknown algorithm, file or env id is a :class:`ConfigError` listing
    the valid ones.
    """
    if algo not in ALGOS:
        raise ConfigError(f"--algo: unknown algorithm {algo!r}; available: {', '.join(ALGOS)}")
    path = hyperparams_path(algo, conf)
    data = load_yaml_mapping(path)
    if env_id not in data:
        raise ConfigError(f"{path}: no hyperparameters for env {env_id!r}; it has: {', '.join(data)}")
    hp = dict(data[env_id])
    for key in ("policy_kwargs", "normalize", "env_kwargs"):
        if isinstance(hp.get(key), str):
            hp[key] = parse_literal(hp[key], path, key)
    return hp


def hyperparams_path(algo: str, conf: str | None = None) -> Path:
    """The hyperparameter file: ``conf`` as a path if it is a file, else
    ``configs/hyperparams/<conf or algo>.yml``; a missing one is a ConfigError listing the shipped."""
    if conf is not None and Path(conf).is_file():
        return Path(conf)
    folder = config_dir() / "hyperparams"
    path = folder / f"{conf or algo}.yml"
    if not path.is_file():
        shipped = ", ".join(sorted(p.stem for p in folder.glob("*.yml")))
        raise ConfigError(f"--conf: got {conf!r}, expected a file or a name among {shipped}")
    return path


def parse_overrides(items: Iterable[str] | None) -> dict[str, Any]:
    """``["gamma=0.99", "policy_kwargs=dict(net_arch=[32])"]`` -> a dict of literals.

    RL Zoo's ``--hyperparams`` (``mount-env train --hyperparams KEY=VALUE ...``); a value that
    is not a literal stays a string (``policy=MlpPolicy``). An item without ``=`` is a
    :class:`ConfigError`.
    """
    out: dict[str, Any] = {}
    for item in items or ():
        key, sep, text = item.partition("=")
        key = key.strip()
        if not sep or not key:
            raise ConfigError(f"--hyperparams: got {item!r}, expected KEY=VALUE")
        try:
            out[key] = parse_literal(text, "--hyperparams", key)
        except ConfigError:
            out[key] = text
    return out


def parse_literal(text: str, where: object, key: str) -> Any:
    """A Python literal as RL Zoo writes it, read without ``eval``.

    Besides :func:`ast.literal_eval`'s literals: ``dict(a=1)`` (nested too) and the classes of
    ``torch.nn`` named as ``nn.X``, ``th.nn.X`` or ``torch.nn.X`` (activation functions).
    Anything else (calls, names, ``dict(**x)``, unhashable keys) is a :class:`ConfigError`
    naming ``where`` (the file or option) and ``key``.
    """
    try:
        return _node(ast.parse(text.strip(), mode="eval").body)
    except (ValueError, SyntaxError, TypeError, RecursionError, MemoryError):  # TypeError: {[1]: 2}
        raise ConfigError(f"{where}: key {key!r}: cannot read {text!r} as a literal") from None


def _node(node: ast.expr) -> Any:
    if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id == "dict" and not node.args:
        if any(kw.arg is None for kw in node.keywords):
            raise ValueError("dict(**...)")
        return {kw.arg: _node(kw.value) for kw in node.keywords}
    if isinstance(node, ast.Dict):
        return {_node(k): _node(v) for k, v in zip(node.keys, node.values, strict=True)}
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


def linear_schedule(text: str, key: str) -> Callable[[float], float]:
    """RL Zoo's ``lin_<value>``: from ``value`` down to 0 over the training.

    SB3 calls the schedule with the progress remaining, 1 at the start and 0 at the end.
    Anything but ``lin_<number>`` is a :class:`ConfigError` naming ``key``.
    """
    try:
        if not text.startswith("lin_"):
            raise ValueError(text)
        start = float(text[4:])
    except ValueError:
        raise ConfigError(f"hyperparameter {key!r}: got {text!r}, expected a number or 'lin_<number>'") from None

    def linear(progress_remaining: float) -> float:
        return progress_remaining * start

    return linear


@dataclass
class TrainingHyperparams:
    """One training's hyperparameters, split as :func:`~agents.rl.train` uses them.

    ============== ==================================================================
    attribute      meaning
    ============== ==================================================================
    algo_kwargs    the algorithm class's arguments (schedules made callables)
    policy         SB3 policy name
    n_envs         sub-envs of the training env
    timesteps      length of the training, env steps
    normalize      ``VecNormalize``'s arguments, or ``None``: not normalised
    frame_stack    observations the policy sees at once (1: the current one)
    env_kwargs     the environment's arguments from the entry (no ``scenario``)
    used           the entry as used (overrides applied), for ``run.yaml``
    notes          adjustments made, one line each, for the progress output
    ============== ==================================================================
    """

    algo_kwargs: dict[str, Any]
    policy: str
    n_envs: int
    timesteps: int
    normalize: dict[str, Any] | None
    env_kwargs: dict[str, Any]
    used: dict[str, Any]
    frame_stack: int = 1
    notes: list[str] = field(default_factory=list)


def training_hyperparams(
    algo: str,
    env_id: str,
    overrides: dict[str, Any] | None = None,
    timesteps: int | None = None,
    n_envs: int | None = None,
    conf: str | None = None,
) -> TrainingHyperparams:
    """The YAML entry of ``algo`` for ``env_id`` with ``overrides``, checked and split.

    ``timesteps`` and ``n_envs`` (the command line's) win over the entry's ``n_timesteps``
    and ``n_envs``. With fewer envs than the entry's, PPO's ``batch_size`` is cut to one
    rollout (a mini-batch cannot exceed it) and a note says so. Wrong types of the keys
    read here are :class:`ConfigError`\\ s naming the key.
    """
    hp = load_hyperparams(algo, env_id, conf)
    hp.update(overrides or {})
    _check_types(hp, algo, env_id, timesteps)
    if n_envs is not None:
        n_envs = check_value("--n-envs", "n_envs", n_envs, HYPERPARAM_SPECS["n_envs"])
    if timesteps is not None:
        timesteps = int(check_value("--timesteps", "timesteps", timesteps, HYPERPARAM_SPECS["n_timesteps"]))
    used = copy.deepcopy(hp)  # SB3 adds keys to the dicts it is given
    for key in ("learning_rate", "clip_range"):
        if isinstance(hp.get(key), str):
            hp[key] = linear_schedule(hp[key], key)
    zoo = {key: hp.pop(key, None) for key in _ZOO_KEYS}
    normalize = zoo["normalize"]
    out = TrainingHyperparams(
        algo_kwargs=hp,
        policy=zoo["policy"] or "MlpPolicy",
        n_envs=int(n_envs or zoo["n_envs"] or 16),
        timesteps=int(timesteps or zoo["n_timesteps"]),
        normalize=(normalize if isinstance(normalize, dict) else {}) if normalize else None,
        env_kwargs=dict(zoo["env_kwargs"] or {}),
        used=used,
        frame_stack=int(zoo["frame_stack"] or 1),
    )
    if algo == "ppo":
        n_steps = int(hp.get("n_steps", 2048))
        rollout = n_steps * out.n_envs
        batch_size = int(hp.get("batch_size", 64))
        if batch_size > rollout:
            out.notes.append(f"batch_size {batch_size} is more than a rollout of {out.n_envs} envs x "
                             f"{n_steps} steps; using {rollout}")
            hp["batch_size"] = used["batch_size"] = rollout
    return out


#: What the RL Zoo keys read or passed on here may hold (mount_env.validation's field specs,
#: the mechanism every setting of the project goes through). A key absent from the entry and
#: from the overrides is not checked: the algorithm's default applies.
HYPERPARAM_SPECS: dict[str, Spec] = {
    "n_envs": integer("1", "parallel training envs", low=1, high=N_ENVS_MAX),
    "n_timesteps": number("1", "training steps", low=1.0, high=1e12),
    "n_steps": integer("1", "PPO: steps per env per rollout", low=1),
    "batch_size": integer("1", "mini-batch size (a batch of 1 has no spread to normalise advantages by)", low=2),
    "n_epochs": integer("1", "PPO: epochs per rollout", low=1),
    "gamma": number("1", "discount factor", low=0.0, high=1.0, low_open=True),
    "gae_lambda": number("1", "PPO: GAE lambda", low=0.0, high=1.0),
    "vf_coef": nonnegative("1", "PPO: value-loss weight"),
    "max_grad_norm": positive("1", "gradient clipping norm"),
    "buffer_size": integer("1", "SAC: replay buffer size", low=1),
    "learning_starts": integer("1", "SAC: steps before learning starts", low=0),
    "tau": number("1", "SAC: target smoothing", low=0.0, high=1.0, low_open=True),
    "log_std_init": number("1", "initial log standard deviation of the policy"),
    "frame_stack": integer("1", "observations the policy sees at once", low=1, high=64),
}
#: Keys that take a number or RL Zoo's ``lin_<number>`` schedule (read by linear_schedule).
SCHEDULES: dict[str, Spec] = {
    "learning_rate": positive("1", "learning rate"),
    "clip_range": positive("1", "PPO: clip range"),
}


def _check_types(hp: dict[str, Any], algo: str, env_id: str, timesteps: int | None) -> None:
    """The keys have the values their specs allow (else a ConfigError naming the key)."""
    where = f"hyperparameters of {algo} for {env_id}"
    for key, spec in HYPERPARAM_SPECS.items():
        if hp.get(key) is not None:
            hp[key] = check_value(where, key, hp[key], spec, label="key", from_text=True)
    if timesteps is None and hp.get("n_timesteps") is None:
        raise ConfigError(f"{where}: 'n_timesteps': missing; expected a number of steps (or pass --timesteps)")
    for key, spec in SCHEDULES.items():
        v = hp.get(key)
        if v is not None and not (isinstance(v, str) and v.startswith("lin_")):
            hp[key] = check_value(where, key, v, spec, label="key", from_text=True)
    for key in ("env_kwargs", "policy_kwargs"):
        if hp.get(key) is not None and not isinstance(hp[key], dict):
            raise ConfigError(f"{where}: {key!r}: got {hp[key]!r}, expected a mapping")
    if not isinstance(hp.get("normalize", False), (bool, dict)):
        raise ConfigError(f"{where}: 'normalize': got {hp['normalize']!r}, expected true/false or a mapping")
    policy = hp.get("policy")
    if policy is not None and policy not in ("MlpPolicy", "CnnPolicy", "MultiInputPolicy"):
        raise ConfigError(f"{where}: 'policy': got {policy!r}, expected MlpPolicy (the observation is a vector)")
    net_arch = (hp.get("policy_kwargs") or {}).get("net_arch")
    if net_arch is not None and not _valid_net_arch(net_arch):
        raise ConfigError(f"{where}: 'policy_kwargs.net_arch': got {net_arch!r}, expected layer sizes >= 1, "
                          "e.g. [64, 64] or dict(pi=[64, 64], vf=[64, 64])")


def _valid_net_arch(arch: Any) -> bool:
    if isinstance(arch, dict):
        return bool(arch) and all(_valid_net_arch(v) for v in arch.values())
    return isinstance(arch, (list, tuple)) and all(
        isinstance(n, int) and not isinstance(n, bool) and 1 <= n <= 65536 for n in arch
    )
