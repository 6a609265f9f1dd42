"""The python-control systems of mount_env.linear_systems: the mount's A(s), B(s) and state
space against the model's own frequency response, and the linearised valve -> force path
against the secondary path measured on the environment."""

from __future__ import annotations

import sys

import numpy as np
import pytest

from mount_env import linear_systems as ls
from mount_env.errors import ConfigError
from mount_env.model import LinearMount, dynamic_stiffness, transfer_A, transfer_B
from mount_env.params import ActuatorParams, MountParams

try:
    import control as ct
except ImportError:  # the [control] extra is not installed: only what needs no python-control runs
    ct = None
needs_control = pytest.mark.skipif(ct is None, reason="python-control is not installed (the [control] extra)")

F_GRID = np.geomspace(0.1, 500.0, 200)


def _response(sys_, f):
    return np.asarray(sys_(2j * np.pi * np.asarray(f, dtype=float)))


def _rel(a, b):
    return float(np.max(np.abs(a - b) / np.abs(b)))


@needs_control
@pytest.mark.parametrize("name", ["nominal", "identified"])
def test_A_and_B_are_the_models_own_frequency_response(name):
    p = MountParams.from_yaml(name)
    A, B = ls.tf_A(p), ls.tf_B(name)  # an object or a shipped name
    H_A = _response(A, F_GRID)
    # What `mount-env stiffness` prints: |A| and the loss angle, from mount_env.model.
    K, loss = dynamic_stiffness(p, F_GRID)
    assert _rel(np.abs(H_A), K) < 1e-9
    assert np.max(np.abs(np.degrees(np.angle(H_A)) - loss)) < 1e-7
    assert _rel(H_A, transfer_A(p, F_GRID)) < 1e-9
    assert _rel(_response(B, F_GRID), transfer_B(p, F_GRID)) < 1e-9
    assert (A.input_labels, A.output_labels, B.input_labels) == (["x"], ["F_T"], ["F_air"])
    assert ct.dcgain(B) > 0  # the package's sign of B (docs/model.md)


@needs_control
def test_the_state_space_is_the_linear_mount_with_both_inputs():
    p = MountParams.from_yaml("identified")
    G = ls.ss_mount(p)
    assert G.input_labels == ["x", "F_air"] and G.output_labels == ["F_T"] and G.nstates == 4
    H = np.asarray(G(2j * np.pi * F_GRID))  # (outputs, inputs, frequencies)
    H_x, H_air = LinearMount.from_params(p).frequency_response(F_GRID)
    assert _rel(H[0, 0], H_x) < 1e-9 and _rel(H[0, 1], H_air) < 1e-9


@needs_control
def test_the_operating_point_is_the_chambers_equilibrium():
    from mount_env.actuator import chamber_pressure_rate

    a = ActuatorParams.from_yaml("pneumatic")
    op = ls.valve_operating_point(a, 0.5)
    assert a.p_vac < op.p_a < a.p_atm
    assert abs(float(chamber_pressure_rate(op.p_a, 0.5, a))) < 1e-3  # Pa/s, against rates of 1e6
    assert op.F_air == pytest.approx(a.A_a * (a.p_atm - op.p_a))
    # the slopes against central differences of the nonlinear rate
    h = 1.0
    g_p = float(chamber_pressure_rate(op.p_a + h, 0.5, a) - chamber_pressure_rate(op.p_a - h, 0.5, a)) / (2 * h)
    g_s = float(chamber_pressure_rate(op.p_a, 0.5 + 1e-4, a) - chamber_pressure_rate(op.p_a, 0.5 - 1e-4, a)) / 2e-4
    assert op.rate_slope == pytest.approx(g_p, rel=1e-6) and op.rate_slope < 0
    assert op.rate_per_valve == pytest.approx(g_s, rel=1e-9) and op.rate_per_valve < 0
    # more valve opening: lower pressure, more force; near the end stops the chamber follows its
    # source closely (a short time constant, little small-signal gain), in between it is slowest
    ops = [ls.valve_operating_point(a, u) for u in (0.01, 0.25, 0.5, 0.75, 0.99)]
    assert all(o1.p_a > o2.p_a and o1.F_air < o2.F_air for o1, o2 in zip(ops, ops[1:], strict=False))
    tau = [o.tau_chamber for o in ops]
    assert tau[0] < 0.002 and tau[-1] < 0.002 and tau[2] == max(tau) and 0.01 < tau[2] < 0.1
    H = ls.tf_chamber(a, 0.5)
    assert ct.dcgain(H) == pytest.approx(op.static_gain) and op.static_gain > 0


# The linearised path against the secondary path measured on the environment
# (agents.secondary_path: command u0 + d sin / cos at the drive frequency, d = 0.05, Fourier fit).
#
# Measured at u0 = 0.5 (control rate 1 kHz, 5 simulation steps per control step): gain ratio
# 0.9968 at 25 Hz and 0.9938 at 50 Hz, phase +0.87 deg and +1.76 deg. The residual is the
# discretisation, not the chamber's nonlinearity: it does not change with the amplitude
# (d = 0.02 and 0.1 agree with d = 0.05 to 1e-4 in gain and 0.005 deg), the phase lead is
# half a simulation step (backward Euler takes the valve position at the step's end:
# 360 f dt_sim / 2 = 1.8 deg at 50 Hz) and the gain loss is mostly the command's zero-order
# hold over a control step (1 - sinc(f / 1 kHz) = 0.4 % at 50 Hz); both shrink with the steps
# (test below). The bound: 2 % in gain and 4 deg in phase, about twice the residual. It fails
# on a wrong sign (180 deg), a missing valve lag (17 deg and 4.6 % at 25 Hz, 32 deg and 15 %
# at 50 Hz), a missing chamber lag or a missing 1 ms dead time (18 deg at 50 Hz); the test
# checks that it would.
GAIN_TOL = 0.02
PHASE_TOL_DEG = 4.0


