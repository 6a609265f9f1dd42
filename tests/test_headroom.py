"""The default suite informs: on every scenario the oracle gains at least 10 dB on the
scenario's own metric, on the identified model and on held-out plants (docs/control.md,
"Headroom"); the order tracker that metric uses; the oracle on time-varying scenarios."""

from __future__ import annotations

import math

import numpy as np
import pytest

from agents.oracle import OracleController, knot_weights
from agents.passive import PassiveController
from agents.rollout import run_episode
from agents.signals import SCORE_FLOOR, order_amplitude, order_rms, order_track, rms_db, score_db, score_window
from mount_env.family import family
from mount_env.scenarios import DEFAULT_SUITE, load_scenario

HEADROOM_DB = 10.0
#: Members 3 and 6 of family(8, seed=0): the two with the least valve authority (the largest
#: chamber volume and the highest vacuum pressure), where the headroom is smallest; the note in
#: docs/control.md has all eight (python benchmarks/headroom.py).
WEAK_MEMBERS = (3, 6)
FS = 5000.0


def _plant(which: str | int) -> dict:
    if which == "model":
        return {"plant": "model"}
    m = family(8, seed=0)[which]
    return {"plant": m.mount, "actuator": m.actuator, "nonlinear": m.nonlinear}


@pytest.mark.parametrize("which", ["model", *WEAK_MEMBERS])
@pytest.mark.parametrize("scenario", DEFAULT_SUITE)
def test_oracle_has_10_db_of_headroom_on_every_default_scenario(scenario, which):
    kw = _plant(which)
    p = run_episode(PassiveController(), seed=0, scenario=scenario, **kw)
    o = run_episode(OracleController(), seed=0, scenario=scenario, **kw)
    assert o.steps == round(load_scenario(scenario)[1].duration * 1000)  # the whole scenario was played
    gain = score_db(scenario, p.F_T, p.phase, o.F_T, o.phase, o.t)
    assert gain >= HEADROOM_DB, f"{scenario} on {which}: {gain:.1f} dB"


@pytest.mark.parametrize("scenario", ["idle-load", "runup"])
def test_oracle_stays_above_the_adaptive_controller_on_time_varying_scenarios(scenario):
    """The oracle is the suite's denominator: FxLMS (the best classical row) stays below it by
    at least 1 dB (seed 1, FxLMS adapting on the high-passed error: 22.9 against 34.6 dB on
    idle-load, 20.8 against 22.5 dB on the run-up, where the valve's authority near 40 Hz
    bounds both)."""
    from agents.benchmark import score_episode
    from agents.fxlms import FxLMSController

    oracle = score_episode(OracleController(), 1, scenario, "identified")["score_db"]
    assert oracle > score_episode(FxLMSController(), 1, scenario, "identified")["score_db"] + 1.0


# --------------------------------------------------------------------------- the metric


def _sweep(t: np.ndarray, f0: float, f1: float) -> np.ndarray:
    """Phase of a linear sweep f0 -> f1 over t's span (2nd-order phase), rad."""
    T = t[-1]
    return 2 * np.pi * (f0 * t + 0.5 * (f1 - f0) / T * t**2)


def test_order_rms_of_a_steady_order_is_its_rms():
    t = np.arange(int(FS)) / FS
    ph = 2 * np.pi * 25.0 * t + 0.3
    F = 3.0 * np.sin(ph + 0.4) + 1.0 * np.cos(2 * ph) + 5.0  # 2nd, 4th order and a static load
    assert order_rms(F, ph, orders=(1,)) == pytest.approx(3.0 / math.sqrt(2), rel=1e-9)
    assert order_rms(F, ph) == pytest.approx(math.sqrt((9.0 + 1.0) / 2), rel=1e-9)
    assert abs(order_amplitude(F, ph, 1)) == pytest.approx(3.0, rel=1e-9)  # the old fit agrees


def test_order_rms_follows_a_sweep_and_a_changing_amplitude():
    """A 20 -> 50 Hz sweep whose 2nd-order amplitude rises 1 -> 3 N and whose 4th order (at
    40 -> 100 Hz) is there too: the tracker gives the RMS over time of the amplitude law."""
    t = np.arange(int(3 * FS)) / FS
    ph = _sweep(t, 20.0, 50.0)
    a = 1.0 + 2.0 * t / t[-1]
    F = a * np.sin(ph) + 0.5 * np.sin(2 * ph + 1.0)
    want = math.sqrt(np.mean(a**2) / 2)
    assert order_rms(F, ph, orders=(1,)) == pytest.approx(want, rel=0.01)
    # a single fit over the whole sweep would not do: it sees the mean amplitude
    _, A, _ = order_track(F, ph)
    assert abs(A[0, 0]) < 1.3 and abs(A[-1, 0]) > 2.7  # the windows follow the amplitude
    np.testing.assert_allclose(np.abs(A[:, 1]), 0.5, rtol=1e-3)  # the 4th order stays apart


