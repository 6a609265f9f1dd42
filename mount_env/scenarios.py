"""Engine scenarios: the engine-side displacement ``x(t)`` an environment imposes on the mount.

The dominant engine vibration of an inline-4, 4-stroke engine is its
second order, ``f2 = rpm / 30`` Hz (two firings per crank revolution; 750 rpm -> 25 Hz). A
scenario is a YAML file under ``configs/scenarios/`` (selected by name or by path) holding one
:class:`ScenarioParams`; :func:`realise` turns it into one episode's signals, drawing every
random quantity from the generator it is given.

===============  =================================================================================
name             scenario
===============  =================================================================================
``idle``         750 rpm, 2nd order 0.1 mm, 4th order at 20 % of it, +/- 15 rpm slow drift
``idle-random``  as idle, base speed drawn uniformly in [600, 900] rpm at each episode
``runup``        base speed 600 -> 6000 rpm linearly over the episode (2nd order 20 -> 200 Hz)
``road``         idle engine plus chassis (road) input: 0.5 mm RMS band-limited below 25 Hz
===============  =================================================================================

The signal model, for an episode of base speed ``r0`` (``rpm``, or drawn in
``[rpm_min, rpm_max]``)::

    rpm(t)   = r0 + (rpm_end - rpm) * clip(t / duration, 0, 1)
                  + drift_rpm * sin(2 pi t / drift_period + psi)     [rpm]
    f2(t)    = rpm(t) / 30                                   [Hz]
    phase(t) = phi0 + 2 pi * integral_0^t f2 dt              [rad]  (exact, closed form)
    x(t)     = A2 sin(phase) + A2 order4_ratio sin(2 phase + order4_phase) + road(t)

with ``A2 = order2_amplitude`` and ``phi0``, ``psi`` uniform in ``[0, 2 pi)`` per episode.
``phase`` is the phase of the 2nd order, i.e. twice the crank angle: the crank (engine phase)
signal a controller may know. ``road(t)`` is white noise through an ideal zero-phase low-pass
at ``road_cutoff``, in its periodic form (period ``duration``): a sum of cosines at every
multiple of ``1 / duration`` up to ``road_cutoff`` with complex Gaussian coefficients, scaled
so that its RMS over the episode is exactly ``road_rms``. Every signal is defined for all
``t`` (before 0 and after ``duration`` the rpm law holds its end values), so a simulation may
start early to reach steady state.

Units are SI except engine speeds, which are in rpm (rev/min), the engine's own unit.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar

import numpy as np

from .errors import ConfigError
from .params import _param, _Params, resolve_config, shipped_configs
from .validation import number, spec_field

__all__ = [
    "ScenarioParams",
    "EngineRealisation",
    "load_scenario",
    "scenario_names",
    "realise",
    "RPM_PER_HZ",
]

#: Engine speed [rpm] per hertz of the 2nd order (inline-4, 4-stroke): ``f2 = rpm / 30``.
RPM_PER_HZ = 30.0

_TWO_PI = 2.0 * math.pi


@dataclass(frozen=True)
class ScenarioParams(_Params):
    """One engine scenario; see the module docstring for the signal model.

    Engine speeds are in rpm; everything else is SI. Cross-checks:
    ``rpm_min <= rpm <= rpm_max``; a run-up (``rpm_end != rpm``) starts from a fixed speed
    (``rpm_min == rpm == rpm_max``); the drift never takes the speed to zero or below;
    with road input, ``road_cutoff >= 1 / duration``.
    """

    kind: ClassVar[str] = "scenarios"

    duration: float = _param("s", "episode length")
    rpm: float = _param(
        "rpm", "nominal base engine speed; the start speed of a run-up (2nd order f2 = rpm/30 Hz)"
    )
    rpm_min: float = _param(
        "rpm",
        "lowest base speed drawn per episode (uniform in [rpm_min, rpm_max]); "
        "equal to rpm for a fixed speed",
    )
    rpm_max: float = _param(
        "rpm", "highest base speed drawn per episode; equal to rpm for a fixed speed"
    )
    rpm_end: float = _param(
        "rpm",
        "base speed at t = duration, reached linearly from rpm (run-up); equal to rpm for none",
    )
    drift_rpm: float = _param(
        "rpm", "amplitude of the slow sinusoidal speed drift (random phase per episode)",
        check="nonnegative",
    )
    drift_period: float = _param("s", "period of the speed drift")
    order2_amplitude: float = _param(
        "m", "amplitude of the 2nd engine order displacement", check="nonnegative"
    )
    order4_ratio: float = _param(
        "1", "4th-order amplitude as a fraction of the 2nd-order amplitude", check="nonnegative"
    )
    order4_phase: float = spec_field(
        number(
            "rad", "phase of the 4th order relative to twice the 2nd-order phase, in [0, 2 pi)",
            low=0.0, high=_TWO_PI, high_open=True, expected="a phase in [0, 2 pi)",
        )
    )
    road_rms: float = _param(
        "m", "RMS over the episode of the road (chassis) displacement; 0 for none",
        check="nonnegative",
    )
    road_cutoff: float = _param("Hz", "band limit of the road displacement (ideal low-pass)")

    @property
    def random_rpm(self) -> bool:
        """True when the base speed is drawn per episode."""
        return self.rpm_min < self.rpm_max

    @property
    def runup(self) -> bool:
        """True when the base speed sweeps from ``rpm`` to ``rpm_end`` over the episode."""
        return self.rpm_end != self.rpm

    def at_fixed_rpm(self, rpm: float) -> ScenarioParams:
        """This scenario at the constant speed ``rpm``: no drift, no run-up, no road input."""
        return self.replace(rpm=rpm, rpm_min=rpm, rpm_max=rpm, rpm_end=rpm, drift_rpm=0.0, road_rms=0.0)

    def _check_consistency(self, source: str) -> None:
        def fail(key: str, expected: str) -> None:
            raise ConfigError(
                f"{source}: key {key!r}: got {getattr(self, key)!r}, expected {expected}"
            )

        if self.rpm_min > self.rpm_max:
            fail("rpm_min", f"at most rpm_max = {self.rpm_max!r} (rpm)")
        if not self.rpm_min <= self.rpm <= self.rpm_max:
            fail("rpm", f"a speed in [rpm_min, rpm_max] = [{self.rpm_min!r}, {self.rpm_max!r}]")
        if self.runup and self.random_rpm:
            fail(
                "rpm_end",
                f"equal to rpm = {self.rpm!r} when the speed is drawn per episode "
                f"(rpm_min < rpm_max); a run-up starts from a fixed speed (rpm)",
            )
        lowest = min(self.rpm_min, self.rpm_end)
        if not self.drift_rpm < lowest:
            fail("drift_rpm", f"less than the lowest base speed {lowest!r}, so rpm stays > 0 (rpm)")
        if self.road_rms > 0 and self.road_cutoff * self.duration < 1.0:
            fail(
                "road_cutoff",
                f"at least 1 / duration = {1.0 / self.duration!r} when road_rms > 0, so the "
                f"road input has a frequency component (Hz)",
            )


def scenario_names() -> list[str]:
    """Names of the shipped scenarios (``configs/scenarios/*.yaml``), sorted."""
    return shipped_configs(ScenarioParams.kind)


def load_scenario(scenario: str | os.PathLike | ScenarioParams) -> tuple[str, ScenarioParams]:
    """A scenario by shipped name (``idle``), by file path, or as it is (a :class:`ScenarioParams`).

    Returns:
        ``(name, params)``; ``name`` is the file's stem (``idle``, ``my-scenario``), or
        ``"custom"`` for an object.

    Raises:
        ConfigError: no such file or shipped name; a missing, unknown or bad key (the
            message names the file, the key and the value).
    """
    if isinstance(scenario, ScenarioParams):
        return "custom", scenario
    path = resolve_config(scenario, ScenarioParams.kind)
    return Path(path).stem, ScenarioParams.from_yaml(path)


@dataclass
class EngineRealisation:
    """One episode of a scenario, sampled at times ``t``.

    Attributes:
        t: ``(T,)`` sample times [s].
        x: ``(T,)`` engine-side displacement about the static equilibrium [m]: engine orders
            plus road input.
        phase: ``(T,)`` phase of the 2nd engine order [rad], unwrapped; twice the crank angle
            (the crank signal).
        f2: ``(T,)`` instantaneous 2nd-order frequency [Hz], ``d phase/dt / (2 pi)``.
        rpm: the episode's base speed [rpm] (drawn for a random-speed scenario).
        road: ``(T,)`` the road (chassis) part of ``x`` [m]; zeros without road input.
    """

    t: np.ndarray
    x: np.ndarray
    phase: np.ndarray
    f2: np.ndarray
    rpm: float
    road: np.ndarray


def realise(params: ScenarioParams, t: np.ndarray, rng: np.random.Generator) -> EngineRealisation:
    """One episode of the scenario ``params`` at times ``t`` ``(T,)`` [s].

    Every random quantity (base speed, 2nd-order start phase, drift phase, road input) comes
    from ``rng``, drawn in a fixed order, so the same generator state gives identical arrays.
    The engine part does not depend on ``road_rms``: with the same seed, setting it to 0
    removes exactly ``road`` from ``x``. Vectorised: for 10 000 samples about 0.8 ms
    (idle: four sines per sample), 0.45 ms (run-up, no drift) and 1.7 ms (road, whose 25
    components add about 1 ms).

    Raises:
        ValueError: ``t`` is not a 1-D array of finite times.
    """
    p = params
    t = np.asarray(t, dtype=float)
    if t.ndim != 1:
        raise ValueError(f"realise: t must be 1-D (T,), got shape {t.shape}")
    if not np.all(np.isfinite(t)):
        raise ValueError("realise: t must hold finite times")

    # Fixed draw order: start phase, drift phase, base speed, then road coefficients.
    phi0, psi = rng.uniform(0.0, _TWO_PI, size=2)
    r0 = float(rng.uniform(p.rpm_min, p.rpm_max)) if p.random_rpm else float(p.rpm)

    # Speed law rpm(t) [rpm] and phase = phi0 + (2 pi / 30) integral_0^t rpm dt, exact.
    # In-place arithmetic: fewer temporaries, about 25 % faster.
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
    f2 = rpm_t
    f2 *= 1.0 / RPM_PER_HZ

    # x = A2 sin(phase) + A2 order4_ratio sin(2 phase + order4_phase)
    x = np.sin(phase)
    if p.order4_ratio > 0.0:
        h4 = phase * 2.0
        h4 += p.order4_phase
        np.sin(h4, out=h4)
        h4 *= p.order4_ratio
        x += h4
    x *= p.order2_amplitude

    road = _road(p, t, rng)
    x += road
    return EngineRealisation(t=t, x=x, phase=phase, f2=f2, rpm=r0, road=road)


def _road(p: ScenarioParams, t: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """Road displacement ``(T,)`` [m]: periodic band-limited white noise of RMS ``road_rms``.

    ``Re sum_k C_k exp(i 2 pi k t / duration)``, ``k = 1 .. floor(road_cutoff duration)``,
    ``C_k`` complex standard normal, scaled so that ``sum |C_k|^2 / 2 = road_rms^2``
    (the mean square over one period). Evaluated by Horner's rule in ``z = exp(i 2 pi t / D)``.
    """
    if p.road_rms == 0.0:
        return np.zeros_like(t)
    K = math.floor(p.road_cutoff * p.duration * (1.0 + 1e-12))
    c = rng.standard_normal(K) + 1j * rng.standard_normal(K)
    c *= p.road_rms / math.sqrt(0.5 * float(np.sum(np.abs(c) ** 2)))
    z = np.exp((1j * _TWO_PI / p.duration) * t)
    acc = np.full(t.shape, c[-1], dtype=complex)
    for ck in c[-2::-1]:
        acc *= z
        acc += ck
    acc *= z
    return acc.real.copy()
