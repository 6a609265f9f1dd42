"""Training a valve controller with stable-baselines3: :func:`train` and its callbacks.

The batched environment trains through its SB3 adapter (:mod:`mount_env.envs.sb3`), with
``VecNormalize`` when the hyperparameters ask for it (:mod:`agents.rl.hyperparams`). Three
SB3 callbacks run beside the algorithm:

- :class:`LineProgress` prints a progress line every 5 %;
- :class:`KeepBestEvalCallback`, SB3's ``EvalCallback``: every ``eval_every`` steps the policy
  plays deterministic episodes of the training env's configuration on seeds apart from the
  training ones; the final policy competes too;
- :class:`SaveRunOnNewBest`, its ``callback_on_new_best``: the run folder
  (:mod:`agents.rl.run_folder`) gets the new best policy with the normalisation statistics
  of that moment, so the folder holds the best evaluated policy and an interrupted run keeps
  its best. RL Zoo keeps its best model too.

TensorBoard logs (SB3's, and ``eval/mean_reward``) go to ``<out>/tb`` when tensorboard is
installed. This module imports stable-baselines3 (so torch) at import time; :mod:`agents.rl`
imports it only when :func:`train` is asked for.
"""

from __future__ import annotations

import math
import os
import shlex
import sys
import time
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import Any

from stable_baselines3.common.callbacks import BaseCallback, EvalCallback
from stable_baselines3.common.logger import Logger
from stable_baselines3.common.vec_env import VecCheckNan, VecEnv, VecFrameStack, VecNormalize

from mount_env.envs.sb3 import make_sb3_vec_env
from mount_env.errors import ConfigError
from mount_env.files import check_distinct, refuse_unwritable
from mount_env.validation import check_value, integer

from .hyperparams import TrainingHyperparams, algo_class, training_env_kwargs, training_hyperparams
from .residual import ResidualVectorEnv
from .run_folder import MODEL, NORMALIZATION, RECORD, save_run
from .threads import one_thread
from .warm_start import start_from

__all__ = ["EVAL_SEED_BASE", "KeepBestEvalCallback", "LineProgress", "SaveRunOnNewBest", "train"]

#: Evaluation episodes are seeded from here up, apart from the training env's seeds.
EVAL_SEED_BASE = 10_000


def train(
    algo: str,
    env_id: str,
    timesteps: int | None,
    out_dir: str | os.PathLike,
    scenario: str | None = None,
    n_envs: int | None = None,
    seed: int = 0,
    progress: Callable[[str], None] | None = None,
    overrides: dict[str, Any] | None = None,
    eval_every: int | None = None,
    eval_episodes: int = 4,
    conf: str | None = None,
    init_from: str | os.PathLike | None = None,
) -> Path:
    """Train ``algo`` on ``env_id`` and save the run folder; returns the folder.

    ============== ====================================================================
    argument       meaning
    ============== ====================================================================
    algo           ``ppo`` or ``sac`` (:data:`~agents.rl.ALGOS`)
    env_id         a registered env with an entry in ``configs/hyperparams/<algo>.yml``
    timesteps      env steps to train; ``None``: the entry's ``n_timesteps``
    out_dir        the run folder (``model.zip``, ``vecnormalize.pkl``, ``run.yaml``, ``tb/``)
    scenario       the engine scenario, or several joined by commas (``idle,runup``: each
                   episode draws one); wins over the entry's ``env_kwargs``; ``None``:
                   the entry's (``idle`` if it has none)
    n_envs         sub-envs of the training env; ``None``: the entry's ``n_envs``
    seed           the training's seed; evaluation seeds are ``10000 + seed * eval_episodes + k``
    progress       called with each line of progress (``None``: quiet)
    overrides      replace keys of the entry (``--hyperparams KEY=VALUE``)
    eval_every     evaluate every this many env steps; ``None``: 20 times a run, at most
                   every 50,000 steps; ``0``: never, the final policy is kept
    eval_episodes  deterministic episodes per evaluation
    conf           the hyperparameter file (a name in ``configs/hyperparams/`` or a path);
                   ``None``: ``<algo>.yml``
    init_from      a run folder to start from (RL Zoo's ``--trained-agent``): its policy's
                   weights and its normalisation statistics, then trained on as this call
                   says (same algorithm, env id and hidden layers, else a ConfigError
                   before training); the training may see more frames or observation
                   rows than the run did, whose weights start at zero
                   (:mod:`agents.rl.warm_start`)
    ============== ====================================================================

    The folder holds the best evaluated policy (the final one competes too) with the
    normalisation statistics of its moment; if no evaluation gave a finite reward it holds
    the final policy, and ``run.yaml`` has ``eval_reward: null``. Bad hyperparameters (an
    argument the algorithm, ``VecNormalize`` or the env does not take, a wrong type) are a
    :class:`ConfigError` naming them, raised before training starts.
    """
    with one_thread():
        return _train(algo, env_id, timesteps, out_dir, scenario, n_envs, seed, progress or _quiet, overrides,
                      eval_every, eval_episodes, conf, init_from)


