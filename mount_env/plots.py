"""Figures (PNG). matplotlib is imported here only, with the non-interactive Agg backend."""

from __future__ import annotations

import os
import sys
from collections.abc import Sequence
from typing import Any

import numpy as np

from .files import atomic_path

__all__ = ["plot_stiffness", "save_figure"]


def _pyplot():
    if "matplotlib" not in sys.modules:  # figures are files: a bad MPLBACKEND in the shell must not stop them
        os.environ["MPLBACKEND"] = "Agg"  # (matplotlib validates it on import, before use() could override it)
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    return plt


def save_figure(fig: Any, path: str | os.PathLike) -> None:
    """Save a figure as PNG atomically (never half-written), then close it."""
    try:
        with atomic_path(path) as tmp:
            fig.savefig(tmp, dpi=110, format="png")
    finally:
        _pyplot().close(fig)


def plot_stiffness(
    path: str | os.PathLike,
    f: np.ndarray,
    curves: Sequence[tuple[str, np.ndarray, np.ndarray]],
    title: str = "Dynamic stiffness and loss angle",
) -> None:
    """Paper Fig. 9 form: |A| [N/mm] and loss angle [deg] against frequency [Hz].

    Arguments:
        path: PNG to write.
        f: (n,) frequencies [Hz].
        curves: (label, K [N/m] (n,), loss angle [deg] (n,)) per curve.
    """
    plt = _pyplot()
    fig, (ax_k, ax_l) = plt.subplots(2, 1, sharex=True, figsize=(7, 6))
    for label, K, loss in curves:
        ax_k.plot(f, np.asarray(K) / 1e3, label=label)
        ax_l.plot(f, loss, label=label)
    ax_k.set_ylabel("dynamic stiffness [N/mm]")
    ax_l.set_ylabel("loss angle [deg]")
    ax_l.set_xlabel("frequency [Hz]")
    for ax in (ax_k, ax_l):
        ax.grid(True, alpha=0.3)
    ax_k.legend(loc="best", fontsize=8)
    ax_k.set_title(title)
    fig.tight_layout()
    save_figure(fig, path)
