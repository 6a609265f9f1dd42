"""Scoring signals (docs/control.md): dB reductions and engine-order amplitudes."""

from __future__ import annotations

import numpy as np

__all__ = ["order_amplitude", "rms_db", "order_db"]


def order_amplitude(F: np.ndarray, phase: np.ndarray, order: int = 1, n_orders: int = 4) -> complex:
    """Complex amplitude ``a + j b`` of the ``order``-th harmonic of ``phase`` in ``F``.

    ``phase`` is the 2nd-order engine phase [rad] at each sample, so ``order=1`` is the 2nd
    engine order and ``order=2`` the 4th. ``F`` is fitted by least squares with
    ``c + sum_k a_k sin(k phase) + b_k cos(k phase)``, ``k = 1..n_orders`` jointly, over the
    whole cycles of ``phase`` (samples after the last completed cycle are left out), so the
    harmonics do not leak into each other.
    """
    if not (isinstance(order, (int, np.integer)) and 1 <= order <= n_orders):
        raise ValueError(f"order: got {order!r}, expected a whole number from 1 to {n_orders}")
    F = np.asarray(F, dtype=float)
    ph = np.asarray(phase, dtype=float)
    cycles = np.floor((ph - ph[0]) / (2 * np.pi))
    keep = cycles < cycles[-1] if cycles[-1] >= 1 else np.ones_like(ph, dtype=bool)
    cols = [np.ones(int(keep.sum()))]
    for k in range(1, n_orders + 1):
        cols += [np.sin(k * ph[keep]), np.cos(k * ph[keep])]
    coef, *_ = np.linalg.lstsq(np.column_stack(cols), F[keep], rcond=None)
    return complex(coef[2 * order - 1], coef[2 * order])


def rms_db(F_passive: np.ndarray, F_controlled: np.ndarray) -> float:
    """``20 log10(rms(F_passive) / rms(F_controlled))``, each with its mean removed."""
    p = np.asarray(F_passive) - np.mean(F_passive)
    c = np.asarray(F_controlled) - np.mean(F_controlled)
    return float(20.0 * np.log10(np.sqrt(np.mean(p**2)) / np.sqrt(np.mean(c**2))))


def order_db(F_passive: np.ndarray, phase_passive: np.ndarray, F_controlled: np.ndarray,
             phase_controlled: np.ndarray, order: int = 1) -> float:
    """Reduction of one engine order's amplitude in dB (positive: less vibration)."""
    a_p = abs(order_amplitude(F_passive, phase_passive, order))
    a_c = abs(order_amplitude(F_controlled, phase_controlled, order))
    return float(20.0 * np.log10(a_p / max(a_c, 1e-300)))