def _train(algo: str, env_id: str, timesteps: int | None, out_dir: str | os.PathLike, scenario: str | None,
           n_envs: int | None, seed: int, say: Callable[[str], None], overrides: dict[str, Any] | None,
           eval_every: int | None, eval_episodes: int, conf: str | None,
           init_from: str | os.PathLike | None = None) -> Path:
    hp = training_hyperparams(algo, env_id, overrides, timesteps, n_envs, conf)
    eval_episodes = check_value("--eval-episodes", "eval_episodes", eval_episodes, EVAL_EPISODES)
    out = _checked_out(out_dir, init_from)
    env_kwargs = training_env_kwargs(env_id, hp, scenario)  # --scenario wins over the YAML
    scenario = env_kwargs["scenario"]
    venv = _training_env(algo, env_id, hp, env_kwargs, seed)
    tb = _tensorboard_dir(out)
    try:
        model = algo_class(algo)(hp.policy, venv, seed=seed, device="cpu", tensorboard_log=tb, verbose=0,
                                 **hp.algo_kwargs)
    except (TypeError, ValueError, AssertionError) as exc:  # what the checks before could not see
        first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        raise ConfigError(f"hyperparameters of {algo} for {env_id}: {first}") from None
    record = _record(algo, env_id, scenario, seed, hp, venv)
    if init_from is not None:
        start_from(model, init_from, algo, env_id, hp.frame_stack, hp.residual)
        record["init_from"] = str(init_from)
    if eval_every is None:
        eval_every = max(hp.timesteps // 20, 50_000)
    eval_env = (_evaluation_env(env_id, env_kwargs, eval_episodes, hp)
                if eval_every > 0 else None)
    # said once everything is built, so that a refusal is the command's only line
    for note in hp.notes:
        say(note)
    if init_from is not None:
        say(f"starting from the policy and normalisation of {init_from}")
    saver = SaveRunOnNewBest(out, record)
    callbacks: list[BaseCallback] = [LineProgress(hp.timesteps, say)]
    if eval_env is not None:
        callbacks.append(KeepBestEvalCallback(eval_env, eval_every, EVAL_SEED_BASE + seed * eval_episodes, saver, say))
    say(f"training {algo} on {env_id} ({scenario}), {hp.n_envs} envs, {hp.timesteps} steps"
        + (f"; TensorBoard logs in {tb}" if tb else " (TensorBoard not installed: no logs)")
        + (f"; evaluating every {eval_every} steps on {eval_episodes} episodes, keeping the best"
           if eval_every > 0 else ""))
    if tb is None:  # SB3's own logger would make an empty SB3-<date> folder in the system's temp folder
        model.set_logger(Logger(folder=None, output_formats=[]))
    model.learn(hp.timesteps, callback=callbacks)
    if eval_every <= 0:
        save_run(out, model, record)
    elif saver.n_calls:
        say(f"kept the policy of step {saver.best_step} (mean episode reward {saver.best_reward:.2f})")
    else:  # no evaluation gave a finite score: keep the final policy, and say so
        save_run(out, model, {**record, "eval_reward": None})
        say("no evaluation gave a finite reward; kept the final policy")
    say(f"saved to {out}")
    return out


#: deterministic episodes per evaluation (sub-envs of the evaluation env), as the benchmark's seeds
EVAL_EPISODES = integer("1", "episodes per evaluation", low=1, high=100)


def _checked_out(out_dir: str | os.PathLike, init_from: str | os.PathLike | None) -> Path:
    """The run folder, refused before anything is built: empty, a file, not writable, or the
    folder the training starts from (it would be overwritten)."""
    if not os.fspath(out_dir).strip():
        raise ConfigError(f"--out: got {os.fspath(out_dir)!r}, expected a folder to write the run to")
    out = Path(out_dir)
    refuse_unwritable("--out", out, folder=True)
    held = [name for name in (MODEL, NORMALIZATION, RECORD) if (out / name).exists()]
    if held:  # a run trained before would be overwritten file by file, its record with the others
        raise ConfigError(f"--out: {out_dir}: refused: it holds a run already ({held[0]}); expected a new or "
                          "empty folder (remove the run, or give another --out)")
    try:
        check_distinct({"--init-from": init_from}, {"--out": out})
    except OSError as exc:
        raise ConfigError(f"--out: {exc.filename}: {exc.strerror}") from None
    check_apart(out, init_from)
    return out


def check_apart(out_dir: str | os.PathLike, init_from: str | os.PathLike | None) -> None:
    """Refuse an output folder (a run, or a study's) inside the ``--init-from`` run or holding
    it: the run read would change as it is written."""
    if init_from is None:
        return
    try:
        here, there = Path(out_dir).resolve(), Path(init_from).resolve()
    except (RuntimeError, OSError):  # Python < 3.13 raises RuntimeError on a loop
        raise ConfigError(f"--init-from: {init_from}: a symbolic link that leads back to itself (or --out "
                          f"{out_dir}); expected a run folder") from None
    if there in here.parents or here in there.parents:
        raise ConfigError(f"--out: {out_dir}: refused: it {'lies inside' if there in here.parents else 'holds'} "
                          f"the --init-from folder {init_from}; expected a folder apart from it")


def _quiet(line: str) -> None:
    pass


def _training_env(algo: str, env_id: str, hp: TrainingHyperparams, env_kwargs: dict[str, Any], seed: int) -> VecEnv:
    """The batched env (VecMonitor'ed, VecNormalize'd if asked); bad arguments are ConfigErrors."""
    try:
        venv = make_sb3_vec_env(env_id, n_envs=hp.n_envs, seed=seed, wrap=_residual_wrap(hp), **env_kwargs)
    except TypeError as exc:  # an argument the env does not take
        raise ConfigError(f"env_kwargs of {algo} for {env_id}: {exc}") from None
    if algo == "sac" and not hasattr(venv.action_space, "low"):
        raise ConfigError(f"--algo sac needs a continuous action space; {env_id} has {venv.action_space}")
    if hp.normalize is not None:
        try:
            venv = VecNormalize(venv, **hp.normalize)
        except TypeError as exc:
            raise ConfigError(f"normalize of {algo} for {env_id}: {exc}") from None
    return _stacked(venv, hp.frame_stack)


def _stacked(venv: VecEnv, k: int) -> VecEnv:
    """The last ``k`` (normalised) observations side by side, newest last (RL Zoo's order)."""
    return VecFrameStack(venv, k) if k > 1 else venv


def _residual_wrap(hp: TrainingHyperparams) -> Callable[[Any], Any] | None:
    """The residual policy's base in every sub-env (:mod:`agents.rl.residual`), if the entry asks for one."""
    spec = hp.residual
    return None if spec is None else (lambda venv: ResidualVectorEnv(venv, spec))


def _evaluation_env(env_id: str, env_kwargs: dict[str, Any], episodes: int, hp: TrainingHyperparams) -> VecEnv:
    """``episodes`` sub-envs of the training env's configuration, one episode each.

    Wrapped as the training env is, for ``sync_envs_normalization`` (which walks both wrapper
    chains in step): ``VecNormalize`` (not updating, rewards left raw) over ``VecCheckNan``
    where the training env has ``VecMonitor``. Not ``VecMonitor``: it sums episode rewards
    in float32, and ``evaluate_policy`` reads its sums when it is there; without it the
    rewards are summed in float64, so a replay of the saved policy gives ``run.yaml``'s
    ``eval_reward`` to 1e-6. ``VecCheckNan`` warns if a NaN turns up while evaluating.
    """
    venv = VecCheckNan(make_sb3_vec_env(env_id, n_envs=episodes, monitor=False, wrap=_residual_wrap(hp), **env_kwargs),
                       raise_exception=False)
    if hp.normalize is not None:
        venv = VecNormalize(venv, **{**hp.normalize, "training": False, "norm_reward": False})
    return _stacked(venv, hp.frame_stack)


def _tensorboard_dir(out: Path) -> str | None:
    """``<out>/tb`` if tensorboard is installed, else ``None`` (the model then gets a logger
    with no output, which writes nothing anywhere)."""
    try:
        import tensorboard  # noqa: F401
    except ImportError:
        return None
    return str(out / "tb")


def _record(algo: str, env_id: str, scenario: str, seed: int, hp: TrainingHyperparams, venv: VecEnv) -> dict[str, Any]:
    """``run.yaml``'s content before any evaluation (see :mod:`agents.rl.run_folder`)."""
    return {
        "algo": algo, "env_id": env_id, "scenario": scenario, "timesteps": hp.timesteps,
        "frame_stack": hp.frame_stack,
        **({"residual": hp.residual.record()} if hp.residual is not None else {}),
        "n_envs": hp.n_envs, "seed": seed, "hyperparams": hp.used,
        "env_kwargs": {k: v for k, v in hp.env_kwargs.items() if k != "scenario"},
        "observation_shape": list(venv.observation_space.shape),
        "action": str(venv.action_space),
        "command": shlex.join(["mount-env"] + sys.argv[1:]) if sys.argv and "mount-env" in sys.argv[0] else "",
    }


def _bar(fraction: float, width: int = 20) -> str:
    n = int(round(min(max(fraction, 0.0), 1.0) * width))
    return "[" + "#" * n + "." * (width - n) + "]"


class LineProgress(BaseCallback):
    """A progress line every 5 % of ``total`` steps: bar, percent, steps, fps, time left.

    ``[#########...........]  45%  6,300,000 steps  9,870 fps  778 s left``

    Lines, not SB3's ``ProgressBarCallback``: that one is a tqdm/rich bar redrawn in place,
    which reads as one garbled line (or thousands of carriage returns) in the log of an
    unattended run; lines read the same in a CI log as in a terminal.

    Parameters
    ----------
    total
        The training's length, env steps.
    say
        Called with each line.
    """

    def __init__(self, total: int, say: Callable[[str], None]):
        super().__init__()
        self.total, self.say = total, say
        self.t0, self.next_percent = 0.0, 5

    def _on_training_start(self) -> None:
        self.t0, self.next_percent = time.perf_counter(), 5

    def _on_step(self) -> bool:
        percent = 100 * self.num_timesteps // self.total
        if percent >= self.next_percent:
            done = self.num_timesteps / self.total
            elapsed = time.perf_counter() - self.t0
            self.say(f"{_bar(done)} {min(percent, 100):3d}%  {self.num_timesteps:,} steps  "
                     f"{self.num_timesteps / elapsed:,.0f} fps  "
                     f"{max(elapsed * (1 - done) / max(done, 1e-9), 0.0):.0f} s left")
            self.next_percent = 5 * (percent // 5 + 1)
        return True


class SaveRunOnNewBest(BaseCallback):
    """``EvalCallback``'s ``callback_on_new_best``: saves the run folder with the new best.

    SB3's own ``best_model_save_path`` saves the model alone, not atomically, and RL Zoo's
    ``SaveVecNormalizeCallback`` saves the statistics alone on its own schedule; here
    :func:`~agents.rl.run_folder.save_run` writes model, statistics and ``run.yaml`` (with
    ``selected_at_step``, ``eval_episodes``, ``eval_reward``) as one set, at the moment of
    the evaluation (nothing has trained between the evaluation and the save).
    ``n_calls`` counts the saves.

    Parameters
    ----------
    folder
        The run folder.
    record
        ``run.yaml``'s content apart from the evaluation's keys.
    """

    parent: EvalCallback

    def __init__(self, folder: str | os.PathLike, record: dict[str, Any]):
        super().__init__()
        self.folder, self.record = Path(folder), record
        self.best_step, self.best_reward = 0, -math.inf

    def _on_step(self) -> bool:
        self.best_step, self.best_reward = int(self.num_timesteps), float(self.parent.best_mean_reward)
        save_run(self.folder, self.model, {**self.record, "selected_at_step": self.best_step,
                                           "eval_episodes": self.parent.n_eval_episodes,
                                           "eval_reward": self.best_reward})
        return True


class KeepBestEvalCallback(EvalCallback):
    """SB3's ``EvalCallback``, with the evaluation semantics of ``mount-env train``.

    A thin subclass, because ``EvalCallback`` differs in four ways:

    - it counts ``eval_freq`` in callback calls, each one step of *every* sub-env; here
      ``eval_every`` is env steps, so ``eval_freq = ceil(eval_every / n_envs)`` of the
      training env (equal when ``n_envs`` divides ``eval_every``; otherwise the
      evaluations are the next whole vector step later);
    - it resets the evaluation env unseeded, so every evaluation would play other episodes;
      here every evaluation plays the same ones, seeds ``first_seed + k`` (apart from the
      training ones), so that evaluations are comparable and a replay reproduces them;
    - it has no evaluation of the final policy; here it competes too, at training end;
    - it prints (``verbose``) to stdout; here each evaluation is one progress line.

    Everything else is ``EvalCallback``'s: the normalisation statistics synchronised into
    the evaluation env, ``evaluate_policy`` with deterministic actions, ``eval/mean_reward``
    logged (TensorBoard), the best kept by ``callback_on_new_best`` (NaN never is).

    Parameters
    ----------
    eval_env
        The evaluation env, wrapped as the training env is (see ``_evaluation_env``); one
        episode per sub-env.
    eval_every
        Env steps between evaluations.
    first_seed
        The seed of the first sub-env's episode.
    on_new_best
        Called when an evaluation is the best so far (:class:`SaveRunOnNewBest`).
    say
        Called with one line per evaluation.
    """

    def __init__(self, eval_env: VecEnv, eval_every: int, first_seed: int, on_new_best: BaseCallback,
                 say: Callable[[str], None]):
        # eval_freq (callback calls) is set from eval_every (env steps) once the training env is known
        super().__init__(eval_env, callback_on_new_best=on_new_best, n_eval_episodes=eval_env.num_envs,
                         eval_freq=0, deterministic=True, verbose=0, warn=False)
        self.eval_every, self.first_seed, self.say = eval_every, first_seed, say
        self.what = "evaluation"

    def _init_callback(self) -> None:
        self.eval_freq = max(1, math.ceil(self.eval_every / self.training_env.num_envs))
        with warnings.catch_warnings():  # VecCheckNan where the training env has VecMonitor, on purpose
            warnings.filterwarnings("ignore", message="Training and eval env are not of the same type")
            super()._init_callback()

    def _on_step(self) -> bool:
        if not (self.eval_freq > 0 and self.n_calls % self.eval_freq == 0):
            return True  # not due (EvalCallback would do nothing either)
        self.eval_env.seed(self.first_seed)  # applied at evaluate_policy's reset
        best = self.best_mean_reward
        go_on = super()._on_step()
        better = self.best_mean_reward > best
        self.say(f"{self.what} at step {self.num_timesteps:,}: mean episode reward {self.last_mean_reward:.2f}"
                 + ("  (best so far: saved)" if better else ""))
        return go_on

    def _on_training_end(self) -> None:
        """Evaluate the final policy (trained after the last evaluation): EvalCallback's step, made due."""
        every, self.eval_freq, self.what = self.eval_freq, 1, "final policy"
        self.num_timesteps = self.model.num_timesteps
        try:
            self._on_step()
        finally:
            self.eval_freq, self.what = every, "evaluation"
