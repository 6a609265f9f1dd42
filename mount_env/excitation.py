"""Excitation signals: the engine displacement ``x(t)`` a rig or an engine imposes.

Each function maps a time array [s] to a displacement [m] about the static equilibrium.

=============  ===============================================================================
name           signal
=============  ===============================================================================
``idle``       the paper's idle record: 25 Hz sine (2nd order of a 4-cylinder at 750 rpm),
               0.1 mm amplitude
``chirp``      logarithmic sweep 5 -> 200 Hz, raised-cosine fade in/out, scaled to 0.1 mm RMS
``multisine``  every whole hertz from 5 to 200 Hz, equal amplitudes, Schroeder phases (low
               crest factor), periodic with 1 s period, scaled to 0.1 mm RMS
=============  ===============================================================================
"""

from __future__ import annotations

import numpy as np

from .errors import ConfigError

__all__ = ["RIG_EXCITATIONS", "idle", "chirp", "multisine", "rig_excitation"]

RIG_EXCITATIONS = ("idle", "chirp", "multisine")


def idle(t: np.ndarray, f: float = 25.0, amplitude: float = 1e-4) -> np.ndarray:
    """Sine of frequency ``f`` [Hz] and ``amplitude`` [m]; periodic, defined for all ``t``."""
    return amplitude * np.sin(2 * np.pi * f * np.asarray(t, dtype=float))


def chirp(
    t: np.ndarray,
    duration: float,
    f0: float = 5.0,
    f1: float = 200.0,
    rms: float = 1e-4,
    fade: float = 0.05,
) -> np.ndarray:
    """Logarithmic sweep ``f0 -> f1`` [Hz] over ``[0, duration]`` s, zero outside.

    The first and last ``fade`` fraction of the sweep are faded in and out (raised cosine)
    so that it starts and ends at rest. Scaled so that its RMS over ``[0, duration]`` is
    ``rms`` [m] (evaluated on a fine grid, independent of how ``t`` samples it).
    """

    def raw(tt: np.ndarray) -> np.ndarray:
        tt = np.asarray(tt, dtype=float)
        inside = (tt >= 0) & (tt <= duration)
        tau = np.clip(tt / duration, 0.0, 1.0)
        k = np.log(f1 / f0)
        phase = 2 * np.pi * f0 * duration / k * (np.exp(k * tau) - 1.0)
        w = np.ones_like(tau)
        if fade > 0:
            w = np.where(tau < fade, 0.5 - 0.5 * np.cos(np.pi * tau / fade), w)
            w = np.where(tau > 1 - fade, 0.5 - 0.5 * np.cos(np.pi * (1 - tau) / fade), w)
        return np.where(inside, w * np.sin(phase), 0.0)

    fine = np.linspace(0.0, duration, max(200_001, int(duration * f1 * 200)))
    scale = rms / np.sqrt(np.mean(raw(fine) ** 2))
    return scale * raw(t)


def multisine(
    t: np.ndarray, f0: float = 5.0, f1: float = 200.0, rms: float = 1e-4, df: float = 1.0
) -> np.ndarray:
    """Sum of equal sines at every multiple of ``df`` [Hz] in ``[f0, f1]``, RMS ``rms`` [m].

    Schroeder phases ``phi_k = -pi k (k - 1) / K`` keep the crest factor low. The signal is
    periodic with period ``1/df``; its RMS over whole periods is exactly ``rms``.
    """
    freqs = np.arange(np.ceil(f0 / df), np.floor(f1 / df) + 1) * df
    K = freqs.size
    k = np.arange(1, K + 1)
    phases = -np.pi * k * (k - 1) / K
    amp = rms * np.sqrt(2.0 / K)  # each sine carries rms^2/K of the power
    t = np.asarray(t, dtype=float)
    out = np.zeros_like(t)
    for f, ph in zip(freqs, phases, strict=True):
        out += np.sin(2 * np.pi * f * t + ph)
    return amp * out


def rig_excitation(name: str, t: np.ndarray, duration: float) -> np.ndarray:
    """The rig excitation ``name`` (one of :data:`RIG_EXCITATIONS`) at times ``t``.

    Periodic signals (idle, multisine) are defined for ``t < 0`` too, so a simulation can
    start before the record and reach steady state; the chirp is zero before it starts.
    """
    if name == "idle":
        return idle(t)
    if name == "chirp":
        return chirp(t, duration)
    if name == "multisine":
        return multisine(t)
    raise ConfigError(
        f"excitation: got {name!r}, expected one of: {', '.join(RIG_EXCITATIONS)}"
    )
