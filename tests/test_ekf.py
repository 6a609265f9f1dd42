"""The joint EKF: fast kernel against filterpy, exact Jacobians, online use, faults; the observer chain."""

from __future__ import annotations

import numpy as np
import pytest

from mount_env.estimation.ekf import (
    KNOWN_NAMES,
    N_STATE,
    PARAM_NAMES,
    JointConsts,
    JointEKF,
    JointModel,
    gain_observer_step,
    measurement,
    observer_gains,
    observer_matrices,
    rk4_step,
)
from mount_env.estimation.reference import FilterpyJointEKF, linear_observer_step, observer_step
from mount_env.params import ActuatorParams, MountParams
from mount_env.rig import RigSettings, run_rig

DT = 1e-4


@pytest.fixture(scope="module")
def nominal():
    return MountParams.from_yaml("nominal")


@pytest.fixture(scope="module")
def record(nominal):
    rec = run_rig(
        # One whole period of the multisine: removing the means is then exact.
        RigSettings(excitation="multisine", duration=1.0, rate=1 / DT, snr_db=40, seed=3),
        nominal,
        ActuatorParams.from_yaml("pneumatic"),
    )
    x = rec.columns["x"] - rec.columns["x"].mean()
    y = rec.columns["F_T"] - rec.columns["F_T"].mean()
    return x, y, rec


def _setup(nominal, guess_factor=1.3):
    guess = nominal.replace(**{n: getattr(nominal, n) * guess_factor for n in PARAM_NAMES})
    model = JointModel.of(nominal, guess)
    P0 = np.diag([1e-6, 1e-2, 1e-6, 1e-2] + [0.25] * 5)
    Q = np.zeros((N_STATE, N_STATE))
    Q[1, 1] = Q[3, 3] = 1e-10
    return model, np.zeros(N_STATE), P0, Q, 0.3


def test_constants_travel_by_name(nominal):
    guess = nominal.replace(k_p=2.0 * nominal.k_p, c_1=0.5 * nominal.c_1)
    model = JointModel.of(nominal, guess)
    c = model.consts
    assert isinstance(c, JointConsts)
    for name in KNOWN_NAMES:
        assert getattr(c, name) == getattr(nominal, name)
    np.testing.assert_array_equal(c.scales(), [getattr(guess, n) for n in PARAM_NAMES])
    theta = np.array([0.1, -0.2, 0.3, 0.0, -0.1])
    values = model.values(theta)
    params = model.params(theta)
    for i, name in enumerate(PARAM_NAMES):
        assert params[name] == pytest.approx(values[i], rel=1e-15)
        assert getattr(model.mount(theta), name) == params[name]
    assert model.mount(np.zeros(5)) == guess
    np.testing.assert_array_equal(model.values(np.zeros((3, 5))), np.tile(c.scales(), (3, 1)))


def test_fast_filter_equals_filterpy_to_1e12(nominal, record):
    x, y, _ = record
    x, y = x[:1500], y[:1500]
    args = _setup(nominal)
    fast = JointEKF(*args[:1], DT, *args[1:])
    ref = FilterpyJointEKF(*args[:1], DT, *args[1:])
    hf, hr = fast.run(x, y), ref.run(x, y)
    assert hf.n_ok == hr.n_ok == x.size
    scale = np.max(np.abs(hr.xi), axis=0)
    assert np.max(np.abs(hf.xi - hr.xi) / scale) < 1e-12
    assert np.max(np.abs(fast.P - ref.P)) / np.max(np.abs(ref.P)) < 1e-12
    assert np.max(np.abs(hf.innovation - hr.innovation)) / np.max(np.abs(hr.innovation)) < 1e-12
    assert np.max(np.abs(hf.S - hr.S) / hr.S[1:].max()) < 1e-12
    np.testing.assert_array_equal(fast.P, fast.P.T)  # kept exactly symmetric
    # The parameters really moved: the comparison is not of two filters standing still.
    assert np.max(np.abs(hf.xi[-1, 4:])) > 0.05


