"""The run folder: a trained policy's files, saved as a set and loaded back.

A folder written by ``mount-env train`` holds:

==================== ===================================================================
file                 content
==================== ===================================================================
``model.zip``        the SB3 model (``PPO.save`` / ``SAC.save``)
``vecnormalize.pkl`` the ``VecNormalize`` statistics the model was trained (and scored)
                     with; absent if the training was not normalised
``run.yaml``         algo, env id, scenario, timesteps, the hyperparameters as used, the
                     env's arguments, the spaces, the command, and which evaluation chose it;
                     ``residual`` (base and scale) for a residual policy
==================== ===================================================================

:func:`save_run` writes the three together: each to a temporary file first, all renamed into
place only when all are written, so the folder never holds a model beside another moment's
statistics (and an interrupted save leaves the previous set).

An RL Zoo run folder (``logs/ppo/mount_env-HydroMount-v0_1``: ``<env>.zip`` beside
``<env>/args.yml``, ``<env>/config.yml`` and ``<env>/vecnormalize.pkl``) is read too.

Importing this module imports neither torch nor stable-baselines3 (the benchmark asks
:func:`is_run_folder` before it forks its workers).
"""

from __future__ import annotations

import contextlib
import math
import os
import pickle
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import gymnasium as gym
import numpy as np

from mount_env.envs.observation import obs_dim
from mount_env.errors import ConfigError
from mount_env.files import atomic_path
from mount_env.params import StrictLoader, load_yaml_mapping, yaml_text

from .hyperparams import ALGOS, algo_class, refuse_fixed_arguments
from .residual import ResidualSpec, policy_space

if TYPE_CHECKING:
    from stable_baselines3.common.base_class import BaseAlgorithm
    from stable_baselines3.common.vec_env import VecNormalize

__all__ = ["MODEL", "NORMALIZATION", "RECORD", "RunFolder", "is_run_folder", "save_run"]

MODEL, NORMALIZATION, RECORD = "model.zip", "vecnormalize.pkl", "run.yaml"
_HEADER = "A trained valve controller (mount-env train)."


def save_run(folder: str | os.PathLike, model: BaseAlgorithm, record: Mapping[str, Any]) -> None:
    """Write ``model``, its env's normalisation statistics and ``record`` (run.yaml) as a set.

    The statistics are those of ``model.get_vec_normalize_env()`` at this moment; a model
    trained without normalisation removes an earlier run's ``vecnormalize.pkl``, which would
    mislead. All files are written first and renamed into place together, on leaving the
    ``with`` block.
    """
    out = Path(folder)
    norm = model.get_vec_normalize_env()
    with contextlib.ExitStack() as stack:
        model.save(stack.enter_context(atomic_path(out / MODEL)))
        if norm is not None:
            norm.save(str(stack.enter_context(atomic_path(out / NORMALIZATION))))
        elif (out / NORMALIZATION).exists():
            (out / NORMALIZATION).unlink()
        stack.enter_context(atomic_path(out / RECORD)).write_text(yaml_text(record, header=_HEADER), encoding="utf-8")


def is_run_folder(folder: str | os.PathLike) -> bool:
    """Is ``folder`` a trained policy's folder (``mount-env train`` or RL Zoo)?"""
    p = Path(folder)
    return p.is_dir() and ((p / MODEL).is_file() or _zoo_model(p) is not None)


#: the only globals a VecNormalize pickle may name: unpickling runs whatever callable a pickle
#: names, so a run folder's statistics must not name any other (``os.system``, ``eval``, ...)
_STATS_GLOBALS = frozenset({
    ("numpy", "dtype"), ("numpy", "ndarray"),
    ("numpy._core.multiarray", "_reconstruct"), ("numpy.core.multiarray", "_reconstruct"),
    ("numpy._core.multiarray", "scalar"), ("numpy.core.multiarray", "scalar"),
    ("numpy.random._pcg64", "PCG64"), ("numpy.random._pickle", "__generator_ctor"),
    ("numpy.random._pickle", "__bit_generator_ctor"), ("numpy.random._pickle", "__randomstate_ctor"),
    ("numpy.random.bit_generator", "__pyx_unpickle_SeedSequence"), ("numpy.random.bit_generator", "SeedSequence"),
    ("gymnasium.spaces.box", "Box"), ("gymnasium.spaces.discrete", "Discrete"),
    ("gymnasium.spaces.multi_discrete", "MultiDiscrete"), ("gymnasium.spaces.multi_binary", "MultiBinary"),
    ("gymnasium.spaces.dict", "Dict"), ("collections", "OrderedDict"),
    ("stable_baselines3.common.running_mean_std", "RunningMeanStd"),
    ("stable_baselines3.common.vec_env.vec_normalize", "VecNormalize"),
})


