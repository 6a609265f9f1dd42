"""Engine scenarios: shipped files, validation, and the realised signals (docs/environments.md)."""

from __future__ import annotations

import math
import re
import shutil
from pathlib import Path

import numpy as np
import pytest
import yaml

from mount_env.errors import ConfigError
from mount_env.scenarios import (
    DEFAULT_SUITE,
    EngineRealisation,
    ScenarioParams,
    load_scenario,
    realise,
    scenario_names,
)

ROOT = Path(__file__).resolve().parent.parent
SCENARIO_DIR = ROOT / "configs" / "scenarios"
SHIPPED = ["idle", "idle-load", "idle-random", "road", "runup", "runup-full"]
DURATION = {"idle": 1.0, "idle-load": 2.0, "idle-random": 1.0, "road": 1.0, "runup": 3.0, "runup-full": 1.0}
FS = 10_000.0  # Hz, the env's fastest sampling rate
T1 = np.arange(10_000) / FS  # 1 s at 10 kHz


@pytest.fixture(autouse=True)
def _no_config_dir_override(monkeypatch):
    monkeypatch.delenv("MOUNT_ENV_CONFIG_DIR", raising=False)


def _scenario(name: str) -> ScenarioParams:
    return load_scenario(name)[1]


def _episode(name_or_params, seed: int = 0, t: np.ndarray = T1) -> EngineRealisation:
    p = _scenario(name_or_params) if isinstance(name_or_params, str) else name_or_params
    return realise(p, t, np.random.default_rng(seed))


def _fd_rate_error(r: EngineRealisation) -> float:
    """Largest relative error between the central-difference d phase/dt and 2 pi f2."""
    dphi = (r.phase[2:] - r.phase[:-2]) / (r.t[2:] - r.t[:-2])
    want = 2 * np.pi * r.f2[1:-1]
    return float(np.max(np.abs(dphi - want) / want))


def _order_fit(r: EngineRealisation) -> np.ndarray:
    """Least squares x ~ a sin(phase) + b cos(phase) + c sin(2 phase) + d cos(2 phase)."""
    M = np.column_stack(
        [np.sin(r.phase), np.cos(r.phase), np.sin(2 * r.phase), np.cos(2 * r.phase)]
    )
    return np.linalg.lstsq(M, r.x, rcond=None)[0]


# --------------------------------------------------------------------------- shipped files


def test_scenario_names_lists_the_shipped_ones_and_the_default_suite_leaves_out_runup_full():
    assert scenario_names() == SHIPPED
    assert DEFAULT_SUITE == ("idle", "idle-random", "idle-load", "runup", "road")
    assert set(DEFAULT_SUITE) <= set(SHIPPED) and "runup-full" not in DEFAULT_SUITE


@pytest.mark.parametrize("name", SHIPPED)
def test_every_scenario_names_its_score_and_window(name):
    p = _scenario(name)
    assert p.score in ("rms", "orders")
    assert 0.0 <= p.score_from < p.duration
    # time-varying scenarios (and the road, whose input is not the engine's) score the orders
    if p.runup or p.load_event or p.road_rms > 0:
        assert p.score == "orders", name


