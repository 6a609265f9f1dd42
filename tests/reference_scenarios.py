"""The engine scenarios' signals in NumPy array arithmetic: the reference the compiled
realisation (:func:`mount_env.scenarios.realise_into`) is checked against, operation for
operation (tests/test_resets.py). It was the package's realisation until the compiled one
replaced it, for speed: a batch's resets spent most of their time here."""

from __future__ import annotations

import math

import numpy as np

from mount_env.scenarios import (
    RPM_PER_HZ,
    EngineRealisation,
    ScenarioParams,
    _road_coefficients,
    _road_phasor,
    _road_signal,
)

_TWO_PI = 2.0 * math.pi


def numpy_realise(params: ScenarioParams, t: np.ndarray, rng: np.random.Generator) -> EngineRealisation:
    """:func:`mount_env.scenarios.realise` as NumPy array arithmetic (the reference)."""
    p = params
    t = np.asarray(t, dtype=float)
    if t.ndim != 1:
        raise ValueError(f"realise: t must be 1-D (T,), got shape {t.shape}")
    if not np.all(np.isfinite(t)):
        raise ValueError("realise: t must hold finite times")

    # Fixed draw order: start phase, drift phase, base speed, load time, then road coefficients
    # (each only when the scenario has it, so adding a feature leaves the others' draws as they were).
    phi0, psi = rng.uniform(0.0, _TWO_PI, size=2)
    r0 = float(rng.uniform(p.rpm_min, p.rpm_max)) if p.random_rpm else float(p.rpm)
    t_load = float(rng.uniform(p.load_time_min, p.load_time_max)) if p.load_event else math.inf

    rpm_t, phase = _speed_and_phase(p, t, r0, phi0, psi)
    if p.load_event and p.load_dip_rpm > 0.0:
        _load_dip(p, t, t_load, rpm_t, phase)
    f2 = rpm_t
    f2 *= 1.0 / RPM_PER_HZ

    # x = A2 g(t) [sin(phase) + order4_ratio sin(2 phase + order4_phase)]
    x = np.sin(phase)
    if p.order4_ratio > 0.0:
        h4 = phase * 2.0
        h4 += p.order4_phase
        np.sin(h4, out=h4)
        h4 *= p.order4_ratio
        x += h4
    x *= p.order2_amplitude
    if p.load_event and p.load_gain > 0.0:
        x *= _load_gain(p, t, t_load)

    road = _road(p, t, rng)
    x += road
    return EngineRealisation(t=t, x=x, phase=phase, f2=f2, rpm=r0, road=road, t_load=t_load)


def _speed_and_phase(p: ScenarioParams, t: np.ndarray, r0: float, phi0: float,
                     psi: float) -> tuple[np.ndarray, np.ndarray]:
    """Speed law ``rpm(t)`` [rpm] (base, run-up, drift) and ``phase = phi0 + (2 pi / 30) integral_0^t rpm``,
    exact. In-place arithmetic: fewer temporaries, about 25 % faster."""
    D = p.duration
    K = _TWO_PI / RPM_PER_HZ
    rpm_t = np.full_like(t, r0)
    phase = t * (K * r0)
    phase += phi0
    if p.drift_rpm > 0.0:
        # drift_rpm sin(w t + psi); its integral is (drift_rpm / w) (cos psi - cos(w t + psi)).
        w = _TWO_PI / p.drift_period
        arg = t * w
        arg += psi
        tmp = np.sin(arg)
        tmp *= p.drift_rpm
        rpm_t += tmp
        np.cos(arg, out=arg)
        arg *= K * p.drift_rpm / w
        phase -= arg
        phase += K * p.drift_rpm / w * math.cos(psi)
    k = p.rpm_end - p.rpm  # zero unless run-up (then the base speed is fixed, r0 = rpm)
    if k != 0.0:
        tc = np.clip(t, 0.0, D)
        rpm_t += (k / D) * tc
        # integral_0^t clip(s/D, 0, 1) ds: 0 for t <= 0, t^2/(2D) inside, D/2 + (t - D) after.
        tc *= tc
        tc *= 1.0 / (2.0 * D)
        tc += np.maximum(t - D, 0.0)
        tc *= K * k
        phase += tc
    return rpm_t, phase


def _load_dip(p: ScenarioParams, t: np.ndarray, t_load: float, rpm_t: np.ndarray, phase: np.ndarray) -> None:
    """Take the load's speed dip off ``rpm_t`` and its exact integral off ``phase``, in place.

    ``dip(t) = load_dip_rpm h(u)``, ``u = (t - t_load) / a``, ``a = load_dip_time``,
    ``h(u) = u exp(1 - u)`` for ``u >= 0`` (0 before), whose integral over time is
    ``a e (1 - (1 + u) exp(-u))``."""
    a = p.load_dip_time
    u = np.maximum(t - t_load, 0.0)
    u *= 1.0 / a
    e = np.exp(-u)
    rpm_t -= (p.load_dip_rpm * math.e) * u * e
    u += 1.0
    u *= e
    np.subtract(1.0, u, out=u)
    u *= (_TWO_PI / RPM_PER_HZ) * p.load_dip_rpm * a * math.e
    phase -= u


def _load_gain(p: ScenarioParams, t: np.ndarray, t_load: float) -> np.ndarray:
    """``g(t) = 1 + load_gain s(u)``, ``u = (t - t_load) / load_rise``, ``s(u) = 3 u^2 - 2 u^3`` on [0, 1]."""
    u = np.clip((t - t_load) / p.load_rise, 0.0, 1.0)
    return 1.0 + p.load_gain * (u * u * (3.0 - 2.0 * u))


def _road(p: ScenarioParams, t: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """Road displacement ``(T,)`` [m]: the package's own road part (NumPy before and since:
    its coefficients drawn, then summed by Horner's rule), zeros without road input."""
    c = _road_coefficients(p, rng)
    return _road_signal(c, _road_phasor(p, t)) if c.size else np.zeros_like(t)