class _StatsUnpickler(pickle.Unpickler):
    """Unpickles VecNormalize statistics, refusing any global outside :data:`_STATS_GLOBALS`
    (``VecNormalize.load`` is a bare ``pickle.load``: a hostile file would run code)."""

    def find_class(self, module: str, name: str) -> Any:
        if (module, name) not in _STATS_GLOBALS:
            raise pickle.UnpicklingError(f"it names {module}.{name}, which statistics never hold")
        return super().find_class(module, name)


def _why(exc: BaseException) -> str:
    """A refused global's reason (the unpickler's own), for the error line."""
    return f": {str(exc).splitlines()[0]}" if isinstance(exc, pickle.UnpicklingError) and str(exc) else ""


@dataclass(frozen=True)
class RunFolder:
    """Where a run folder's files are, and what its record says.

    ==================== ==============================================================
    attribute            meaning
    ==================== ==============================================================
    path                 the folder
    meta                 ``run.yaml`` (RL Zoo: ``algo``, ``env_id``, ``source: rl_zoo3``)
    model_path           the model's zip file
    normalization_path   the ``VecNormalize`` pickle (it may not exist)
    env_kwargs           the environment arguments it was trained with
    ==================== ==============================================================
    """

    path: Path
    meta: dict[str, Any]
    model_path: Path
    normalization_path: Path
    env_kwargs: dict[str, Any]

    @classmethod
    def read(cls, folder: str | os.PathLike) -> RunFolder:
        """The run in ``folder``; a folder without one, or of another algorithm, is a ConfigError."""
        path = Path(folder)
        if (path / MODEL).is_file():
            meta = load_yaml_mapping(path / RECORD)
            kwargs = meta.get("env_kwargs") or {}
            if not isinstance(kwargs, Mapping) or not all(isinstance(k, str) for k in kwargs):
                raise ConfigError(f"{path / RECORD}: key 'env_kwargs': got {kwargs!r}, expected a mapping of the "
                                  "env's arguments")
            run = cls(path, meta, path / MODEL, path / NORMALIZATION, dict(kwargs))
        else:
            run = _zoo_run(path)
        if run.algo not in ALGOS:
            raise ConfigError(f"{path}: algorithm {run.algo!r} is not one of {', '.join(ALGOS)}")
        if not isinstance(run.env_id, str) or run.env_id not in gym.registry:
            raise ConfigError(f"{path}: env id {run.env_id!r} is not a registered env (e.g. mount_env/HydroMount-v0)")
        run.frame_stack  # noqa: B018 - checked here, with the rest of the record
        run.residual  # noqa: B018
        run._check_env_kwargs()
        return run

    def _check_env_kwargs(self) -> None:
        """The env's arguments are ones the env takes, checked as it checks them (a damaged
        ``control_rate: fast`` is refused here, though the benchmark scores in the standard env)."""
        from mount_env.envs.config import EnvConfig

        given = {k: v for k, v in self.env_kwargs.items() if k != "render_mode"}
        where = f"{self.path / RECORD}: env_kwargs"
        refuse_fixed_arguments(self.env_id, given, where, "expected the run's own env id")
        try:
            EnvConfig.of({**gym.spec(self.env_id).kwargs, **given}, where)
        except ConfigError as exc:
            why = str(exc).removeprefix(f"{where}: ").removeprefix("HydroMount: ")
            raise ConfigError(f"{where}: {why}") from None

    @property
    def algo(self) -> str:
        """The algorithm's name (``ppo``, ``sac``)."""
        return self.meta.get("algo")

    @property
    def frame_stack(self) -> int:
        """Observations the policy sees at once (``VecFrameStack``; 1: none)."""
        k = self.meta.get("frame_stack", 1)
        k = 1 if k is None else k
        if isinstance(k, bool) or not isinstance(k, int) or not 1 <= k <= 64:
            raise ConfigError(f"{self.path}: frame_stack: got {k!r}, expected a whole number from 1 to 64")
        return k

    @property
    def residual(self) -> ResidualSpec | None:
        """The residual policy's base and scale (:mod:`agents.rl.residual`), or ``None``."""
        return ResidualSpec.of(self.meta.get("residual"), str(self.path / RECORD))

    @property
    def env_id(self) -> str:
        """The registered env it was trained in."""
        return self.meta.get("env_id")

    def load_model(self) -> BaseAlgorithm:
        """The SB3 model, on the CPU; a file that does not load as ``algo``'s model is a
        ConfigError naming it (a damaged zip, another algorithm's model)."""
        try:
            model = algo_class(self.algo).load(self.model_path, device="cpu")
        except Exception as exc:  # noqa: BLE001 - whatever SB3, zipfile or torch raise on a bad file
            raise ConfigError(f"{self.model_path}: not a {self.algo} model this package can load "
                              f"({type(exc).__name__}: {str(exc).splitlines()[0] if str(exc) else ''})") from None
        recorded = self.meta.get("observation_shape")
        have = list(model.observation_space.shape)
        if recorded is not None and recorded != have:
            raise ConfigError(f"{self.path / RECORD}: observation_shape: got {recorded!r}, but the model's "
                              f"observations have shape {have}; expected the record of this model")
        self._check_against(model)
        return model

    def _check_against(self, model: BaseAlgorithm) -> None:
        """The record says what the model is: a residual's policy acts as its base needs (one
        number over FxLMS, two over phase switching), and the recorded network is the model's."""
        action = self.meta.get("action")
        if action is not None and str(action) != str(model.action_space):
            raise ConfigError(f"{self.path / RECORD}: action: got {action!r}, but the model acts in "
                              f"{model.action_space}; expected the record of this model")
        rows = self._frame_rows()
        have_rows = model.observation_space.shape[-1]
        if rows is not None and have_rows != rows * self.frame_stack:
            raise ConfigError(f"{self.path / RECORD}: frame_stack: got {self.frame_stack}, but the model sees "
                              f"{have_rows} rows, not {self.frame_stack} frames of {self.env_id}'s {rows}; "
                              "expected the record of this model")
        residual = self.residual
        if residual is not None and model.action_space.shape != policy_space(residual).shape:
            raise ConfigError(f"{self.path / RECORD}: residual: base {residual.base!r} takes "
                              f"{policy_space(residual).shape[0]} action(s), but the model gives "
                              f"{model.action_space.shape[0]}; expected the record of this model")
        hp = self.meta.get("hyperparams")
        stacked = hp.get("frame_stack", 1) if isinstance(hp, Mapping) else 1
        if (stacked or 1) != self.frame_stack:
            raise ConfigError(f"{self.path / RECORD}: hyperparams.frame_stack: got {stacked!r}, but the record's "
                              f"frame_stack is {self.frame_stack}; expected the two to agree")
        kwargs = hp.get("policy_kwargs") if isinstance(hp, Mapping) else None
        recorded = kwargs.get("net_arch") if isinstance(kwargs, Mapping) else None
        have = getattr(model, "policy_kwargs", {}).get("net_arch")
        if recorded is not None and have is not None and _plain(recorded) != _plain(have):
            raise ConfigError(f"{self.path / RECORD}: hyperparams.policy_kwargs.net_arch: got {recorded!r}, but the "
                              f"model's network is {_plain(have)!r}; expected the record of this model")

    def _frame_rows(self) -> int | None:
        """The rows of one frame of what the policy sees: the env's observation (with the
        recorded observer) and, for a residual, the base's action; None for an env id or
        record this package cannot read that from."""
        try:
            action_type = gym.spec(self.env_id).kwargs.get("action_type")
        except Exception:  # noqa: BLE001 - an unknown id is refused elsewhere, by name
            return None
        kwargs = self.meta.get("env_kwargs")
        observer = kwargs.get("observer", "states") if isinstance(kwargs, Mapping) else "states"
        if action_type not in ("continuous", "onoff", "cycle") or observer not in ("states", "joint"):
            return None
        return obs_dim(action_type, observer) + (1 if self.residual is not None else 0)

    def load_normalization(self, model: BaseAlgorithm) -> VecNormalize | None:
        """The saved ``VecNormalize`` (``VecNormalize.load``), or ``None`` if there is none.

        ``VecNormalize.load`` needs a ``VecEnv`` to wrap. The statistics are used to
        normalise observations handed in one at a time (:meth:`RLController.act`), not to
        step an env, so they wrap a placeholder env that has only ``model``'s spaces; the
        load checks that the statistics are for its observations. Loaded for acting:
        ``training`` (updating the statistics) and reward normalisation are off.
        """
        if not self.normalization_path.is_file():
            if self.normalization_path.exists():  # a folder, or a device: never "no statistics"
                raise ConfigError(f"{self.normalization_path}: not a file, expected the VecNormalize statistics "
                                  "(or none at all)")
            if self.normalized:  # played on raw observations, such a policy scores as if it were broken
                raise ConfigError(f"{self.normalization_path}: missing; the run was trained on normalised "
                                  "observations (its hyperparameters' normalize), expected their statistics")
            return None
        from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

        placeholder = DummyVecEnv([lambda: _Spaces(self.frame_space(model.observation_space), model.action_space)])
        try:
            with open(self.normalization_path, "rb") as f:
                norm = _StatsUnpickler(f).load()
            if not isinstance(norm, VecNormalize):
                raise TypeError(type(norm).__name__)
            norm.set_venv(placeholder)
        except AssertionError as exc:  # check_shape_equal's
            raise ConfigError(f"{self.normalization_path}: statistics for other observations ({exc})") from None
        except Exception as exc:  # noqa: BLE001 - a damaged pickle, or one of something else
            raise ConfigError(f"{self.normalization_path}: not VecNormalize statistics this package can load "
                              f"({type(exc).__name__}{_why(exc)})") from None
        frame = self.frame_space(model.observation_space).shape
        for what, rms in (("obs_rms.mean", norm.obs_rms.mean), ("obs_rms.var", norm.obs_rms.var)):
            if np.shape(rms) != frame:
                raise ConfigError(f"{self.normalization_path}: {what} has shape {np.shape(rms)}, but the policy's "
                                  f"observation frame {frame}; expected the statistics of this model")
        for what in ("clip_obs", "clip_reward", "epsilon"):
            value = getattr(norm, what, None)
            if not (isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
                    and value > 0):
                raise ConfigError(f"{self.normalization_path}: {what}: got {value!r}, expected a positive "
                                  "finite number")
        for what, rms in (("obs_rms", norm.obs_rms), ("ret_rms", norm.ret_rms)):
            mean, var = np.asarray(rms.mean, dtype=float), np.asarray(rms.var, dtype=float)
            if not (np.isfinite(mean).all() and np.isfinite(var).all() and (var >= 0).all()):
                raise ConfigError(f"{self.normalization_path}: {what} holds non-finite means or negative "
                                  "variances, expected statistics of real observations")
        norm.training, norm.norm_reward = False, False
        return norm

    @property
    def normalized(self) -> bool:
        """Whether the run was trained on normalised observations (its hyperparameters' ``normalize``)."""
        hp = self.meta.get("hyperparams")
        norm = hp.get("normalize") if isinstance(hp, Mapping) else None
        return bool(norm.get("norm_obs", True) if isinstance(norm, Mapping) else norm)


    def frame_space(self, space: gym.spaces.Box) -> gym.spaces.Box:
        """One frame of the policy's (stacked) observation space: what the env gives, and
        what the normalisation statistics are of."""
        return self.frame_space_of(space, self.frame_stack)

    @staticmethod
    def frame_space_of(space: gym.spaces.Box, k: int) -> gym.spaces.Box:
        """One frame of ``space``, ``k`` frames side by side."""
        if k == 1:
            return space
        n = space.shape[-1] // k
        return gym.spaces.Box(space.low[..., -n:], space.high[..., -n:], dtype=space.dtype)


