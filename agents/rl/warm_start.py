"""Starting a training from a trained run (``mount-env train --init-from DIR``).

The new training takes the run's policy weights and normalisation statistics. Its network may
see *more* than the run's did, and then begins by ignoring the extra inputs:

- more frames (``frame_stack: k`` over a run of fewer): the run's weights act on the newest
  frames, the older frames' weights are zero;
- more observation rows per frame (``observer="joint"``'s parameter estimates after a run of
  the states observer): the run's weights act on the rows it knew, the new rows' weights are
  zero.

So the new policy starts out acting exactly as the run's (with more frames) or as the run's on
the rows it knew (with more rows), and training decides what the extra inputs are worth: net2net's
function-preserving widening, applied to the input layer. The run's normalisation statistics
are kept as they were for the rows it knew (with their count, so that they stay where the
policy learnt them); the new rows' mean and variance are measured on :data:`MEASURE_STEPS`
steps of the training env played by the run's policy before training starts. Anything else
that differs (hidden sizes, another env or algorithm) is a ConfigError.
"""

from __future__ import annotations

import os
from typing import Any

import numpy as np

from mount_env.errors import ConfigError

from .run_folder import RunFolder

__all__ = ["MEASURE_STEPS", "check_init_from", "start_from", "widen_input"]

#: Steps of the training env (each of all its sub-envs) on which added observation rows'
#: normalisation statistics are measured.
MEASURE_STEPS = 200


def check_init_from(folder: str | os.PathLike, algo: str, env_id: str, frame_stack: int,
                    residual: Any = None) -> RunFolder:
    """The run ``folder`` a training of ``algo`` on ``env_id`` (``frame_stack`` frames,
    ``residual``'s base or none) may start from, read and checked for what needs no model
    (:func:`start_from` checks the observation rows against the model): a training study
    calls it before any seed starts. A run with another residual (or none where this
    training has one) is refused: its actions mean another thing."""
    try:
        run = RunFolder.read(folder)
    except ConfigError as exc:  # the option named: a folder's own complaint does not say where it came from
        raise ConfigError(f"--init-from: {exc}") from None
    if run.algo != algo or run.env_id != env_id:
        raise ConfigError(f"--init-from: {folder} holds a run of {run.algo!r} on {run.env_id!r}, not {algo!r} on "
                          f"{env_id!r}")
    if run.residual != residual:
        def said(r: Any) -> str:
            return "no residual" if r is None else f"residual {r.record()}"
        raise ConfigError(f"--init-from: {folder} was trained with {said(run.residual)}, this training has "
                          f"{said(residual)}; expected the same (the policy's action means another thing)")
    if frame_stack < run.frame_stack:
        raise ConfigError(f"--init-from: {folder} saw {run.frame_stack} frames; this training sees {frame_stack}: "
                          "give at least as many")
    return run


def start_from(model: Any, folder: str | os.PathLike, algo: str, env_id: str, frame_stack: int,
               residual: Any = None) -> None:
    """``model`` (of a training with ``frame_stack`` frames, and ``residual``'s base or none)
    takes the weights of run ``folder`` and its training env the run's normalisation
    statistics (which go on updating), once :func:`check_init_from` took the folder."""
    run = check_init_from(folder, algo, env_id, frame_stack, residual)
    old = run.load_model()
    rows_old = run.frame_space(old.observation_space).shape[-1]
    rows_new = RunFolder.frame_space_of(model.observation_space, frame_stack).shape[-1]
    if rows_new < rows_old:
        raise ConfigError(f"--init-from: {folder}'s observation has {rows_old} rows, this training's {rows_new}; "
                          "it may add rows, not drop them")
    target = model.policy.state_dict()
    try:
        weights = widen_input(old.policy.state_dict(), target, (run.frame_stack, rows_old), (frame_stack, rows_new))
    except ValueError as exc:
        raise ConfigError(f"--init-from: {folder}: its network does not fit this training's ({exc}); give "
                          "policy_kwargs.net_arch as it was trained with") from None
    model.policy.load_state_dict(weights)
    stats, norm = run.load_normalization(old), model.get_vec_normalize_env()
    if (stats is None) != (norm is None):
        raise ConfigError(f"--init-from: {folder} was trained {'without' if stats is None else 'with'} "
                          "normalisation, this training is not; give the same normalize")
    if norm is not None:
        if rows_new > rows_old:
            samples = _measure_rows(norm.venv, old, stats, run.frame_stack)
            stats.obs_rms = _widened_statistics(stats.obs_rms, samples)
        norm.obs_rms, norm.ret_rms = stats.obs_rms, stats.ret_rms