def _agrees(S: complex, H: complex) -> bool:
    r = S / H
    return abs(abs(r) - 1.0) < GAIN_TOL and abs(np.degrees(np.angle(r))) < PHASE_TOL_DEG


def _measured(f, u0=0.5, **env_kwargs):
    from agents.secondary_path import secondary_path

    return secondary_path(f, u0, **env_kwargs)


@needs_control
@pytest.mark.parametrize("f", [25.0, 50.0])
def test_valve_force_path_agrees_with_the_measured_secondary_path(f):
    H = ls.tf_valve_force("identified", "pneumatic", 0.5)  # the env's model and actuator
    assert H.input_labels == ["u"] and H.output_labels == ["F_T"]
    S, h = _measured(f), complex(_response(H, f))
    assert _agrees(S, h), (abs(S / h), np.degrees(np.angle(S / h)))
    # ... and the bound would catch the usual mistakes
    a = ActuatorParams.from_yaml("pneumatic")
    no_lag = ls.tf_B("identified") * ls.tf_chamber(a, 0.5)
    static_chamber = ls.tf_B("identified") * ls.tf_valve_lag(a) * ct.dcgain(ls.tf_chamber(a, 0.5))
    for wrong in (-h, complex(_response(no_lag, f)), complex(_response(static_chamber, f))):
        assert not _agrees(S, wrong)


@needs_control
def test_the_residual_is_the_discretisation_and_shrinks_with_the_steps():
    H = ls.tf_valve_force()
    coarse = _measured(50.0) / complex(_response(H, 50.0))
    fine = _measured(50.0, control_rate=4000.0) / complex(_response(H, 50.0))  # dt_sim 0.2 ms -> 0.05 ms
    assert abs(abs(fine) - 1.0) < abs(abs(coarse) - 1.0) / 3
    assert abs(np.angle(fine)) < abs(np.angle(coarse)) / 3


@needs_control
def test_the_dead_time_enters_as_a_pade_approximation():
    a = ActuatorParams.from_yaml("pneumatic").replace(dead_time=1e-3)  # 5 simulation steps of the env
    S = _measured(50.0, actuator=a)
    with_delay = complex(_response(ls.tf_valve_force("identified", a, 0.5, pade_order=3), 50.0))
    without = complex(_response(ls.tf_valve_force("identified", a, 0.5, pade_order=None), 50.0))
    assert _agrees(S, with_delay) and not _agrees(S, without)
    # no dead time: the Pade order changes nothing
    assert ls.tf_valve_force(pade_order=5).den[0][0].size == ls.tf_valve_force(pade_order=None).den[0][0].size


@needs_control
@pytest.mark.parametrize("bad", [float("nan"), float("inf"), -0.1, 0.0, 1.0, 1.5, "0.5", True, None, [0.5]])
def test_a_bad_u0_is_refused_naming_it(bad):
    with pytest.raises(ConfigError, match="'u0'"):
        ls.valve_operating_point("pneumatic", bad)
    with pytest.raises(ConfigError, match="'u0'"):
        ls.tf_valve_force(u0=bad)


@needs_control
@pytest.mark.parametrize("bad", [0, -1, 11, 2.0, float("nan"), "3", True])
def test_a_bad_pade_order_is_refused_naming_it(bad):
    with pytest.raises(ConfigError, match="'pade_order'"):
        ls.tf_valve_force(pade_order=bad)


@needs_control
@pytest.mark.parametrize("bad", [3, None, "", float("nan"), ["nominal"]])
def test_a_bad_mount_or_actuator_is_refused_naming_it(bad):
    for fn in (ls.tf_A, ls.tf_B, ls.ss_mount):
        with pytest.raises(ConfigError, match="'mount'"):
            fn(bad)
    with pytest.raises(ConfigError, match="'mount'"):
        ls.tf_valve_force(mount=bad)
    for fn in (ls.valve_operating_point, ls.tf_valve_lag, ls.tf_chamber):
        with pytest.raises(ConfigError, match="'actuator'"):
            fn(bad)
    with pytest.raises(ConfigError, match="'actuator'"):
        ls.tf_valve_force(actuator=bad)
    with pytest.raises(ConfigError, match="no shipped actuator config"):
        ls.tf_valve_force(actuator="nominal")  # a mount's name is not an actuator's


def test_without_python_control_the_error_names_the_extra(monkeypatch):
    monkeypatch.setitem(sys.modules, "control", None)  # import control now raises ImportError
    with pytest.raises(ImportError, match=r"\[control\]"):
        ls.tf_A()
    # building the operating point needs no python-control
    assert ls.valve_operating_point().u0 == 0.5


@needs_control
def test_the_example_in_the_docs_runs_and_prints_what_it_says():
    import re
    from pathlib import Path

    text = (Path(__file__).resolve().parents[1] / "docs" / "control.md").read_text(encoding="utf-8")
    section = text.split("### Linear systems for control design", 1)[1].split("\n## ", 1)[0]
    (code,) = re.findall(r"```python\n(.*?)\n```", section, flags=re.S)
    scope: dict = {}
    exec(code, scope)
    S = scope["S"]
    assert f"({S.real:.1f}{S.imag:+.1f}j)" in code
    assert f"{abs(S):.1f} N" in code and f"{np.degrees(np.angle(S)):.1f} deg" in code
