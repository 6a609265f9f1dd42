"""Hostile input to the commands: each case is one line on stderr naming the input and what was
expected, exit status 2, and no file written or changed (no traceback, no RuntimeWarning before
the line, no result of inf or nan)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml
from cli_run import run

from mount_env import records
from mount_env.errors import RecordError
from mount_env.params import MountParams
from mount_env.records import read_record, write_record

ROOT = Path(__file__).resolve().parent.parent
NOMINAL = (ROOT / "configs" / "mount" / "nominal.yaml").read_text(encoding="utf-8")
KNOWN = ROOT / "configs" / "identify" / "known.yaml"


def _snapshot(folder: Path) -> dict[str, tuple[int, int, int]]:
    """Every file and folder below ``folder``: (size, inode, mtime), to see any change."""
    out = {}
    for p in sorted(folder.rglob("*")):
        st = p.lstat()  # (a link that loops has no target to stat)
        out[str(p.relative_to(folder))] = (st.st_size, st.st_ino, st.st_mtime_ns)
    return out


def refused(argv: list, folder: Path, capsys, *fragments: str) -> str:
    """Run the command; assert exit status 2, one error line (the last on stderr: only progress
    lines ``[command] ...`` may come before it) holding every fragment, and nothing in ``folder``
    written or changed. Returns the line."""
    before = _snapshot(folder)
    code, out, err = run(argv, capsys)
    lines = err.splitlines()
    errors = [line for line in lines if not line.startswith(f"[{argv[0]}] ")]
    assert code == 2, err
    assert len(errors) == 1 and lines[-1] == errors[0], err
    assert errors[0].startswith(f"mount-env {argv[0]}: error: "), err
    for fragment in fragments:
        assert fragment in errors[0], (fragment, errors[0])
    assert "nan" not in out and "inf" not in out
    assert _snapshot(folder) == before
    return errors[0]


# --------------------------------------------------------------------------- YAML files


def _known(**changes) -> str:
    data = yaml.safe_load(KNOWN.read_text(encoding="utf-8")) | changes
    return yaml.safe_dump(data)


# nine levels of nine aliases each: 9^9 = 387 million strings if they were expanded
ALIAS_BOMB = "a: &a [x, x, x, x, x, x, x, x, x]\n" + "".join(
    f"{b}: &{b} [{', '.join([f'*{a}'] * 9)}]\n" for a, b in zip("abcdefgh", "bcdefghi", strict=True))

# (id, file content (text, or bytes as they are), fragments of the message)
YAML_CASES = [
    ("duplicate-key", NOMINAL + "k_r: 2.0e+5\n", ["'k_r' given twice"]),
    ("deep-nesting", "a: " + "[" * 100_000 + "]" * 100_000 + "\n", ["nested deeper than 20"]),
    ("deep-mapping", "".join(" " * i + f"k{i}:\n" for i in range(100)) + " " * 100 + "v: 1\n", ["nested deeper"]),
    ("alias-bomb", ALIAS_BOMB, ["aliases (*name) are not allowed"]),
    ("python-object", "k_r: !!python/object/apply:os.system ['echo hi']\n", ["could not determine a constructor"]),
    ("python-name", "!!python/name:os.system\n", ["could not determine a constructor"]),
    ("top-level-list", "- 1\n- 2\n", ["expected a mapping", "got list"]),
    ("top-level-scalar", "42\n", ["expected a mapping", "got int"]),
    ("top-level-string", "k_r 1.0e+5\n", ["expected a mapping", "got str"]),
    ("int-key", NOMINAL + "1: 5\n", ["line 16, column 1: key 1 is int, expected a name (text)"]),
    ("null-key", NOMINAL + "null: 5\n", ["key None is NoneType, expected a name"]),
    ("bool-key", NOMINAL + "true: 5\n", ["key True is bool, expected a name"]),
    ("list-key", NOMINAL + "? [a, b]\n: 5\n", ["key ['a', 'b'] is list, expected a name"]),
    ("nested-int-key", "mount:\n  1: 5\n", ["line 2, column 3: key 1 is int"]),
    ("bad-float-tag", NOMINAL.replace("k_r: 1.0e+5", "k_r: !!float abc"), ["line 5", "cannot read 'abc' as float"]),
    ("bad-bool-tag", NOMINAL.replace("k_r: 1.0e+5", "k_r: !!bool maybe"), ["cannot read 'maybe' as bool"]),
    ("bad-date", NOMINAL.replace("k_r: 1.0e+5", "k_r: 2001-02-30"), ["cannot read '2001-02-30' as timestamp"]),
    ("5000-digit-int", NOMINAL.replace("k_r: 1.0e+5", "k_r: " + "1" * 5000), ["(5,000 characters) as int"]),
    ("5000-digit-hex", NOMINAL.replace("k_r: 1.0e+5", "k_r: 0x" + "f" * 5000), ["'k_r'", "an integer of 6,021 digits"]),
    ("long-string", NOMINAL.replace("k_r: 1.0e+5", "k_r: " + "a" * 500_000), ["'k_r'", "(500,000 characters)"]),
    ("long-unknown-key", NOMINAL + "'" + "q" * 300 + "': 1\n", ["unknown key", "(300 characters)"]),
    ("date-value", NOMINAL.replace("k_r: 1.0e+5", "k_r: 2001-12-14"), ["'k_r'", "datetime.date(2001, 12, 14)"]),
    ("two-documents", NOMINAL + "---\nk_r: 1\n", ["another document"]),
    ("nul-character", "k_r: 1\x00\n", ["special characters are not allowed"]),
    ("empty", "", ["got nothing (an empty file"]),
    ("only-comments", "# nothing here\n", ["got nothing (an empty file"]),
    ("latin-1", NOMINAL.encode() + b"# caf\xe9\n", ["not UTF-8 text (byte 0xe9", "expected a UTF-8 text file"]),
    ("utf-16", NOMINAL.encode("utf-16"), ["not UTF-8 text (byte 0xff at offset 0)"]),
]
# the commands that load a YAML file by one loader: which option takes it
YAML_COMMANDS = {
    "stiffness": lambda f, d: ["stiffness", "--params", f, "--n", "3", "--plot", d / "out.png"],
    "rig": lambda f, d: ["rig", "--params", f, "--duration", "0.05", "--out", d / "out.csv"],
    "identify": lambda f, d: ["identify", d / "rec.csv", "--known", f, "--out", d / "out.yaml"],
}


@pytest.mark.parametrize("command", list(YAML_COMMANDS))
@pytest.mark.parametrize("content, fragments", [c[1:] for c in YAML_CASES], ids=[c[0] for c in YAML_CASES])
def test_hostile_yaml_is_one_line(tmp_path, capsys, command, content, fragments):
    path = tmp_path / "in.yaml"
    (path.write_bytes if isinstance(content, bytes) else path.write_text)(content)
    line = refused(YAML_COMMANDS[command](path, tmp_path), tmp_path, capsys, str(path), *fragments)
    assert len(line) < 400, line  # a value is echoed by its start and its length


@pytest.mark.parametrize("command", list(YAML_COMMANDS))
def test_a_50_mb_yaml_file_is_refused_unread(tmp_path, capsys, command):
    path = tmp_path / "big.yaml"
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(NOMINAL)
        fh.truncate(50_000_000)  # sparse: the size is what is refused, before any byte is read
    refused(YAML_COMMANDS[command](path, tmp_path), tmp_path, capsys, str(path), "50,000,000 bytes",
            "at most 1,000,000")


def test_a_hyperparameter_file_with_a_key_that_is_no_name_is_one_line(tmp_path, capsys):
    """The same loader reads every command's YAML: train --conf joined its keys as text and died
    with a TypeError on an int key."""
    conf = tmp_path / "hp.yaml"
    conf.write_text("1: 5\nmount_env/HydroMount-v0: {n_timesteps: 10}\n")
    refused(["train", "--conf", conf, "--timesteps", "10", "--out", tmp_path / "run"], tmp_path, capsys, str(conf),
            "key 1 is int, expected a name (text)")


# --------------------------------------------------------------------------- CSV records


@pytest.fixture(scope="module")
def rig_columns() -> dict[str, np.ndarray]:
    """A virtual-rig record that identify accepts (0.3 s multisine at 10 kHz)."""
    from mount_env.params import ActuatorParams
    from mount_env.rig import RigSettings, run_rig

    rec = run_rig(RigSettings(excitation="multisine", duration=0.3), MountParams.from_yaml("nominal"),
                  ActuatorParams.from_yaml("pneumatic"))
    return {k: v.copy() for k, v in rec.columns.items()}


def _csv_text(columns: dict[str, np.ndarray]) -> str:
    names = list(columns)
    rows = zip(*(columns[n] for n in names), strict=True)
    return ",".join(names) + "\n" + "".join(",".join(repr(float(v)) for v in r) + "\n" for r in rows)


def _with_cell(text: str, row: int, column: int, cell: str) -> str:
    """``text`` with the cell of data row ``row`` (1-based), field ``column`` (0-based) replaced."""
    lines = text.split("\n")
    fields = lines[row].split(",")
    fields[column] = cell
    lines[row] = ",".join(fields)
    return "\n".join(lines)


def _alternating(n: int) -> np.ndarray:
    return np.where(np.arange(n) % 2 == 0, -1.7e308, 1.7e308)


# (id, the record's text from the rig's columns, fragments of the message)
CSV_CASES = [
    ("F_T-times-1e300", lambda c: _csv_text(c | {"F_T": c["F_T"] * 1e300}),
     ["row 1, column 'F_T'", "expected a finite number in [-1e+06, 1e+06] (N)", "transmitted force"]),
    ("x-times-1e300", lambda c: _csv_text(c | {"x": c["x"] * 1e300}),
     ["row 1, column 'x'", "expected a finite number in [-1, 1] (m)", "displacement"]),
    ("F_T-alternating-1.7e308", lambda c: _csv_text(c | {"F_T": _alternating(c["t"].size)}),
     ["row 1, column 'F_T'", "got -1.7e+308"]),
    ("x-alternating-1.7e308", lambda c: _csv_text(c | {"x": _alternating(c["t"].size)}),
     ["row 1, column 'x'", "got -1.7e+308"]),
    ("x_1-times-1e300", lambda c: _csv_text(c | {"x_1": c["x_1"] * 1e300}), ["column 'x_1'", "slug displacement"]),
    ("p_a-negative", lambda c: _csv_text(c | {"p_a": -c["p_a"]}), ["column 'p_a'", "[0, 1e+07] (Pa)"]),
    ("time-step-1e-300", lambda c: _csv_text(c | {"t": np.arange(c["t"].size) * 1e-300}),
     ["row 2, column 't': step 1e-300 s", "in [1e-09, 1] (s)", "sample rate 1 Hz to 1 GHz"]),
    ("time-step-1e300", lambda c: _csv_text(c | {"t": np.arange(c["t"].size) * 1e300}),
     ["row 2, column 't': step 1e+300 s"]),
    ("time-step-beyond-the-float-range", lambda c: _csv_text(c | {"t": np.r_[-1.7e308, np.linspace(1e308, 1.7e308,
                                                                                      c["t"].size - 1)]}),
     ["row 2, column 't': step inf s"]),
    ("200000-digit-number", lambda c: _with_cell(_csv_text(c), 2, 1, "1" * 200_000),
     ["line 3: longer than 10,000 characters"]),
    ("200000-character-string", lambda c: _with_cell(_csv_text(c), 2, 2, "a" * 200_000),
     ["line 3: longer than 10,000 characters"]),
    ("200000-character-quoted-field", lambda c: _with_cell(_csv_text(c), 2, 2, '"' + "1\n" * 100_000 + '"'),
     ["not a CSV row (field larger than field limit"]),
    ("unclosed-quote", lambda c: _with_cell(_csv_text(c), 2, 2, '"800'), ["not a CSV row"]),
    ("empty", lambda c: "", ["empty file; expected a header with columns t, x, F_T"]),
    ("header-only", lambda c: "t,x,F_T\n", ["0 samples, expected at least 500"]),
    ("wrong-columns", lambda c: "time,disp,force\n" + _csv_text(c).split("\n", 1)[1],
     ["missing column 't'; header has time, disp, force"]),
    ("duplicate-column", lambda c: _csv_text(c).replace("p_a", "x", 1), ["column 'x' appears twice", "fields 2 and 4"]),
    ("nan-cell", lambda c: _with_cell(_csv_text(c), 7, 1, "nan"), ["row 7, column 'x': nan is not finite"]),
    ("inf-cell", lambda c: _with_cell(_csv_text(c), 9, 2, "-inf"), ["row 9, column 'F_T': -inf is not finite"]),
    ("underscore-digits", lambda c: _with_cell(_csv_text(c), 3, 2, "8_00"),
     ["row 3, column 'F_T': '8_00' is not a number"]),  # Python's float() reads 800
    ("non-ascii-digits", lambda c: _with_cell(_csv_text(c), 3, 2, "\uff18\uff10\uff10"),
     ["row 3, column 'F_T': '\uff18\uff10\uff10' is not a number"]),  # full-width 800: float() reads it too
    ("ragged-row", lambda c: _with_cell(_csv_text(c), 4, 2, "800,1"), ["row 4: 8 fields, expected 7"]),
    ("non-utf-8", lambda c: _csv_text(c).encode().replace(b"\n", b"\n\xff", 4).replace(b"\n\xff", b"\n", 3),
     ["line 5: not UTF-8 text (byte 0xff", "expected a UTF-8 text file"]),
]


@pytest.mark.parametrize("make, fragments", [c[1:] for c in CSV_CASES], ids=[c[0] for c in CSV_CASES])
def test_hostile_record_is_one_line(tmp_path, capsys, rig_columns, make, fragments):
    data = tmp_path / "rec.csv"
    content = make(rig_columns)
    (data.write_bytes if isinstance(content, bytes) else data.write_text)(content)
    line = refused(["identify", data, "--known", KNOWN, "--out", tmp_path / "out.yaml"], tmp_path, capsys,
                   str(data), *fragments)
    assert len(line) < 400, line


def test_a_record_beyond_the_sample_budget_is_refused_at_the_row_past_it(tmp_path, capsys, rig_columns,
                                                                          monkeypatch):
    """The budget is MAX_SAMPLES (10^7); lowered here, so as not to write a 1 GB file."""
    monkeypatch.setattr(records, "MAX_SAMPLES", 1000)
    data = tmp_path / "rec.csv"
    data.write_text(_csv_text(rig_columns))
    refused(["identify", data, "--known", KNOWN, "--out", tmp_path / "out.yaml"], tmp_path, capsys,
            str(data), "row 1001: more than 1,000 samples of 7 columns", "expected at most 1,000 samples")
    monkeypatch.setattr(records, "MAX_SAMPLES", 10_000_000)
    monkeypatch.setattr(records, "MAX_VALUES", 7 * 2000)  # and the numbers in all, for a wide record
    refused(["identify", data, "--known", KNOWN, "--out", tmp_path / "out.yaml"], tmp_path, capsys,
            str(data), "row 2001: more than 2,000 samples of 7 columns", "14,000 numbers in all")


def test_a_record_with_a_bom_and_crlf_line_ends_reads_as_the_plain_one(tmp_path, rig_columns):
    plain = tmp_path / "plain.csv"
    plain.write_text(_csv_text(rig_columns))
    spreadsheet = tmp_path / "spreadsheet.csv"
    spreadsheet.write_bytes(b"\xef\xbb\xbf" + plain.read_bytes().replace(b"\n", b"\r\n"))
    a, b = read_record(plain), read_record(spreadsheet)
    assert list(a.columns) == list(b.columns) == list(rig_columns) and a.dt == b.dt
    for name in a.columns:
        np.testing.assert_array_equal(a[name], b[name])


def test_the_rig_writes_no_record_that_reading_would_refuse(tmp_path, rig_columns):
    """The bounds of reading are checked on writing: a preload of 2 MN is no record."""
    path = tmp_path / "r.csv"
    with pytest.raises(RecordError, match="column 'F_T': got 2000.*expected a finite number in"):
        write_record(path, rig_columns | {"F_T": rig_columns["F_T"] + 2e6})
    with pytest.raises(RecordError, match="column 't': step 1e-10 s"):
        write_record(path, rig_columns | {"t": np.arange(rig_columns["t"].size) * 1e-10})
    assert not any(tmp_path.iterdir())


# --------------------------------------------------------------------------- parameters and the numeric core


# (id, key, value): each beyond a mount parameter's range 1e-9 ... 1e9 (SI)
MOUNT_CASES = [("k_r-1e300", "k_r", 1e300), ("m_1-1e-300", "m_1", 1e-300), ("A_p-1e300", "A_p", 1e300),
               ("k_p-1e10", "k_p", 1e10), ("c_1-1e-10", "c_1", 1e-10)]


@pytest.mark.parametrize("command", list(YAML_COMMANDS))
@pytest.mark.parametrize("key, value", [c[1:] for c in MOUNT_CASES], ids=[c[0] for c in MOUNT_CASES])
def test_a_mount_parameter_beyond_physical_size_is_refused(tmp_path, capsys, command, key, value):
    path = tmp_path / "in.yaml"
    path.write_text(_known(**{key: value}) if command == "identify" else yaml.safe_dump(yaml.safe_load(NOMINAL)
                                                                                         | {key: value}))
    refused(YAML_COMMANDS[command](path, tmp_path), tmp_path, capsys, str(path), f"key {key!r}: got {value!r}",
            "expected a finite number in [1e-09, 1e+09]")


def test_known_parameters_too_fast_for_the_record_are_one_line_before_any_progress(tmp_path, capsys, rig_columns):
    data = tmp_path / "rec.csv"
    data.write_text(_csv_text(rig_columns))
    known = tmp_path / "known.yaml"
    known.write_text(_known(A_p=1e-9, A_1=1e9, A_2=1e9, k_p=1e9, m_1=1e-9, m_2=1e-9))
    _, _, err = run(["identify", data, "--known", known, "--out", tmp_path / "x.yaml"], capsys)
    assert err.count("\n") == 1 and "sample rate 10000 Hz is too low for this mount" in err, err
    assert "expected at least 2.828e+27 Hz" in err  # not 28 digits of an integer
    assert not (tmp_path / "x.yaml").exists()


def test_a_diverging_estimate_is_one_line_and_the_previous_result_stays(tmp_path, capsys, rig_columns):
    """A force sensor gone mad half way (1000x, still within 1 MN): the EKF diverges; the line
    says so after the progress lines, and the previous run's result is left as it was."""
    F = rig_columns["F_T"].copy()
    F[1500:] *= 1e3
    data = tmp_path / "rec.csv"
    data.write_text(_csv_text(rig_columns | {"F_T": F}))
    out = tmp_path / "out.yaml"
    out.write_text("previous result\n")
    refused(["identify", data, "--known", KNOWN, "--out", out, "--report", tmp_path / "report"], tmp_path, capsys,
            "rec.csv: the joint EKF diverged at sample")
    assert out.read_text() == "previous result\n"


