"""Scoring signals (docs/control.md): dB reductions and engine-order amplitudes.

Two ways to read the engine orders of a transmitted force ``F`` from the 2nd-order engine
phase ``phase`` (the crank signal) at each sample:

- :func:`order_amplitude`: one least-squares Fourier fit over all the whole cycles given, for
  a steady speed (the amplitude of one order over a window);
- :func:`order_rms`: an order tracker by Fourier fits over whole cycles in short, overlapping,
  Hann-tapered windows, for a changing speed or amplitude (run-up, load step): each window
  follows the orders' own phase, so the orders stay apart however the speed moves, and the
  taper keeps a broadband input (road) out of them.

:func:`score_db` applies a scenario's metric (``score``: ``rms`` or ``orders``) over its
window (``score_from`` to the end).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from mount_env.scenarios import ScenarioParams, load_scenario

__all__ = ["order_amplitude", "order_fit", "order_rms", "order_track", "order_windows", "rms_db", "order_db",
           "score_db", "SCORE_FLOOR", "score_window", "CYCLES_PER_WINDOW"]

#: Whole 2nd-order cycles per window of the order tracker: 8 cycles are 0.32 s at 25 Hz and
#: 0.16 s at 50 Hz, short against a run-up or a load step, long enough that the Hann taper
#: separates the orders (4 cycles apart in frequency resolution) from a road input below 15 Hz.
CYCLES_PER_WINDOW = 8


def order_fit(F: np.ndarray, phase: np.ndarray, weights: np.ndarray | None = None, n_orders: int = 4) -> np.ndarray:
    """Complex amplitudes ``a_k + j b_k``, ``k = 1..n_orders`` (n_orders,), of the (weighted)
    least-squares fit ``F ~ c + sum_k a_k sin(k phase) + b_k cos(k phase)`` over the samples given.

    ``weights`` (same shape, >= 0) weigh each sample's residual (a taper); None: all equal.
    """
    F = np.asarray(F, dtype=float)
    ph = np.asarray(phase, dtype=float)
    cols = [np.ones(ph.size)]
    for k in range(1, n_orders + 1):
        cols += [np.sin(k * ph), np.cos(k * ph)]
    M = np.column_stack(cols)
    if weights is not None:
        s = np.sqrt(np.asarray(weights, dtype=float))
        M, F = M * s[:, None], F * s
    coef, *_ = np.linalg.lstsq(M, F, rcond=None)
    return coef[1::2] + 1j * coef[2::2]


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
    return complex(order_fit(F[keep], ph[keep], n_orders=n_orders)[order - 1])


def order_windows(phase: np.ndarray, cycles_per_window: int = CYCLES_PER_WINDOW,
                  anchor: int = 0) -> list[tuple[int, int, np.ndarray]]:
    """The order tracker's windows over ``phase`` (the 2nd-order phase at each sample).

    A window is ``cycles_per_window`` whole cycles (fewer if the samples from ``anchor`` on
    hold fewer: then one window over those there are), starting a whole number of half windows
    (``hop``) of cycles from the phase of sample ``anchor``: after it up to the last sample,
    and before it down to the first (so with ``anchor = 0`` only after). It covers the samples
    whose phase lies in ``[phi_w, phi_w + 2 pi span)``, weighted by the Hann taper
    ``sin^2(pi (phase - phi_w) / (2 pi span))``.

    Returns:
        ``[(lo, hi, w), ...]`` in time order: the window's samples ``lo:hi`` and their weights.
    """
    if isinstance(cycles_per_window, bool) or not isinstance(cycles_per_window, (int, np.integer)) \
            or cycles_per_window < 1:
        raise ValueError(f"cycles_per_window: got {cycles_per_window!r}, expected a whole number >= 1")
    ph = np.asarray(phase, dtype=float)
    rel = (ph - ph[anchor]) / (2 * np.pi)  # cycles since the anchor sample
    n_whole = int(np.floor(rel[-1]))
    span = min(int(cycles_per_window), max(n_whole, 1))
    hop = max(span // 2, 1)
    first = -hop * int(np.floor(-rel[0] / hop)) if rel[0] < 0 else 0  # earliest start >= the first sample
    out = []
    for start in range(first, max(n_whole - span, 0) + 1, hop):
        lo, hi = (int(i) for i in np.searchsorted(rel, [start, start + span]))
        out.append((lo, hi, np.sin(np.pi * (rel[lo:hi] - start) / span) ** 2))
    return out


def order_track(F: np.ndarray, phase: np.ndarray, cycles_per_window: int = CYCLES_PER_WINDOW,
                n_orders: int = 4, anchor: int = 0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The order tracker: Hann-weighted Fourier fits (:func:`order_fit`) over windows of
    ``cycles_per_window`` whole cycles of ``phase``, each starting half a window after the last
    (:func:`order_windows` from sample ``anchor``: the first by default).

    Returns:
        ``(centre, A, weight)``: each window's middle sample index (n_w,), its complex order
        amplitudes ``(n_w, n_orders)`` and its sum of weights (n_w,), proportional to its
        length in samples.
    """
    F = np.asarray(F, dtype=float)
    ph = np.asarray(phase, dtype=float)
    centres, amps, weights = [], [], []
    for lo, hi, w in order_windows(ph, cycles_per_window, anchor):
        if hi - lo < 2 * n_orders + 2:
            continue
        centres.append((lo + hi) // 2)
        amps.append(order_fit(F[lo:hi], ph[lo:hi], w, n_orders))
        weights.append(float(w.sum()))
    if not amps:
        raise ValueError("order_track: too few samples for one window")
    return np.array(centres), np.array(amps), np.array(weights)


def order_rms(F: np.ndarray, phase: np.ndarray, orders: tuple[int, ...] = (1, 2),
              cycles_per_window: int = CYCLES_PER_WINDOW, n_orders: int = 4) -> float:
    """RMS force [N] of the engine ``orders`` of ``F``, followed along a changing speed.

    ``orders`` count harmonics of the 2nd-order phase (1: the 2nd engine order, 2: the 4th).
    Order tracker of :func:`order_track` (Hann-weighted Fourier fits over whole cycles in short
    windows); the mean square ``sum_k |A_k|^2 / 2`` of each window is averaged with the
    window's length as its weight, so the result is the RMS over time of the orders' force.
    """
    bad = [k for k in orders if not (isinstance(k, (int, np.integer)) and 1 <= k <= n_orders)]
    if bad or not orders:
        raise ValueError(f"orders: got {orders!r}, expected whole numbers from 1 to {n_orders}")
    _, A, w = order_track(F, phase, cycles_per_window, n_orders)
    idx = np.asarray(orders) - 1
    ms = 0.5 * np.sum(np.abs(A[:, idx]) ** 2, axis=1)
    return float(np.sqrt(np.sum(w * ms) / np.sum(w)))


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


def _scenario(scenario: Any) -> ScenarioParams:
    return load_scenario(scenario)[1]


def score_window(scenario: Any, t: np.ndarray) -> np.ndarray:
    """Boolean mask of the samples at times ``t`` [s] inside ``scenario``'s scored window
    (``score_from <= t <= duration``). ``scenario``: a name, a path or a ``ScenarioParams``."""
    p = _scenario(scenario)
    t = np.asarray(t, dtype=float)
    return (t >= p.score_from) & (t <= p.duration + 1e-12)


#: The force a reduction is counted down to [N RMS]: the env's force sensor noise (1-sigma).
#: A rig cannot measure a residual below it, and without it the oracle, which cancels the
#: engine orders of a linear model to rounding (100 dB and more), would set the scale that
#: every controller's share of it is read on.
SCORE_FLOOR = 0.1


def score_db(scenario: Any, F_passive: np.ndarray, phase_passive: np.ndarray, F_ctrl: np.ndarray,
             phase_ctrl: np.ndarray, t: np.ndarray, floor: float = SCORE_FLOOR) -> float:
    """The scenario's score of a controlled episode against the passive one, in dB (positive:
    less vibration), over the scenario's window.

    Arguments are whole episodes at the simulation samples, times ``t`` [s] (both episodes are
    sampled at the same times). ``score: rms``: the RMS of the dynamic force; ``score:
    orders``: :func:`order_rms` of the 2nd and 4th engine orders; either with the measurement
    floor ``floor`` [N] added in quadrature, ``20 log10(sqrt(a_p^2 + floor^2) / sqrt(a_c^2 +
    floor^2))`` (``floor=0``: the plain ratio, which :func:`rms_db` gives too).
    """
    p = _scenario(scenario)
    keep = score_window(p, t)
    Fp, Pp = np.asarray(F_passive)[keep], np.asarray(phase_passive)[keep]
    Fc, Pc = np.asarray(F_ctrl)[keep], np.asarray(phase_ctrl)[keep]
    if p.score == "rms":
        a_p, a_c = float(np.std(Fp)), float(np.std(Fc))
    else:
        a_p, a_c = order_rms(Fp, Pp), order_rms(Fc, Pc)
    return float(10.0 * np.log10((a_p**2 + floor**2) / max(a_c**2 + floor**2, 1e-300)))