def test_fast_steps_with_air_force_equal_filterpy(nominal, record):
    """Online steps with an air force on slug 2 (the input identification does not use)."""
    x, y, _ = record
    args = _setup(nominal)
    fast = JointEKF(*args[:1], DT, *args[1:])
    ref = FilterpyJointEKF(*args[:1], DT, *args[1:])
    f_air = 5.0 * np.sin(np.arange(400) * 0.3)
    for k in range(1, 400):
        i1 = fast.step(x[k - 1], x[k], y[k], f_air[k - 1], f_air[k])
        i2 = ref.step(x[k - 1], x[k], y[k], f_air[k - 1], f_air[k])
        assert abs(i1 - i2) <= 1e-12 * max(1.0, abs(i2))
    np.testing.assert_allclose(fast.xi, ref.xi, rtol=1e-12, atol=1e-18)


def test_online_steps_equal_a_batch_run(nominal, record):
    x, y, _ = record
    args = _setup(nominal)
    batch = JointEKF(*args[:1], DT, *args[1:])
    h = batch.run(x[:400], y[:400])
    online = JointEKF(*args[:1], DT, *args[1:])
    for k in range(1, 400):
        innov = online.step(x[k - 1], x[k], y[k])
        assert innov == h.innovation[k]
    np.testing.assert_array_equal(online.xi, batch.xi)
    np.testing.assert_array_equal(online.P, batch.P)


def test_rk4_jacobian_is_the_derivative_of_the_step(nominal):
    model = JointModel.of(nominal)
    rng = np.random.default_rng(0)
    xi = np.concatenate([rng.normal(0, 1e-4, 4) * [1, 100, 1, 100], rng.normal(0, 0.2, 5)])
    c = model.consts
    _, F = rk4_step(xi, 1e-4, 1.2e-4, DT, c)
    F_fd = np.empty_like(F)
    for j in range(N_STATE):
        h = 1e-6 * max(abs(xi[j]), 1e-3)
        e = np.zeros(N_STATE)
        e[j] = h
        F_fd[:, j] = (rk4_step(xi + e, 1e-4, 1.2e-4, DT, c)[0] - rk4_step(xi - e, 1e-4, 1.2e-4, DT, c)[0]) / (2 * h)
    np.testing.assert_allclose(F, F_fd, rtol=1e-6, atol=1e-9)
    h0, H = measurement(xi, 1e-4, c)
    H_fd = np.array([
        (measurement(xi + e, 1e-4, c)[0] - measurement(xi - e, 1e-4, c)[0]) / (2 * 1e-7)
        for e in np.eye(N_STATE) * 1e-7
    ])
    np.testing.assert_allclose(H, H_fd, rtol=1e-6, atol=1e-6)


def test_rk4_step_matches_the_exact_discretisation(nominal):
    """With parameters at their values the prediction is the mount itself (to RK4 accuracy)."""
    from mount_env.plant import Plant

    model = JointModel.of(nominal)
    t = np.arange(2000) * DT
    x = 1e-4 * np.sin(2 * np.pi * 50 * t)
    traj = Plant(nominal, DT).simulate(x)
    xi = np.zeros(N_STATE)
    for k in range(1, t.size):
        xi, _ = rk4_step(xi, x[k - 1], x[k], DT, model.consts)
    assert np.max(np.abs(xi[:4] - traj.z[-1]) / np.max(np.abs(traj.z), axis=0)) < 1e-6


