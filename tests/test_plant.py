"""The plant in time: exact discretisation, actuator coupling, switchable nonlinear aspects."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import signal

from mount_env.errors import ConfigError
from mount_env.model import LinearMount
from mount_env.params import NonlinearParams
from mount_env.plant import Discretisation, Plant

DT = 1e-4


def _excitation(n: int, seed: int = 0) -> np.ndarray:
    """A rich, smooth-ish displacement: a few sines plus filtered noise, ~0.1 mm."""
    t = np.arange(n) * DT
    rng = np.random.default_rng(seed)
    x = 1e-4 * (np.sin(2 * np.pi * 25 * t) + 0.5 * np.sin(2 * np.pi * 52 * t + 1.0))
    b, a = signal.butter(2, 300 * 2 * DT)
    return x + 3e-5 * signal.lfilter(b, a, rng.standard_normal(n))


def _square(n: int, f: float) -> np.ndarray:
    t = np.arange(n) * DT
    return (np.mod(t * f, 1.0) < 0.5).astype(float)


def test_linear_plant_equals_lsim_first_order_hold(mount, actuator):
    """The exact discretisation equals scipy's lsim (linear interpolation) on both inputs."""
    n = 4000
    x = _excitation(n)
    plant = Plant(mount, DT, actuator=actuator)
    traj = plant.simulate(x, u=_square(n, 25.0))
    assert np.ptp(traj.F_air) > 1.0  # the actuator really drives the mount here
    lm = LinearMount.from_params(mount)
    C = np.vstack([lm.C, lm.C_P, np.eye(4)])
    D = np.vstack([lm.D, lm.D_P, np.zeros((4, 2))])
    _, y, _ = signal.lsim((lm.A, lm.B, C, D), np.column_stack([x, traj.F_air]), traj.t, interp=True)
    scale = np.abs(y).max(axis=0)
    assert np.max(np.abs(traj.F_T - y[:, 0])) / scale[0] < 1e-9
    assert np.max(np.abs(traj.P - y[:, 1])) / scale[1] < 1e-9
    assert np.max(np.abs(traj.z - y[:, 2:]) / scale[2:]) < 1e-9


def test_nonlinear_off_is_exactly_the_linear_model(mount, actuator):
    n = 3000
    x = 10 * _excitation(n, seed=3)  # 1 mm: nonlinear aspects would show if they acted
    u = _square(n, 30.0)
    ref = Plant(mount, DT, actuator=actuator).simulate(x, u)
    for nl in (
        NonlinearParams.from_yaml("off"),
        # switches on but zero coefficients, and coefficients set but switches off
        NonlinearParams(orifice_turbulence=True, rubber_stiffening=True),
        NonlinearParams(c_q1=1.0, c_q2=1.0, beta=1e5),
    ):
        assert not nl.active
        traj = Plant(mount, DT, actuator=actuator, nonlinear=nl).simulate(x, u)
        np.testing.assert_array_equal(traj.F_T, ref.F_T)
        np.testing.assert_array_equal(traj.z, ref.z)


def test_rubber_stiffening_adds_kr_beta_x_cubed(mount):
    n = 2000
    x = 10 * _excitation(n, seed=4)
    lin = Plant(mount, DT).simulate(x)
    nl = NonlinearParams(rubber_stiffening=True, beta=1e5)
    traj = Plant(mount, DT, nonlinear=nl).simulate(x)
    np.testing.assert_array_equal(traj.z, lin.z)  # the slugs do not feel it
    np.testing.assert_allclose(traj.F_T - lin.F_T, mount.k_r * 1e5 * x**3, rtol=1e-9, atol=1e-12)


