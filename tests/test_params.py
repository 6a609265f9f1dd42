"""Parameter files: the shipped configs, validation of bad input, name resolution, API."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest
import yaml

from mount_env.errors import ConfigError, MountEnvError
from mount_env.params import (
    ActuatorParams,
    MountParams,
    NonlinearParams,
    config_dir,
    load_yaml_mapping,
    shipped_configs,
)

ROOT = Path(__file__).resolve().parent.parent
NOMINAL = ROOT / "configs" / "mount" / "nominal.yaml"
PNEUMATIC = ROOT / "configs" / "actuator" / "pneumatic.yaml"
NL_OFF = ROOT / "configs" / "nonlinear" / "off.yaml"
NL_TRUE = ROOT / "configs" / "nonlinear" / "true.yaml"

MOUNT_KEYS = {"k_r", "k_p", "A_p", "A_1", "A_2", "m_1", "m_2", "c_1", "c_2", "k_1", "k_2"}

# docs/model.md, the nominal mount (configs/mount/nominal.yaml): k_p from the paper, the rest assumed.
NOMINAL_MOUNT = {
    "k_r": 1.0e5,
    "k_p": 19412.0,
    "A_p": 3.5e-3,
    "A_1": 7.85e-5,
    "A_2": 3.0e-4,
    "m_1": 3.4e-3,
    "m_2": 3.2e-3,
    "c_1": 0.08,
    "c_2": 0.30,
    "k_1": 3.1,
    "k_2": 175.0,
}


@pytest.fixture(autouse=True)
def _no_config_dir_override(monkeypatch):
    monkeypatch.delenv("MOUNT_ENV_CONFIG_DIR", raising=False)


# --------------------------------------------------------------------------- shipped files


def test_nominal_has_exactly_the_mount_keys_and_design_values():
    raw = yaml.safe_load(NOMINAL.read_text(encoding="utf-8"))
    assert set(raw) == MOUNT_KEYS
    m = MountParams.from_yaml(NOMINAL)
    assert set(m.to_dict()) == MOUNT_KEYS
    assert m.k_p == 19412.0
    for key, value in NOMINAL_MOUNT.items():
        assert getattr(m, key) == pytest.approx(value, rel=1e-12), key
        assert isinstance(getattr(m, key), float), key


def test_nominal_every_key_line_has_a_comment():
    keys_seen = set()
    for line in NOMINAL.read_text(encoding="utf-8").splitlines():
        stripped = line.strip()
        if not stripped or stripped.startswith("#"):
            continue
        match = re.match(r"^(\w+)\s*:\s*(\S+)\s+#\s*\S", line)
        assert match, f"key line without a comment: {line!r}"
        keys_seen.add(match.group(1))
    assert keys_seen == MOUNT_KEYS


def test_actuator_and_nonlinear_shipped_files_load():
    a = ActuatorParams.from_yaml(PNEUMATIC)
    assert a.p_atm == 101325.0 and a.p_vac == 40000.0 and a.p_vac < a.p_atm
    off = NonlinearParams.from_yaml(NL_OFF)
    true = NonlinearParams.from_yaml(NL_TRUE)
    assert off.active is False
    assert true.active is True
    assert true.orifice_turbulence is True and true.rubber_stiffening is True
    assert true.c_q1 == 0.2 and true.c_q2 == 0.5 and true.beta == 1.0e5
    # shipped names give the same objects
    assert ActuatorParams.from_yaml("pneumatic") == a
    assert NonlinearParams.from_yaml("off") == off
    assert NonlinearParams.from_yaml("true") == true


def test_shipped_config_names():
    assert config_dir().is_dir()
    assert shipped_configs("mount") == ["identified", "nominal"]
    assert shipped_configs("actuator") == ["pneumatic"]
    assert shipped_configs("nonlinear") == ["off", "true"]


# --------------------------------------------------------------------------- bad input


def _replace_line(text: str, key: str, new_line: str | None) -> str:
    """Replace the line of ``key`` by ``new_line`` (None: delete it)."""
    out, hits = [], 0
    for line in text.splitlines():
        if re.match(rf"^{re.escape(key)}\s*:", line):
            hits += 1
            if new_line is not None:
                out.append(new_line)
        else:
            out.append(line)
    assert hits == 1, key
    return "\n".join(out) + "\n"


# (id, file, key, replacement line or None to delete, text the message must name as the value)
BAD_CASES = [
    ("missing-key", NOMINAL, "k_p", None, None),
    ("negative", NOMINAL, "k_p", "k_p: -3.0", "-3.0"),
    ("zero", NOMINAL, "c_1", "c_1: 0.0", "0.0"),
    ("zero-int", NOMINAL, "m_2", "m_2: 0", "got 0,"),
    ("nan", NOMINAL, "k_p", "k_p: .nan", "nan"),
    ("inf", NOMINAL, "k_2", "k_2: .inf", "inf"),
    ("minus-inf", NOMINAL, "k_1", "k_1: -.inf", "-inf"),
    ("huge-int", NOMINAL, "k_r", "k_r: 1" + "0" * 400, "1000000000"),
    ("string", NOMINAL, "k_p", "k_p: abc", "'abc'"),
    ("bool-for-number", NOMINAL, "A_p", "A_p: true", "True"),
    ("list-for-number", NOMINAL, "A_1", "A_1: [1, 2]", "[1, 2]"),
    ("null", NOMINAL, "A_2", "A_2:", "None"),
    ("actuator-negative", PNEUMATIC, "V_a", "V_a: -2.0e-5", "-2e-05"),
    ("actuator-b-out-of-range", PNEUMATIC, "b", "b: 1.5", "1.5"),
    ("actuator-string", PNEUMATIC, "tau_v", "tau_v: fast", "'fast'"),
    ("nonlinear-number-for-bool", NL_TRUE, "orifice_turbulence", "orifice_turbulence: 1", "got 1,"),
    ("nonlinear-string-for-bool", NL_TRUE, "rubber_stiffening", "rubber_stiffening: on_off", "'on_off'"),
    ("nonlinear-negative", NL_TRUE, "beta", "beta: -1.0", "-1.0"),
]

CLASS_OF = {NOMINAL: MountParams, PNEUMATIC: ActuatorParams, NL_TRUE: NonlinearParams}


@pytest.mark.parametrize(
    "src, key, new_line, value_text", [c[1:] for c in BAD_CASES], ids=[c[0] for c in BAD_CASES]
)
def test_bad_value_raises_config_error_naming_file_key_value(tmp_path, src, key, new_line, value_text):
    bad = tmp_path / "bad.yaml"
    bad.write_text(_replace_line(src.read_text(encoding="utf-8"), key, new_line), encoding="utf-8")
    with pytest.raises(ConfigError) as info:
        CLASS_OF[src].from_yaml(bad)
    msg = str(info.value)
    assert str(bad) in msg
    assert repr(key) in msg
    if value_text is None:
        assert "missing" in msg
    else:
        assert value_text in msg
    assert "\n" not in msg


def test_unknown_key_names_file_key_and_value(tmp_path):
    bad = tmp_path / "extra.yaml"
    bad.write_text(NOMINAL.read_text(encoding="utf-8") + "k_x: 3.5  # N/m  not a parameter\n")
    with pytest.raises(ConfigError) as info:
        MountParams.from_yaml(bad)
    msg = str(info.value)
    assert str(bad) in msg and "'k_x'" in msg and "3.5" in msg and "unknown" in msg


def test_malformed_yaml(tmp_path):
    bad = tmp_path / "broken.yaml"
    bad.write_text("k_r: 1.0e+5\nk_p: [19412\nA_p: 3.5e-3\n", encoding="utf-8")
    with pytest.raises(ConfigError) as info:
        MountParams.from_yaml(bad)
    msg = str(info.value)
    assert "malformed" in msg.lower()
    assert str(bad) in msg


def test_missing_file(tmp_path):
    missing = tmp_path / "nope.yaml"
    with pytest.raises(ConfigError) as info:
        MountParams.from_yaml(missing)
    assert str(missing) in str(info.value)
    assert "not found" in str(info.value)


def test_list_instead_of_mapping(tmp_path):
    bad = tmp_path / "list.yaml"
    bad.write_text("- k_r: 1.0e+5\n- k_p: 19412.0\n", encoding="utf-8")
    with pytest.raises(ConfigError) as info:
        MountParams.from_yaml(bad)
    msg = str(info.value)
    assert str(bad) in msg and "mapping" in msg and "list" in msg


def test_from_mapping_rejects_a_non_mapping():
    with pytest.raises(ConfigError, match="mapping"):
        MountParams.from_mapping([1, 2, 3], "somewhere")


def test_exponent_without_dot_is_accepted(tmp_path):
    text = _replace_line(NOMINAL.read_text(encoding="utf-8"), "k_r", "k_r: 1e5  # N/m")
    assert yaml.safe_load(text)["k_r"] == "1e5"  # YAML 1.1 reads it as a string
    f = tmp_path / "exp.yaml"
    f.write_text(text, encoding="utf-8")
    m = MountParams.from_yaml(f)
    assert m.k_r == 1e5 and isinstance(m.k_r, float)


def test_numpy_scalars_are_numbers_and_are_stored_as_float():
    data = {**NOMINAL_MOUNT, "k_r": np.float32(1.0e5), "k_p": np.int64(19412), "c_1": np.float64(0.08)}
    m = MountParams.from_mapping(data)
    assert m == MountParams.from_mapping(NOMINAL_MOUNT)
    assert all(type(v) is float for v in m.to_dict().values())
    with pytest.raises(ConfigError, match="'k_p': got "):
        MountParams.from_mapping({**NOMINAL_MOUNT, "k_p": np.bool_(True)})
    with pytest.raises(ConfigError, match="'orifice_turbulence': got .*expected true or false"):
        NonlinearParams.from_mapping({"orifice_turbulence": np.int64(1)})
    assert NonlinearParams.from_mapping({"orifice_turbulence": np.bool_(True)}).orifice_turbulence is True


@pytest.mark.parametrize("p_vac", ["101325.0", "120000.0"])
def test_p_vac_not_below_p_atm_is_rejected(tmp_path, p_vac):
    f = tmp_path / "act.yaml"
    f.write_text(_replace_line(PNEUMATIC.read_text(encoding="utf-8"), "p_vac", f"p_vac: {p_vac}"))
    with pytest.raises(ConfigError) as info:
        ActuatorParams.from_yaml(f)
    msg = str(info.value)
    assert str(f) in msg and "'p_vac'" in msg and p_vac in msg and "p_atm" in msg


def test_config_error_hierarchy():
    assert issubclass(ConfigError, ValueError)
    assert issubclass(ConfigError, MountEnvError)
    with pytest.raises(ValueError):
        MountParams.from_mapping({**NOMINAL_MOUNT, "k_p": -1.0})
    with pytest.raises(MountEnvError):
        MountParams.from_mapping({**NOMINAL_MOUNT, "k_p": -1.0})


# --------------------------------------------------------------------------- sections, names


def test_mount_section_of_a_truth_file_loads(tmp_path):
    other = {**NOMINAL_MOUNT, "k_p": 25000.0}
    sidecar = {
        "mount": other,
        "actuator": ActuatorParams.from_yaml(PNEUMATIC).to_dict(),
        "nonlinear": NonlinearParams().to_dict(),
        "record": {"excitation": "idle", "rate": 10000.0},
    }
    f = tmp_path / "rec.truth.yaml"
    f.write_text("# truth\n" + yaml.safe_dump(sidecar, sort_keys=False), encoding="utf-8")
    m = MountParams.from_yaml(f)
    assert m == MountParams.from_mapping(other)
    assert m.k_p == 25000.0
    assert ActuatorParams.from_yaml(f) == ActuatorParams.from_yaml(PNEUMATIC)
    # a bad value inside the section names the file and the section
    sidecar["mount"]["c_2"] = -1.0
    f.write_text(yaml.safe_dump(sidecar), encoding="utf-8")
    with pytest.raises(ConfigError) as info:
        MountParams.from_yaml(f)
    assert str(f) in str(info.value) and "[mount]" in str(info.value) and "'c_2'" in str(info.value)


def test_shipped_name_works_from_any_cwd(tmp_path, monkeypatch):
    expected = MountParams.from_yaml(NOMINAL)
    monkeypatch.chdir(tmp_path)
    assert MountParams.from_yaml("nominal") == expected
    assert ActuatorParams.from_yaml("pneumatic") == ActuatorParams.from_yaml(PNEUMATIC)
    assert NonlinearParams.from_yaml("true").active is True


def test_unknown_shipped_name_lists_available_names(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(ConfigError) as info:
        MountParams.from_yaml("nomnal")
    msg = str(info.value)
    assert "nomnal" in msg and "nominal" in msg.replace("nomnal", "")
    with pytest.raises(ConfigError) as info:
        NonlinearParams.from_yaml("maybe")
    assert "off" in str(info.value) and "true" in str(info.value)


def test_path_like_name_that_does_not_exist_is_not_a_shipped_name(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(ConfigError, match="file not found"):
        MountParams.from_yaml("nominal.yaml")  # looks like a path; none in cwd


# --------------------------------------------------------------------------- API


def test_to_dict_from_mapping_round_trip():
    for obj in (
        MountParams.from_yaml(NOMINAL),
        ActuatorParams.from_yaml(PNEUMATIC),
        NonlinearParams.from_yaml(NL_TRUE),
    ):
        d = obj.to_dict()
        assert type(obj).from_mapping(d) == obj
        assert type(obj).from_mapping(yaml.safe_load(yaml.safe_dump(d))) == obj


def test_replace_validates():
    m = MountParams.from_yaml(NOMINAL)
    m2 = m.replace(k_p=2.0e4)
    assert m2.k_p == 2.0e4 and m.k_p == 19412.0
    assert {k: v for k, v in m2.to_dict().items() if k != "k_p"} == {
        k: v for k, v in m.to_dict().items() if k != "k_p"
    }
    with pytest.raises(ConfigError, match="'k_p'"):
        m.replace(k_p=-1)
    with pytest.raises(ConfigError, match="'k_p'"):
        m.replace(k_p=math.nan)
    with pytest.raises(ConfigError, match="unknown key"):
        m.replace(k_q=1.0)
    a = ActuatorParams.from_yaml(PNEUMATIC)
    with pytest.raises(ConfigError, match="p_vac"):
        a.replace(p_vac=2.0e5)


@pytest.mark.parametrize("text, fragment", [
    ("k_r: 1.0e5\nk_r: 2.0e5\n", "given twice"),
    ("a: &x [1, 2]\nb: *x\n", "aliases"),
    ("a: " + "[" * 200 + "]" * 200 + "\n", "nested deeper"),
    ("a: " + "[" * 100_000 + "]" * 100_000 + "\n", "nested deeper"),
])
def test_hostile_yaml_is_refused_in_one_line(tmp_path, text, fragment):
    """Duplicate keys, aliases (the alias bomb) and deep nesting: a ConfigError naming the
    file, at once, with no recursion error and no memory blow-up."""
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError, match=fragment) as err:
        load_yaml_mapping(path)
    assert str(path) in str(err.value) and "\n" not in str(err.value)


def test_a_lone_anchor_is_refused_with_its_line(tmp_path):
    """An anchor (``&g``) no alias uses is refused as aliases are: one line naming the file and line."""
    path = tmp_path / "bad.yaml"
    path.write_text("a: 1\ngamma: &g 0.9\n")
    with pytest.raises(ConfigError, match=r"YAML that a config may not use at line 2, column 8: anchors \(&g\)") as err:
        load_yaml_mapping(path)
    assert str(path) in str(err.value) and "\n" not in str(err.value)


@pytest.mark.parametrize("text, value", [
    ("1e5", 1e5), ("1.0e+5", 1e5), ("-.5", -0.5), ("017", "017"), ("0o17", "0o17"), ("0x1F", 31), ("-0", 0),
    ("0", 0), ("017.5", 17.5),
    (".inf", math.inf), ("-.Inf", -math.inf),
    ("7_50", "7_50"), ("12:30", "12:30"), ("0b11", "0b11"), ("1_0.5", "1_0.5"), ('"1.0"', "1.0"), ("!!str 1", "1"),
])
def test_numbers_resolve_by_yaml_1_2_core(tmp_path, text, value):
    """YAML 1.2 core numerals: 1e5 is a number; 1.1's 7_50, 12:30 (base 60), 0b11 are text (a number key
    refuses them), and so are 0o17 (text to 1.1) and 017 (15 to 1.1, 17 to 1.2). .nan is a float (the checks
    refuse it)."""
    path = tmp_path / "n.yaml"
    path.write_text(f"a: {text}\nb: .nan\n")
    data = load_yaml_mapping(path)
    assert data["a"] == value and type(data["a"]) is type(value)
    assert math.isnan(data["b"])


@pytest.mark.parametrize("text", ["!!int 7_50", "!!float 1_0.5", "!!int 12:30", "!!float 1:30", "!!int 017",
                                  "!!int 0b1"])
def test_a_yaml_1_1_numeral_under_an_explicit_tag_is_a_yaml_error(tmp_path, text):
    path = tmp_path / "n.yaml"
    path.write_text(f"a: {text}\n")
    with pytest.raises(ConfigError, match=r"n\.yaml: malformed YAML at line 1, column 4: cannot read"):
        load_yaml_mapping(path)


@pytest.mark.parametrize("line", ['k_p: "27000.0"', "k_p: '27000.0'", "k_p: !!str 27000", "k_p: 27_000"])
def test_text_for_a_number_in_a_file_is_refused_as_text(tmp_path, line):
    """A quoted number or !!str is text in YAML: a mount file and a partial (known) file refuse it, naming
    the file and the key; the same value given as text by a caller (from_text) is still read."""
    path = tmp_path / "m.yaml"
    path.write_text(re.sub(r"(?m)^k_p:.*$", line, NOMINAL.read_text()))
    with pytest.raises(ConfigError, match=r"m\.yaml: key 'k_p': got the text '27_?000(\.0)?', expected a finite"):
        MountParams.from_yaml(path)
    with pytest.raises(ConfigError, match=r"m\.yaml: key 'k_p': got the text"):
        MountParams.from_partial_yaml(path, required=("k_p",), defaults=MountParams.from_yaml("nominal"))
    assert MountParams.from_mapping({**MountParams.from_yaml("nominal").to_dict(), "k_p": "2.7e4"}).k_p == 2.7e4


def test_written_text_that_yaml_1_2_reads_as_a_number_is_quoted():
    from mount_env.params import StrictLoader, yaml_text

    data = {"a": "1e5", "b": "7_50", "c": "lin_1e-4", "d": 1e-5, "e": math.inf}
    text = yaml_text(data)
    assert "a: '1e5'" in text and "c: lin_1e-4" in text
    assert yaml.load(text, Loader=StrictLoader) == data == yaml.safe_load(text)


@pytest.mark.parametrize("section, fragment", [
    ("sigma:\n  k_p: .nan\n", "key 'sigma.k_p': got nan, expected a non-negative finite number (N/m)"),
    ("sigma:\n  c_1: .inf\n", "key 'sigma.c_1': got inf"),
    ("sigma:\n  c_1: -1.0\n", "key 'sigma.c_1': got -1.0"),
    ("sigma:\n  c_1: '0.1'\n", "key 'sigma.c_1': got the text '0.1'"),
    ("sigma:\n  k_r: 1.0\n", "key 'sigma.k_r': unknown parameter"),
    ("sigma: [1]\n", "key 'sigma': got [1], expected a mapping"),
])
def test_a_result_file_s_sigma_is_checked_wherever_the_mount_is_read(tmp_path, section, fragment):
    from mount_env.estimation.result import load_result

    path = tmp_path / "res.yaml"
    path.write_text(NOMINAL.read_text() + section)
    for read in (MountParams.from_yaml, load_result):
        with pytest.raises(ConfigError) as err:
            read(path)
        assert str(err.value).startswith(f"{path}: ") and fragment in str(err.value), str(err.value)


def test_a_huge_config_file_is_refused_before_reading_it(tmp_path):
    from mount_env.params import YAML_MAX_BYTES

    path = tmp_path / "big.yaml"
    path.write_text("a: 1\n" + "#" * (YAML_MAX_BYTES + 1))
    with pytest.raises(ConfigError, match="at most"):
        load_yaml_mapping(path)


@pytest.mark.parametrize("text", ["yes", "no", "on", "off", "Yes", "y"])
def test_yaml_1_1_booleans_are_text_where_a_flag_is_due(tmp_path, text):
    """Found by round r6: ``orifice_turbulence: yes`` loaded as true (YAML 1.1); YAML 1.2 has
    only true/false, and a flag refuses anything else naming the file and key."""
    from mount_env.params import NonlinearParams

    f = tmp_path / "n.yaml"
    f.write_text(f"orifice_turbulence: {text}\nrubber_stiffening: false\nc_q1: 0.0\nc_q2: 0.0\nbeta: 0.0\n")
    with pytest.raises(ConfigError, match=f"n.yaml: key 'orifice_turbulence': got '{text}', expected true or false"):
        NonlinearParams.from_yaml(f)
    f.write_text("orifice_turbulence: True\nrubber_stiffening: FALSE\nc_q1: 0.0\nc_q2: 0.0\nbeta: 0.0\n")
    assert NonlinearParams.from_yaml(f).orifice_turbulence is True


def test_a_nonlinear_file_names_every_key(tmp_path):
    """Found by round r7: a file holding only ``c_q1: 0.2`` loaded with the turbulence off by
    default, the coefficient ignored without a word. A file names all five keys (the Python
    API keeps its defaults)."""
    from mount_env.params import NonlinearParams

    f = tmp_path / "n.yaml"
    f.write_text("c_q1: 0.2\n")
    with pytest.raises(ConfigError, match="n.yaml: missing key 'orifice_turbulence'"):
        NonlinearParams.from_yaml(f)
    assert NonlinearParams.from_mapping({"c_q1": 0.0}).orifice_turbulence is False
    assert NonlinearParams.from_yaml("true").active