@pytest.mark.parametrize("method", ["joint", "paper"])
@pytest.mark.parametrize("column, factor", [("F_T", 1e300), ("x", 1e300), ("x", 1e-300)])
def test_the_numeric_core_stops_at_its_first_overflow_in_one_line(rig_columns, method, column, factor):
    """A Record made in code skips reading's bounds: the arithmetic itself is guarded (any
    RuntimeWarning would fail this test: pytest makes them errors)."""
    from mount_env.estimation.identify import identify
    from mount_env.estimation.result import IdentificationError
    from mount_env.records import Record

    cols = rig_columns | {column: rig_columns[column] * factor}
    known = MountParams.from_yaml("nominal")
    with pytest.raises((IdentificationError, RecordError)) as info:
        identify(Record("mad.csv", cols, 1e-4), known, method=method)
    assert "\n" not in str(info.value) and str(info.value).startswith("mad.csv: ")



# ---------------------------------------------------- found by the held-out re-attack (round r3)


def _only_line(argv: list, folder: Path, capsys, *fragments: str) -> str:
    """As :func:`refused`, and the error is stderr's only line: no progress line before it."""
    before = _snapshot(folder)
    code, out, err = run(argv, capsys)
    assert code == 2 and not out and err.count("\n") == 1, err
    for fragment in fragments:
        assert fragment in err, (fragment, err)
    assert _snapshot(folder) == before
    return err