def test_turbulent_orifice_loss_dissipates(mount):
    """Quadratic loss damps the slug motion, more at larger amplitude."""
    n = 6000
    t = np.arange(n) * DT
    nl = NonlinearParams.from_yaml("true").replace(rubber_stiffening=False)
    ratios = []
    for amp in (1e-6, 1e-3):
        x = amp * np.sin(2 * np.pi * 50.0 * t)  # at the orifice-2 resonance
        lin = Plant(mount, DT).simulate(x)
        tur = Plant(mount, DT, nonlinear=nl).simulate(x)
        last = t > 0.3
        ratios.append(np.std(tur.x_2[last]) / np.std(lin.x_2[last]))
    assert ratios[0] < 1.0 and ratios[1] < ratios[0]
    assert ratios[0] > 0.99  # 1 um: almost linear
    assert ratios[1] < 0.9  # 1 mm: clearly damped


def test_turbulent_loss_converges_with_step(mount):
    """Exponential Euler on the nonlinear force: halving dt changes the response little."""
    nl = NonlinearParams.from_yaml("true")
    out = []
    for dt in (1e-4, 5e-5):
        t = np.arange(int(0.4 / dt)) * dt
        traj = Plant(mount, dt, nonlinear=nl).simulate(5e-4 * np.sin(2 * np.pi * 50 * t))
        out.append(traj.F_T[:: int(round(1e-4 / dt))])
    assert np.max(np.abs(out[0] - out[1])) / np.ptp(out[1]) < 2e-3


def test_batched_step_equals_single_steps(mount):
    disc = Discretisation.of(LinearMount.from_params(mount), DT)
    rng = np.random.default_rng(1)
    z, u0, u1, w = (rng.standard_normal((7, k)) for k in (4, 2, 2, 2))
    batch = disc.step(z, u0, u1, w)
    for i in range(7):
        np.testing.assert_allclose(batch[i], disc.step(z[i], u0[i], u1[i], w[i]), rtol=1e-14, atol=0)


def test_valve_at_rest_means_no_air_force(mount, actuator):
    traj = Plant(mount, DT, actuator=actuator).simulate(_excitation(500))
    assert np.all(traj.p_a == actuator.p_atm)
    assert np.all(traj.F_air == 0.0)


def test_bad_arguments(mount, actuator):
    with pytest.raises(ConfigError, match="'dt'.*-1"):
        Plant(mount, -1.0)
    with pytest.raises(ConfigError, match="'dt'"):
        Plant(mount, float("nan"))
    with pytest.raises(ConfigError, match="needs an actuator"):
        Plant(mount, DT).simulate(np.zeros(10), u=np.zeros(10))
    with pytest.raises(ValueError, match="non-finite"):
        Plant(mount, DT).simulate(np.array([0.0, np.nan]))
    with pytest.raises(ValueError, match="shape"):
        Plant(mount, DT, actuator=actuator).simulate(np.zeros(10), u=np.zeros(9))


@pytest.mark.parametrize("dead_time", [0.0, 3e-4])
def test_compiled_plant_equals_the_numpy_reference_with_the_valve_switching(mount, actuator, dead_time):
    """The compiled step against an independent NumPy/Python writing of the same model
    (tests/reference_plant.py): valve switching, nonlinear aspects on, with a dead time.
    Both solve the chamber to the same tolerance (1e-9 p_atm), so they agree to about that."""
    from reference_plant import simulate_reference

    n = 3000
    x = 10 * _excitation(n, seed=5)
    u = _square(n, 40.0) * 0.8 + 0.1
    act = actuator.replace(dead_time=dead_time)
    nl = NonlinearParams.from_yaml("true")
    F = Plant(mount, DT, actuator=act, nonlinear=nl).simulate(x, u).F_T
    F_ref = simulate_reference(mount, DT, act, nl, x, u)
    assert np.ptp(F) > 1.0
    assert np.max(np.abs(F - F_ref)) <= 1e-8 * np.max(np.abs(F_ref))


def test_after_a_fault_every_signal_is_nan_not_uninitialised(mount, actuator):
    x = _excitation(400)
    x[5] = 1e308
    traj = Plant(mount, DT, actuator=actuator).simulate(x, u=_square(400, 25.0))
    assert np.all(np.isfinite(traj.F_T[:5]))
    for name in ("F_T", "p_a", "valve", "F_air"):
        assert np.all(np.isnan(getattr(traj, name)[7:])), name
