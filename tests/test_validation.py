"""One validation mechanism: field specs, their messages, and hostile input to every field of
EnvConfig and RigSettings."""

from __future__ import annotations

import argparse
import dataclasses
import math
from dataclasses import dataclass

import numpy as np
import pytest

from mount_env.envs.config import EnvConfig
from mount_env.errors import ConfigError
from mount_env.params import MountParams
from mount_env.rig import RigSettings
from mount_env.validation import (
    arg_type,
    check_value,
    choice,
    describe,
    field_spec,
    integer,
    nonnegative,
    number,
    positive,
    shown,
    spec_field,
    validate_dataclass,
)

NAN, INF = math.nan, math.inf
HUGE_INT = 10**400  # too large for a float: not finite

# --------------------------------------------------------------------------- the mechanism


def test_check_value_message_names_source_key_value_and_expectation():
    with pytest.raises(ConfigError) as info:
        check_value("somewhere.yaml", "k_p", -3.0, positive("N/m", "bulge stiffness"), label="key")
    assert str(info.value) == "somewhere.yaml: key 'k_p': got -3.0, expected a positive finite number (N/m)"
    with pytest.raises(ConfigError) as info:
        check_value("HydroMount", "sim_multiple", 2.5, integer("1", "steps", low=1))
    assert str(info.value) == "HydroMount: argument 'sim_multiple': got 2.5, expected a whole number >= 1"


@pytest.mark.parametrize(
    "spec, text",
    [
        (positive("Hz", ""), "a positive finite number (Hz)"),
        (nonnegative("1", ""), "a non-negative finite number"),
        (number("1", "", low=0, high=1, low_open=True, high_open=True), "a number strictly between 0 and 1"),
        (number("1", "", low=0, high=1, high_open=True), "a finite number in [0, 1)"),
        (number("dB", "", inf=True), "a number or inf (dB)"),
        (integer("1", "", low=2), "a whole number >= 2"),
        (positive("s", "", optional=True), "None or a positive finite number (s)"),
        (choice("", ("a", "b", "c")), "'a', 'b' or 'c'"),
        (choice("", ("a", "b"), optional=True), "None, 'a' or 'b'"),
        (number("rad", "", low=0, expected="a phase"), "a phase (rad)"),
    ],
)
def test_expected_text_is_made_from_the_spec(spec, text):
    assert spec.expected_text == text


@pytest.mark.parametrize("value", [np.float32(1000.0), np.float64(1000.0), np.int64(1000), np.int8(100), 1000])
def test_numpy_and_python_numbers_are_accepted_and_stored_as_float(value):
    out = check_value("s", "x", value, positive("Hz", ""))
    assert type(out) is float and out == float(value)


@pytest.mark.parametrize("value", [np.int64(5), np.uint8(5), 5])
def test_whole_numbers_are_stored_as_int(value):
    out = check_value("s", "n", value, integer("1", "", low=1))
    assert type(out) is int and out == 5


@pytest.mark.parametrize("value", [True, False, np.bool_(True)])
def test_bool_is_not_a_number(value):
    for spec in (nonnegative("1", ""), integer("1", "", low=0)):
        with pytest.raises(ConfigError, match=f"got {value!r}"):
            check_value("s", "x", value, spec)


def test_text_numbers_only_where_asked_for():
    spec = positive("N/m", "")
    assert check_value("f.yaml", "k", "1e5", spec, label="key", from_text=True) == 1e5
    with pytest.raises(ConfigError, match="got '1e5'"):
        check_value("HydroMount", "k", "1e5", spec)
    with pytest.raises(ConfigError, match="got 'inf'"):
        check_value("f.yaml", "k", "inf", spec, from_text=True)
    assert check_value("s", "snr", " inf ", number("dB", "", inf=True), from_text=True) == INF


def test_validate_dataclass_stores_checked_values_on_a_frozen_dataclass():
    @dataclass(frozen=True)
    class Settings:
        rate: float = spec_field(positive("Hz", "sample rate"), 1000.0)
        seed: int = spec_field(integer("1", "noise seed", low=0), 0)
        note: str = "no spec: not checked"

        def __post_init__(self):
            validate_dataclass(self, "settings")

    s = Settings(rate=np.float32(500.0), seed=np.int64(3), note=None)
    assert (type(s.rate), type(s.seed), s.note) == (float, int, None)
    with pytest.raises(ConfigError, match="settings: argument 'seed': got True"):
        Settings(seed=True)
    assert describe(s) == [("rate", 500.0, "Hz", "sample rate"), ("seed", 3, "1", "noise seed")]
    assert field_spec(Settings, "rate").unit == "Hz"