class _Spaces(gym.Env):
    """An env that has only spaces (never reset nor stepped): what
    :meth:`RunFolder.load_normalization` gives ``VecNormalize.load`` to wrap."""

    def __init__(self, observation_space: gym.Space, action_space: gym.Space):
        self.observation_space, self.action_space = observation_space, action_space


# ------------------------------------------------------------------------- RL Zoo


def _plain(arch: Any) -> Any:
    """A network's layers as plain lists and dicts (a record's YAML and the model's may differ
    in tuples and key order only)."""
    if isinstance(arch, Mapping):
        return {str(k): _plain(v) for k, v in sorted(arch.items(), key=lambda kv: str(kv[0]))}
    if isinstance(arch, (list, tuple)):
        return [_plain(v) for v in arch]
    return arch


def _zoo_model(folder: Path) -> Path | None:
    """The model of an RL Zoo run folder (``<env>.zip`` beside ``<env>/args.yml``), if any."""
    return next((p for p in sorted(folder.glob("*.zip")) if (folder / p.stem / "args.yml").is_file()), None)


class _ZooLoader(StrictLoader):
    """RL Zoo writes its arguments as an OrderedDict (and tuples as Python tuples); this
    loader reads them as plain data, never as Python objects, as strictly as a config
    (no aliases, no deep nesting, no key twice, at most a config file's size)."""


