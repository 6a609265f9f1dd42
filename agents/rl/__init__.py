"""Learned valve controllers: stable-baselines3 training on the batched env, and playing it.

==================== ==================================================================
module               what it holds
==================== ==================================================================
``hyperparams``      RL-Zoo-format YAML (``configs/hyperparams/<algo>.yml``): reading,
                     ``--hyperparams`` overrides, ``lin_`` schedules, literals without eval
``training``         :func:`train` and its SB3 callbacks (progress lines, evaluation with
                     the best kept)
``run_folder``       a run's ``model.zip`` + ``vecnormalize.pkl`` + ``run.yaml``, saved as
                     a set and loaded back; RL Zoo's run folders are read too
``controller``       :class:`RLController`, which plays a run folder's policy
``study``            :func:`run_study`: one training per seed (local processes or Ray
                     tasks), each policy scored on the suite, a summary over the seeds
==================== ==================================================================

``train`` and ``run_study`` are imported on first use (``from agents.rl import train`` works
as usual): :mod:`~agents.rl.training` imports stable-baselines3, so torch, at import time, and
the benchmark imports this package (for :func:`is_run_folder`) before it forks its workers,
which must not inherit torch. The other names import neither (:mod:`~agents.rl.study`
imports torch only in its worker processes, and to play policies in this one).
"""

from __future__ import annotations

from typing import Any

from .controller import RLController
from .hyperparams import ALGOS, load_hyperparams, parse_overrides
from .run_folder import is_run_folder

__all__ = ["ALGOS", "RLController", "is_run_folder", "load_hyperparams", "parse_overrides", "run_study", "train"]


def __getattr__(name: str) -> Any:
    if name == "train":
        from .training import train

        return train
    if name == "run_study":
        from .study import run_study

        return run_study
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
