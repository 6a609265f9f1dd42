"""Frames of the environments: transmitted force against the passive reference, chamber
pressure. matplotlib is imported here only, when a render mode asks for it."""

from __future__ import annotations

from typing import Any

import numpy as np

_window = {}


def render_frame(history: list[tuple[np.ndarray, np.ndarray, np.ndarray]], F_ref: float, config: Any,
                 human: bool = False) -> np.ndarray:
    """An RGB frame (H, W, 3) uint8 of the episode so far.

    ``history``: list of (t, F_T, p_a) arrays per step. The passive mount's RMS is drawn as
    the +/- F_ref band, the reference every reward is scaled by.
    """
    import matplotlib

    if not human:
        matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    fig = _window.get("fig") if human else None
    if fig is None:
        fig, _ = plt.subplots(2, 1, figsize=(6.4, 4.8), dpi=80, sharex=True)
        if human:
            _window["fig"] = fig
            plt.ion()
    ax_f, ax_p = fig.axes
    ax_f.clear()
    ax_p.clear()
    if history:
        t = np.concatenate([h[0] for h in history])
        F = np.concatenate([h[1] for h in history])
        p = np.concatenate([h[2] for h in history])
        ax_f.plot(t, F, lw=0.8, label="transmitted force")
        ax_p.plot(t, p / 1e3, lw=0.8, color="tab:green")
    ax_f.axhspan(-np.sqrt(2) * F_ref, np.sqrt(2) * F_ref, color="grey", alpha=0.2, label="passive amplitude")
    ax_f.set_ylabel("F_T [N]")
    ax_f.legend(loc="upper right", fontsize=7)
    ax_p.set_ylabel("p_a [kPa]")
    ax_p.set_xlabel("t [s]")
    ax_f.set_title(f"HydroMount ({config.scenario}, {config.action_type})", fontsize=9)
    fig.canvas.draw()
    frame = np.asarray(fig.canvas.buffer_rgba())[..., :3].copy()
    if human:
        plt.pause(0.001)
    else:
        plt.close(fig)
    return frame


def close_window() -> None:
    fig = _window.pop("fig", None)
    if fig is not None:
        import matplotlib.pyplot as plt

        plt.close(fig)