@pytest.mark.skipif(not Path("/proc/self").is_dir(), reason="needs /proc (Linux)")
@pytest.mark.parametrize("argv, option", [
    (["benchmark", "--scenarios", "idle", "--controllers", "passive", "--seeds", "1", "--workers", "50",
      "--json", "/proc/mount-env-b.json"], "--json"),
    (["train", "--timesteps", "64", "--n-envs", "2", "--eval-every", "0", "--out", "/proc/mount-env-run"], "--out"),
    (["stiffness", "--n", "5", "--plot", "/proc/mount-env.png"], "--plot"),
])
def test_an_output_where_no_file_can_be_made_is_refused_before_any_work(tmp_path, capsys, monkeypatch, argv, option):
    """os.access says yes to root on /proc: the folder is tried instead (an unnamed O_TMPFILE
    file, or a named one removed), before the first progress line."""
    monkeypatch.chdir(tmp_path)
    _only_line(argv, tmp_path, capsys, option, "cannot write")


def test_a_file_output_ending_in_a_separator_is_refused(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    _only_line(["stiffness", "--n", "5", "--plot", "x.png/"], tmp_path, capsys, "--plot", "ends in a separator")


def test_trying_whether_a_folder_takes_files_leaves_no_trace(tmp_path):
    from mount_env.files import check_writable

    (tmp_path / "kept.txt").write_text("x")
    before = _snapshot(tmp_path), tmp_path.stat().st_mtime_ns
    check_writable(tmp_path / "new.json")
    check_writable(tmp_path / "sub" / "run", folder=True)
    assert (_snapshot(tmp_path), tmp_path.stat().st_mtime_ns) == before


@pytest.mark.parametrize("argv, fragment", [
    (["benchmark", "--scenarios", "idle", "--controllers", "run,run/", "--seeds", "1", "--workers", "1"],
     "'run' and 'run/' name the same"),
    (["benchmark", "--scenarios", f"idle,{ROOT / 'configs' / 'scenarios' / 'idle.yaml'}", "--controllers", "passive",
      "--seeds", "1"], "name the same"),
    (["benchmark", "--scenarios", "idle", "--controllers", f"ppo-idle,{ROOT / 'agents' / 'policies' / 'ppo-idle'}",
      "--seeds", "1"], "name the same"),
    (["train", "--scenario", "idle,idle", "--timesteps", "64", "--out", "r"], "'idle' twice"),
])
def test_two_spellings_of_one_file_in_a_list_are_refused(tmp_path, capsys, monkeypatch, argv, fragment):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "run").mkdir()
    _only_line(argv, tmp_path, capsys, fragment)