_ZooLoader.add_constructor(
    "tag:yaml.org,2002:python/object/apply:collections.OrderedDict",
    lambda loader, node: dict(loader.construct_sequence(node, deep=True)[0]),
)
_ZooLoader.add_constructor(
    "tag:yaml.org,2002:python/tuple", lambda loader, node: tuple(loader.construct_sequence(node, deep=True))
)


def _zoo_yaml(path: Path) -> dict[str, Any]:
    """One of RL Zoo's YAML files (``{}`` if absent); unreadable is a ConfigError naming it."""
    if not path.is_file():
        return {}
    try:
        return load_yaml_mapping(path, loader=_ZooLoader)
    except ConfigError as exc:
        raise ConfigError(f"not an RL Zoo file this package can read: {exc}") from None


def _mapping(path: Path, key: str, value: Any) -> dict[str, Any]:
    """``value`` of ``key`` in an RL Zoo file: a mapping of the env's arguments (None: none)."""
    if value is None:
        return {}
    if not isinstance(value, Mapping) or not all(isinstance(k, str) for k in value):
        raise ConfigError(f"{path}: key {key!r}: got {value!r}, expected a mapping of the env's arguments")
    return dict(value)


def _zoo_run(folder: Path) -> RunFolder:
    """The run of an RL Zoo run folder; none there is a ConfigError saying what was looked for."""
    model_path = _zoo_model(folder)
    if model_path is None:
        raise ConfigError(
            f"{folder}: no {MODEL} (a folder written by mount-env train) and no RL Zoo run "
            f"(<env>.zip beside <env>/args.yml)"
        )
    files = folder / model_path.stem
    args, config = _zoo_yaml(files / "args.yml"), _zoo_yaml(files / "config.yml")
    meta = {"algo": args.get("algo"), "env_id": args.get("env"), "source": "rl_zoo3",
            "frame_stack": config.get("frame_stack"), "hyperparams": {"normalize": config.get("normalize")}}
    # the YAML's env_kwargs land in config.yml, the command line's in args.yml (which win)
    env_kwargs = {**_mapping(files / "config.yml", "env_kwargs", config.get("env_kwargs")),
                  **_mapping(files / "args.yml", "env_kwargs", args.get("env_kwargs"))}
    return RunFolder(folder, meta, model_path, files / NORMALIZATION, env_kwargs)
