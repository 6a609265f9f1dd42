"""Frequency-response estimates from a record: the H1 estimator and its coherence.

For a record with input ``x`` (engine displacement [m]) and output ``y`` (transmitted force
[N]) the H1 estimate of the frequency response is::

    H1(f) = S_xy(f) / S_xx(f)          [N/m]

with the cross- and auto-spectral densities averaged over Welch segments (Hann window, 50 %
overlap, the record's mean removed). H1 is unbiased by noise on ``y``; noise on ``x`` biases
it low by ``S_xx,signal / (S_xx,signal + S_xx,noise)``. The (magnitude-squared) coherence::

    gamma^2(f) = |S_xy|^2 / (S_xx S_yy)        in [0, 1]

says where the record can tell ``H``: near 1 where ``x`` carries power and ``y`` follows it
linearly, near 0 where there is only noise. With few segments the coherence estimate is
biased towards 1 (one segment gives exactly 1 everywhere), which is why the default segment
length keeps at least :data:`MIN_SEGMENTS` segments (see :func:`default_nperseg`).

:func:`h1_coherent` returns only the bins where the record can tell the response: coherence
above a threshold (0.9) and the input excited there (see its docstring).
"""

from __future__ import annotations

import numpy as np
from scipy import signal

__all__ = [
    "MIN_SEGMENTS",
    "COHERENCE_THRESHOLD",
    "default_nperseg",
    "INPUT_DYNAMIC_RANGE_DB",
    "h1_estimate",
    "h1_coherent",
]

#: Fewest Welch segments the default segment length allows (when the record has them).
MIN_SEGMENTS = 8
#: Default coherence above which an H1 bin is taken as telling the frequency response.
COHERENCE_THRESHOLD = 0.9
#: Default: bins whose input power is this far below the strongest bin count as not excited.
INPUT_DYNAMIC_RANGE_DB = 30.0
_TARGET_RESOLUTION = 1.0  # Hz
_COARSEST_PREFERRED = 2.0  # Hz
_MIN_NPERSEG = 64  # samples


def _segments(n: int, nperseg: int) -> int:
    """Number of Welch segments of ``nperseg`` samples, 50 % overlap, in ``n`` samples."""
    step = nperseg - nperseg // 2
    return 0 if nperseg > n else (n - nperseg) // step + 1


