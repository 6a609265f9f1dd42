"""Engine scenarios: the engine-side displacement ``x(t)`` an environment imposes on the mount.

The dominant engine vibration of an inline-4, 4-stroke engine is its
second order, ``f2 = rpm / 30`` Hz (two firings per crank revolution; 750 rpm -> 25 Hz). A
scenario is a YAML file under ``configs/scenarios/`` (selected by name or by path) holding one
:class:`ScenarioParams`; :func:`realise` turns it into one episode's signals, drawing every
random quantity from the generator it is given.

================  ================================================================================
name              scenario
================  ================================================================================
``idle``          750 rpm, 2nd order 0.1 mm, 4th order at 20 % of it, +/- 15 rpm slow drift
``idle-random``   as idle, base speed drawn uniformly in [600, 900] rpm at each episode
``idle-load``     idle, and an accessory load (air conditioning) engages at a random time: the
                  engine orders rise by half within 0.1 s, the speed dips by 40 rpm and recovers
``runup``         slow in-gear run-up inside the idle band: 600 -> 1500 rpm (20 -> 50 Hz) in 3 s
``road``          idle engine plus chassis (road) input: 0.5 mm RMS band-limited below 15 Hz
``runup-full``    600 -> 6000 rpm (20 -> 200 Hz) in 1 s: the actuator's out-of-band limit, not in
                  :data:`DEFAULT_SUITE`
================  ================================================================================

Each scenario also says how an episode of it is scored (``score``: ``rms`` of the dynamic
transmitted force, or ``orders``: the RMS of its 2nd and 4th engine orders followed in short
windows, ``agents.signals.score_db``) and over which window (``score_from`` to ``duration``).
The environments' episodes last ``duration``.

The signal model, for an episode of base speed ``r0`` (``rpm``, or drawn in
``[rpm_min, rpm_max]``)::

    rpm(t)   = r0 + (rpm_end - rpm) * clip(t / duration, 0, 1)
                  + drift_rpm * sin(2 pi t / drift_period + psi)
                  - load_dip_rpm * h((t - t_L) / load_dip_time)        [rpm]
    f2(t)    = rpm(t) / 30                                   [Hz]
    phase(t) = phi0 + 2 pi * integral_0^t f2 dt              [rad]  (exact, closed form)
    g(t)     = 1 + load_gain * s((t - t_L) / load_rise)
    x(t)     = A2 g(t) [sin(phase) + order4_ratio sin(2 phase + order4_phase)] + road(t)

with ``A2 = order2_amplitude`` and ``phi0``, ``psi`` uniform in ``[0, 2 pi)`` per episode.
The accessory load engages at ``t_L``, drawn uniformly in ``[load_time_min, load_time_max]``
per episode (only when the scenario has a load event: ``load_gain > 0`` or
``load_dip_rpm > 0``). Its amplitude step is the smooth step ``s(u) = 3 u^2 - 2 u^3`` on
``[0, 1]`` (0 before, 1 after): the engine orders rise by ``load_gain`` within ``load_rise``.
Its speed dip is ``h(u) = u exp(1 - u)`` for ``u >= 0`` (0 before): the speed falls by
``load_dip_rpm`` at ``load_dip_time`` after engaging, as an idle-speed controller catches the
new torque, and recovers (9 % of the dip left at 5 ``load_dip_time``, 3 % at 6); its integral
``a e (1 - (1 + u) exp(-u))`` keeps the phase exact.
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
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar, NamedTuple

import numpy as np
from numba import njit, prange

from .errors import ConfigError
from .params import _param, _Params, resolve_config, shipped_configs
from .validation import choice, number, spec_field

__all__ = [
    "ScenarioParams",
    "EngineRealisation",
    "load_scenario",
    "scenario_names",
    "realise",
    "realise_into",
    "draw",
    "EngineDraw",
    "RPM_PER_HZ",
    "DEFAULT_SUITE",
    "SCORES",
]

#: The benchmark's default scenarios: the ones in which a pneumatic mount can act (the idle
#: band, 20-50 Hz). ``runup-full`` (20 -> 200 Hz) is shipped but left out: above 50 Hz the
#: valve has no authority (docs/control.md, "Where a pneumatic mount has authority").
DEFAULT_SUITE = ("idle", "idle-random", "idle-load", "runup", "road")

#: The score metrics a scenario may name (``agents.signals.score_db``).
SCORES = ("rms", "orders")

#: Engine speed [rpm] per hertz of the 2nd order (inline-4, 4-stroke): ``f2 = rpm / 30``.
RPM_PER_HZ = 30.0

_TWO_PI = 2.0 * math.pi


@dataclass(frozen=True)
class ScenarioParams(_Params):
    """One engine scenario; see the module docstring for the signal model.

    Engine speeds are in rpm; everything else is SI. Cross-checks:
    ``rpm_min <= rpm <= rpm_max``; a run-up (``rpm_end != rpm``) starts from a fixed speed
    (``rpm_min == rpm == rpm_max``); the drift never takes the speed to zero or below;
    with road input, ``road_cutoff >= 1 / duration``; some excitation (``order2_amplitude`` or
    ``road_rms`` above 0).
    """

    kind: ClassVar[str] = "scenarios"

    duration: float = _param("s", "episode length (at most an hour)", check="duration")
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
    score: str = spec_field(
        choice(
            "how an episode is scored: 'rms' the dynamic transmitted force's RMS, 'orders' the RMS of its "
            "2nd and 4th engine orders followed in short windows (agents.signals.score_db)",
            SCORES,
        )
    )
    score_from: float = _param(
        "s", "start of the scored window, which ends at duration (before it controllers converge)",
        check="nonnegative",
    )
    load_gain: float = _param(
        "1", "relative rise of the engine-order amplitude when the accessory load engages (0: no load event)",
        check="nonnegative", default=0.0,
    )
    load_rise: float = _param("s", "time the engine-order amplitude takes to rise (smooth step)", default=0.1)
    load_dip_rpm: float = _param(
        "rpm", "depth of the idle-speed dip when the load engages (0: none)", check="nonnegative", default=0.0
    )
    load_dip_time: float = _param(
        "s", "time from engaging to the deepest point of the speed dip (9 % of it left at 5 times that)",
        default=0.1,
    )
    load_time_min: float = _param(
        "s", "earliest time the load engages (drawn uniformly per episode)", check="nonnegative", default=0.0
    )
    load_time_max: float = _param("s", "latest time the load engages", check="nonnegative", default=0.0)

    @property
    def random_rpm(self) -> bool:
        """True when the base speed is drawn per episode."""
        return self.rpm_min < self.rpm_max

    @property
    def load_event(self) -> bool:
        """True when an accessory load engages during the episode."""
        return self.load_gain > 0.0 or self.load_dip_rpm > 0.0

    @property
    def runup(self) -> bool:
        """True when the base speed sweeps from ``rpm`` to ``rpm_end`` over the episode."""
        return self.rpm_end != self.rpm

    @property
    def lowest_rpm(self) -> float:
        """A lower bound of the engine speed over any episode [rpm]: the lowest base speed, less
        the drift and the load dip (what the cycle action type sizes a step's buffers by)."""
        return min(self.rpm_min, self.rpm_end) - self.drift_rpm - self.load_dip_rpm

    @property
    def highest_rpm(self) -> float:
        """An upper bound of the engine speed over any episode [rpm]: the highest base speed
        (or a run-up's end) plus the drift."""
        return max(self.rpm, self.rpm_max, self.rpm_end) + self.drift_rpm

    def at_fixed_rpm(self, rpm: float) -> ScenarioParams:
        """This scenario at the constant speed ``rpm``: no drift, no run-up, no road input, no load event."""
        return self.replace(rpm=rpm, rpm_min=rpm, rpm_max=rpm, rpm_end=rpm, drift_rpm=0.0, road_rms=0.0,
                            load_gain=0.0, load_dip_rpm=0.0)

    def _check_consistency(self, source: str) -> None:
        def fail(key: str, expected: str) -> None:
            raise ConfigError(
                f"{source}: key {key!r}: got {getattr(self, key)!r}, expected {expected}"
            )

        if self.order2_amplitude == 0.0 and self.road_rms == 0.0:
            fail("order2_amplitude", "more than 0 (m), or road_rms more than 0: a scenario without excitation "
                 "transmits no force to score")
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
        if not self.drift_rpm + self.load_dip_rpm < lowest:
            fail("load_dip_rpm", f"less than {lowest - self.drift_rpm!r} (the lowest base speed less the drift), "
                 f"so rpm stays > 0 (rpm)")
        if not self.score_from < self.duration:
            fail("score_from", f"less than duration = {self.duration!r}, so the scored window is not empty (s)")
        if self.load_time_min > self.load_time_max:
            fail("load_time_min", f"at most load_time_max = {self.load_time_max!r} (s)")
        if self.load_event and not self.load_time_max < self.duration:
            fail("load_time_max", f"less than duration = {self.duration!r}, so the load engages in the episode (s)")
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
        t_load: the time the accessory load engages [s] (drawn per episode); ``inf`` without a load event.
    """

    t: np.ndarray
    x: np.ndarray
    phase: np.ndarray
    f2: np.ndarray
    rpm: float
    road: np.ndarray
    t_load: float = math.inf


class EngineDraw(NamedTuple):
    """An episode's random quantities of a scenario (:func:`draw`): the 2nd order's start
    phase ``phi0`` and the drift's ``psi`` [rad], the base speed ``rpm`` [rpm], the load's
    time ``t_load`` [s] (``inf`` without a load event), the road's complex coefficients
    ``road`` (K,) (none without road input)."""

    phi0: float
    psi: float
    rpm: float
    t_load: float
    road: np.ndarray


class _Law(NamedTuple):
    """A scenario's numbers as the compiled realisation (:func:`_engine_rows`) reads them:
    each product of constants as NumPy's in-place arithmetic formed it (so the same bits)."""

    K: float  # 2 pi / 30: rad/s of the 2nd order per rpm
    drift: bool
    drift_rpm: float
    w: float  # the drift's angular frequency [rad/s]
    c_drift: float  # K drift_rpm / w
    run_k: float  # rpm_end - rpm (0: no run-up)
    D: float  # duration [s]
    dip: bool
    dip_e: float  # load_dip_rpm e
    inv_a: float  # 1 / load_dip_time
    c_dip: float  # K load_dip_rpm load_dip_time e
    gain: bool
    load_gain: float
    load_rise: float
    ratio4: float
    phase4: float
    amp: float

    @classmethod
    def of(cls, p: ScenarioParams) -> _Law:
        K = _TWO_PI / RPM_PER_HZ
        drift, dip = p.drift_rpm > 0.0, p.load_event and p.load_dip_rpm > 0.0
        # (the terms of a part the scenario has not are not formed: a drift_period of inf, say,
        # is fine without drift)
        w = _TWO_PI / p.drift_period if drift else 0.0
        a = p.load_dip_time
        return cls(K, drift, p.drift_rpm, w, K * p.drift_rpm / w if drift else 0.0, p.rpm_end - p.rpm, p.duration,
                   dip, p.load_dip_rpm * math.e, 1.0 / a if dip else 0.0,
                   (_TWO_PI / RPM_PER_HZ) * p.load_dip_rpm * a * math.e, p.load_event and p.load_gain > 0.0,
                   p.load_gain, p.load_rise, p.order4_ratio, p.order4_phase, p.order2_amplitude)


def draw(params: ScenarioParams, rng: np.random.Generator) -> EngineDraw:
    """One episode's random quantities of scenario ``params``, from ``rng`` in a fixed order:
    start phase, drift phase, base speed, load time, then road coefficients (each only when
    the scenario has it, so adding a feature leaves the others' draws as they were)."""
    p = params
    phi0, psi = rng.uniform(0.0, _TWO_PI, size=2)
    r0 = float(rng.uniform(p.rpm_min, p.rpm_max)) if p.random_rpm else float(p.rpm)
    t_load = float(rng.uniform(p.load_time_min, p.load_time_max)) if p.load_event else math.inf
    return EngineDraw(float(phi0), float(psi), r0, t_load, _road_coefficients(p, rng))


def realise(params: ScenarioParams, t: np.ndarray, rng: np.random.Generator) -> EngineRealisation:
    """One episode of the scenario ``params`` at times ``t`` ``(T,)`` [s].

    Every random quantity comes from ``rng`` (:func:`draw`), so the same generator state
    gives identical arrays. The engine part does not depend on ``road_rms``: with the same
    seed, setting it to 0 removes exactly ``road`` from ``x``. The signals are
    :func:`realise_into`'s.

    Raises:
        ValueError: ``t`` is not a 1-D array of finite times.
    """
    t = _checked_times(t, "realise")
    d = draw(params, rng)
    x, phase, f2 = (np.empty((1, t.size)) for _ in range(3))
    road = realise_into(params, t, [d], np.zeros(1, dtype=np.int64), x, phase, f2)[0]
    if road is None:
        road = np.zeros_like(t)
    return EngineRealisation(t=t, x=x[0], phase=phase[0], f2=f2[0], rpm=d.rpm, road=road, t_load=d.t_load)


def realise_into(params: ScenarioParams, t: np.ndarray, draws: Sequence[EngineDraw], rows: np.ndarray,
                 x: np.ndarray, phase: np.ndarray, f2: np.ndarray, parallel: bool = False) -> list[np.ndarray]:
    """The signals of episodes ``draws`` of scenario ``params`` at times ``t`` (T,) into rows
    ``rows`` of ``x``, ``phase``, ``f2`` (2-D, T columns; views of a larger array will do),
    compiled (with ``parallel`` and more than one, the episodes on all cores: numba's thread
    pool, which a process that forks later must not have started); a division by zero gives
    inf or nan, as NumPy's did (``error_model="numpy"``); returns each episode's road part (T,),
    None for a scenario without road input.

    The engine part is the signal model's closed forms, sample by sample (on one core,
    measured: 46-77 ns a sample for idle's four sines and cosines, as the shared machine's
    load went; 28 ns for the run-up's two, 63 ns with idle-load's exponential and smooth step,
    on the quicker day), the road part the sum of its cosines by Horner's rule in NumPy, in
    the first harmonic computed once for all the episodes (road's 15: about 24 ns a sample).

    Raises:
        ValueError: ``t`` is not a 1-D array of finite times; ``x``, ``phase`` or ``f2`` is
            no writeable float64 array of ``T`` columns; ``rows`` are not distinct rows of
            them, one per draw; a draw is not one of this scenario (:func:`draw`'s). Nothing
            is written then.
    """
    t = _checked_times(t, "realise_into")
    rows = _checked_rows(rows, len(draws), t.size, x, phase, f2)
    dr = _checked_draws(params, draws)
    engine = _engine_rows_parallel if parallel and rows.size > 1 else _engine_rows_serial
    engine(t, _Law.of(params), dr, rows, x, phase, f2)
    roads: list[np.ndarray | None] = []
    z = _road_phasor(params, t) if any(d.road.size for d in draws) else None  # (once for all episodes)
    for r, d in zip(rows, draws, strict=True):
        road = _road_signal(d.road, z) if d.road.size else None
        if road is not None:
            x[r] += road
        roads.append(road)
    return roads


def _checked_rows(rows: Any, n: int, T: int, *outs: np.ndarray) -> np.ndarray:
    """``rows`` as distinct int64 indices of the rows of ``outs`` (float64, 2-D, ``T``
    columns each), one per draw (``n``): the compiled writer checks no bounds."""
    for name, a in zip(("x", "phase", "f2"), outs, strict=True):
        if not (isinstance(a, np.ndarray) and a.dtype == np.float64 and a.ndim == 2 and a.shape[1] == T):
            got = f"{a.dtype} {a.shape}" if isinstance(a, np.ndarray) else type(a).__name__
            raise ValueError(f"realise_into: argument {name!r}: got {got}, expected a float64 array (rows, {T})")
        if not a.flags.writeable:
            raise ValueError(f"realise_into: argument {name!r} is read-only")
    rows = np.asarray(rows)
    if rows.ndim != 1 or rows.size != n or (rows.size and rows.dtype.kind not in "iu"):
        raise ValueError(f"realise_into: argument 'rows': got {rows.dtype} {rows.shape}, expected {n} integer row "
                         "indices, one per draw")
    rows = rows.astype(np.int64)
    R = min(a.shape[0] for a in outs)
    if rows.size and (rows.min() < 0 or rows.max() >= R or np.unique(rows).size != rows.size):
        raise ValueError(f"realise_into: argument 'rows': expected distinct rows in [0, {R}), got {rows.tolist()}")
    return rows


def _checked_draws(p: ScenarioParams, draws: Sequence[EngineDraw]) -> np.ndarray:
    """The draws' numbers (n, 4: phi0, psi, rpm, t_load), each draw checked to be one of
    scenario ``p`` (:func:`draw`'s: finite phases and speed, a road of its coefficients)."""
    K = _road_count(p)
    for k, d in enumerate(draws):
        if not isinstance(d, EngineDraw):
            raise ValueError(f"realise_into: draw {k}: got {type(d).__name__}, expected an EngineDraw (scenarios.draw)")
        nums = (d.phi0, d.psi, d.rpm, d.t_load)
        if not all(isinstance(v, (float, int)) and not isinstance(v, bool) for v in nums) or not all(
                math.isfinite(v) for v in nums[:3]) or math.isnan(d.t_load):
            raise ValueError(f"realise_into: draw {k}: got {nums!r}, expected finite phases and speed, a load time")
        if not (isinstance(d.road, np.ndarray) and d.road.dtype == complex and d.road.shape == (K,)):
            got = f"{d.road.dtype} {d.road.shape}" if isinstance(d.road, np.ndarray) else type(d.road).__name__
            raise ValueError(f"realise_into: draw {k}: its road: got {got}, expected the scenario's {K} complex "
                             "coefficients")
    return np.array([[d.phi0, d.psi, d.rpm, d.t_load] for d in draws], dtype=float).reshape(-1, 4)


def _checked_times(t: np.ndarray, who: str) -> np.ndarray:
    t = np.asarray(t, dtype=float)
    if t.ndim != 1:
        raise ValueError(f"{who}: t must be 1-D (T,), got shape {t.shape}")
    if not np.all(np.isfinite(t)):
        raise ValueError(f"{who}: t must hold finite times")
    return t


@njit(cache=True, inline="always", error_model="numpy")
def _engine_row(t, law, dr, q, r, x, phase, f2):
    """Row ``r`` of ``x``, ``phase``, ``f2``: the engine part of the episode with the draws
    ``dr[q]`` (phi0, psi, rpm, t_load), the signal model's formulas in the order of
    operations of NumPy's in-place arithmetic on whole arrays, which this replaced (the
    same bits; NumPy's sines are the C library's, as the compiled code's are, on x86-64)."""
    D = law.D
    phi0, psi, r0, t_load = dr[q, 0], dr[q, 1], dr[q, 2], dr[q, 3]
    k_r0 = law.K * r0
    c_psi = law.c_drift * math.cos(psi)
    for s in range(t.shape[0]):
        ts = t[s]
        rpm = r0
        ph = ts * k_r0
        ph += phi0
        if law.drift:  # drift_rpm sin(w t + psi); its integral (drift_rpm / w) (cos psi - cos(w t + psi))
            arg = ts * law.w
            arg += psi
            rpm += math.sin(arg) * law.drift_rpm
            ph -= math.cos(arg) * law.c_drift
            ph += c_psi
        if law.run_k != 0.0:  # integral_0^t clip(s / D, 0, 1) ds: t^2 / (2 D) inside, D / 2 + (t - D) after
            tc = min(max(ts, 0.0), D)
            rpm += (law.run_k / D) * tc
            tc2 = tc * tc
            tc2 *= 1.0 / (2.0 * D)
            tc2 += max(ts - D, 0.0)
            tc2 *= law.K * law.run_k
            ph += tc2
        if law.dip:  # the load's dip u e^(1 - u), u = (t - t_load) / a, and its integral off the phase
            u = max(ts - t_load, 0.0)
            u *= law.inv_a
            e = math.exp(-u)
            rpm -= law.dip_e * u * e
            v = u + 1.0
            v *= e
            v = 1.0 - v
            v *= law.c_dip
            ph -= v
        xs = math.sin(ph)
        if law.ratio4 > 0.0:
            h4 = ph * 2.0
            h4 += law.phase4
            xs += math.sin(h4) * law.ratio4
        xs *= law.amp
        if law.gain:  # 1 + load_gain s(u), u = (t - t_load) / load_rise on [0, 1]
            g = min(max((ts - t_load) / law.load_rise, 0.0), 1.0)
            xs *= 1.0 + law.load_gain * (g * g * (3.0 - 2.0 * g))
        x[r, s] = xs
        phase[r, s] = ph
        f2[r, s] = rpm * (1.0 / RPM_PER_HZ)


@njit(cache=True, error_model="numpy")
def _engine_rows_serial(t, law, dr, rows, x, phase, f2):
    for q in range(rows.shape[0]):
        _engine_row(t, law, dr, q, rows[q], x, phase, f2)


@njit(cache=True, parallel=True, error_model="numpy")
def _engine_rows_parallel(t, law, dr, rows, x, phase, f2):
    """:func:`_engine_rows_serial` with the episodes on all cores."""
    for q in prange(rows.shape[0]):
        _engine_row(t, law, dr, q, rows[q], x, phase, f2)


def _road_count(p: ScenarioParams) -> int:
    """How many road coefficients an episode of ``p`` has: ``floor(road_cutoff duration)``
    harmonics (the cutoff's own included despite rounding), none when ``road_rms`` is 0."""
    return math.floor(p.road_cutoff * p.duration * (1.0 + 1e-12)) if p.road_rms != 0.0 else 0


def _road_coefficients(p: ScenarioParams, rng: np.random.Generator) -> np.ndarray:
    """The road input's complex coefficients ``C_k`` (K,) (none when ``road_rms`` is 0):
    complex standard normal, scaled so that ``sum |C_k|^2 / 2 = road_rms^2``."""
    K = _road_count(p)
    if K == 0:
        return np.zeros(0, dtype=complex)
    c = rng.standard_normal(K) + 1j * rng.standard_normal(K)
    c *= p.road_rms / math.sqrt(0.5 * float(np.sum(np.abs(c) ** 2)))
    return c


def _road_phasor(p: ScenarioParams, t: np.ndarray) -> np.ndarray:
    """``z = exp(i 2 pi t / duration)`` (T,): the road part's first harmonic, the variable of
    :func:`_road_signal`'s polynomial (the same for every episode of a scenario)."""
    return np.exp((1j * _TWO_PI / p.duration) * t)


def _road_signal(c: np.ndarray, z: np.ndarray) -> np.ndarray:
    """Road displacement ``(T,)`` [m]: periodic band-limited white noise of RMS ``road_rms``,
    ``Re sum_k C_k exp(i 2 pi k t / duration)``, ``k = 1 .. floor(road_cutoff duration)``
    (coefficients ``c``, :func:`_road_coefficients`, at least one), evaluated by Horner's
    rule in ``z`` (:func:`_road_phasor`)."""
    acc = np.full(z.shape, c[-1], dtype=complex)
    for ck in c[-2::-1]:
        acc *= z
        acc += ck
    acc *= z
    return acc.real.copy()