def test_order_rms_keeps_a_road_input_below_15_hz_out():
    rng = np.random.default_rng(0)
    t = np.arange(int(FS)) / FS
    ph = 2 * np.pi * 25.0 * t
    road = sum(rng.normal() * 3.0 * np.sin(2 * np.pi * f * t + rng.uniform(0, 6.3)) for f in range(1, 16))
    F = np.sin(ph)
    assert np.std(road) > 5 * np.std(F)  # the road dominates the force
    assert order_rms(F + road, ph, orders=(1,)) == pytest.approx(order_rms(F, ph, orders=(1,)), rel=0.05)


def test_score_db_applies_the_scenarios_metric_over_its_window():
    t = np.arange(1, int(FS) + 1) / FS
    ph = 2 * np.pi * 25.0 * t
    Fp = 10.0 * np.sin(ph) + np.where(t < 0.5, 50.0 * np.sin(2 * np.pi * 3.0 * t), 0.0)
    Fc = 0.1 * np.sin(ph) + np.where(t < 0.5, 500.0, 0.0)  # what happens before the window is not scored
    keep = score_window("idle", t)
    assert keep.sum() == np.sum(t >= 0.5) and keep[-1]
    assert score_db("idle", Fp, ph, Fc, ph, t, floor=0.0) == pytest.approx(rms_db(Fp[keep], Fc[keep]))
    assert score_db("idle", Fp, ph, Fc, ph, t, floor=0.0) == pytest.approx(40.0, abs=0.01)
    assert score_db("road", Fp, ph, Fc, ph, t, floor=0.0) == pytest.approx(40.0, abs=0.01)
    assert score_db("road", Fp, ph, Fp, ph, t) == 0.0
    # the measurement floor: a residual at the force sensor's noise level counts half its power,
    # a perfect cancellation (zero residual) a finite, measurable reduction
    rms_p = np.std(Fp[keep])
    assert score_db("idle", Fp, ph, Fc, ph, t) == pytest.approx(
        10 * np.log10((rms_p**2 + SCORE_FLOOR**2) / (0.1**2 / 2 + SCORE_FLOOR**2)), abs=0.01)
    assert score_db("idle", Fp, ph, 0 * Fp, ph, t) == pytest.approx(20 * np.log10(np.hypot(rms_p, SCORE_FLOOR)
                                                                                  / SCORE_FLOOR), abs=1e-9)


# --------------------------------------------------------------------------- the oracle


def test_knot_weights_are_a_smooth_partition_of_unity():
    knots = np.array([0.1, 0.3, 0.4, 0.8])
    t = np.linspace(0.0, 1.0, 1001)
    B = knot_weights(t, knots)
    np.testing.assert_allclose(B.sum(axis=1), 1.0, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(B[t <= 0.1, 0], 1.0)
    np.testing.assert_array_equal(B[t >= 0.8, 3], 1.0)
    assert np.all(np.abs(np.diff(B, axis=0)) < 0.02)  # no jumps
    for j, tk in enumerate(knots):
        assert B[np.argmin(np.abs(t - tk)), j] == pytest.approx(1.0, abs=1e-3)


def test_oracle_weights_follow_the_load_step():
    """On idle-load the oracle's 2nd-order weight rises by about the load's half after the
    compressor engages: it follows the step, as one set of coefficients could not."""
    import gymnasium as gym

    p = load_scenario("idle-load")[1]
    env = gym.make("mount_env/HydroMount-v0", scenario="idle-load")
    _, info = env.reset(seed=0)
    oracle = OracleController()
    oracle.reset(env.unwrapped, info)
    w = np.abs(oracle.W[:, 0])
    before = w[oracle.knots < p.load_time_min - 0.2]
    after = w[oracle.knots > p.load_time_max + 0.3]
    assert before.size >= 2 and after.size >= 2
    assert np.median(after) / np.median(before) == pytest.approx(1.5, rel=0.1)
    ph = np.linspace(0, 2 * np.pi, 1000)
    W = oracle.W
    wave = (W[:, :1].real * np.sin(ph) + W[:, :1].imag * np.cos(ph)
            + W[:, 1:].real * np.sin(2 * ph) + W[:, 1:].imag * np.cos(2 * ph))
    assert np.abs(wave).max() <= 0.5  # the command stays in [0, 1]