def test_an_error_is_one_line_whatever_the_value_holds(tmp_path, capsys, monkeypatch):
    """A newline or tab in a value is written as an escape, also where a nested message quotes
    the value raw."""
    from mount_env.cli import one_line

    assert one_line("a\nb\tc\x00 d é") == "a\\nb\\tc\\x00 d é"
    monkeypatch.chdir(tmp_path)
    err = _only_line(["benchmark", "--scenarios", "idle", "--controllers", "passive", "--seeds", "1",
                      "--plant", "bad\nplant"], tmp_path, capsys, "--plant")
    assert "bad\\nplant" in err


def test_a_text_number_in_a_reset_option_is_refused_as_at_construction():
    import gymnasium as gym

    from mount_env.errors import ConfigError

    env = gym.make("mount_env/HydroMount-v0")
    with pytest.raises(ConfigError, match=r"reset option 'plant'.*'k_p': got '2e4'"):
        env.reset(options={"plant": {"k_p": "2e4"}})
    with pytest.raises(ConfigError, match="got '1e5'"):
        MountParams.from_yaml(ROOT / "configs" / "mount" / "nominal.yaml").replace(k_r="1e5")
    env.reset(options={"plant": {"k_p": 2e4}})  # a number is a number
    assert MountParams.from_mapping(yaml.safe_load(NOMINAL) | {"k_r": "1e5"}, "file").k_r == 1e5  # YAML 1.1's text


