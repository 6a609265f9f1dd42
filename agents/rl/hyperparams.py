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

and one key of this project's (RL Zoo does not know it, so a file using it is for
``mount-env train`` only):

============== ======================================================================
``residual``   a residual policy: ``{base: fxlms, scale: 0.5}``, the policy's action
               times ``scale`` added to the classical ``base``'s
               (:mod:`agents.rl.residual`); default none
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
from mount_env.validation import Spec, check_value, flag, integer, nonnegative, number, positive

from .residual import ResidualSpec

__all__ = [
    "ALGOS",
    "TrainingHyperparams",
    "algo_class",
    "linear_schedule",
    "load_hyperparams",
    "parse_literal",
    "parse_overrides",
    "refuse_fixed_arguments",
    "training_env_kwargs",
    "training_hyperparams",
]

#: The stable-baselines3 algorithms ``mount-env train`` runs and :class:`~agents.rl.RLController` plays.
ALGOS = ("ppo", "sac")

# The RL Zoo keys read here; the rest of an entry goes to the algorithm's class.
_ZOO_KEYS = ("n_envs", "n_timesteps", "policy", "normalize", "env_kwargs", "frame_stack")
# This project's keys read here (not RL Zoo's).
_OWN_KEYS = ("residual",)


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
        raise ConfigError(f"{path}: no hyperparameters for env {env_id!r}; it has: {', '.join(map(str, data))}")
    if not isinstance(data[env_id], dict):
        raise ConfigError(f"{path}: key {env_id!r}: got {data[env_id]!r}, expected a mapping of hyperparameters")
    hp = dict(data[env_id])
    for key in ("policy_kwargs", "normalize", "env_kwargs", "residual"):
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
    is not a literal stays a string (``policy=MlpPolicy``). An item without ``=``, or a key
    given twice, is a :class:`ConfigError`.
    """
    out: dict[str, Any] = {}
    for item in items or ():
        key, sep, text = item.partition("=")
        key = key.strip()
        if not sep or not key:
            raise ConfigError(f"--hyperparams: got {item!r}, expected KEY=VALUE")
        if key in out:  # as a YAML file may not give a key twice: the last would win unseen
            raise ConfigError(f"--hyperparams: key {key!r} given twice, expected each key once")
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
    residual       the residual policy's base and scale, or ``None``: the policy alone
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
    residual: ResidualSpec | None = None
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
    entry = load_hyperparams(algo, env_id, conf)
    overrides = overrides or {}
    # the command line's keys first, in its order, then the entry's: checks name the first bad one given
    hp = {**overrides, **{k: v for k, v in entry.items() if k not in overrides}}
    _check_types(hp, algo, env_id, timesteps)
    if n_envs is not None:
        n_envs = check_value("--n-envs", "n_envs", n_envs, HYPERPARAM_SPECS["n_envs"])
    if timesteps is not None:
        timesteps = int(check_value("--timesteps", "timesteps", timesteps, HYPERPARAM_SPECS["n_timesteps"]))
    used = copy.deepcopy(hp)  # SB3 adds keys to the dicts it is given
    for key in ("learning_rate", "clip_range"):
        if isinstance(hp.get(key), str):
            hp[key] = linear_schedule(hp[key], key)
    zoo = {key: hp.pop(key, None) for key in _ZOO_KEYS + _OWN_KEYS}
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
        residual=ResidualSpec.of(zoo["residual"], f"hyperparameters of {algo} for {env_id}"),
    )
    _check_sizes(algo, env_id, hp, used, out)
    return out


def _check_sizes(algo: str, env_id: str, hp: dict[str, Any], used: dict[str, Any], out: TrainingHyperparams) -> None:
    """What the values make together: PPO's rollout (n_steps x n_envs) holds at least 2 samples
    (advantages are normalised over it) and at most ROLLOUT_MAX, its mini-batch at most the
    rollout (cut, with a note); SAC's mini-batch at most the replay buffer."""
    where = f"hyperparameters of {algo} for {env_id}"
    if algo == "ppo":
        n_steps = int(hp.get("n_steps", 2048))
        rollout = n_steps * out.n_envs
        if rollout < 2 and hp.get("normalize_advantage", True):
            raise ConfigError(f"{where}: key 'n_steps': got {n_steps} with {out.n_envs} env(s), a rollout of "
                              f"{rollout} sample; expected n_steps x n_envs >= 2 (advantages are normalised over it)")
        if rollout > ROLLOUT_MAX:
            raise ConfigError(f"{where}: key 'n_steps': got {n_steps} with {out.n_envs} envs, a rollout of "
                              f"{rollout:,} samples; expected at most {ROLLOUT_MAX:,}")
        batch_size = int(hp.get("batch_size", 64))
        if batch_size > rollout:
            out.notes.append(f"batch_size {batch_size} is more than a rollout of {out.n_envs} envs x "
                             f"{n_steps} steps; using {rollout}")
            hp["batch_size"] = used["batch_size"] = rollout
    else:
        batch_size, buffer_size = int(hp.get("batch_size", 256)), int(hp.get("buffer_size", 1_000_000))
        if batch_size > buffer_size:
            raise ConfigError(f"{where}: key 'batch_size': got {batch_size}, expected at most the replay buffer's "
                              f"buffer_size = {buffer_size}")