def default_nperseg(n: int, fs: float) -> int:
    """Default Welch segment length [samples] for ``n`` samples at ``fs`` [Hz].

    The rule, in order:

    1. a frequency resolution of 1 Hz (``nperseg = fs``) when that leaves at least
       :data:`MIN_SEGMENTS` segments (records of 4.5 s and longer);
    2. otherwise the finest resolution between 1 and 2 Hz that leaves that many segments
       (records of 2.25 to 4.5 s);
    3. a shorter record keeps :data:`MIN_SEGMENTS` segments and gets a coarser resolution
       (``fs / nperseg``; a 1 s record: 4.5 Hz), because a coherence estimated from fewer
       averages is biased towards 1 and would pass noise-only bins as "coherent";
    4. never fewer than 64 samples, and never more than the record.
    """
    if n < 1:
        raise ValueError(f"n: expected a positive number of samples, got {n}")
    if not (np.isfinite(fs) and fs > 0):
        raise ValueError(f"fs: expected a positive finite sample rate [Hz], got {fs!r}")
    fine = max(1, int(round(fs / _TARGET_RESOLUTION)))
    coarse = max(1, int(round(fs / _COARSEST_PREFERRED)))
    if _segments(n, fine) >= MIN_SEGMENTS:
        return min(fine, n)
    # Longest segment that still leaves MIN_SEGMENTS segments: n >= nperseg (K + 1) / 2.
    longest = int(2 * n // (MIN_SEGMENTS + 1))
    while longest > 1 and _segments(n, longest) < MIN_SEGMENTS:
        longest -= 1
    nperseg = max(min(fine, longest), 1)
    if nperseg >= coarse:  # rule 2
        return nperseg
    return int(min(n, max(nperseg, _MIN_NPERSEG)))  # rules 3 and 4


def _spectra(x, y, fs, nperseg):
    """Welch ``f, S_xx, S_yy, S_xy`` (Hann, 50 % overlap, the record's mean removed)."""
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    if x.ndim != 1 or y.shape != x.shape:
        raise ValueError(f"x, y: expected two 1-D arrays of one length, got {x.shape} and {y.shape}")
    if x.size < 2:
        raise ValueError(f"x, y: expected at least 2 samples, got {x.size}")
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(y))):
        raise ValueError("x, y: contain non-finite values")
    fs = float(fs)
    if nperseg is None:
        nperseg = default_nperseg(x.size, fs)
    nperseg = int(nperseg)
    if not (1 < nperseg <= x.size):
        raise ValueError(f"nperseg: expected 2 ... {x.size} (the record length), got {nperseg}")
    # The record's mean is removed once; segments are not detrended: removing each segment's
    # mean puts a DC main lobe (bins 0 and 1) into every segment, which passes as coherent.
    x = x - x.mean()
    y = y - y.mean()
    kw = dict(fs=fs, window="hann", nperseg=nperseg, noverlap=nperseg // 2, detrend=False)
    f, S_xx = signal.welch(x, **kw)
    _, S_yy = signal.welch(y, **kw)
    _, S_xy = signal.csd(x, y, **kw)  # conj(X) Y: the H1 numerator
    return f, S_xx, S_yy, S_xy


def _band_mask(f: np.ndarray, band) -> np.ndarray:
    if band is None:
        return np.ones(f.size, dtype=bool)
    fmin, fmax = (float(v) for v in band)
    if not fmin <= fmax:
        raise ValueError(f"band: expected (fmin, fmax) with fmin <= fmax, got {band!r}")
    return (f >= fmin) & (f <= fmax)


def _h1_and_coherence(S_xx, S_yy, S_xy):
    tiny = np.finfo(float).tiny
    ok = S_xx > tiny
    H = np.full(S_xy.shape, np.nan + 0j)
    H[ok] = S_xy[ok] / S_xx[ok]
    denom = S_xx * S_yy
    coh = np.zeros(S_xx.shape)
    pos = denom > tiny
    coh[pos] = np.abs(S_xy[pos]) ** 2 / denom[pos]
    return H, np.clip(coh, 0.0, 1.0)


def h1_estimate(
    x: np.ndarray,
    y: np.ndarray,
    fs: float,
    nperseg: int | None = None,
    band: tuple[float, float] | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """H1 frequency-response estimate ``S_xy / S_xx`` of ``y`` over ``x``, with coherence.

    Arguments:
        x: (T,) input, e.g. engine displacement [m]. Its mean is removed (a preload's static
            deflection does not matter).
        y: (T,) output, e.g. transmitted force [N], sampled with ``x``; its mean is removed.
        fs: sample rate [Hz].
        nperseg: Welch segment length [samples]; default :func:`default_nperseg`.
            Hann window, 50 % overlap.
        band: ``(fmin, fmax)`` [Hz]: return only the bins with ``fmin <= f <= fmax``.

    Returns:
        ``(f, H, coherence)``: frequencies [Hz] (n,), the complex H1 estimate (n,) in units of
        ``y`` per unit of ``x`` (N/m for m and N), and the magnitude-squared coherence (n,)
        in [0, 1]. Bins where ``x`` has no power give ``H = nan`` and coherence 0.
    """
    f, S_xx, S_yy, S_xy = _spectra(x, y, fs, nperseg)
    H, coh = _h1_and_coherence(S_xx, S_yy, S_xy)
    keep = _band_mask(f, band)
    return f[keep], H[keep], coh[keep]


def h1_coherent(
    x: np.ndarray,
    y: np.ndarray,
    fs: float,
    threshold: float = COHERENCE_THRESHOLD,
    dynamic_range_db: float = INPUT_DYNAMIC_RANGE_DB,
    nperseg: int | None = None,
    band: tuple[float, float] | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The bins of :func:`h1_estimate` where the record can tell the frequency response.

    A bin is kept when

    - its coherence exceeds ``threshold``, and
    - the input ``x`` is excited there: its auto-spectrum is within ``dynamic_range_db`` of
      its largest bin. This drops the bins next to a strong line (an idle record's 25 Hz):
      the window's leakage (Hann side lobes: -31 dB and falling) gives them a coherence
      near 1 too, but they carry the line's response at the wrong frequency.

    Arguments as :func:`h1_estimate`; the DC bin (f = 0) is never kept. Returns
    ``(f, H, coherence)`` of the kept bins (possibly empty).
    """
    f, S_xx, S_yy, S_xy = _spectra(x, y, fs, nperseg)
    H, coh = _h1_and_coherence(S_xx, S_yy, S_xy)
    peak = float(S_xx.max())
    excited = (S_xx >= peak * 10.0 ** (-float(dynamic_range_db) / 10.0)) & (peak > 0)
    keep = _band_mask(f, band) & (f > 0) & excited & (coh > threshold) & np.isfinite(H)
    return f[keep], H[keep], coh[keep]