def test_arg_type_refuses_with_the_library_words():
    spec = field_spec(RigSettings, "preload")
    parse = arg_type(spec)
    assert parse("800") == 800.0 and parse("1e3") == 1000.0
    for text in ("-1", "nan", "inf", "heavy", "", "1_000"):
        with pytest.raises(argparse.ArgumentTypeError) as info:
            parse(text)
        assert str(info.value) == f"got {text!r}, expected {spec.expected_text}"
        with pytest.raises(ConfigError) as info:
            check_value("rig", "preload", text, spec, from_text=True)
        assert str(info.value) == f"rig: argument 'preload': got {text!r}, expected {spec.expected_text}"
    count = arg_type(integer("1", "", low=1))
    assert count("3") == 3
    for text in ("0", "2.5", "3.0", "1e3", "three"):
        with pytest.raises(argparse.ArgumentTypeError, match="a whole number >= 1"):
            count(text)


# --------------------------------------------------------------------------- hostile input

# Bad values by what a field takes; each must be refused naming the field and the value.
WRONG_TYPES = ["1.0", [1.0], True, np.bool_(False), None]
POSITIVE = [NAN, INF, -INF, 0.0, -1.0, HUGE_INT, *WRONG_TYPES]
NONNEGATIVE = [NAN, INF, -INF, -1e-12, -1.0, -HUGE_INT, *WRONG_TYPES]
FRACTION = [NAN, INF, -0.1, 1.0 + 1e-9, 1e300, *WRONG_TYPES]
COUNT = [0, -1, 2.5, 5.0, np.float64(5.0), NAN, INF, "5", [5], True, None]
SEED = [-1, 1.5, 0.0, NAN, INF, "0", [0], True, None]
NAMES = [1, 1.5, True, ["idle"], b"idle", None, "", "  "]
OPTIONAL_NAMES = [1, 1.5, True, ["idle"], b"idle", ""]
OPTIONAL_CHOICES = ["", "Sigma", 1, True, ["sigma"]]

ENV_BAD = {
    "scenario": [v for v in NAMES if v != ["idle"]],  # a list is several scenarios (tests/test_episodes.py)
    "plant": NAMES,
    "model": OPTIONAL_NAMES,
    "params": OPTIONAL_NAMES,
    "actuator": NAMES,
    "nonlinear": OPTIONAL_NAMES,
    "action_type": ["Continuous", "discrete", 0, True, None],
    "observer": ["Joint", "state", "", 3, True, None],
    "control_rate": POSITIVE,
    "sim_multiple": COUNT,
    "reward_lambda": NONNEGATIVE,
    "reward_tau": NONNEGATIVE,
    "preroll_command": FRACTION,
    "sensor_sigma_x": [*NONNEGATIVE, 1e300, 0.011],  # beyond 1 cm, 10 kN, 1 bar: no sensor
    "sensor_sigma_F": [*NONNEGATIVE, 1e300, 1.1e4],
    "sensor_sigma_p": [*NONNEGATIVE, 1e300, 1.1e5],
    "randomize": OPTIONAL_CHOICES,
    "randomize_scale": NONNEGATIVE,
    "randomize_nonlinear": [NAN, INF, -1.0, 100.5, 1e300, *WRONG_TYPES],
    "randomize_actuator": [NAN, INF, -0.1, 0.51, 1e300, *WRONG_TYPES],
}
RIG_BAD = {
    "excitation": ["sine", "Idle", "", 0, True, None],
    "duration": POSITIVE,
    "rate": POSITIVE,
    "snr_db": [NAN, -INF, HUGE_INT, -7000.0, 1e6, -40.5, -100.0, 300.5, *WRONG_TYPES],
    "seed": SEED,
    "preload": NONNEGATIVE,
    "preroll": NONNEGATIVE,
}
CASES = [("HydroMount", EnvConfig, k, v) for k, vs in ENV_BAD.items() for v in vs]
CASES += [("rig", RigSettings, k, v) for k, vs in RIG_BAD.items() for v in vs]


def _id(case):
    source, cls, key, value = case
    text = repr(value)
    return f"{cls.__name__}.{key}={text[:12]}"


@pytest.mark.parametrize("source, cls, key, value", CASES, ids=[_id(c) for c in CASES])
def test_every_field_refuses_hostile_values(source, cls, key, value):
    with pytest.raises(ConfigError) as info:
        cls(**{key: value})
    msg = str(info.value)
    assert msg.startswith(f"{source}: argument {key!r}: got {shown(value)}, expected ")
    assert "\n" not in msg


