"""The ``mount-env`` command: in-process through ``main``, end to end through subprocesses."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml
from cli_run import run

from mount_env.cli import main
from mount_env.model import dynamic_stiffness
from mount_env.params import ActuatorParams, MountParams
from mount_env.records import read_record

ROOT = Path(__file__).resolve().parent.parent
NOMINAL = ROOT / "configs" / "mount" / "nominal.yaml"
HEADER = "t,x,F_T,p_a,u,x_1,x_2"
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
CONSOLE_SCRIPT = Path(sys.executable).parent / "mount-env"


@pytest.fixture(autouse=True)
def _no_config_dir_override(monkeypatch):
    monkeypatch.delenv("MOUNT_ENV_CONFIG_DIR", raising=False)


def _sub_env():
    env = dict(os.environ)
    env.pop("MOUNT_ENV_CONFIG_DIR", None)
    return env


def run_module(args, cwd):
    return subprocess.run(
        [sys.executable, "-m", "mount_env.cli", *map(str, args)],
        cwd=cwd, capture_output=True, text=True, timeout=120, env=_sub_env(),
    )


def _mutated_nominal(path: Path, key: str, line: str | None) -> Path:
    out = []
    for old in NOMINAL.read_text(encoding="utf-8").splitlines():
        if old.startswith(f"{key}:"):
            if line is not None:
                out.append(line)
        else:
            out.append(old)
    path.write_text("\n".join(out) + "\n", encoding="utf-8")
    return path


# --------------------------------------------------------------------------- help


def test_help_lists_subcommands(capsys):
    code, out, err = run(["--help"], capsys)
    assert code == 0
    assert "stiffness" in out and "rig" in out
    code, out, _ = run(["stiffness", "--help"], capsys)
    assert code == 0 and "--fmin" in out and "--plot" in out
    code, out, _ = run(["rig", "--help"], capsys)
    assert code == 0 and "--excitation" in out and "--out" in out


# --------------------------------------------------------------------------- stiffness


def test_stiffness_json_matches_model(capsys):
    code, out, err = run(["stiffness", "--params", "nominal", "--fmin", 1, "--fmax", 200, "--n", 200, "--json"], capsys)
    assert code == 0, err
    data = json.loads(out)
    assert set(data) == {"f", "K", "loss_deg"}
    assert all(len(data[k]) == 200 for k in data)
    f = np.array(data["f"])
    assert f[0] == 1.0 and f[-1] == 200.0
    np.testing.assert_allclose(f, np.linspace(1, 200, 200), rtol=1e-15)
    K, loss = dynamic_stiffness(MountParams.from_yaml(NOMINAL), f)
    np.testing.assert_allclose(data["K"], K, rtol=1e-12)
    np.testing.assert_allclose(data["loss_deg"], loss, rtol=1e-12, atol=1e-12)
    assert np.ptp(data["K"]) > 0.05 * np.mean(data["K"])  # not a constant


def test_stiffness_log_spacing_and_file_params(tmp_path, capsys):
    other = tmp_path / "stiff.yaml"
    other.write_text(yaml.safe_dump(MountParams.from_yaml(NOMINAL).replace(k_p=3e4).to_dict()))
    args = ["stiffness", "--params", other, "--fmin", 2, "--fmax", 100, "--n", 7, "--log", "--json"]
    code, out, err = run(args, capsys)
    assert code == 0, err
    data = json.loads(out)
    np.testing.assert_allclose(data["f"], np.geomspace(2, 100, 7), rtol=1e-14)
    K, _ = dynamic_stiffness(MountParams.from_yaml(other), np.array(data["f"]))
    np.testing.assert_allclose(data["K"], K, rtol=1e-12)


def test_stiffness_table(capsys):
    code, out, _ = run(["stiffness", "--n", 5], capsys)
    assert code == 0
    rows = [r for r in out.splitlines() if r and not r.startswith("#") and "[" not in r]
    assert len(rows) == 5
    assert float(rows[0].split()[0]) == 1.0 and float(rows[-1].split()[0]) == 200.0


def test_stiffness_plot_writes_png(tmp_path, capsys):
    png = tmp_path / "out.png"
    code, out, err = run(["stiffness", "--n", 50, "--plot", png], capsys)
    assert code == 0, err
    data = png.read_bytes()
    assert data[:8] == PNG_SIGNATURE
    assert len(data) > 10_000
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.png"]


# --------------------------------------------------------------------------- rig


@pytest.mark.parametrize("excitation", ["idle", "chirp", "multisine"])
def test_rig_writes_record_and_sidecar(tmp_path, capsys, excitation):
    out = tmp_path / "rec.csv"
    argv = ["rig", "--excitation", excitation, "--duration", 0.5, "--rate", 5000,
            "--snr-db", 30, "--seed", 1, "--out", out]
    code, stdout, err = run(argv, capsys)
    assert code == 0, err
    lines = out.read_text().splitlines()
    assert lines[0] == HEADER
    assert len(lines) == 1 + 2500
    side = tmp_path / "rec.truth.yaml"
    assert side.is_file()
    truth = yaml.safe_load(side.read_text())
    assert truth["record"]["excitation"] == excitation
    assert truth["record"]["snr_db"] == 30.0 and truth["record"]["seed"] == 1
    assert MountParams.from_yaml(side) == MountParams.from_yaml("nominal")
    assert ActuatorParams.from_yaml(side) == ActuatorParams.from_yaml("pneumatic")
    rec = read_record(out)
    assert rec.rate == pytest.approx(5000.0, rel=1e-9)
    assert str(out) in err  # the report goes to stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["rec.csv", "rec.truth.yaml"]


def test_rig_same_seed_same_file(tmp_path, capsys):
    a, b = tmp_path / "a.csv", tmp_path / "b.csv"
    for p in (a, b):
        assert run(["rig", "--duration", 0.2, "--rate", 2000, "--seed", 4, "--out", p], capsys)[0] == 0
    assert a.read_bytes() == b.read_bytes()


# --------------------------------------------------------------------------- bad input


def _files_after(tmp_path, inputs):
    return sorted(p.name for p in tmp_path.iterdir() if p.name not in inputs)


def _with_sigma(path: Path, line: str) -> Path:
    """The nominal mount as an identification result whose sigma section holds ``line``."""
    path.write_text(NOMINAL.read_text(encoding="utf-8") + f"sigma:\n  {line}\n", encoding="utf-8")
    return path


def _case_files(tmp_path):
    """Bad parameter files for the error cases; name -> path."""
    d = tmp_path
    malformed = d / "malformed.yaml"
    malformed.write_text("k_r: 1.0e+5\nk_p: [19412\n", encoding="utf-8")
    unknown = d / "unknown.yaml"
    unknown.write_text(NOMINAL.read_text(encoding="utf-8") + "k_x: 3.5\n", encoding="utf-8")
    listy = d / "list.yaml"
    listy.write_text("- 1\n- 2\n", encoding="utf-8")
    pneumatic = ROOT / "configs" / "actuator" / "pneumatic.yaml"
    bad_act = d / "act.yaml"
    bad_act.write_text(pneumatic.read_text(encoding="utf-8").replace("p_vac: 40000.0", "p_vac: 2.0e+5"))
    assert bad_act.read_text() != pneumatic.read_text()
    bad_nl = d / "nl.yaml"
    bad_nl.write_text("orifice_turbulence: 1\n", encoding="utf-8")
    return {
        "missing": d / "missing.yaml",
        "malformed": malformed,
        "missing_key": _mutated_nominal(d / "missing_key.yaml", "k_p", None),
        "unknown": unknown,
        "negative": _mutated_nominal(d / "negative.yaml", "k_p", "k_p: -3.0"),
        "zero": _mutated_nominal(d / "zero.yaml", "c_1", "c_1: 0.0"),
        "inf": _mutated_nominal(d / "inf.yaml", "k_2", "k_2: .inf"),
        "nan": _mutated_nominal(d / "nan.yaml", "k_p", "k_p: .nan"),
        "string": _mutated_nominal(d / "string.yaml", "k_p", "k_p: abc"),
        "bool": _mutated_nominal(d / "bool.yaml", "A_p", "A_p: true"),
        # YAML a config may not use, and text where a number is due: refused, not read as 1e5
        "anchor": _mutated_nominal(d / "anchor.yaml", "k_r", "k_r: &k 1.0e+5"),
        "quoted": _mutated_nominal(d / "quoted.yaml", "k_r", 'k_r: "1.0e+5"'),
        "str_tag": _mutated_nominal(d / "str_tag.yaml", "k_r", "k_r: !!str 100000"),
        "underscore": _mutated_nominal(d / "underscore.yaml", "k_r", "k_r: 100_000"),  # YAML 1.1: 100000
        "sexagesimal": _mutated_nominal(d / "sexagesimal.yaml", "k_r", "k_r: 27:46:40"),  # YAML 1.1: 100000
        "sigma_nan": _with_sigma(d / "sigma_nan.yaml", "k_p: .nan"),
        "sigma_inf": _with_sigma(d / "sigma_inf.yaml", "c_1: .inf"),
        "list": listy,
        "bad_nl": bad_nl,
        "bad_act": bad_act,
    }


# (id, argv template with {name} for a bad file from _case_files, message fragments)
STIFF = ["stiffness", "--plot", "{png}"]
RIG = ["rig", "--duration", "0.2", "--rate", "2000", "--out", "{csv}"]
BAD = [
    ("missing-file", STIFF + ["--params", "{missing}"], ["{missing}", "not found"]),
    ("malformed", STIFF + ["--params", "{malformed}"], ["{malformed}", "malformed"]),
    ("missing-key", STIFF + ["--params", "{missing_key}"], ["{missing_key}", "'k_p'", "missing"]),
    ("unknown-key", STIFF + ["--params", "{unknown}"], ["{unknown}", "'k_x'", "3.5"]),
    ("negative", STIFF + ["--params", "{negative}"], ["{negative}", "'k_p'", "-3.0"]),
    ("zero", STIFF + ["--params", "{zero}"], ["{zero}", "'c_1'", "0.0"]),
    ("inf", STIFF + ["--params", "{inf}"], ["{inf}", "'k_2'", "inf"]),
    ("nan", STIFF + ["--params", "{nan}"], ["{nan}", "'k_p'", "nan"]),
    ("non-numeric", STIFF + ["--params", "{string}"], ["{string}", "'k_p'", "'abc'"]),
    ("bool", STIFF + ["--params", "{bool}"], ["{bool}", "'A_p'", "True"]),
    ("anchor", STIFF + ["--params", "{anchor}"], ["{anchor}", "anchors (&k)", "at line"]),
    ("double-quoted-number", STIFF + ["--params", "{quoted}"], ["{quoted}", "'k_r'", "got the text '1.0e+5'"]),
    ("str-tag-number", STIFF + ["--params", "{str_tag}"], ["{str_tag}", "'k_r'", "got the text '100000'"]),
    ("yaml11-underscore", STIFF + ["--params", "{underscore}"], ["{underscore}", "'k_r'", "the text '100_000'"]),
    ("yaml11-sexagesimal", STIFF + ["--params", "{sexagesimal}"],
     ["{sexagesimal}", "'k_r'", "the text '27:46:40'"]),
    ("result-sigma-nan", STIFF + ["--params", "{sigma_nan}"], ["{sigma_nan}", "'sigma.k_p'", "got nan"]),
    ("model-sigma-inf", ["benchmark", "--scenarios", "idle", "--controllers", "passive", "--seeds", "1", "--workers",
                         "1", "--model", "{sigma_inf}"], ["{sigma_inf}", "'sigma.c_1'", "got inf"]),
    ("list", STIFF + ["--params", "{list}"], ["{list}", "mapping"]),
    ("unknown-shipped-name", STIFF + ["--params", "nomnal"], ["nomnal", "one of: identified, nominal"]),
    ("fmin-zero", STIFF + ["--fmin", "0"], ["--fmin", "'0'"]),
    ("fmin-negative", STIFF + ["--fmin", "-5"], ["--fmin", "'-5'"]),
    ("fmin-text", STIFF + ["--fmin", "low"], ["--fmin", "'low'"]),
    ("fmin-nan", STIFF + ["--fmin", "nan"], ["--fmin", "'nan'"]),
    ("fmax-equal", STIFF + ["--fmin", "50", "--fmax", "50"], ["--fmax", "50", "--fmin"]),
    ("fmax-below", STIFF + ["--fmin", "50", "--fmax", "10"], ["--fmax", "10", "50"]),
    ("n-one", STIFF + ["--n", "1"], ["--n", "'1'"]),
    ("rig-missing-file", RIG + ["--params", "{missing}"], ["{missing}", "not found"]),
    ("rig-negative", RIG + ["--params", "{negative}"], ["{negative}", "'k_p'", "-3.0"]),
    ("rig-non-numeric", RIG + ["--params", "{string}"], ["{string}", "'k_p'", "'abc'"]),
    ("rig-bad-actuator", RIG + ["--actuator", "{bad_act}"], ["{bad_act}", "'p_vac'", "200000.0"]),
    ("rig-mount-file-as-actuator", RIG + ["--actuator", "{negative}"], ["{negative}", "unknown key", "'k_r'"]),
    ("rig-bad-nonlinear", RIG + ["--nonlinear", "{bad_nl}"], ["{bad_nl}", "'orifice_turbulence'", "1"]),
    ("rig-bad-excitation", RIG + ["--excitation", "sine"], ["--excitation", "'sine'"]),
    ("rig-bad-snr", RIG + ["--snr-db", "nan"], ["--snr-db", "'nan'"]),
    ("rig-bad-preload", RIG + ["--preload", "-1"], ["preload", "-1"]),
    ("rig-nan-preload", RIG + ["--preload", "nan"], ["--preload", "'nan'", "a finite number in [0, 1e+06] (N)"]),
    ("rig-negative-seed", RIG + ["--seed", "-1"], ["--seed", "'-1'", "whole number >= 0"]),
    ("rig-fractional-seed", RIG + ["--seed", "1.5"], ["--seed", "'1.5'", "whole number >= 0"]),
    ("rig-infinite-rate", RIG + ["--rate", "inf"], ["--rate", "'inf'", "a finite number in [1, 1e+09] (Hz)"]),
    ("rig-rate-beyond-a-record", RIG + ["--rate", "2e9"], ["--rate", "'2e9'", "[1, 1e+09] (Hz)"]),
    ("rig-preload-beyond-a-record", RIG + ["--preload", "1e300"], ["--preload", "'1e300'", "[0, 1e+06] (N)"]),
    ("rig-text-duration", RIG + ["--duration", "long"], ["--duration", "'long'", "positive finite number (s)"]),
    ("rig-minus-inf-snr", RIG + ["--snr-db=-inf"], ["--snr-db", "'-inf'", "a number in [-40, 300] or inf (dB)"]),
    ("rig-snr-far-below", RIG + ["--snr-db=-7000"], ["--snr-db", "'-7000'", "in [-40, 300]"]),
    ("rig-snr-far-above", RIG + ["--snr-db", "1e6"], ["--snr-db", "'1e6'", "in [-40, 300]"]),
    ("train-seed-2-32", ["train", "--timesteps", "100", "--seed", "4294967296", "--out", "t"],
     ["--seed", "'4294967296'", "in [0, 4294967295]"]),
    ("n-fractional", STIFF + ["--n", "2.5"], ["--n", "'2.5'", "whole number in [2, 100000]"]),
    ("fmax-inf", STIFF + ["--fmax", "inf"], ["--fmax", "'inf'", "positive finite number (Hz)"]),
    ("rig-too-short", RIG[:1] + ["--duration", "1e-4", "--rate", "1000", "--out", "{csv}"], ["samples"]),
]


@pytest.mark.parametrize("template, fragments", [b[1:] for b in BAD], ids=[b[0] for b in BAD])
def test_bad_input_one_line_exit_2_no_output(tmp_path, capsys, template, fragments):
    names = {k: str(v) for k, v in _case_files(tmp_path).items()}
    names["png"] = str(tmp_path / "out.png")
    names["csv"] = str(tmp_path / "out.csv")
    inputs = {p.name for p in tmp_path.iterdir()}
    code, out, err = run([a.format(**names) for a in template], capsys)
    assert code == 2
    assert "Traceback" not in err
    assert err.endswith("\n") and err.count("\n") == 1, err
    assert "error:" in err
    for frag in fragments:
        assert frag.format(**names) in err, (frag, err)
    assert out == ""
    assert _files_after(tmp_path, inputs) == []  # no CSV, no sidecar, no PNG, no temp file


def test_rig_out_must_be_csv(tmp_path, capsys):
    code, _, err = run(["rig", "--duration", 0.2, "--rate", 2000, "--out", tmp_path / "rec.txt"], capsys)
    assert code == 2 and err.count("\n") == 1 and "--out" in err
    assert list(tmp_path.iterdir()) == []


# --------------------------------------------------------------------------- end to end


def test_module_entry_from_another_cwd_stiffness_and_rig(tmp_path):
    r = run_module(["stiffness", "--n", 5, "--json"], cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    data = json.loads(r.stdout)
    K, _ = dynamic_stiffness(MountParams.from_yaml(NOMINAL), np.array(data["f"]))
    np.testing.assert_allclose(data["K"], K, rtol=1e-12)

    r = run_module(["rig", "--excitation", "idle", "--duration", 0.2, "--rate", 2000, "--out", "rec.csv"], cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "rec.csv").read_text().splitlines()[0] == HEADER
    assert (tmp_path / "rec.truth.yaml").is_file()


def test_module_entry_usage_error_is_one_line(tmp_path):
    r = run_module(["stiffness", "--fmin", "0", "--plot", "out.png"], cwd=tmp_path)
    assert r.returncode == 2
    assert "Traceback" not in r.stderr
    assert r.stderr.count("\n") == 1 and "--fmin" in r.stderr
    assert list(tmp_path.iterdir()) == []


@pytest.mark.skipif(not CONSOLE_SCRIPT.is_file(), reason="console script not installed")
def test_console_script_bad_params_no_traceback_no_files(tmp_path):
    bad = _mutated_nominal(tmp_path / "bad.yaml", "k_p", "k_p: -3.0")
    r = subprocess.run(
        [str(CONSOLE_SCRIPT), "rig", "--params", str(bad), "--duration", "0.2", "--out", "rec.csv"],
        cwd=tmp_path, capture_output=True, text=True, timeout=120, env=_sub_env(),
    )
    assert r.returncode == 2
    assert "Traceback" not in r.stderr
    assert r.stderr.count("\n") == 1
    assert str(bad) in r.stderr and "'k_p'" in r.stderr and "-3.0" in r.stderr
    assert r.stderr.startswith("mount-env rig: error:")
    assert r.stdout == ""
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.yaml"]


def test_unwritable_output_is_one_line_exit_2(tmp_path, capsys):
    blocker = tmp_path / "not_a_folder"
    blocker.write_text("a file where a folder should be")
    out = blocker / "rec.csv"
    code = main(["rig", "--excitation", "idle", "--duration", "0.05", "--out", str(out)])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1
    assert str(out) in err[0] and "Traceback" not in err[0]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["not_a_folder"]


def test_outputs_appear_together_or_not_at_all(tmp_path):
    """A failure inside the block leaves neither the new files nor a changed old one; success
    renames all of them into place."""
    from mount_env.files import outputs_together, write_text_atomic

    old = tmp_path / "results.json"
    old.write_text("previous run")
    with pytest.raises(RuntimeError), outputs_together():
        write_text_atomic(old, "new run")
        write_text_atomic(tmp_path / "plots" / "a.png", "figure")
        raise RuntimeError("the third output fails")
    assert old.read_text() == "previous run"
    assert not (tmp_path / "plots" / "a.png").exists()
    assert sorted(p.name for p in tmp_path.rglob("*")) == ["results.json"]  # no temporaries, no new folder
    with outputs_together() as keep:
        write_text_atomic(old, "new run")
        keep(old)
        assert old.read_text() == "previous run"  # not before the block ends
    assert old.read_text() == "new run" and keep.paths == [old]


def test_identify_with_an_unwritable_result_leaves_no_report(tmp_path, capsys):
    """--report and --out appear together: the result cannot be written, so no figure stays."""
    rec = tmp_path / "rec.csv"
    assert main(["rig", "--excitation", "multisine", "--duration", "0.3", "--out", str(rec)]) == 0
    blocker = tmp_path / "file"
    blocker.write_text("x")
    before = sorted(p.name for p in tmp_path.iterdir())
    known = Path(__file__).resolve().parents[1] / "configs" / "identify" / "known.yaml"
    code = main(["identify", str(rec), "--known", str(known), "--out", str(blocker / "res.yaml"),
                 "--report", str(tmp_path / "rep")])
    assert code == 2
    assert sorted(p.name for p in tmp_path.iterdir()) == before  # no rep/, no figure


@pytest.mark.parametrize("argv, fragment", [
    (["stiffness", "--n", "1000000000000"], "--n"),
    (["rig", "--duration", "1e9", "--out", "r.csv"], "samples, expected at most"),
    (["rig", "--rate", "1e9", "--duration", "1e-6", "--out", "r.csv"], "samples, expected at most"),
])
def test_sizes_that_cannot_fit_exit_2_naming_the_limit(argv, fragment, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse's own refusals
        code = exc.code
    assert code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and fragment in err[0], err
    assert not any(tmp_path.iterdir())


def test_an_overflowing_mount_is_refused_not_written(tmp_path, capsys):
    """No command prints or writes a non-finite number: one line naming what is not finite. Each
    value is within a mount file's bounds (1e-9 ... 1e9); together they overflow the simulation."""
    extreme = {"k_p": 1e9, "A_1": 1e9, "A_2": 1e9, "A_p": 1e-9, "m_1": 1e-9, "m_2": 1e-9}
    params = tmp_path / "mount.yaml"
    params.write_text(yaml.safe_dump(MountParams.from_yaml(NOMINAL).replace(**extreme).to_dict()))
    before = sorted(p.name for p in tmp_path.iterdir())
    argv = ["rig", "--params", str(params), "--duration", "0.05", "--out", str(tmp_path / "r.csv")]
    code, out, err = run(argv, capsys)
    assert code == 2 and "not finite" in err and len(err.strip().splitlines()) == 1, err
    assert "nan" not in out.lower() and "inf" not in out.lower()
    assert sorted(p.name for p in tmp_path.iterdir()) == before


