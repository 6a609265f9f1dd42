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
function-preserving widening, applied to the input layer. The new rows' normalisation starts at
mean 0, variance 1, and the statistics' count is capped at :data:`ADAPT_COUNT` so that they
adapt to the new rows within the first few thousand samples. Anything else that differs (hidden
sizes, another env or algorithm) is a ConfigError.
"""

from __future__ import annotations

import os
from typing import Any

import numpy as np

from mount_env.errors import ConfigError

from .run_folder import RunFolder

__all__ = ["ADAPT_COUNT", "start_from", "widen_input"]

#: The normalisation statistics' count when observation rows were added: the weight the run's
#: statistics keep against the new training's samples.
ADAPT_COUNT = 1e4


def start_from(model: Any, folder: str | os.PathLike, algo: str, env_id: str, frame_stack: int) -> None:
    """``model`` (of a training with ``frame_stack`` frames) takes the weights of run ``folder``
    and its training env the run's normalisation statistics (which go on updating)."""
    run = RunFolder.read(folder)
    if run.algo != algo or run.env_id != env_id:
        raise ConfigError(f"--init-from: {folder} holds a run of {run.algo!r} on {run.env_id!r}, not {algo!r} on "
                          f"{env_id!r}")
    if frame_stack < run.frame_stack:
        raise ConfigError(f"--init-from: {folder} saw {run.frame_stack} frames; this training sees {frame_stack}: "
                          "give at least as many")
    old = run.load_model()
    rows_old = run.frame_space(old.observation_space).shape[-1]
    rows_new = model.observation_space.shape[-1] // frame_stack
    if rows_new < rows_old:
        raise ConfigError(f"--init-from: {folder}'s observation has {rows_old} rows, this training's {rows_new}; "
                          "it may add rows, not drop them")
    target = model.policy.state_dict()
    try:
        weights = widen_input(old.policy.state_dict(), target, (run.frame_stack, rows_old), (frame_stack, rows_new))
    except ValueError as exc:
        raise ConfigError(f"--init-from: {folder}: its network does not fit this training's ({exc}); give "
                          "policy_kwargs as it was trained with") from None
    model.policy.load_state_dict(weights)
    stats, norm = run.load_normalization(old), model.get_vec_normalize_env()
    if (stats is None) != (norm is None):
        raise ConfigError(f"--init-from: {folder} was trained {'without' if stats is None else 'with'} "
                          "normalisation, this training is not; give the same normalize")
    if norm is not None:
        norm.obs_rms, norm.ret_rms = _widened_statistics(stats.obs_rms, rows_new), stats.ret_rms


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


def _widened_statistics(rms: Any, rows: int) -> Any:
    """``rms`` (SB3's RunningMeanStd) over ``rows`` rows: the first as they were, the added ones
    at mean 0 and variance 1, the count capped at ADAPT_COUNT when rows were added."""
    if rms.mean.shape[-1] == rows:
        return rms
    from stable_baselines3.common.running_mean_std import RunningMeanStd

    wide = RunningMeanStd(shape=(rows,))
    n = rms.mean.shape[-1]
    wide.mean[:n], wide.var[:n] = rms.mean, rms.var
    wide.count = min(float(rms.count), ADAPT_COUNT)
    return wide
