"""The paper's identification method (Eqs. 10-21): two per-orifice EKFs, then k_p by least squares.

Records come from the virtual rig (the method needs the slug displacements, which only a
virtual rig has). filterpy costs ~0.1 ms per filter step, so the long runs (1.5 s at 10 kHz,
two filters) are made once per module; the other tests use short slices.
"""

from __future__ import annotations

import math
import time

import numpy as np
import pytest

from mount_env.errors import MountEnvError
from mount_env.estimation.paper import (
    PaperEstimate,
    euler_bias,
    measure_euler_bias,
    pressure_noise_sigma,
    run_paper_method,
)
from mount_env.estimation.result import IdentificationError
from mount_env.params import MountParams
from mount_env.rig import RigSettings, run_rig

RATE = 10_000.0
DT = 1.0 / RATE
DURATION = 1.5
IDLE_HZ = 25.0
SLUG_KEYS = ("c_1", "k_1", "c_2", "k_2")
ALL_KEYS = SLUG_KEYS + ("k_p",)


def _guess(mount: MountParams, factor: float) -> MountParams:
    """The nominal mount with every unknown off by ``factor``."""
    return mount.replace(**{k: getattr(mount, k) * factor for k in MountParams.UNKNOWN})


def _signals(rec):
    """Dynamic x, F_T (means removed, as the caller must) and the true slugs."""
    c = rec.columns
    return c["x"] - c["x"].mean(), c["F_T"] - c["F_T"].mean(), c["x_1"], c["x_2"]


class Run:
    """A record, the method's estimate on it, and how long that took."""

    def __init__(self, rec, est: PaperEstimate, seconds: float, guess: MountParams):
        self.rec, self.est, self.seconds, self.guess = rec, est, seconds, guess
        self.x, self.F_T, self.x_1, self.x_2 = _signals(rec)


def _run(mount, actuator, excitation, seed, factor) -> Run:
    rec = run_rig(
        RigSettings(excitation=excitation, duration=DURATION, rate=RATE, snr_db=40.0, seed=seed),
        mount,
        actuator,
    )
    x, F, x1, x2 = _signals(rec)
    guess = _guess(mount, factor)
    t0 = time.perf_counter()
    est = run_paper_method(x, F, x1, x2, DT, guess)
    return Run(rec, est, time.perf_counter() - t0, guess)


@pytest.fixture(scope="module")
def idle_run(mount, actuator):
    """The paper's idle record (25 Hz, 0.1 mm, 40 dB); guess 30 % high in every unknown."""
    return _run(mount, actuator, "idle", seed=1, factor=1.3)


@pytest.fixture(scope="module")
def multisine_run(mount, actuator):
    """5-200 Hz multisine (0.1 mm RMS, 40 dB); guess 30 % low in every unknown."""
    return _run(mount, actuator, "multisine", seed=1, factor=0.7)


@pytest.fixture(scope="module")
def short_idle(mount, actuator):
    """A short idle record (0.3 s) for the cheap tests."""
    rec = run_rig(
        RigSettings(excitation="idle", duration=0.3, rate=RATE, snr_db=40.0, seed=5), mount, actuator
    )
    return _signals(rec)


def _rel(est: float, true: float) -> float:
    return est / true - 1.0


def _after_transient(a: np.ndarray) -> np.ndarray:
    return a[int(0.1 * a.size) :]


# ------------------------------------------------------------------ acceptance: k_p


@pytest.mark.parametrize("which", ["idle_run", "multisine_run"])
def test_kp_within_5_percent_from_a_guess_30_percent_off(which, request, mount):
    r = request.getfixturevalue(which)
    k_p, s = r.est.params["k_p"], r.est.sigma["k_p"]
    assert abs(_rel(r.guess.k_p, mount.k_p)) == pytest.approx(0.3)
    assert abs(_rel(k_p, mount.k_p)) < 0.05, (which, k_p)
    # Its least-squares sigma is of the right size (measured: errors 0.05-0.5 %, 0.5-3 sigma).
    assert 0 < s < 0.01 * mount.k_p
    assert abs(k_p - mount.k_p) < 5 * s, (which, k_p, s)