# randomize_ranges is read with randomize="ranges": (value, text the message must hold)
RANGES_BAD = [
    (None, "got None"),
    ({}, "got {}"),
    ([("k_p", 0.1)], "got [('k_p', 0.1)]"),
    ("k_p=0.1", "got 'k_p=0.1'"),
    ({"k_q": 0.1}, "'k_q'"),
    ({1: 0.1}, "got unknown key 1"),
    ({"k_p": 1.0}, "'k_p': got 1.0"),
    ({"k_p": -0.1}, "'k_p': got -0.1"),
    ({"k_p": NAN}, "'k_p': got nan"),
    ({"k_p": INF}, "'k_p': got inf"),
    ({"k_p": 1e300}, "'k_p': got 1e+300"),
    ({"k_p": True}, "'k_p': got True"),
    ({"k_p": "0.1"}, "'k_p': got '0.1'"),
    ({"k_p": None}, "'k_p': got None"),
    ({"k_p": 0.1, "c_1": [0.1]}, "'c_1': got [0.1]"),
]


@pytest.mark.parametrize("value, fragment", RANGES_BAD, ids=[repr(v)[:16] for v, _ in RANGES_BAD])
def test_randomize_ranges_refuses_hostile_values(value, fragment):
    with pytest.raises(ConfigError) as info:
        EnvConfig(randomize="ranges", randomize_ranges=value)
    msg = str(info.value)
    assert msg.startswith("HydroMount: argument 'randomize_ranges': ") and fragment in msg, msg


def test_every_validated_field_has_hostile_cases_and_a_documented_spec():
    for cls, bad in ((EnvConfig, {**ENV_BAD, "randomize_ranges": RANGES_BAD}), (RigSettings, RIG_BAD)):
        specs = {f.name: f.metadata.get("spec") for f in dataclasses.fields(cls)}
        assert set(bad) == set(specs), cls
        for key, spec in specs.items():
            assert spec is not None and spec.doc and spec.unit, (cls, key)


def test_randomize_ranges_is_only_read_with_ranges():
    assert EnvConfig(randomize=None, randomize_ranges="ignored").randomize_ranges == "ignored"
    cfg = EnvConfig(randomize="ranges", randomize_ranges={"k_p": np.float32(0.25), "c_1": 0})
    assert cfg.randomize_ranges == {"k_p": 0.25, "c_1": 0.0}
    assert all(type(v) is float for v in cfg.randomize_ranges.values())
    assert set(field_spec(EnvConfig, "randomize_ranges").keys) == set(MountParams.UNKNOWN + MountParams.KNOWN)


def test_good_values_at_the_edges_are_accepted_and_made_plain():
    cfg = EnvConfig(
        control_rate=np.float32(1000.0), sim_multiple=np.int64(5), reward_lambda=0, reward_tau=np.float64(0.0),
        preroll_command=np.float32(1.0), sensor_sigma_x=0.0, randomize_scale=np.int64(2),
    )
    assert (cfg.control_rate, cfg.sim_multiple, cfg.preroll_command, cfg.randomize_scale) == (1000.0, 5, 1.0, 2.0)
    for key in ("control_rate", "reward_lambda", "reward_tau", "preroll_command", "randomize_scale"):
        assert type(getattr(cfg, key)) is float, key
    assert type(cfg.sim_multiple) is int
    assert EnvConfig() == EnvConfig(**{f.name: f.default for f in dataclasses.fields(EnvConfig)})
    s = RigSettings(duration=np.float32(0.5), rate=np.int64(2000), snr_db=INF, seed=np.int64(2**40), preload=0)
    assert (type(s.duration), type(s.rate), type(s.seed), type(s.preload)) == (float, float, int, float)
    assert RigSettings(snr_db=-20.0).snr_db == -20.0


def test_cross_field_checks_stay():
    with pytest.raises(ConfigError, match="'preroll_command': got 0.5, expected 0 for the on/off"):
        EnvConfig(action_type="onoff", preroll_command=0.5)
    with pytest.raises(ConfigError, match="--duration: got 0.001 s, 1 samples"):
        RigSettings(duration=1e-3, rate=1000.0)


def test_specs_document_the_fields():
    rows = {r[0]: r for r in EnvConfig().describe()}
    assert rows["control_rate"][1:3] == (1000.0, "Hz")
    assert rows["reward_tau"][2] == "s" and "running mean" in rows["reward_tau"][3]
    assert [r[0] for r in RigSettings().describe()] == [f.name for f in dataclasses.fields(RigSettings)]
    assert dict((r[0], r[2]) for r in RigSettings().describe())["snr_db"] == "dB"