@pytest.mark.parametrize("n", [0, -1, "2", 2.5, True, float("nan")])
def test_make_sb3_vec_env_names_its_own_argument(n):
    from mount_env.envs.sb3 import make_sb3_vec_env
    from mount_env.errors import ConfigError

    with pytest.raises(ConfigError, match="make_sb3_vec_env: argument 'n_envs'"):
        make_sb3_vec_env("mount_env/HydroMount-v0", n_envs=n)


# ---------------------------------------------------- found by the held-out re-attack (round r4)


@pytest.mark.parametrize("which", ["record", "run.yaml", "params"])
def test_a_named_pipe_as_an_input_is_refused_without_waiting(tmp_path, capsys, monkeypatch, which):
    import os
    import shutil

    from agents.benchmark import POLICIES

    monkeypatch.chdir(tmp_path)
    if which == "record":
        os.mkfifo("rec.csv")
        argv = ["identify", "rec.csv", "--known", str(KNOWN), "--out", "res.yaml"]
    elif which == "run.yaml":
        shutil.copytree(POLICIES / "ppo-idle", "run")
        (tmp_path / "run" / "run.yaml").unlink()
        os.mkfifo("run/run.yaml")
        argv = ["evaluate", "run", "--episodes", "1"]
    else:
        os.mkfifo("p.yaml")
        argv = ["stiffness", "--n", "5", "--params", "p.yaml"]
    _only_line(argv, tmp_path, capsys, "a named pipe, expected a regular file")