# ------------------------------------------------------------------ slugs (Figs. 5-7)


@pytest.mark.parametrize("which", ["idle_run", "multisine_run"])
def test_estimated_slugs_and_x_p_track_the_simulated_ones(which, request, mount):
    r = request.getfixturevalue(which)
    est = r.est
    x_p_est = (mount.A_1 * est.slug_est[:, 0] + mount.A_2 * est.slug_est[:, 2]) / mount.A_p
    x_p_true = (mount.A_1 * r.x_1 + mount.A_2 * r.x_2) / mount.A_p
    for name, e, t in (
        ("x_1", est.slug_est[:, 0], r.x_1),
        ("x_2", est.slug_est[:, 2], r.x_2),
        ("x_p", x_p_est, x_p_true),
    ):
        e, t = _after_transient(e), _after_transient(t)
        corr = np.corrcoef(e, t)[0, 1]
        rel_rms = np.sqrt(np.mean((e - t) ** 2) / np.mean(t**2))
        assert corr > 0.99, (which, name, corr)
        assert rel_rms < 0.05, (which, name, rel_rms)
    # The velocity states follow the slugs' finite-difference velocity too.
    for j, y in ((1, r.x_1), (3, r.x_2)):
        v_fd = np.gradient(y, DT)
        v = est.slug_est[:, j]
        assert np.corrcoef(_after_transient(v), _after_transient(v_fd))[0, 1] > 0.99


# ------------------------------------------------------------------ c_i, k_i


def test_idle_c_k_land_on_the_euler_consistent_values(idle_run, mount):
    """On a single sine the Euler map of Eq. (21) has exactly one consistent (c', k') per slug
    (:func:`euler_bias`); the EKF must land there within its own noise. Measured (seed 1):
    c_1 +9.6 %, k_1 +8.5 %, c_2 +2.7 %, k_2 +0.06 % against the truth; Euler predicts
    +10.5 %, +3.1 %, +2.6 %, +0.2 %; EKF sigma 0.9 %, 3.5 %, 0.3 %, 0.08 %."""
    est = idle_run.est
    for i, (m, c, k) in enumerate(((mount.m_1, mount.c_1, mount.k_1), (mount.m_2, mount.c_2, mount.k_2)), 1):
        c_e, k_e = euler_bias(m, c, k, IDLE_HZ, DT)
        for name, e_val, ref in ((f"c_{i}", est.params[f"c_{i}"], c_e), (f"k_{i}", est.params[f"k_{i}"], k_e)):
            tol = 4 * est.sigma[name] + 0.005 * abs(ref)
            assert abs(e_val - ref) < tol, (name, e_val, ref, est.sigma[name])
    # Against the truth: the bounds the Euler bias plus noise allow.
    assert abs(_rel(est.params["c_1"], mount.c_1)) < 0.15
    assert abs(_rel(est.params["k_1"], mount.k_1)) < 0.15  # k_1 is 4 % of slug 1's stiffness at 25 Hz
    assert abs(_rel(est.params["c_2"], mount.c_2)) < 0.05
    assert abs(_rel(est.params["k_2"], mount.k_2)) < 0.01


