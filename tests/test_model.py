"""The linear mount (paper Eqs. 1-9): state space, coefficient form, closed forms."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from mount_env.model import (
    LinearMount,
    closed_form_A,
    closed_form_B,
    coefficients,
    dynamic_stiffness,
    static_stiffness,
    transfer_A,
    transfer_B,
)
from mount_env.params import MountParams
from mount_env.plant import Plant

F_GRID = np.geomspace(0.1, 500.0, 200)


@pytest.fixture(scope="module")
def nominal() -> MountParams:
    return MountParams.from_yaml("nominal")


def _rel(a, b):
    return np.max(np.abs(a - b) / np.abs(b))


def test_state_space_equals_eq9_coefficient_form(nominal):
    H_x, H_air = LinearMount.from_params(nominal).frequency_response(F_GRID)
    assert _rel(H_x, transfer_A(nominal, F_GRID)) < 1e-9
    assert _rel(H_air, transfer_B(nominal, F_GRID)) < 1e-9


# Each parameter log-uniform within a factor 10 of nominal: all positive, so all valid.
_factor = st.floats(min_value=-1.0, max_value=1.0, allow_nan=False)


@st.composite
def mount_params(draw):
    base = MountParams.from_yaml("nominal").to_dict()
    return MountParams.from_mapping({k: v * 10.0 ** draw(_factor) for k, v in base.items()})


@settings(max_examples=60, deadline=None)
@given(p=mount_params())
def test_state_space_equals_eq9_for_random_valid_parameters(p):
    H_x, H_air = LinearMount.from_params(p).frequency_response(F_GRID)
    assert _rel(H_x, transfer_A(p, F_GRID)) < 1e-9
    assert _rel(H_air, transfer_B(p, F_GRID)) < 1e-9


@settings(max_examples=60, deadline=None)
@given(p=mount_params())
def test_eq9_coefficients_equal_independent_closed_form(p):
    # docs/model.md closed forms, derived without the coefficient expansion.
    assert _rel(transfer_A(p, F_GRID), closed_form_A(p, F_GRID)) < 1e-9
    assert _rel(transfer_B(p, F_GRID), closed_form_B(p, F_GRID)) < 1e-9


def test_paper_coefficient_d0_and_high_frequency_limit(nominal):
    c = coefficients(nominal)
    p = nominal
    assert c["b0"] == p.k_r + p.k_p
    assert c["d0"] == pytest.approx(p.A_2 * p.k_p / (p.m_2 * p.A_p))
    # A(inf) = k_r + k_p; B(s) ~ d0 / s^2 -> 0.
    assert transfer_A(p, 1e6) == pytest.approx(p.k_r + p.k_p, rel=1e-6)
    s = 2j * np.pi * 1e6
    assert transfer_B(p, 1e6) * s**2 == pytest.approx(c["d0"], rel=1e-4)


def test_sign_convention_of_B_is_plus(nominal):
    """F_T = A X + B F_air: a static air force raises F_T by B(0) F_air, B(0) > 0."""
    assert np.real(transfer_B(nominal, 0.0)) > 0
    lm = LinearMount.from_params(nominal)
    z_ss = np.linalg.solve(lm.A, -lm.B[:, 1])  # steady state for F_air = 1 N, x = 0
    F_ss = (lm.C @ z_ss + lm.D[0, 1])[0]
    assert F_ss == pytest.approx(np.real(transfer_B(nominal, 0.0)), rel=1e-12)


def test_notch_and_resonances(nominal):
    # Without damping, |A| = k_r exactly where D_1 = 0, i.e. at f = sqrt(k_1/m_1)/(2 pi).
    p = nominal.replace(c_1=1e-9, c_2=1e-9)
    f_notch = np.sqrt(p.k_1 / p.m_1) / (2 * np.pi)
    assert abs(transfer_A(p, f_notch)) == pytest.approx(p.k_r, rel=1e-6)
    # Undamped resonances: the slugs couple through the upper chamber, stiffness matrix
    # K_ij = k_i delta_ij + k_p A_i A_j / A_p^2 (from Eqs. 2-5 with x = 0), masses m_i.
    A = np.array([p.A_1, p.A_2])
    K = np.diag([p.k_1, p.k_2]) + p.k_p * np.outer(A, A) / p.A_p**2
    w_modes = np.sqrt(np.sort(np.linalg.eigvals(np.linalg.solve(np.diag([p.m_1, p.m_2]), K)).real))
    poles = np.linalg.eigvals(LinearMount.from_params(p).A)
    w_poles = np.sort(np.abs(poles.imag))[::2]
    np.testing.assert_allclose(w_poles, w_modes, rtol=1e-6)


def test_nominal_matches_design_figures(nominal):
    f = np.linspace(0.0, 200.0, 4001)
    K, loss = dynamic_stiffness(nominal, f)
    assert K.min() == pytest.approx(101.5e3, rel=0.005)
    assert K.max() == pytest.approx(134e3, rel=0.005)
    assert f[np.argmax(K)] == pytest.approx(56.0, abs=1.0)
    assert loss.max() == pytest.approx(15.0, abs=0.1)
    assert 800.0 / static_stiffness(nominal) == pytest.approx(7.7e-3, rel=0.01)
    assert abs(transfer_A(nominal, 25.0)) * 1e-4 == pytest.approx(10.9, rel=0.01)
    assert abs(transfer_B(nominal, 25.0)) == pytest.approx(7.18, rel=0.001)


def _sine_fit(t, y, f):
    M = np.column_stack([np.sin(2 * np.pi * f * t), np.cos(2 * np.pi * f * t), np.ones_like(t)])
    a, b, _ = np.linalg.lstsq(M, y, rcond=None)[0]
    return np.hypot(a, b), np.arctan2(b, a)


def test_time_domain_steady_state_matches_A_at_25_hz(nominal):
    f, amp, dt = 25.0, 1e-4, 1e-4
    plant = Plant(nominal, dt)
    t = np.arange(int(1.0 / dt)) * dt
    traj = plant.simulate(amp * np.sin(2 * np.pi * f * t))
    last = t >= 0.6  # ten whole periods, after the transients (slowest ~0.09 s) died out
    a_F, ph_F = _sine_fit(t[last], traj.F_T[last], f)
    H = transfer_A(nominal, f)
    assert a_F / amp == pytest.approx(abs(H), rel=0.005)
    assert np.degrees(ph_F) == pytest.approx(np.degrees(np.angle(H)), abs=0.5)
    # The discretisation is exact for piecewise-linear x: far tighter than the 0.5 % asked.
    assert abs(a_F / amp / abs(H) - 1) < 1e-4
