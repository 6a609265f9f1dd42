"""The virtual test rig: preload, excitation, noise, determinism, files."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mount_env.errors import ConfigError
from mount_env.model import static_stiffness, transfer_A
from mount_env.params import ActuatorParams, MountParams, NonlinearParams
from mount_env.records import read_record
from mount_env.rig import RigSettings, run_rig, save_rig_record, sidecar_path

RATE = 10_000.0
DURATION = 1.0
PRELOAD = 800.0


_cache: dict = {}


def rig(mount, actuator, excitation="idle", snr_db=40.0, seed=0, duration=DURATION, rate=RATE):
    """Run (once per settings) and return the rig record."""
    key = (mount, excitation, snr_db, seed, duration, rate)
    if key not in _cache:
        s = RigSettings(excitation=excitation, duration=duration, rate=rate, snr_db=snr_db, seed=seed)
        _cache[key] = run_rig(s, mount, actuator)
    return _cache[key]


def _sine_fit(t, y, f):
    """Least-squares fit y ~ a sin + b cos + c at frequency f; (amplitude, offset, residual rms)."""
    M = np.column_stack([np.sin(2 * np.pi * f * t), np.cos(2 * np.pi * f * t), np.ones_like(t)])
    coef, *_ = np.linalg.lstsq(M, y, rcond=None)
    resid = y - M @ coef
    return math.hypot(coef[0], coef[1]), coef[2], float(np.sqrt(np.mean(resid**2)))


def _rms(y):
    y = np.asarray(y, dtype=float)
    return float(np.sqrt(np.mean((y - y.mean()) ** 2)))


# --------------------------------------------------------------------------- idle


def test_idle_preload_and_static_deflection(mount, actuator):
    c = rig(mount, actuator).columns
    assert abs(c["F_T"].mean() - PRELOAD) < 0.5
    x_static = PRELOAD / static_stiffness(mount)
    assert 5e-3 < x_static < 1e-2  # about 7.7 mm (sanity of the nominal mount)
    assert c["x"].mean() == pytest.approx(x_static, rel=0.01)


def test_idle_x_is_a_25_hz_sine_of_0_1_mm(mount, actuator):
    c = rig(mount, actuator).columns
    amp, offset, resid = _sine_fit(c["t"], c["x"], 25.0)
    assert amp == pytest.approx(1e-4, rel=0.01)
    assert offset == pytest.approx(PRELOAD / static_stiffness(mount), rel=0.01)
    assert resid < 0.03 * amp  # nothing but the sine and 40 dB of noise
    # a fit at the wrong frequency explains almost nothing
    assert _sine_fit(c["t"], c["x"], 30.0)[0] < 0.05 * amp


def test_idle_transmitted_force_amplitude_matches_A_of_25_hz(mount, actuator):
    rec = rig(mount, actuator, snr_db=math.inf)
    expected = abs(transfer_A(mount, 25.0)) * 1e-4
    amp_traj, off_traj, resid_traj = _sine_fit(rec.columns["t"], rec.trajectory.F_T, 25.0)
    assert amp_traj == pytest.approx(expected, rel=0.005)
    assert resid_traj < 0.005 * amp_traj  # steady state: the preroll removed the transient
    amp_col, off_col, _ = _sine_fit(rec.columns["t"], rec.columns["F_T"], 25.0)
    assert amp_col == pytest.approx(expected, rel=0.005)
    assert off_col == pytest.approx(PRELOAD, abs=0.05)
    # and it is not simply the static stiffness times the amplitude
    assert abs(expected - static_stiffness(mount) * 1e-4) > 0.02 * expected


# --------------------------------------------------------------------------- broadband


@pytest.mark.parametrize("excitation", ["chirp", "multisine"])
def test_broadband_rms_and_band(mount, actuator, excitation):
    c = rig(mount, actuator, excitation=excitation).columns
    x = c["x"] - c["x"].mean()
    assert _rms(x) == pytest.approx(1e-4, rel=0.03)
    power = np.abs(np.fft.rfft(x)) ** 2
    f = np.fft.rfftfreq(x.size, 1.0 / RATE)
    in_band = (f >= 5.0) & (f <= 200.0)
    assert power[in_band].sum() >= 0.95 * power.sum()
    # broadband: no single line carries most of the power (unlike the idle sine)
    assert power.max() < 0.2 * power.sum()


# --------------------------------------------------------------------------- noise


@pytest.mark.parametrize("snr_db", [40.0, 20.0])
@pytest.mark.parametrize("excitation", ["idle", "multisine"])
def test_measured_snr_matches_request(mount, actuator, excitation, snr_db):
    rec = rig(mount, actuator, excitation=excitation, snr_db=snr_db)
    c, traj = rec.columns, rec.trajectory
    x_static = PRELOAD / static_stiffness(mount)
    noise_x = c["x"] - x_static - traj.x
    noise_F = c["F_T"] - PRELOAD - traj.F_T
    for signal, noise in ((traj.x, noise_x), (traj.F_T, noise_F)):
        measured = 20 * math.log10(_rms(signal) / float(np.sqrt(np.mean(noise**2))))
        assert measured == pytest.approx(snr_db, abs=0.5)
        assert abs(noise.mean()) < 5 * noise.std() / math.sqrt(noise.size)  # zero mean
    rr = rec.truth["record"]
    assert rr["snr_db"] == snr_db
    assert rr["noise_sigma_x"] == pytest.approx(noise_x.std(), rel=0.05)
    assert rr["noise_sigma_F_T"] == pytest.approx(noise_F.std(), rel=0.05)


def test_infinite_snr_gives_no_noise(mount, actuator):
    rec = rig(mount, actuator, snr_db=math.inf)
    c, traj = rec.columns, rec.trajectory
    x_static = PRELOAD / static_stiffness(mount)
    np.testing.assert_array_equal(c["x"], x_static + traj.x)
    np.testing.assert_array_equal(c["F_T"], PRELOAD + traj.F_T)
    assert rec.truth["record"]["noise_sigma_x"] == 0.0
    assert rec.truth["record"]["noise_sigma_F_T"] == 0.0


# --------------------------------------------------------------------------- determinism


def test_same_seed_same_record_different_seed_different_noise(mount, actuator):
    s = RigSettings(excitation="multisine", duration=0.3, rate=RATE, snr_db=30.0, seed=7)
    a = run_rig(s, mount, actuator)
    b = run_rig(s, mount, actuator)
    assert list(a.columns) == list(b.columns)
    for k in a.columns:
        np.testing.assert_array_equal(a.columns[k], b.columns[k], err_msg=k)
    c = run_rig(RigSettings(excitation="multisine", duration=0.3, rate=RATE, snr_db=30.0, seed=8), mount, actuator)
    for k in ("x", "F_T"):
        diff = c.columns[k] - a.columns[k]
        assert np.count_nonzero(diff) > 0.99 * diff.size, k
    for k in ("t", "p_a", "u", "x_1", "x_2"):  # noise-free truth does not depend on the seed
        np.testing.assert_array_equal(c.columns[k], a.columns[k], err_msg=k)
    np.testing.assert_array_equal(c.trajectory.F_T, a.trajectory.F_T)


# --------------------------------------------------------------------------- columns


@pytest.mark.parametrize("excitation", ["idle", "chirp", "multisine"])
def test_columns_time_axis_and_valve_at_rest(mount, actuator, excitation):
    rec = rig(mount, actuator, excitation=excitation)
    c = rec.columns
    assert list(c) == ["t", "x", "F_T", "p_a", "u", "x_1", "x_2"]
    n = int(round(DURATION * RATE))
    assert all(v.shape == (n,) for v in c.values())
    assert c["t"][0] == 0.0
    np.testing.assert_allclose(c["t"], np.arange(n) / RATE, rtol=0, atol=1e-12)
    np.testing.assert_allclose(np.diff(c["t"]), 1.0 / RATE, rtol=1e-9)
    assert np.all(c["p_a"] == actuator.p_atm)
    assert np.all(c["u"] == 0.0)
    np.testing.assert_array_equal(c["x_1"], rec.trajectory.x_1)
    np.testing.assert_array_equal(c["x_2"], rec.trajectory.x_2)
    assert np.ptp(c["x_1"]) > 0 and np.ptp(c["x_2"]) > 0


def test_chirp_starts_at_rest(mount, actuator):
    traj = rig(mount, actuator, excitation="chirp").trajectory
    assert traj.x[0] == 0.0 and np.all(traj.z[0] == 0.0)


# --------------------------------------------------------------------------- files


def test_save_rig_record_writes_csv_and_truth_sidecar(tmp_path, actuator):
    mount = MountParams.from_yaml("nominal").replace(k_p=25_000.0, c_2=0.4)
    nonlinear = NonlinearParams.from_yaml("true")
    s = RigSettings(excitation="idle", duration=0.2, rate=RATE, snr_db=40.0, seed=3)
    rec = run_rig(s, mount, actuator, nonlinear)
    out = tmp_path / "rec.csv"
    side = save_rig_record(rec, out)
    assert side == tmp_path / "rec.truth.yaml" == sidecar_path(out)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["rec.csv", "rec.truth.yaml"]
    assert MountParams.from_yaml(side) == mount
    assert ActuatorParams.from_yaml(side) == actuator
    assert NonlinearParams.from_yaml(side) == nonlinear
    loaded = read_record(out)
    assert list(loaded.columns) == list(rec.columns)
    for k, v in rec.columns.items():
        np.testing.assert_allclose(loaded[k], v, rtol=1e-11, atol=1e-300, err_msg=k)
    assert loaded.rate == pytest.approx(RATE, rel=1e-9)


# --------------------------------------------------------------------------- settings


@pytest.mark.parametrize(
    "kwargs, fragment",
    [
        ({"excitation": "sine"}, "'sine'"),
        ({"excitation": "Idle"}, "'Idle'"),
        ({"duration": 0.0}, "duration"),
        ({"duration": -1.0}, "duration"),
        ({"duration": math.nan}, "duration"),
        ({"duration": math.inf}, "duration"),
        ({"rate": 0.0}, "rate"),
        ({"rate": -10.0}, "rate"),
        ({"snr_db": math.nan}, "snr_db"),
        ({"snr_db": -math.inf}, "snr_db"),
        ({"preload": -1.0}, "preload"),
        ({"preroll": math.nan}, "preroll"),
        ({"seed": -1}, "seed"),
        ({"seed": 0.5}, "seed"),
        ({"duration": 1e-5, "rate": 1e4}, "samples"),
    ],
)
def test_rig_settings_reject_bad_values(kwargs, fragment):
    with pytest.raises(ConfigError) as info:
        RigSettings(**kwargs)
    assert fragment in str(info.value)


def test_rig_settings_defaults_are_valid():
    s = RigSettings()
    assert s.excitation == "multisine" and s.preload == 800.0
    RigSettings(snr_db=math.inf)
    RigSettings(snr_db=-10.0)


def test_no_record_is_left_without_its_truth_sidecar(tmp_path, monkeypatch):
    import mount_env.rig as rig_module

    rec = run_rig(RigSettings(excitation="idle", duration=0.05), MountParams.from_yaml("nominal"),
                  ActuatorParams.from_yaml("pneumatic"))

    def fail(*args, **kwargs):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(rig_module, "write_yaml_atomic", fail)
    with pytest.raises(OSError):
        save_rig_record(rec, tmp_path / "rec.csv")
    assert list(tmp_path.iterdir()) == []