def test_multisine_c_k(multisine_run, mount):
    """Measured (seed 1, guess 30 % low): k_1 +0.8 %, k_2 +0.7 %; c_1 +21 %, c_2 +15 %,
    the Euler bias (m_i w^2 T grows with frequency), which the central-difference fit of the
    same record does not have."""
    r, est = multisine_run, multisine_run.est
    assert abs(_rel(est.params["k_1"], mount.k_1)) < 0.05
    assert abs(_rel(est.params["k_2"], mount.k_2)) < 0.02
    P = (r.F_T - mount.k_r * r.x) / mount.A_p
    start = int(0.1 * r.x.size)
    for i, (y, A, m, c) in enumerate(
        ((r.x_1, mount.A_1, mount.m_1, mount.c_1), (r.x_2, mount.A_2, mount.m_2, mount.c_2)), 1
    ):
        c_hat = est.params[f"c_{i}"]
        b = measure_euler_bias(y, P, A, m, DT, start)
        # Euler biases c_i upwards; the EKF estimate sits between the truth and the plain
        # least-squares fit of the Euler difference equation.
        assert b["dc"] > 0.05 * c
        assert c < c_hat < 1.05 * b["c_euler"], (i, c_hat, b)
        assert _rel(c_hat, c) < 0.35
        # The bias is the discretisation's: a 2nd-order fit of the same data has none.
        assert abs(_rel(b["c_central"], c)) < 0.03, (i, b)


def test_euler_bias_formula():
    m, c, k = 3.4e-3, 0.08, 3.1
    # Exact consistency: the Euler difference equation with (c', k') reproduces the sine.
    for T in (1e-4, 2e-4):
        c_e, k_e = euler_bias(m, c, k, IDLE_HZ, T)
        w = 2 * math.pi * IDLE_HZ
        q = complex(math.cos(w * T), math.sin(w * T))
        lhs = m * ((q - 1) / T) ** 2 + c_e * (q - 1) / T + k_e
        assert abs(lhs - complex(-m * w * w + k, w * c)) < 1e-9 * m * w * w
        # First order: c + m w^2 T, k + c w^2 T / 2.
        assert c_e == pytest.approx(c + m * w * w * T, rel=0.02)
        assert k_e - k == pytest.approx(c * w * w * T / 2, rel=0.1)
    # ... and vanishes with the step.
    assert euler_bias(m, c, k, IDLE_HZ, 1e-9) == pytest.approx((c, k), rel=2e-6)


def test_notes_report_the_euler_bias_and_assumptions(idle_run):
    notes = idle_run.est.notes
    assert all(isinstance(n, str) and "\n" not in n for n in notes)
    euler = [n for n in notes if "Euler" in n]
    assert len(euler) == 1 and "c_1" in euler[0] and "k_2" in euler[0] and "%" in euler[0]
    assert any("0.1 %" in n for n in notes)  # the measurement-noise assumption


# ------------------------------------------------------------------ the sign typo of Eq. (21)


def test_typo_sign_of_eq21_fails_where_the_fixed_sign_works(short_idle, mount):
    x, F, x1, x2 = short_idle
    guess = _guess(mount, 1.3)
    fixed = run_paper_method(x, F, x1, x2, DT, guess)
    assert abs(_rel(fixed.params["k_p"], mount.k_p)) < 0.05
    # With the printed +(T z4/m_i) z1 the spring pushes the wrong way: the filter drives k_1
    # through zero to fit the data and is stopped, within the first milliseconds.
    with pytest.raises(IdentificationError, match=r"orifice 1: diverged at sample \d+ .*k_1"):
        run_paper_method(x, F, x1, x2, DT, guess, _typo=True)


# ------------------------------------------------------------------ divergence


def _corrupt(kind, x, F, x1, x2):
    if kind == "pressure x1e6":
        return x, F * 1e6, x1, x2
    if kind == "pressure sign":
        return x, -F, x1, x2
    if kind == "slug-1 jumps":
        j = x1.copy()
        j[::50] += 1.0  # 1 m jumps every 5 ms
        return x, F, j, x2
    if kind == "slugs swapped":
        return x, F, x2, x1
    if kind == "pressure overflow":
        return x, F * 1e300, x1, x2
    raise AssertionError(kind)