def training_env_kwargs(env_id: str, hp: TrainingHyperparams, scenario: str | None = None) -> dict[str, Any]:
    """The training env's arguments: the entry's ``env_kwargs`` with ``scenario`` winning (the
    entry's, else ``idle``, when None), checked as the env checks them, without building it.

    Raises:
        ConfigError: an env id that is not registered, an argument the env refuses.
    """
    import gymnasium as gym

    from mount_env.envs.config import EnvConfig
    from mount_env.scenarios import load_scenario

    kwargs = {**hp.env_kwargs, "scenario": hp.env_kwargs.get("scenario", "idle") if scenario is None else scenario}
    try:
        registered = dict(gym.spec(env_id).kwargs)
    except gym.error.Error:
        raise ConfigError(f"--env: got {env_id!r}, expected a registered env (e.g. mount_env/HydroMount-v0)") from None
    refuse_fixed_arguments(env_id, kwargs, "env_kwargs", "expected it left out (choose the env by --env)")
    config = EnvConfig.of({**registered, **{k: v for k, v in kwargs.items() if k != "render_mode"}})
    for s in config.scenarios:  # a name is read where the env is built: here, so that it is refused first
        try:
            load_scenario(s)
        except ConfigError as e:
            raise ConfigError(f"--scenario: {e}") from None
    return kwargs


def refuse_fixed_arguments(env_id: str, kwargs: dict[str, Any], where: str, expected: str) -> None:
    """Refuse an env argument that ``env_id``'s registration sets to another value (e.g.
    ``action_type``): a run with it would be recorded under an id whose env it is not."""
    import gymnasium as gym

    registered = gym.spec(env_id).kwargs
    fixed = [k for k in kwargs if k in registered and k != "scenario" and kwargs[k] != registered[k]]
    if fixed:
        raise ConfigError(f"{where}: {fixed[0]!r}: got {kwargs[fixed[0]]!r}, but {env_id} sets it to "
                          f"{registered[fixed[0]]!r}; {expected}")


#: the most samples one PPO rollout holds (n_steps x n_envs; SB3's buffer takes about 80 bytes
#: a sample: 4 GB)
ROLLOUT_MAX = 50_000_000
#: the most transitions SAC's replay buffer holds (about 120 bytes each: 6 GB)
REPLAY_MAX = 50_000_000
#: the most weights of a policy's hidden layers (net_arch; 4 bytes each and as much again in
#: each of Adam's moments: 1.2 GB a network)
NET_WEIGHTS_MAX = 100_000_000

_SCHEDULE = "a number or 'lin_<number>'"