def widen_input(old: dict[str, Any], new: dict[str, Any], old_input: tuple[int, int],
                new_input: tuple[int, int]) -> dict[str, Any]:
    """``old``'s tensors in ``new``'s shapes.

    ``old_input`` and ``new_input`` are (frames, rows per frame) of the inputs; frames are side
    by side, newest last. A tensor of equal shape is copied; a weight matrix that reads the
    input (columns = frames x rows) is widened: old frame ``j`` counted from the newest goes to
    new frame ``j`` from the newest, its rows to the first rows of that frame, every other
    column is zero. Any other difference is a ValueError naming the tensor.
    """
    (k0, d0), (k1, d1) = old_input, new_input
    columns = np.concatenate([np.arange(d0) + (k1 - k0 + j) * d1 for j in range(k0)])
    out = {}
    for name, target in new.items():
        if name not in old:
            raise ValueError(f"{name} is not in the run's network")
        source = old[name]
        if tuple(source.shape) == tuple(target.shape):
            out[name] = source.clone()
        elif (source.ndim == 2 and target.ndim == 2 and source.shape[0] == target.shape[0]
              and source.shape[1] == k0 * d0 and target.shape[1] == k1 * d1):
            wide = target.new_zeros(target.shape)
            wide[:, columns] = source
            out[name] = wide
        else:
            raise ValueError(f"{name}: {tuple(source.shape)} against {tuple(target.shape)}")
    return out


def _measure_rows(venv: Any, old: Any, stats: Any, frames: int) -> np.ndarray:
    """Raw observations (samples, rows) of ``venv`` (the training env below its normalisation)
    over MEASURE_STEPS steps, played by the run's policy ``old`` (of ``frames`` frames) on the
    rows it knows, normalised by the run's ``stats``; the env is left for training to reset.
    (An episode's end is not marked in the run's frames: a few steps of a measurement.)"""
    rows_old = stats.obs_rms.mean.shape[-1]
    obs = venv.reset()
    seen = [obs]
    stack = np.zeros((obs.shape[0], frames * rows_old), dtype=np.float32)
    for _ in range(MEASURE_STEPS):
        stack = np.roll(stack, -rows_old, axis=1)
        stack[:, -rows_old:] = stats.normalize_obs(obs[:, :rows_old])
        action, _ = old.predict(stack, deterministic=True)
        obs = venv.step(action)[0]
        seen.append(obs)
    return np.concatenate(seen)


def _widened_statistics(rms: Any, samples: np.ndarray) -> Any:
    """``rms`` (SB3's RunningMeanStd) widened to the rows of ``samples``: its own rows (and
    count) as they were, the added rows' mean and variance those of ``samples``."""
    from stable_baselines3.common.running_mean_std import RunningMeanStd

    n, rows = rms.mean.shape[-1], samples.shape[-1]
    wide = RunningMeanStd(shape=(rows,))
    wide.mean[:n], wide.var[:n] = rms.mean, rms.var
    wide.mean[n:], wide.var[n:] = samples[:, n:].mean(axis=0), np.maximum(samples[:, n:].var(axis=0), 1e-8)
    wide.count = rms.count
    return wide