@pytest.mark.parametrize(
    "kind, orifice, what",
    [
        ("pressure x1e6", 1, "ran away"),
        ("pressure sign", 1, "ran away"),
        ("slug-1 jumps", 1, "not positive"),
        ("slugs swapped", 2, "not positive"),
        ("pressure overflow", 1, "not finite"),
    ],
)
def test_divergence_raises_naming_orifice_sample_and_what(kind, orifice, what, short_idle, mount):
    args = _corrupt(kind, *short_idle)
    with pytest.raises(IdentificationError) as info:
        run_paper_method(*args, DT, _guess(mount, 1.3))
    msg = str(info.value)
    assert isinstance(info.value, MountEnvError)
    assert "\n" not in msg
    assert f"orifice {orifice}" in msg and "sample" in msg and "t = " in msg and what in msg, msg


# ------------------------------------------------------------------ shapes, determinism, API


def test_shapes_and_traces(idle_run):
    est, N = idle_run.est, idle_run.x.size
    assert est.slug_est.shape == (N, 4)
    assert set(est.params) == set(est.sigma) == set(est.trace_values) == set(est.trace_sigma) == set(ALL_KEYS)
    for k in ALL_KEYS:
        assert est.trace_values[k].shape == (N,) and est.trace_sigma[k].shape == (N,)
        assert est.trace_values[k][-1] == est.params[k]
        assert est.trace_sigma[k][-1] == est.sigma[k]
        assert math.isfinite(est.params[k]) and est.params[k] > 0
        assert math.isfinite(est.sigma[k]) and est.sigma[k] > 0
    assert np.all(est.trace_values["k_p"] == est.params["k_p"])
    for k in SLUG_KEYS:
        # Starts at the guess with rel_sigma0 = 0.5, and learns.
        assert est.trace_values[k][0] == pytest.approx(getattr(idle_run.guess, k), rel=0.5)
        assert est.trace_sigma[k][-1] < 0.1 * est.trace_sigma[k][0]
    assert np.array_equal(est.x_1, est.slug_est[:, 0]) and np.array_equal(est.x_2, est.slug_est[:, 2])


def test_deterministic_and_reports_progress(short_idle, mount):
    guess = _guess(mount, 1.3)
    seen: list[float] = []
    a = run_paper_method(*short_idle, DT, guess, progress=seen.append)
    b = run_paper_method(*short_idle, DT, guess)
    assert a.params == b.params and a.sigma == b.sigma and a.notes == b.notes
    assert np.array_equal(a.slug_est, b.slug_est)
    for k in ALL_KEYS:
        assert np.array_equal(a.trace_values[k], b.trace_values[k])
        assert np.array_equal(a.trace_sigma[k], b.trace_sigma[k])
    assert len(seen) > 10 and seen[-1] == 1.0
    assert all(0.0 <= f <= 1.0 for f in seen) and seen == sorted(seen)


def test_bad_inputs_are_rejected(short_idle, mount):
    x, F, x1, x2 = short_idle
    with pytest.raises(ValueError, match="x_2"):
        run_paper_method(x, F, x1, x2[:-1], DT, mount)
    bad = F.copy()
    bad[3] = np.nan
    with pytest.raises(ValueError, match="F_T"):
        run_paper_method(x, bad, x1, x2, DT, mount)
    with pytest.raises(ValueError, match="dt"):
        run_paper_method(x, F, x1, x2, 0.0, mount)


def test_pressure_noise_estimate():
    rng = np.random.default_rng(0)
    t = np.arange(20_000) * DT
    smooth = 500.0 * np.sin(2 * np.pi * 25.0 * t)
    noisy = smooth + rng.normal(0.0, 30.0, t.size)
    assert pressure_noise_sigma(noisy) == pytest.approx(30.0, rel=0.03)
    assert pressure_noise_sigma(smooth) < 0.1


def test_runtime_is_reported(idle_run, multisine_run):
    # Not a benchmark: a sanity bound so that a regression to something absurd is seen.
    for r in (idle_run, multisine_run):
        assert r.seconds < 60.0