#: What the RL Zoo keys read or passed on here may hold (mount_env.validation's field specs,
#: the mechanism every setting of the project goes through). A key absent from the entry and
#: from the overrides is not checked: the algorithm's default applies.
HYPERPARAM_SPECS: dict[str, Spec] = {
    "n_envs": integer("1", "parallel training envs", low=1, high=N_ENVS_MAX),
    "n_timesteps": number("1", "training steps", low=1.0, high=1e12),
    "frame_stack": integer("1", "observations the policy sees at once", low=1, high=64),
}
#: Keys that take a number or RL Zoo's ``lin_<number>`` schedule (read by linear_schedule).
SCHEDULES: dict[str, Spec] = {
    "learning_rate": positive("1", "learning rate"),
    "clip_range": positive("1", "PPO: clip range"),
    "clip_range_vf": positive("1", "PPO: value-function clip range", optional=True),
}
#: The algorithms' own arguments an entry may set, and what each may hold (a spec, or a
#: function checking the value): every other key is refused before anything is built, the
#: arguments mount-env train sets itself too (:data:`SET_BY_TRAIN`).
#: the largest mini-batch (PPO cuts a larger one to the rollout, SAC to its buffer: above this
#: it is a typo, and 10^7 samples of a few rows already take gigabytes a gradient step)
BATCH_MAX = 10_000_000
_COMMON: dict[str, Any] = {
    "batch_size": integer("1", "mini-batch size (a batch of 1 has no spread to normalise advantages by)", low=2,
                          high=BATCH_MAX),
    "gamma": number("1", "discount factor", low=0.0, high=1.0, low_open=True),
    "use_sde": flag("generalised state-dependent exploration"),
    "sde_sample_freq": integer("1", "steps between noise samples of gSDE (-1: at rollout start only)", low=-1),
    "stats_window_size": integer("1", "episodes averaged in the logged statistics", low=1, high=1_000_000),
}
ALGO_SPECS: dict[str, dict[str, Any]] = {
    "ppo": {
        **_COMMON,
        "n_steps": integer("1", "PPO: steps per env per rollout", low=1),
        "n_epochs": integer("1", "PPO: epochs per rollout", low=1, high=10_000),
        "gae_lambda": number("1", "PPO: GAE lambda", low=0.0, high=1.0),
        "ent_coef": nonnegative("1", "PPO: entropy bonus weight"),
        "vf_coef": nonnegative("1", "PPO: value-loss weight"),
        "max_grad_norm": positive("1", "gradient clipping norm"),
        "normalize_advantage": flag("PPO: normalise the advantages per mini-batch"),
        "target_kl": positive("1", "PPO: KL divergence at which an update's epochs stop", optional=True),
    },
    "sac": {
        **_COMMON,
        "buffer_size": integer("1", "SAC: replay buffer size", low=1, high=REPLAY_MAX),
        "learning_starts": integer("1", "SAC: steps before learning starts", low=0),
        "tau": number("1", "SAC: target smoothing", low=0.0, high=1.0, low_open=True),
        "train_freq": lambda where, v: _train_freq(where, v),
        "gradient_steps": lambda where, v: _gradient_steps(where, v),
        "ent_coef": lambda where, v: _auto_or(where, "ent_coef", v, positive("1", "SAC: entropy weight"), True),
        "target_entropy": lambda where, v: _auto_or(where, "target_entropy", v, number("1", "SAC: target entropy"),
                                                    False),
        "target_update_interval": integer("1", "SAC: gradient steps between target updates", low=1),
        "n_steps": integer("1", "SAC: steps of the n-step return", low=1, high=10_000),
        "optimize_memory_usage": flag("SAC: a replay buffer without a copy of the next observations"),
        "use_sde_at_warmup": flag("SAC: gSDE before learning starts"),
    },
}
#: SB3 arguments mount-env train sets itself (``--seed``, the env, the CPU, TensorBoard, quiet)
SET_BY_TRAIN = ("env", "seed", "device", "tensorboard_log", "verbose", "_init_setup_model")
#: VecNormalize's arguments an entry's ``normalize`` may set
NORMALIZE_SPECS: dict[str, Spec] = {
    "norm_obs": flag("normalise observations"),
    "norm_reward": flag("normalise rewards"),
    "clip_obs": positive("1", "clip of the normalised observations"),
    "clip_reward": positive("1", "clip of the normalised rewards"),
    "gamma": number("1", "discount of the reward normalisation", low=0.0, high=1.0, low_open=True),
    "epsilon": positive("1", "added to the variance before dividing"),
}
#: the policy's arguments (``policy_kwargs``) besides ``net_arch`` and ``activation_fn``
POLICY_SPECS: dict[str, Spec] = {
    "log_std_init": number("1", "initial log standard deviation of the policy", low=-20.0, high=2.0),
    "ortho_init": flag("orthogonal initialisation"),
    "squash_output": flag("squash the actions with tanh"),
    "full_std": flag("gSDE: a full standard deviation matrix"),
    "use_expln": flag("gSDE: expln instead of exp"),
    "share_features_extractor": flag("actor and critic share the features extractor"),
    "normalize_images": flag("divide image observations by 255"),
    "n_critics": integer("1", "SAC: critic networks", low=1, high=16),
    "clip_mean": positive("1", "SAC with gSDE: clip of the mean action"),
}


