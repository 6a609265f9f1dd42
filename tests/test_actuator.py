"""Tests of the pneumatic actuator (mount_env.actuator), docs/actuator.md.

Run from the repository root: ``python -m pytest tests/test_actuator.py``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from mount_env.actuator import (
    PneumaticActuator,
    air_force,
    chamber_pressure_rate,
    chamber_pressure_rate_slope,
    chamber_step,
    iso6358_flow,
    iso6358_flow_partials,
    valve_conductances,
    valve_step,
)
from mount_env.errors import ConfigError
from mount_env.params import ActuatorParams

P = ActuatorParams.from_yaml("pneumatic")
K_FLOW = P.C * P.rho_0  # kg/(s Pa): choked flow per Pa of upstream pressure
R0 = 1.0 - P.r_lin
DT = 1e-4


def flow(p_up, p_dn, C=P.C):
    return iso6358_flow(p_up, p_dn, C, P.b, P.rho_0, P.r_lin)


def square_wave(freq: float, dt: float, duration: float) -> np.ndarray:
    """50 % square wave (0 for the first half period, then 1), switching on whole steps."""
    half = round(1.0 / (2.0 * freq * dt))
    assert math.isclose(half * dt, 0.5 / freq, rel_tol=1e-9), "half period not whole steps"
    return ((np.arange(round(duration / dt)) // half) % 2).astype(float)


def swing(p: np.ndarray, dt: float, start: float = 0.2) -> float:
    """Peak-to-peak of p after the time ``start`` (p[i] is the value at (i + 1) dt)."""
    t = (np.arange(len(p)) + 1) * dt
    w = p[t > start + 1e-12]
    return float(w.max() - w.min())


@pytest.fixture(scope="module")
def square_runs():
    """p_a under 50 % square waves, dt = 1e-4, 0.4 s from p_atm (valve to atmosphere)."""
    runs = {}
    for f in (25, 50, 100):
        act = PneumaticActuator(P, DT)
        runs[f] = act.simulate(square_wave(f, DT, 0.4))[0]
    return runs


# --------------------------------------------------------------------------- ISO 6358 flow


def test_flow_values_in_each_regime():
    p_up = 1.0e5
    # choked: phi = 1
    assert flow(p_up, 0.3e5) == pytest.approx(K_FLOW * p_up, rel=1e-14)
    # subsonic: r = (1 + b)/2 -> (r - b)/(1 - b) = 1/2 -> phi = sqrt(3)/2
    r = 0.5 * (1.0 + P.b)
    assert flow(p_up, r * p_up) == pytest.approx(K_FLOW * p_up * math.sqrt(0.75), rel=1e-12)
    # laminar end: linear in the pressure difference, slope phi(r0)/(1 - r0)
    x0 = (R0 - P.b) / (1.0 - P.b)
    phi_r0 = math.sqrt(1.0 - x0 * x0)
    r = 1.0 - 0.25 * P.r_lin
    assert flow(p_up, r * p_up) == pytest.approx(
        K_FLOW * p_up * phi_r0 * (1.0 - r) / (1.0 - R0), rel=1e-12
    )
    assert flow(p_up, p_up) == 0.0


@pytest.mark.parametrize("p_up", [4.0e4, 1.01325e5, 3.0e5])
def test_flow_is_choked_below_critical_ratio(p_up):
    p_dn = np.linspace(0.0, P.b * p_up * (1 - 1e-12), 50)
    m = flow(p_up, p_dn)
    np.testing.assert_allclose(m, K_FLOW * p_up, rtol=1e-14)  # independent of p_dn
    # ... and no longer choked just above it
    assert flow(p_up, (P.b + 0.2) * p_up) < 0.95 * K_FLOW * p_up  # phi = 0.939 there


@pytest.mark.parametrize("r_c", [P.b, R0])
@pytest.mark.parametrize("p_up", [4.0e4, 1.01325e5])
def test_flow_continuous_across_regime_boundaries(r_c, p_up):
    eps = 1e-9
    lo = flow(p_up, r_c * (1 - eps) * p_up)
    hi = flow(p_up, r_c * (1 + eps) * p_up)
    # The steepest slope of phi anywhere is phi(r0)/(1 - r0) (about 59): a continuous phi moves
    # by at most ~59 * 2 eps r_c; a jump (e.g. a missing phi(r0) factor) is orders larger.
    assert abs(hi - lo) <= 100.0 * 2 * eps * K_FLOW * p_up
    assert abs(hi - lo) <= 1e-5 * abs(lo)


@pytest.mark.parametrize("p", [4.0e4, 1.01325e5])
def test_flow_continuous_and_sign_changing_through_zero(p):
    eps = np.array([-1e-6, -1e-9, 0.0, 1e-9, 1e-6])
    m = flow(p, p * (1 + eps))
    assert m[2] == 0.0
    assert np.all(m[:2] > 0.0) and np.all(m[3:] < 0.0)  # flow reverses with the difference
    np.testing.assert_array_less(np.abs(m), 100.0 * 1e-6 * K_FLOW * p * 1.01)
    # laminar end: |m| proportional to the pressure difference near zero
    assert abs(m[0]) == pytest.approx(1000.0 * abs(m[1]), rel=1e-3)


pressures = st.floats(1.0e3, 5.0e5)


@settings(max_examples=100, deadline=None)
@given(pressures, pressures, st.floats(1e-10, 1e-8))
def test_reverse_flow_is_negative_of_swapped(p1, p2, C):
    assert flow(p1, p2, C) == -flow(p2, p1, C)
    assert np.sign(flow(p1, p2, C)) == np.sign(p1 - p2)
    assert abs(flow(p1, p2, C)) <= C * P.rho_0 * max(p1, p2) * (1 + 1e-15)


@settings(max_examples=100, deadline=None)
@given(pressures, pressures)
def test_flow_partials_match_finite_differences(p_up, p_dn):
    r = min(p_up, p_dn) / max(p_up, p_dn)
    h = 1e-7 * max(p_up, p_dn)
    # keep away from the kinks (r = r0, r = 1) where the one-sided slopes differ
    if abs(r - R0) < 1e-5 or r > 1 - 1e-5:
        return
    m, d_up, d_dn = iso6358_flow_partials(p_up, p_dn, P.C, P.b, P.rho_0, P.r_lin)
    fd_up = (flow(p_up + h, p_dn) - flow(p_up - h, p_dn)) / (2 * h)
    fd_dn = (flow(p_up, p_dn + h) - flow(p_up, p_dn - h)) / (2 * h)
    scale = K_FLOW * 60.0
    assert d_up == pytest.approx(fd_up, rel=1e-4, abs=1e-6 * scale)
    assert d_dn == pytest.approx(fd_dn, rel=1e-4, abs=1e-6 * scale)


def test_flow_broadcasts_over_conductance_and_pressures():
    C = np.array([0.0, 1e-9, 3e-9])
    p_dn = np.array([[3e4], [9e4]])
    m = flow(1e5, p_dn, C)
    assert m.shape == (2, 3)
    for i in range(2):
        for j in range(3):
            assert m[i, j] == flow(1e5, float(p_dn[i, 0]), float(C[j]))


# --------------------------------------------------------------------------- chamber model


def test_valve_conductances():
    c_vac, c_atm = valve_conductances(np.array([0.0, 0.25, 1.0]), 2.0)
    np.testing.assert_array_equal(c_vac, [0.0, 0.5, 2.0])
    np.testing.assert_array_equal(c_atm, [2.0, 1.5, 0.0])


def test_air_force_sign_and_value():
    assert air_force(P.p_atm, P) == 0.0
    assert air_force(P.p_vac, P) == pytest.approx(P.A_a * (P.p_atm - P.p_vac))
    assert air_force(P.p_vac, P) > 0.0  # chamber below atmosphere pulls: positive F_air
    np.testing.assert_allclose(air_force(np.array([9e4, 5e4]), P), P.A_a * (P.p_atm - np.array([9e4, 5e4])))


def test_chamber_rate_value():
    # chamber at 60 kPa, valve half open: both paths subsonic (60/101.3 = 0.59 > b and
    # 40/60 = 0.67 > b), so both use the square-root branch
    p, s = 6.0e4, 0.5
    m_in = 0.5 * K_FLOW * P.p_atm * math.sqrt(1 - ((p / P.p_atm - P.b) / (1 - P.b)) ** 2)
    m_out = 0.5 * K_FLOW * p * math.sqrt(1 - ((P.p_vac / p - P.b) / (1 - P.b)) ** 2)
    expected = P.n * P.R * P.T / P.V_a * (m_in - m_out)
    assert chamber_pressure_rate(p, s, P) == pytest.approx(expected, rel=1e-12)
    # valve to atmosphere at p_vac: the atmosphere path is choked (40/101.3 < b)
    assert chamber_pressure_rate(P.p_vac, 0.0, P) == pytest.approx(
        P.n * P.R * P.T / P.V_a * K_FLOW * P.p_atm, rel=1e-12
    )


@settings(max_examples=100, deadline=None)
@given(st.floats(0.0, 1.0), st.floats(0.0, 1.0), st.floats(0.0, 1.0))
def test_chamber_rate_monotone_and_signed_at_bounds(s, a, c):
    p1, p2 = sorted([P.p_vac + a * (P.p_atm - P.p_vac), P.p_vac + c * (P.p_atm - P.p_vac)])
    assert chamber_pressure_rate(P.p_vac, s, P) >= 0.0
    assert chamber_pressure_rate(P.p_atm, s, P) <= 0.0
    assert chamber_pressure_rate(p1, s, P) >= chamber_pressure_rate(p2, s, P)
    assert chamber_pressure_rate_slope(p1, s, P) <= 0.0


# --------------------------------------------------------------------------- valve


@settings(max_examples=100, deadline=None)
@given(st.floats(0.0, 1.0), st.floats(-2.0, 3.0), st.floats(1e-7, 1.0), st.floats(1e-4, 1e-1))
def test_valve_step_is_exact_first_order_response(s0, u, dt, tau):
    uc = min(max(u, 0.0), 1.0)
    analytic = uc + (s0 - uc) * math.exp(-dt / tau)
    got = valve_step(s0, u, dt, tau)
    assert got == pytest.approx(analytic, rel=1e-12, abs=1e-15)
    # exact, not an approximation: two half steps give the same as one full step
    assert valve_step(valve_step(s0, u, dt / 2, tau), u, dt / 2, tau) == pytest.approx(
        got, rel=1e-12, abs=1e-15
    )
    assert 0.0 <= got <= 1.0


def test_valve_step_vectorised():
    s = np.array([0.0, 0.5, 1.0])
    u = np.array([1.0, 0.0, 0.3])
    got = valve_step(s, u, 1e-3, 2e-3)
    for i in range(3):
        assert got[i] == valve_step(s[i], u[i], 1e-3, 2e-3)


# --------------------------------------------------------------------------- chamber step


@settings(max_examples=100, deadline=None)
@given(st.floats(0.0, 1.0), st.floats(0.0, 1.0), st.floats(1e-6, 1e3))
def test_chamber_step_solves_backward_euler(a, s, dt):
    p0 = P.p_vac + a * (P.p_atm - P.p_vac)
    p1 = chamber_step(p0, s, dt, P)
    assert P.p_vac <= p1 <= P.p_atm
    residual = p1 - p0 - dt * chamber_pressure_rate(p1, s, P)
    assert abs(residual) < 1e-9 * P.p_atm * 1.0001


def test_chamber_step_vectorised_matches_scalar():
    rng = np.random.default_rng(1)
    p0 = rng.uniform(P.p_vac, P.p_atm, 50)
    s = rng.uniform(0.0, 1.0, 50)
    for dt in (1e-5, 1e-3, 1.0):
        got = chamber_step(p0, s, dt, P)
        ref = np.array([chamber_step(float(a), float(b), dt, P) for a, b in zip(p0, s, strict=True)])
        np.testing.assert_allclose(got, ref, rtol=1e-12, atol=0.0)


def test_chamber_step_large_dt_reaches_equilibrium():
    # One huge implicit step lands next to the steady state (no overshoot, no oscillation).
    # Backward Euler leaves p1 - p_eq = (p1 - p0) / (dt |g'|) ~ 6e4 / (1e3 * 1e3) ~ 0.06 Pa.
    assert chamber_step(P.p_vac, 0.0, 1e3, P) == pytest.approx(P.p_atm, abs=0.2)
    assert chamber_step(P.p_atm, 1.0, 1e3, P) == pytest.approx(P.p_vac, abs=0.2)
    p_half = chamber_step(P.p_atm, 0.5, 1e3, P)
    p_eq = brentq(lambda p: float(chamber_pressure_rate(p, 0.5, P)), P.p_vac, P.p_atm, xtol=1e-9)
    assert P.p_vac < p_eq < P.p_atm
    # p1 - p0 = dt g(p1) ~ dt g'(p_eq) (p1 - p_eq): the first-order offset of backward Euler
    offset = (p_half - P.p_atm) / (1e3 * float(chamber_pressure_rate_slope(p_eq, 0.5, P)))
    assert 0.1 < offset < 10.0  # about 1 Pa: g' is only ~ -22 /s mid-range
    assert p_half - p_eq == pytest.approx(offset, rel=0.05)


# --------------------------------------------------------------------------- bounds


commands = st.one_of(
    st.lists(st.floats(0.0, 1.0), min_size=1, max_size=60),
    st.lists(st.sampled_from([0.0, 1.0]), min_size=1, max_size=60),
    st.lists(st.floats(-10.0, 10.0), min_size=1, max_size=60),  # clipped to [0, 1]
)
step_sizes = st.floats(1e-5, 1e-2)


def _assert_bounded(p):
    p = np.asarray(p)
    assert np.all(np.isfinite(p))
    assert np.all(p >= P.p_vac) and np.all(p <= P.p_atm)


@settings(max_examples=60, deadline=None)
@given(commands, step_sizes, st.floats(0.0, 1.0), st.floats(0.0, 1.0))
def test_pressure_bounded_scalar(u, dt, a, s0):
    act = PneumaticActuator(P, dt)
    act.reset(p_a=P.p_vac + a * (P.p_atm - P.p_vac), s=s0)
    for uk in u:
        p = act.step(uk)
        _assert_bounded(p)
        assert 0.0 <= act.s <= 1.0


@settings(max_examples=30, deadline=None)
@given(commands, st.floats(1e-2, 1e3))
def test_pressure_bounded_for_huge_steps(u, dt):
    act = PneumaticActuator(P, dt)
    p, s = act.simulate(np.array(u))
    _assert_bounded(p)


@settings(max_examples=30, deadline=None)
@given(
    st.integers(1, 40).flatmap(
        lambda T: hnp.arrays(
            float, (T, 5), elements=st.one_of(st.floats(0.0, 1.0), st.sampled_from([0.0, 1.0]))
        )
    ),
    step_sizes,
    hnp.arrays(float, 5, elements=st.floats(0.0, 1.0)),
)
def test_pressure_bounded_batch(u, dt, a):
    act = PneumaticActuator(P, dt, n=5)
    act.reset(p_a=P.p_vac + a * (P.p_atm - P.p_vac))
    p, s = act.simulate(u)
    assert p.shape == (len(u), 5)
    _assert_bounded(p)


# --------------------------------------------------------------------------- settling


def test_constant_commands_settle_at_the_sources():
    T = round(0.5 / DT)
    act = PneumaticActuator(P, DT)
    act.reset(p_a=P.p_vac)
    p_open_atm, _ = act.simulate(np.zeros(T))
    assert abs(p_open_atm[-1] - P.p_atm) < 1.0
    act.reset(p_a=P.p_atm)
    p_open_vac, _ = act.simulate(np.ones(T))
    assert abs(p_open_vac[-1] - P.p_vac) < 1.0
    # and monotonically (first-order system driven one way)
    assert np.all(np.diff(p_open_atm) >= 0.0)
    assert np.all(np.diff(p_open_vac) <= 0.0)


# --------------------------------------------------------------------------- authority


def test_square_wave_swing_at_idle(square_runs):
    sw = swing(square_runs[25], DT)
    assert 15e3 < sw < 35e3  # docs/actuator.md: 24.1 kPa


def test_swing_falls_with_frequency(square_runs):
    sw = {f: swing(p, DT) for f, p in square_runs.items()}
    assert sw[25] > sw[50] > sw[100]
    assert sw[100] < 0.4 * sw[25]  # loss of authority above ~60 Hz


def test_backward_euler_matches_tight_ode_reference(square_runs):
    """Against the ODE with the exact valve lag, integrated by DOP853 at rtol 1e-9."""
    f, dt = 25, DT
    p_be = square_runs[f]
    half = round(1.0 / (2.0 * f * dt))
    t_half = half * dt
    n_seg = len(p_be) // half
    p, s = P.p_atm, 0.0
    ref = []
    for j in range(n_seg):
        u = float(j % 2)
        t0 = j * t_half

        def rhs(t, y, t0=t0, s0=s, u=u):
            s_t = u + (s0 - u) * math.exp(-(t - t0) / P.tau_v)
            return [float(chamber_pressure_rate(y[0], s_t, P))]

        t_eval = np.minimum(t0 + (np.arange(half) + 1) * dt, t0 + t_half)
        sol = solve_ivp(
            rhs, (t0, t0 + t_half), [p], method="DOP853", rtol=1e-9, atol=1e-3, t_eval=t_eval
        )
        assert sol.success
        ref.append(sol.y[0])
        p = float(sol.y[0, -1])
        s = u + (s - u) * math.exp(-t_half / P.tau_v)
    ref = np.concatenate(ref)
    sw_be, sw_ref = swing(p_be, dt), swing(ref, dt)
    assert abs(sw_be - sw_ref) < 0.03 * sw_ref
    # the whole trajectory, not only the swing (first-order error: ~90 Pa at dt = 1e-4)
    assert np.max(np.abs(p_be - ref)) < 0.01 * sw_ref


# --------------------------------------------------------------------------- class


def test_step_is_valve_then_backward_euler_chamber():
    dt = 5e-4
    act = PneumaticActuator(P, dt)
    act.reset(p_a=8e4, s=0.2)
    p = act.step(0.9)
    s1 = valve_step(0.2, 0.9, dt, P.tau_v)
    assert act.s == pytest.approx(float(s1), rel=1e-15)
    assert p == pytest.approx(float(chamber_step(8e4, s1, dt, P)), rel=1e-15)
    assert act.force == pytest.approx(P.A_a * (P.p_atm - p), rel=1e-15)


def test_reset_defaults():
    act = PneumaticActuator(P, DT, n=4)
    act.step(np.ones(4))
    act.reset()
    np.testing.assert_array_equal(act.p_a, np.full(4, P.p_atm))
    np.testing.assert_array_equal(act.s, np.zeros(4))
    np.testing.assert_array_equal(act.force, np.zeros(4))
    scalar = PneumaticActuator(P, DT)
    assert scalar.p_a == P.p_atm and scalar.s == 0.0 and isinstance(scalar.p_a, float)


def test_batch_equals_scalar_actuators():
    rng = np.random.default_rng(7)
    T = 400
    u = np.stack(
        [rng.uniform(0, 1, T), (rng.uniform(0, 1, T) > 0.5).astype(float), square_wave(50, DT, T * DT)],
        axis=1,
    )
    p0 = np.array([P.p_atm, 6e4, P.p_vac])
    s0 = np.array([0.0, 0.5, 1.0])
    batch = PneumaticActuator(P, DT, n=3)
    batch.reset(p_a=p0, s=s0)
    pb, sb = batch.simulate(u)
    for i in range(3):
        one = PneumaticActuator(P, DT)
        one.reset(p_a=p0[i], s=s0[i])
        pi, si = one.simulate(u[:, i])
        np.testing.assert_allclose(pb[:, i], pi, rtol=1e-12, atol=0.0)
        np.testing.assert_allclose(sb[:, i], si, rtol=1e-12, atol=1e-15)
    # step() and simulate() agree
    again = PneumaticActuator(P, DT, n=3)
    again.reset(p_a=p0, s=s0)
    for k in range(50):
        np.testing.assert_array_equal(again.step(u[k]), pb[k])


@pytest.mark.parametrize("n", [None, 2])
def test_dead_time_shifts_output(n):
    k = 5
    rng = np.random.default_rng(3)
    T = 300
    shape = (T,) if n is None else (T, n)
    u = (rng.uniform(0, 1, shape) > 0.5).astype(float)
    plain = PneumaticActuator(P, DT, n=n)
    delayed = PneumaticActuator(P.replace(dead_time=k * DT), DT, n=n)
    assert plain.delay_steps == 0 and delayed.delay_steps == k
    p0, s0 = plain.simulate(u)
    p1, s1 = delayed.simulate(u)
    np.testing.assert_array_equal(p1[k:], p0[:-k])
    np.testing.assert_array_equal(s1[k:], s0[:-k])
    np.testing.assert_array_equal(p1[:k], P.p_atm)  # buffer starts at 0: valve to atmosphere
    np.testing.assert_array_equal(s1[:k], 0.0)
    # reset clears the buffer
    delayed.reset()
    p2, _ = delayed.simulate(u)
    np.testing.assert_array_equal(p2, p1)


# --------------------------------------------------------------------------- validation


@pytest.mark.parametrize("dt", [0.0, -1e-4, float("nan"), float("inf"), "abc", None])
def test_bad_dt_raises_config_error(dt):
    with pytest.raises(ConfigError, match=r"dt: got"):
        PneumaticActuator(P, dt)
    with pytest.raises(ConfigError, match=r"dt"):
        chamber_step(P.p_atm, 0.5, dt, P)
    with pytest.raises(ConfigError, match=r"dt"):
        valve_step(0.0, 1.0, dt, P.tau_v)


def test_bad_dt_message_names_value():
    with pytest.raises(ConfigError, match=r"dt: got -0\.001.*positive finite"):
        PneumaticActuator(P, -1e-3)


@pytest.mark.parametrize("bad", [float("nan"), float("inf"), -float("inf")])
def test_non_finite_command_raises_value_error(bad):
    act = PneumaticActuator(P, DT)
    with pytest.raises(ValueError, match=r"^u: got non-finite"):
        act.step(bad)
    batch = PneumaticActuator(P, DT, n=3)
    with pytest.raises(ValueError, match=r"^u: got non-finite"):
        batch.step(np.array([0.0, bad, 1.0]))
    with pytest.raises(ValueError, match=r"u_seq: .*index 2"):
        act.simulate(np.array([0.0, 1.0, bad]))
    with pytest.raises(ValueError, match=r"^u: "):
        valve_step(0.0, bad, DT, P.tau_v)
    # the failed calls left the state alone
    assert act.p_a == P.p_atm and act.s == 0.0


def test_wrong_shapes_and_states_rejected():
    batch = PneumaticActuator(P, DT, n=3)
    with pytest.raises(ValueError, match="u: got shape"):
        batch.step(np.zeros(2))
    with pytest.raises(ValueError, match="u_seq: got shape"):
        batch.simulate(np.zeros((10, 2)))
    with pytest.raises(ValueError, match="p_a"):
        batch.reset(p_a=P.p_atm + 1.0)
    with pytest.raises(ValueError, match="s: got"):
        batch.reset(s=1.5)
    with pytest.raises(ConfigError, match="n: got"):
        PneumaticActuator(P, DT, n=0)


def test_the_chamber_solve_over_lanes_is_the_scalar_solve_bit_for_bit():
    """chamber_solve_lanes (the batched kernel's) against _chamber_solve lane by lane: starts
    inside [p_vac, p_atm] (the SIMD path) and outside it (the scalar fallback), every valve
    position, several time steps and vacuum levels per lane, lanes left out untouched by the
    result's meaning (their rows hold garbage, as in the kernel's blocks)."""
    from numba import njit

    from mount_env.actuator import (
        LANE_DT,
        LANE_P,
        LANE_P0,
        LANE_PVAC,
        LANE_ROWS,
        LANE_S,
        LANE_TODO,
        _chamber_solve,
        chamber_solve_lanes,
        flow_consts,
    )

    @njit(error_model="numpy")
    def lanes(w, n, k, atol, max_iter):
        chamber_solve_lanes(w, 0, n, k, atol, max_iter)

    rng = np.random.default_rng(7)
    k = flow_consts(P)
    atol, max_iter = 1e-6, 50
    n = 64
    for dt in (1e-5, 1e-4, 1e-3):
        w = rng.normal(size=(LANE_ROWS, n)) * 1e3  # garbage where nothing is set
        pvac = P.p_vac * rng.uniform(0.8, 1.2, n)
        span = P.p_atm - pvac
        p0 = pvac + span * rng.uniform(-0.3, 1.3, n)  # a quarter of the starts outside the range
        w[LANE_P0], w[LANE_S], w[LANE_DT], w[LANE_PVAC] = p0, rng.uniform(0, 1, n), dt, pvac
        w[LANE_TODO] = (rng.uniform(size=n) < 0.8).astype(float)
        todo = w[LANE_TODO].copy() != 0
        lanes(w, n, k, atol, max_iter)
        assert (p0[todo] < pvac[todo]).any() and (p0[todo] > P.p_atm).any() and todo.sum() < n
        for e in np.nonzero(todo)[0]:
            ke = k._replace(p_vac=float(pvac[e]))
            want = _chamber_solve(float(p0[e]), float(w[LANE_S, e]), dt, ke, atol, max_iter)
            assert w[LANE_P, e] == want, (dt, e)