def test_an_output_equal_to_an_input_is_refused(tmp_path, capsys):
    params = tmp_path / "p.yaml"
    params.write_text(NOMINAL.read_text())
    text = params.read_text()
    code, _, err = run(["stiffness", "--params", params, "--plot", tmp_path / "." / "p.yaml"], capsys)
    assert code == 2 and "--plot is the input --params" in err and params.read_text() == text
    truth = tmp_path / "t.truth.yaml"
    truth.write_text(text)
    code, _, err = run(["rig", "--params", truth, "--duration", "0.05", "--out", tmp_path / "t.csv"], capsys)
    assert code == 2 and "truth file is the input --params" in err and truth.read_text() == text
    assert not (tmp_path / "t.csv").exists()
    known = tmp_path / "k.yaml"
    known.write_text(text)
    code, _, err = run(["identify", tmp_path / "missing.csv", "--known", known, "--out", known], capsys)
    assert code == 2 and "--out is the input --known" in err and known.read_text() == text


def test_rig_help_states_the_ranges_its_settings_refuse_outside_of(capsys):
    """Found by round r6: --snr-db 1e308 was refused by a range the help did not state."""
    from mount_env.rig import RigSettings
    from mount_env.validation import field_spec

    code, out, _ = run(["rig", "--help"], capsys)
    assert code == 0
    text = " ".join(out.split())
    for key in ("snr_db", "rate"):
        spec = field_spec(RigSettings, key)
        assert f"{spec.low:g} to {spec.high:g}" in text, key


def test_benchmark_help_names_every_controller_it_takes(capsys):
    """Found by round r7: the shipped policies were controllers by name, unlisted in the help."""
    from agents.benchmark import CONTROLLERS

    code, out, _ = run(["benchmark", "--help"], capsys)
    assert code == 0
    text = " ".join(out.replace("-\n", "-").split()).replace("- ", "-")
    for name in CONTROLLERS:
        assert name in text, name


def test_count_options_state_their_bounds_in_the_help(capsys):
    """Found by round r8: stiffness --n refused 1 by a minimum the help did not state."""
    for command, fragment in (("stiffness", "2 to 100000"), ("train", "0 to 2^32 - 1")):
        code, out, _ = run([command, "--help"], capsys)
        assert code == 0 and fragment in " ".join(out.split()), command