def _check_types(hp: dict[str, Any], algo: str, env_id: str, timesteps: int | None) -> None:
    """The keys have the values their specs allow, and no other key is there (else a
    ConfigError naming the key)."""
    where = f"hyperparameters of {algo} for {env_id}"
    specs = ALGO_SPECS[algo]
    schedules = {k: v for k, v in SCHEDULES.items() if algo == "ppo" or k == "learning_rate"}
    known = {*HYPERPARAM_SPECS, *_ZOO_KEYS, *_OWN_KEYS, "policy_kwargs", *schedules, *specs}
    for key in hp:
        if key in SET_BY_TRAIN:
            raise ConfigError(f"{where}: key {key!r} is set by mount-env train (--seed, the batched env, the CPU, "
                              "TensorBoard), expected it not in the hyperparameters")
        if key not in known:
            raise ConfigError(f"{where}: unknown key {key!r}, expected one of {', '.join(sorted(known))}")
    all_specs = {**HYPERPARAM_SPECS, **specs}
    for key in [k for k in hp if k in all_specs]:  # in the order given: the first bad key is named
        spec = all_specs[key]
        if hp[key] is not None or not isinstance(spec, Spec):
            hp[key] = (check_value(where, key, hp[key], spec, label="key", typed=True) if isinstance(spec, Spec)
                       else spec(where, hp[key]))
    if timesteps is None and hp.get("n_timesteps") is None:
        raise ConfigError(f"{where}: 'n_timesteps': missing; expected a number of steps (or pass --timesteps)")
    for key, spec in schedules.items():
        v = hp.get(key)
        if isinstance(v, str) and v.startswith("lin_"):  # the schedule's start is checked as the number
            check_value(where, key, v[4:], spec, label="key", from_text=True)
        elif v is not None:
            hp[key] = check_value(where, key, v, spec, label="key", from_text=True)
    for key in ("env_kwargs", "policy_kwargs"):
        if hp.get(key) is not None and not isinstance(hp[key], dict):
            raise ConfigError(f"{where}: {key!r}: got {hp[key]!r}, expected a mapping")
    _check_normalize(where, hp)
    policy = hp.get("policy")
    if policy is not None and policy != "MlpPolicy":
        raise ConfigError(f"{where}: 'policy': got {policy!r}, expected MlpPolicy (the observation is a vector)")
    _check_policy_kwargs(where, hp.get("policy_kwargs") or {}, algo)


def _check_normalize(where: str, hp: dict[str, Any]) -> None:
    norm = hp.get("normalize", False)
    if not isinstance(norm, (bool, dict)):
        raise ConfigError(f"{where}: 'normalize': got {norm!r}, expected true/false or a mapping")
    if isinstance(norm, dict):
        for key, value in norm.items():
            if key not in NORMALIZE_SPECS:
                raise ConfigError(f"{where}: 'normalize': unknown key {key!r}, expected keys among "
                                  f"{', '.join(NORMALIZE_SPECS)}")
            norm[key] = check_value(f"{where}: 'normalize'", key, value, NORMALIZE_SPECS[key], label="key")


#: the networks a ``net_arch`` mapping may size, per algorithm (SB3 ignores any other key silently)
NET_ARCH_KEYS = {"ppo": ("pi", "vf"), "sac": ("pi", "qf")}


def _check_policy_kwargs(where: str, kwargs: dict[str, Any], algo: str) -> None:
    for key, value in kwargs.items():
        if key == "net_arch":
            if not _valid_net_arch(value):
                raise ConfigError(f"{where}: 'policy_kwargs.net_arch': got {value!r}, expected layer sizes >= 1, "
                                  "e.g. [64, 64] or dict(pi=[64, 64], vf=[64, 64])")
            keys = NET_ARCH_KEYS.get(algo, ())
            if isinstance(value, dict) and keys and not set(value) <= set(keys):
                bad = sorted(map(str, set(value) - set(keys)))[0]
                raise ConfigError(f"{where}: 'policy_kwargs.net_arch': unknown network {bad!r} for {algo}, expected "
                                  f"keys among {', '.join(keys)}")
            if _weights(value) > NET_WEIGHTS_MAX:
                raise ConfigError(f"{where}: 'policy_kwargs.net_arch': got {value!r}, {_weights(value):,} weights "
                                  f"between its layers; expected at most {NET_WEIGHTS_MAX:,}")
        elif key == "activation_fn":
            if not isinstance(value, type):
                raise ConfigError(f"{where}: 'policy_kwargs.activation_fn': got {value!r}, expected a torch.nn "
                                  "activation such as nn.Tanh or nn.ReLU")
        elif key == "optimizer_kwargs":
            _check_optimizer_kwargs(where, value)
        elif key in POLICY_SPECS:
            kwargs[key] = check_value(f"{where}: 'policy_kwargs'", key, value, POLICY_SPECS[key], label="key")
        else:
            raise ConfigError(f"{where}: 'policy_kwargs': unknown key {key!r}, expected keys among net_arch, "
                              f"activation_fn, optimizer_kwargs, {', '.join(POLICY_SPECS)}")