def test_known_parameters_track_the_slug_states(nominal, record):
    """Used as an observer (parameters known and held) the filter recovers x_1, x_2."""
    from mount_env.estimation.identify import clean_input, noise_sigma

    x, y, rec = record
    x, _ = clean_input(x, noise_sigma(x))  # as identification does: no out-of-band noise
    model = JointModel.of(nominal)
    P0 = np.diag([1e-8, 1e-4, 1e-8, 1e-4] + [1e-16] * 5)
    Q = np.diag([0.0, 1e-10, 0.0, 1e-10] + [0.0] * 5)  # lets the states keep listening
    ekf = JointEKF(model, DT, np.zeros(N_STATE), P0, Q, 0.0144)
    h = ekf.run(x, y)
    tail = slice(x.size // 2, None)
    for i, col in ((0, "x_1"), (2, "x_2")):
        truth = rec.columns[col][tail]
        err = np.sqrt(np.mean((h.xi[tail, i] - truth) ** 2)) / np.std(truth)
        assert err < 0.05


def test_a_diverging_filter_stops_and_says_where(nominal, record):
    x, y, _ = record
    args = _setup(nominal)
    ekf = JointEKF(*args[:1], DT, *args[1:])
    bad = y.copy()
    bad[200:] = 1e200  # absurd measurements blow the update up
    h = ekf.run(x, bad)
    assert h.n_ok < x.size
    assert not np.all(np.isfinite(h.xi[h.n_ok - 1]))


def test_observer_is_the_joint_filter_with_parameters_held(nominal, record):
    """observer_step (slug block only) equals the 9-state filter with zero parameter
    covariance, air force input included."""
    x, y, _ = record
    model = JointModel.of(nominal)
    P4 = np.diag([1e-8, 1e-4, 1e-8, 1e-4])
    Q4 = np.diag([0.0, 1e-10, 0.0, 1e-10])
    P9 = np.zeros((N_STATE, N_STATE))
    P9[:4, :4] = P4
    Q9 = np.zeros((N_STATE, N_STATE))
    Q9[:4, :4] = Q4
    joint = JointEKF(model, DT, np.zeros(N_STATE), P9, Q9, 0.02)
    xi = np.zeros(N_STATE)
    P = P4.copy()
    f_air = 5.0 * np.sin(np.arange(x.size) * 0.3)  # some air force on slug 2
    for k in range(1, 3000):
        i1 = joint.step(x[k - 1], x[k], y[k], f_air[k - 1], f_air[k])
        i2, _ = observer_step(xi, P, x[k - 1], x[k], f_air[k - 1], f_air[k], y[k], DT, model.consts, Q4, 0.02)
        assert abs(i1 - i2) <= 1e-10 * max(1.0, abs(i1))
    np.testing.assert_allclose(xi[:4], joint.xi[:4], rtol=1e-10, atol=1e-15)
    np.testing.assert_allclose(P, joint.P[:4, :4], rtol=1e-9, atol=1e-20)
    np.testing.assert_array_equal(joint.xi[4:], 0.0)


def test_linear_observer_equals_the_observer(nominal, record):
    """The precomputed linear form of the held-parameter step gives the same filter."""
    x, y, _ = record
    model = JointModel.of(nominal)
    Fz, G, HH = observer_matrices(model.consts, DT)
    Q4 = np.diag([0.0, 1e-10, 0.0, 1e-10])
    xi, P_a = np.zeros(N_STATE), np.diag([1e-8, 1e-4, 1e-8, 1e-4])
    z, P_b = np.zeros(4), P_a.copy()
    w = np.empty((4, 13))
    f_air = 5.0 * np.sin(np.arange(x.size) * 0.3)
    for k in range(1, 3000):
        i1, s1 = observer_step(xi, P_a, x[k - 1], x[k], f_air[k - 1], f_air[k], y[k], DT, model.consts, Q4, 0.02)
        i2, s2 = linear_observer_step(z, P_b, x[k - 1], x[k], f_air[k - 1], f_air[k], y[k], Fz, G, HH, Q4, 0.02, w)
        assert abs(i1 - i2) <= 1e-9 * max(1.0, abs(i1))
    np.testing.assert_allclose(z, xi[:4], rtol=1e-9, atol=1e-14)
    np.testing.assert_allclose(P_b, P_a, rtol=1e-8, atol=1e-20)


def test_gain_table_observer_equals_the_linear_observer(nominal, record):
    """The covariance recursion does not depend on the data: precomputed gains give the
    same estimates as running the full update."""
    x, y, _ = record
    model = JointModel.of(nominal)
    Fz, G, HH = observer_matrices(model.consts, DT)
    Q4 = np.diag([0.0, 1e-10, 0.0, 1e-10])
    P0 = np.diag([1e-8, 1e-4, 1e-8, 1e-4])
    K, S = observer_gains(Fz, G, HH, Q4, 0.02, P0, 2000)
    z_a, P = np.zeros(4), P0.copy()
    z_b = np.zeros(4)
    w = np.empty((4, 13))
    f_air = 5.0 * np.sin(np.arange(x.size) * 0.3)
    for k in range(1, 2000):
        i1, s1 = linear_observer_step(z_a, P, x[k - 1], x[k], f_air[k - 1], f_air[k], y[k], Fz, G, HH, Q4, 0.02, w)
        i2 = gain_observer_step(z_b, x[k - 1], x[k], f_air[k - 1], f_air[k], y[k], Fz, G, HH, K[k - 1])
        assert s1 == S[k - 1]
        assert abs(i1 - i2) <= 1e-10 * max(1.0, abs(i1))
    np.testing.assert_allclose(z_b, z_a, rtol=1e-10, atol=1e-16)