def test_outputs_that_cannot_both_be_written_are_refused_before_any_work(tmp_path, capsys, monkeypatch, rig_columns):
    import os

    monkeypatch.chdir(tmp_path)
    write_record("rec.csv", rig_columns)
    _only_line(["identify", "rec.csv", "--known", str(KNOWN), "--out", "res.yaml", "--report", "res.yaml/figs"],
               tmp_path, capsys, "--out is a file and another output lies inside it")
    os.symlink("loop.png", "loop.png")
    _only_line(["stiffness", "--n", "5", "--plot", "loop.png"], tmp_path, capsys, "leads back to itself")


def test_an_argument_the_env_id_sets_is_refused_in_training(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    _only_line(["train", "--timesteps", "64", "--n-envs", "2", "--out", "run", "--hyperparams",
                "env_kwargs=dict(action_type='onoff')"], tmp_path, capsys, "'action_type'", "choose the env by --env")


def test_hyperparameters_given_twice_add_up_and_the_first_bad_one_given_is_named(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    _only_line(["train", "--timesteps", "64", "--out", "run", "--hyperparams", "gamma=2", "--hyperparams",
                "n_steps=16"], tmp_path, capsys, "'gamma'")
    _only_line(["train", "--timesteps", "64", "--out", "run", "--hyperparams", "n_epochs=0", "gamma=2"],
               tmp_path, capsys, "'n_epochs'")


def test_a_family_size_of_thousands_of_digits_is_one_line(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    _only_line(["benchmark", "--scenarios", "idle", "--controllers", "passive", "--seeds", "1",
                "--plant", "family:" + "9" * 5000], tmp_path, capsys, "family:N", "characters")


def test_env_and_adapter_arguments_of_the_wrong_kind_are_config_errors():
    import gymnasium as gym

    from mount_env.envs.sb3 import make_sb3_vec_env
    from mount_env.errors import ConfigError

    with pytest.raises(ConfigError, match="'monitor'"):
        make_sb3_vec_env("mount_env/HydroMount-v0", 2, monitor="yes")
    with pytest.raises(ConfigError, match="'wrap'"):
        make_sb3_vec_env("mount_env/HydroMount-v0", 2, wrap=5)
    venv = gym.make_vec("mount_env/HydroMount-v0", 2, vectorization_mode="vector_entry_point")
    with pytest.raises(ConfigError, match="reset options: got \\['idle'\\], expected a mapping"):
        venv.reset(seed=0, options=["idle"])
    env = gym.make("mount_env/HydroMount-v0", scenario=[ROOT / "configs" / "scenarios" / "idle.yaml", "runup"])
    assert env.reset(seed=0)[0].shape == (13,)  # a list of Paths, as a Path alone


def test_outputs_through_links_are_written_through_or_refused(tmp_path, capsys, monkeypatch):
    """An output that is a symbolic link is written through (the link stays, its target gets the
    file), and refused when its target cannot be written; an output folder that is a link to
    nothing is refused before any work (it could not be made where the link is)."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "r.csv").symlink_to("/proc/mount-env-test-r.csv")
    refused(["rig", "--duration", "0.1", "--out", "r.csv"], tmp_path, capsys, "--out", "r.csv", "symbolic link")
    (tmp_path / "d").symlink_to("/proc/mount-env-test-d")
    refused(["rig", "--duration", "0.1", "--out", "d/r.csv"], tmp_path, capsys, "--out", "d/r.csv", "d is a symbolic")
    refused(["benchmark", "--scenarios", "idle", "--controllers", "passive", "--seeds", "1", "--json", "d/b.json"],
            tmp_path, capsys, "--json", "d/b.json")
    (tmp_path / "ok.csv").symlink_to("real.csv")
    code, _, err = run(["rig", "--duration", "0.1", "--out", "ok.csv"], capsys)
    assert code == 0, err
    assert (tmp_path / "ok.csv").is_symlink() and (tmp_path / "real.csv").stat().st_size > 100


def test_a_benchmark_file_that_is_a_folder_already_is_refused_before_any_episode(tmp_path, capsys):
    """Each file an output folder will hold is checked with the folder: a family member's file
    (or a plot) that is a folder now is refused up front, not after the episodes ran."""
    (tmp_path / "out" / "family" / "family-01.yaml").mkdir(parents=True)
    line = refused(["benchmark", "--scenarios", "idle", "--controllers", "passive", "--seeds", "1", "--plant",
                    "family:2", "--json", tmp_path / "out" / "b.json"], tmp_path, capsys, "family-01.yaml", "a folder")
    assert "member file" in line
    (tmp_path / "plots" / "traces_idle.png").mkdir(parents=True)
    refused(["benchmark", "--scenarios", "idle", "--controllers", "passive", "--seeds", "1", "--plots",
             tmp_path / "plots"], tmp_path, capsys, "traces_idle.png", "a folder")


def test_rig_names_its_option_when_the_duration_holds_no_samples(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    refused(["rig", "--duration", "1e-300", "--out", "r.csv"], tmp_path, capsys, "--duration", "0 samples")


def test_a_bad_mplbackend_in_the_shell_does_not_stop_a_figure(tmp_path):
    """Figures are files: matplotlib's validation of MPLBACKEND on import must not make
    ``--plot`` fail (a fresh process, since this one has imported matplotlib already)."""
    import os
    import subprocess
    import sys

    done = subprocess.run([sys.executable, "-m", "mount_env.cli", "stiffness", "--n", "3", "--plot", "p.png"],
                          cwd=tmp_path, env={**os.environ, "MPLBACKEND": "no-such-backend"},
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "p.png").stat().st_size > 1000


# ---------------------------------------------------- found by the held-out re-attack (round r5)


@pytest.mark.parametrize("env_id", ["CartPole-v1", "mount_env/Bogus-v0", 3])
def test_make_sb3_vec_env_of_another_id_names_it_and_the_ids_it_takes(env_id):
    from mount_env.envs.sb3 import make_sb3_vec_env
    from mount_env.errors import ConfigError

    with pytest.raises(ConfigError) as got:
        make_sb3_vec_env(env_id, n_envs=2)
    message = str(got.value)
    assert "\n" not in message and f"argument 'env_id': got {env_id!r}" in message
    assert message.endswith("mount_env/HydroMount-v0, mount_env/HydroMountCycle-v0, mount_env/HydroMountOnOff-v0")


def test_a_device_is_never_an_output(tmp_path, capsys, monkeypatch):
    """Found by round r6: --json /dev/full replaced the device node with a file (a rename over
    it, as root). A device, pipe or socket, or a link to one, is refused before any work."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "b.json").symlink_to("/dev/full")
    for target in ("/dev/full", "b.json"):
        refused(["benchmark", "--scenarios", "idle", "--controllers", "passive", "--seeds", "1", "--json", target],
                tmp_path, capsys, "--json", target, "a device, pipe or socket")
    assert Path("/dev/full").is_char_device()