@pytest.mark.parametrize("name", SHIPPED)
def test_every_shipped_scenario_loads_by_name_from_any_cwd(name, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    got_name, p = load_scenario(name)
    assert got_name == name
    assert isinstance(p, ScenarioParams)
    assert p.duration == DURATION[name]


@pytest.mark.parametrize("name", SHIPPED)
def test_every_key_has_a_comment_and_the_file_says_rpm_is_not_si(name):
    path = SCENARIO_DIR / f"{name}.yaml"
    text = path.read_text(encoding="utf-8")
    fields = [f[0] for f in ScenarioParams.from_yaml(path).describe()]
    assert set(yaml.safe_load(text)) == set(fields)
    key_lines = [ln for ln in text.splitlines() if re.match(r"^\w[\w-]*:", ln)]
    assert len(key_lines) == len(fields)
    for ln in key_lines:
        m = re.match(r"^(\w+):\s*[^#\s]+\s+#\s*(\S.*)$", ln)
        assert m, f"{path}: key line without a comment: {ln!r}"
    assert re.search(r"^#.*SI.*rpm", text, re.MULTILINE), "header: rpm is the exception to SI"


def test_every_field_documents_unit_and_meaning():
    for key, _value, unit, doc in _scenario("idle").describe():
        assert unit and len(doc) > 10, key


def test_load_by_path_names_the_scenario_by_the_file_stem(tmp_path, monkeypatch):
    dst = tmp_path / "my-idle.yaml"
    shutil.copy(SCENARIO_DIR / "idle.yaml", dst)
    monkeypatch.chdir(tmp_path)
    name, p = load_scenario(dst)
    assert name == "my-idle"
    assert p == _scenario("idle")
    assert load_scenario("my-idle.yaml")[0] == "my-idle"


def test_unknown_scenario_name_lists_the_shipped_ones():
    with pytest.raises(ConfigError, match="idle-random"):
        load_scenario("no-such-scenario")


# --------------------------------------------------------------------------- idle


def test_idle_spectrum_peaks_at_25_hz():
    p = _scenario("idle")
    for seed in range(3):
        r = _episode(p, seed)
        spec = np.abs(np.fft.rfft(r.x * np.hanning(r.x.size)))
        freqs = np.fft.rfftfreq(r.x.size, 1 / FS)
        f_peak = freqs[np.argmax(spec)]
        # the drift moves the line by up to drift_rpm / 30; one bin (1 Hz) of resolution
        assert abs(f_peak - 25.0) <= p.drift_rpm / 30 + 1.0, f_peak


def test_idle_order_amplitudes_from_a_fit_on_the_phase():
    p = _scenario("idle")
    for seed in range(3):
        a, b, c, d = _order_fit(_episode(p, seed))
        a2 = math.hypot(a, b)
        assert a2 == pytest.approx(1.0e-4, rel=0.02)
        assert math.hypot(c, d) / a2 == pytest.approx(p.order4_ratio, rel=0.02)
        assert p.order4_ratio == pytest.approx(0.2)
        # x = A2 sin(phase) + A4 sin(2 phase + order4_phase): a = A2, b = 0, atan2(d, c) = phase4
        assert b == pytest.approx(0.0, abs=1e-7)
        assert math.atan2(d, c) == pytest.approx(p.order4_phase, abs=1e-3)


def test_idle_frequency_stays_within_the_drift_and_does_drift():
    p = _scenario("idle")
    lo, hi = (750 - p.drift_rpm) / 30, (750 + p.drift_rpm) / 30
    for seed in range(5):
        r = _episode(p, seed)
        assert r.rpm == 750.0
        assert np.all((r.f2 >= lo - 1e-12) & (r.f2 <= hi + 1e-12))
        assert _fd_rate_error(r) < 1e-6
    # over one whole drift period the speed covers the full +/- drift_rpm
    t = np.arange(0.0, p.drift_period, 1e-3)
    r = _episode(p, 1, t)
    assert np.ptp(r.f2) == pytest.approx(2 * p.drift_rpm / 30, rel=1e-3)
    assert p.drift_rpm == 15.0


# --------------------------------------------------------------------------- idle-random


def test_idle_random_draws_rpm_uniformly_in_600_900():
    p = _scenario("idle-random")
    rpms = np.array([_episode(p, seed).rpm for seed in range(50)])
    assert np.all((rpms >= 600.0) & (rpms <= 900.0))
    assert rpms.min() < 630.0 and rpms.max() > 870.0
    assert len(set(rpms)) == 50


def test_idle_random_phase_rate_is_2_pi_f2_and_f2_follows_the_drawn_rpm():
    p = _scenario("idle-random")
    for seed in range(5):
        r = _episode(p, seed)
        assert _fd_rate_error(r) < 1e-6
        assert np.all(np.abs(r.f2 * 30 - r.rpm) <= p.drift_rpm + 1e-9)
        assert r.f2[0] * 30 != pytest.approx(750.0, abs=1e-6)  # not the nominal speed


# --------------------------------------------------------------------------- idle-load

T2 = np.arange(20_001) / FS  # the 2 s episode at 10 kHz


def _amplitude(r: EngineRealisation, lo: float, hi: float) -> float:
    """2nd-order displacement amplitude fitted over [lo, hi) s."""
    k = (r.t >= lo) & (r.t < hi)
    sub = EngineRealisation(r.t[k], r.x[k], r.phase[k], r.f2[k], r.rpm, r.road[k])
    a, b, _, _ = _order_fit(sub)
    return math.hypot(a, b)


def test_idle_load_engages_at_a_random_time_in_its_range():
    p = _scenario("idle-load")
    times = np.array([_episode(p, seed, T2).t_load for seed in range(40)])
    assert np.all((times >= p.load_time_min) & (times <= p.load_time_max))
    assert (p.load_time_min, p.load_time_max) == (0.8, 1.2)
    assert len(set(times)) == 40 and np.ptp(times) > 0.3
    assert times.max() < p.duration - 0.5  # the transient and the new level are in every episode
    assert _episode("idle", 0).t_load == math.inf  # no load event, nothing drawn


def test_idle_load_orders_rise_by_half_within_0_1_s():
    p = _scenario("idle-load")
    assert p.load_gain == 0.5 and p.load_rise == 0.1
    for seed in range(3):
        r = _episode(p, seed, T2)
        tl = r.t_load
        assert _amplitude(r, 0.2, tl - 0.01) == pytest.approx(1.0e-4, rel=0.02)
        assert _amplitude(r, tl + p.load_rise, p.duration) == pytest.approx(1.5e-4, rel=0.02)
        # the 4th order rises with it (the engine's whole firing force grows)
        k = r.t > tl + p.load_rise
        sub = EngineRealisation(r.t[k], r.x[k], r.phase[k], r.f2[k], r.rpm, r.road[k])
        _, _, c, d = _order_fit(sub)
        assert math.hypot(c, d) == pytest.approx(1.5e-4 * p.order4_ratio, rel=0.02)
        # halfway through the rise, half the rise (smooth step s(1/2) = 1/2)
        i = int(np.argmin(np.abs(r.t - (tl + 0.5 * p.load_rise))))
        u = (r.t[i] - tl) / p.load_rise
        assert u == pytest.approx(0.5, abs=1e-3)
        quiet = _episode(p.replace(load_gain=0.0), seed, T2)
        assert r.x[i] / quiet.x[i] == pytest.approx(1.0 + p.load_gain * (3 * u**2 - 2 * u**3), rel=1e-9)


def test_idle_load_speed_dips_by_tens_of_rpm_and_recovers_within_0_5_s_with_an_exact_phase():
    p = _scenario("idle-load")
    for seed in range(3):
        r = _episode(p, seed, T2)
        base = _episode(p.replace(load_dip_rpm=0.0), seed, T2)  # same draws, no dip
        dip = (base.f2 - r.f2) * 30.0  # rpm
        tl = r.t_load
        assert np.all(dip[r.t < tl] == 0.0)
        i_deep = int(np.argmax(dip))
        assert dip[i_deep] == pytest.approx(p.load_dip_rpm, rel=1e-6)
        assert r.t[i_deep] - tl == pytest.approx(p.load_dip_time, abs=2e-4)
        assert 20.0 <= p.load_dip_rpm <= 90.0  # "some tens of rpm"
        assert dip[r.t >= tl + 0.5].max() < 0.1 * p.load_dip_rpm  # recovered within about 0.5 s
        # the phase is the integral of the dipping speed (away from t_load, where its slope jumps)
        dphi = (r.phase[2:] - r.phase[:-2]) / (r.t[2:] - r.t[:-2])
        err = np.abs(dphi / (2 * np.pi * r.f2[1:-1]) - 1.0)
        assert err[np.abs(r.t[1:-1] - tl) > 2e-4].max() < 1e-6
        # the phase lags the undisturbed one by the dip's integral, a e (1 - (1 + u) e^-u)
        u = np.maximum(r.t - tl, 0.0) / p.load_dip_time
        lag = 2 * np.pi / 30 * p.load_dip_rpm * p.load_dip_time * np.e * (1 - (1 + u) * np.exp(-u))
        np.testing.assert_allclose(base.phase - r.phase, lag, rtol=0, atol=1e-9)


def test_idle_load_without_its_load_is_the_idle_scenario_bit_for_bit():
    p = _scenario("idle-load").replace(load_gain=0.0, load_dip_rpm=0.0, duration=1.0, score="rms")
    q = _scenario("idle")
    assert p.replace(load_time_min=0.0, load_time_max=0.0) == q
    for seed in range(3):
        a, b = _episode(p, seed), _episode(q, seed)
        np.testing.assert_array_equal(a.x, b.x)
        np.testing.assert_array_equal(a.phase, b.phase)


# --------------------------------------------------------------------------- runup


def test_runup_sweeps_inside_the_band_20_to_40_hz_over_3_s():
    t = np.arange(30_001) / FS  # include t = duration
    r = _episode("runup", 0, t)
    assert _scenario("runup").duration == 3.0
    assert r.f2[0] == pytest.approx(20.0, rel=1e-12)
    assert r.f2[-1] == pytest.approx(40.0, rel=1e-12)
    assert np.all(np.diff(r.f2) > 0)
    assert _fd_rate_error(r) < 1e-6


def test_runup_full_sweeps_20_to_200_hz_monotonically():
    t = np.arange(10_001) / FS  # include t = duration
    r = _episode("runup-full", 0, t)
    assert r.f2[0] == pytest.approx(20.0, rel=1e-12)
    assert r.f2[-1] == pytest.approx(200.0, rel=1e-12)
    assert np.all(np.diff(r.f2) > 0)
    assert r.rpm == 600.0
    assert _fd_rate_error(r) < 1e-6


def test_runup_holds_the_end_speed_after_the_episode_with_a_continuous_phase():
    p = _scenario("runup-full")
    t = np.arange(-1000, 11_001) / FS  # 0.1 s before and after the episode
    r = _episode(p, 0, t)
    assert np.all(r.f2[t <= 0] == pytest.approx(20.0))
    assert np.all(r.f2[t >= 1.0] == pytest.approx(200.0))
    before, inside, after = t < -1e-3, (t > 1e-3) & (t < 1.0 - 1e-3), t > 1.0 + 1e-3
    for mask in (before, inside, after):
        part = (t[mask], r.x[mask], r.phase[mask], r.f2[mask], r.rpm, r.road[mask])
        sub = EngineRealisation(*part)
        assert _fd_rate_error(sub) < 1e-6
    # the closed-form integral has no jump at t = duration: one step adds about 2 pi f2 h
    i = int(np.argmin(np.abs(t - 1.0)))
    step = r.phase[i + 1] - r.phase[i - 1]
    assert step == pytest.approx(2 * np.pi * 200.0 * 2 / FS, rel=1e-3)


def test_runup_amplitude_stays_at_0_1_mm():
    for name in ("runup", "runup-full"):
        a, b, _, _ = _order_fit(_episode(name, 3))
        assert math.hypot(a, b) == pytest.approx(1.0e-4, rel=0.02)
        assert np.max(np.abs(_episode(name, 3).x)) < 3e-4  # under the 0.3 mm engine bound


# --------------------------------------------------------------------------- road


def test_road_component_is_large_and_below_30_hz():
    p = _scenario("road")
    for seed in range(5):
        road = _episode(p, seed).road
        rms = float(np.sqrt(np.mean(road**2)))
        assert rms >= 3.0e-4
        assert rms == pytest.approx(p.road_rms, rel=1e-9)  # exact over the periodic episode
        power = np.abs(np.fft.rfft(road)) ** 2
        freqs = np.fft.rfftfreq(road.size, 1 / FS)
        assert power[freqs < 30.0].sum() / power.sum() > 0.95
        assert power[freqs > p.road_cutoff + 0.5].sum() < 1e-20 * power.sum()  # clear of the 25 Hz order
        assert abs(road.mean()) < 1e-12  # about the equilibrium


def test_road_is_added_to_the_unchanged_idle_engine():
    p = _scenario("road")
    quiet = p.replace(road_rms=0.0)
    r, q = _episode(p, 7), _episode(quiet, 7)
    assert np.array_equal(q.road, np.zeros_like(T1))
    np.testing.assert_allclose(r.x - r.road, q.x, rtol=0, atol=1e-18)
    np.testing.assert_array_equal(r.phase, q.phase)
    # without the road the engine part is the idle scenario itself (scored on its orders)
    idle = _scenario("idle")
    assert quiet.replace(road_cutoff=idle.road_cutoff, score=idle.score) == idle
    # the road input is drawn per episode
    assert not np.allclose(r.road, _episode(p, 8).road)


def test_road_cutoff_is_a_band_limit():
    p = _scenario("road").replace(road_cutoff=10.0)
    power = np.abs(np.fft.rfft(_episode(p, 0).road)) ** 2
    freqs = np.fft.rfftfreq(T1.size, 1 / FS)
    assert power[freqs > 10.5].sum() < 1e-20 * power.sum()


# --------------------------------------------------------------------------- determinism


@pytest.mark.parametrize("name", SHIPPED)
def test_same_seed_identical_different_seed_different(name):
    a, b, c = _episode(name, 42), _episode(name, 42), _episode(name, 43)
    for key in ("x", "phase", "f2", "road"):
        np.testing.assert_array_equal(getattr(a, key), getattr(b, key))
    assert a.rpm == b.rpm
    assert not np.allclose(a.x, c.x)
    assert not np.allclose(a.phase, c.phase)
    assert a.x.shape == a.phase.shape == a.f2.shape == a.road.shape == T1.shape


def test_realise_draws_only_from_the_given_rng():
    p = _scenario("road")
    np.random.seed(0)
    a = _episode(p, 5)
    np.random.seed(1)
    b = _episode(p, 5)
    np.testing.assert_array_equal(a.x, b.x)


def test_realise_rejects_a_2d_time_array():
    with pytest.raises(ValueError, match="1-D"):
        realise(_scenario("idle"), np.zeros((2, 3)), np.random.default_rng(0))


# --------------------------------------------------------------------------- bad files


def _write(tmp_path: Path, base: str, changes: dict, drop: tuple = ()) -> Path:
    data = yaml.safe_load((SCENARIO_DIR / f"{base}.yaml").read_text(encoding="utf-8"))
    data.update(changes)
    for key in drop:
        del data[key]
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    return path


@pytest.mark.parametrize(
    "base, changes, drop, key, value",
    [
        ("idle", {"rpm_typo": 800.0}, (), "rpm_typo", "800.0"),
        ("idle", {}, ("road_cutoff",), "road_cutoff", None),
        ("idle", {"order2_amplitude": -1.0e-4}, (), "order2_amplitude", "-0.0001"),
        ("idle", {"road_rms": -1.0e-4}, (), "road_rms", "-0.0001"),
        ("idle", {"duration": 0.0}, (), "duration", "0.0"),
        ("idle", {"rpm": "fast"}, (), "rpm", "'fast'"),
        ("idle-random", {"rpm_min": 950.0}, (), "rpm_min", "950.0"),
        ("idle-random", {"rpm": 1000.0}, (), "rpm", "1000.0"),
        ("idle-random", {"rpm_end": 6000.0}, (), "rpm_end", "6000.0"),
        ("idle", {"drift_rpm": 800.0}, (), "drift_rpm", "800.0"),
        ("idle", {"order4_phase": 7.0}, (), "order4_phase", "7.0"),
        ("road", {"road_cutoff": 0.5}, (), "road_cutoff", "0.5"),
        ("idle", {"score": "peak"}, (), "score", "'peak'"),
        ("idle", {}, ("score",), "score", None),
        ("idle", {}, ("score_from",), "score_from", None),
        ("idle", {"score_from": 1.0}, (), "score_from", "1.0"),
        ("idle", {"score_from": -0.1}, (), "score_from", "-0.1"),
        ("idle-load", {"load_gain": -0.5}, (), "load_gain", "-0.5"),
        ("idle-load", {"load_rise": 0.0}, (), "load_rise", "0.0"),
        ("idle-load", {"load_dip_time": 0.0}, (), "load_dip_time", "0.0"),
        ("idle-load", {"load_dip_rpm": 740.0}, (), "load_dip_rpm", "740.0"),
        ("idle-load", {"load_time_min": 1.5}, (), "load_time_min", "1.5"),
        ("idle-load", {"load_time_max": 2.0}, (), "load_time_max", "2.0"),
    ],
)
def test_bad_file_raises_config_error_naming_file_key_value(
    tmp_path, base, changes, drop, key, value
):
    path = _write(tmp_path, base, changes, drop)
    with pytest.raises(ConfigError) as err:
        load_scenario(path)
    msg = str(err.value)
    assert str(path) in msg
    assert f"'{key}'" in msg
    if value is not None:
        assert value in msg


def test_a_good_copy_loads(tmp_path):
    # the bad-file test writes files this way; an unchanged copy must load
    assert load_scenario(_write(tmp_path, "runup", {}))[1] == _scenario("runup")
    assert load_scenario(_write(tmp_path, "idle-load", {}))[1] == _scenario("idle-load")


def test_a_scenario_of_a_billion_seconds_is_refused(tmp_path):
    from mount_env.errors import ConfigError
    from mount_env.params import write_yaml_atomic
    from mount_env.scenarios import load_scenario

    data = load_scenario("idle")[1].to_dict()
    path = tmp_path / "long.yaml"
    write_yaml_atomic(path, {**data, "duration": 1e9})
    with pytest.raises(ConfigError, match="'duration'"):
        load_scenario(path)


@pytest.mark.parametrize("key, line, fragment", [
    ("duration", "duration: &d 1.0", "anchors (&d)"),
    ("rpm", "rpm: 7_50", "key 'rpm': got the text '7_50'"),  # YAML 1.1 reads 750
    ("rpm", "rpm: 12:30", "key 'rpm': got the text '12:30'"),  # YAML 1.1 reads 750 (base 60)
    ("score_from", 'score_from: "0.5"', "key 'score_from': got the text '0.5'"),
    ("rpm", "rpm: !!str 750", "key 'rpm': got the text '750'"),
])
def test_yaml_a_scenario_may_not_use_is_refused_naming_file_and_key(tmp_path, capsys, key, line, fragment):
    """Anchors, YAML 1.1 numerals and text for a number: the benchmark refuses the scenario file in one
    line naming it (and the key), exit 2, nothing on stdout, nothing written."""
    from mount_env.cli import main

    shipped = (SCENARIO_DIR / "idle.yaml").read_text(encoding="utf-8")
    path = tmp_path / "s.yaml"
    path.write_text(re.sub(rf"(?m)^{key}:.*$", line, shipped, count=1), encoding="utf-8")
    assert path.read_text() != shipped
    with pytest.raises(ConfigError, match=re.escape(fragment)):
        load_scenario(path)
    code = main(["benchmark", "--scenarios", str(path), "--controllers", "passive", "--seeds", "1", "--workers", "1"])
    out, err = capsys.readouterr()
    assert code == 2 and out == "" and err.count("\n") == 1, err
    assert str(path) in err and fragment in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.yaml"]


def test_a_scenario_whose_orders_the_simulation_cannot_resolve_is_refused():
    """Found by round r7: an idle at 1e9 rpm ran (its 4th order at 6.7e7 Hz against a 5 kHz
    simulation). The env refuses a 4th order at or above half the simulation rate, naming the
    speed it allows."""
    import gymnasium as gym

    import mount_env  # noqa: F401

    fast = load_scenario("idle")[1].replace(rpm=4.0e4, rpm_min=4.0e4, rpm_max=4.0e4, rpm_end=4.0e4)
    with pytest.raises(ConfigError, match=r"4th engine order reaches .* expected below 3.75e\+04 rpm"):
        gym.make("mount_env/HydroMount-v0", scenario=fast)
    ok = fast.replace(rpm=3.0e4, rpm_min=3.0e4, rpm_max=3.0e4, rpm_end=3.0e4, drift_rpm=0.0)
    gym.make("mount_env/HydroMount-v0", scenario=ok).reset(seed=0)