def _check_optimizer_kwargs(where: str, value: Any) -> None:
    """Adam's settings besides its learning rate (``learning_rate`` sets that)."""
    what = f"{where}: 'policy_kwargs.optimizer_kwargs'"
    if not isinstance(value, dict):
        raise ConfigError(f"{what}: got {value!r}, expected a mapping such as dict(eps=1e-5)")
    for key, v in value.items():
        if key == "lr":
            raise ConfigError(f"{what}: key 'lr': set by learning_rate, expected it not here")
        if key == "betas":
            ok = isinstance(v, (list, tuple)) and len(v) == 2 and all(
                isinstance(b, (int, float)) and not isinstance(b, bool) and 0.0 <= b < 1.0 for b in v)
            if not ok:
                raise ConfigError(f"{what}: key 'betas': got {v!r}, expected two numbers in [0, 1)")
        elif key in ("eps", "weight_decay"):
            check_value(what, key, v, nonnegative("1", key), label="key")
        elif key in ("amsgrad", "foreach", "maximize", "capturable", "differentiable", "fused"):
            check_value(what, key, v, flag(key), label="key")
        else:
            raise ConfigError(f"{what}: unknown key {key!r}, expected keys among betas, eps, weight_decay, amsgrad")


def _weights(arch: Any) -> int:
    """Weights between consecutive hidden layers, and of each layer to 1,024 inputs or outputs
    (a bound on what the observation and the action add)."""
    if isinstance(arch, dict):
        return sum(_weights(v) for v in arch.values())
    return sum(a * b for a, b in zip(arch, arch[1:], strict=False)) + 2 * 1024 * sum(arch)


def _auto_or(where: str, key: str, value: Any, spec: Spec, scaled: bool) -> Any:
    """SAC's ``'auto'`` (``ent_coef`` also ``'auto_<initial value>'``) or a number by ``spec``."""
    if isinstance(value, str) and value.strip() == "auto":
        return "auto"
    if scaled and isinstance(value, str) and value.startswith("auto_"):
        check_value(where, key, value[5:], positive("1", "initial entropy weight"), label="key", from_text=True)
        return value
    try:
        return check_value(where, key, value, spec, label="key", from_text=True)
    except ConfigError:
        also = " or 'auto_<initial value>'" if scaled else ""
        raise ConfigError(f"{where}: key {key!r}: got {value!r}, expected 'auto'{also} or "
                          f"{spec.expected_text}") from None


def _train_freq(where: str, value: Any) -> Any:
    """SAC's ``train_freq``: a whole number of steps >= 1, or ``(n, 'step' | 'episode')``."""
    steps = integer("1", "steps between updates", low=1)
    if isinstance(value, (list, tuple)):
        if len(value) == 2 and value[1] in ("step", "episode"):
            return (check_value(where, "train_freq", value[0], steps, label="key"), value[1])
        raise ConfigError(f"{where}: key 'train_freq': got {value!r}, expected a whole number >= 1 or "
                          "(n, 'step' | 'episode')")
    return check_value(where, "train_freq", value, steps, label="key", from_text=True)


def _gradient_steps(where: str, value: Any) -> int:
    """SAC's ``gradient_steps``: -1 (as many as the env steps collected) or a whole number >= 1."""
    try:
        v = check_value(where, "gradient_steps", value, integer("1", "gradient steps", low=-1), label="key",
                        from_text=True)
    except ConfigError:
        v = 0
    if v == 0:
        raise ConfigError(f"{where}: key 'gradient_steps': got {value!r}, expected -1 (as many as the env steps "
                          "collected) or a whole number >= 1")
    return v


def _valid_net_arch(arch: Any) -> bool:
    if isinstance(arch, dict):
        return bool(arch) and all(_valid_net_arch(v) for v in arch.values())
    return isinstance(arch, (list, tuple)) and all(
        isinstance(n, int) and not isinstance(n, bool) and 1 <= n <= 65536 for n in arch
    )
