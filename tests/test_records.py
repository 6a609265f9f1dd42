"""Rig records on disk: round trip, validation on read, atomic writes."""

from __future__ import annotations

import os
import pathlib
import stat

import numpy as np
import pytest

from mount_env import files, records
from mount_env.errors import MountEnvError, RecordError
from mount_env.files import default_file_mode
from mount_env.records import read_record, write_record

N = 50
DT = 1e-3


def _columns(n: int = N) -> dict[str, np.ndarray]:
    t = np.arange(n) * DT
    return {
        "t": t,
        "x": 7.7e-3 + 1e-4 * np.sin(2 * np.pi * 25 * t),
        "F_T": 800.0 + 10.0 * np.cos(2 * np.pi * 25 * t + 0.3),
    }


def _csv_lines(n: int = N) -> list[list[str]]:
    """Header row + data rows as strings (row r of the data is lines[r])."""
    c = _columns(n)
    lines = [["t", "x", "F_T"]]
    for i in range(n):
        lines.append([repr(float(c[k][i])) for k in ("t", "x", "F_T")])
    return lines


def _write(path: pathlib.Path, lines: list[list[str]]) -> pathlib.Path:
    path.write_text("".join(",".join(r) + "\n" for r in lines), encoding="utf-8")
    return path


# --------------------------------------------------------------------------- round trip


def test_write_read_round_trip(tmp_path):
    rng = np.random.default_rng(3)
    n = 400
    cols = {
        "t": np.arange(n) / 10_000.0,
        "x": 7.7e-3 + 1e-4 * rng.standard_normal(n),
        "F_T": 800.0 + 11.0 * rng.standard_normal(n),
        "p_a": 101325.0 - 5e4 * rng.random(n),
        "x_1": 1e-3 * rng.standard_normal(n),
    }
    path = tmp_path / "rec.csv"
    write_record(path, cols)
    assert path.read_text().splitlines()[0] == "t,x,F_T,p_a,x_1"
    rec = read_record(path)
    assert list(rec.columns) == list(cols)
    for k, v in cols.items():
        np.testing.assert_allclose(rec[k], v, rtol=6e-12, atol=0, err_msg=k)
    assert len(rec) == n
    assert rec.dt == pytest.approx(1e-4, rel=1e-12)
    assert rec.rate == pytest.approx(1e4, rel=1e-12)
    assert rec.name == "rec.csv"
    assert "p_a" in rec and "nothing" not in rec


def test_write_requires_t_x_F_T(tmp_path):
    cols = _columns()
    del cols["F_T"]
    with pytest.raises(RecordError, match="F_T"):
        write_record(tmp_path / "r.csv", cols)
    assert list(tmp_path.iterdir()) == []


def test_extra_columns_are_kept(tmp_path):
    lines = _csv_lines()
    lines[0] += ["u", "temp"]
    for i, r in enumerate(lines[1:]):
        r += [str(i % 2), repr(20.0 + i)]
    rec = read_record(_write(tmp_path / "extra.csv", lines))
    assert list(rec.columns) == ["t", "x", "F_T", "u", "temp"]
    np.testing.assert_array_equal(rec["u"], np.arange(N) % 2)
    np.testing.assert_array_equal(rec["temp"], 20.0 + np.arange(N))
    # a flat extra column is fine (only required signals must vary)
    lines = _csv_lines()
    lines[0].append("u")
    for r in lines[1:]:
        r.append("0")
    assert np.all(read_record(_write(tmp_path / "flat_extra.csv", lines))["u"] == 0)


# --------------------------------------------------------------------------- bad records


def _set(lines, row, col, value):
    lines[row][lines[0].index(col)] = value
    return lines


def _drop_column(lines, col):
    j = lines[0].index(col)
    return [r[:j] + r[j + 1 :] for r in lines]


def _flat(lines, col):
    j = lines[0].index(col)
    for r in lines[1:]:
        r[j] = "0.25"
    return lines


def _repeat_t(lines, row):
    lines[row][0] = lines[row - 1][0]
    return lines


def _shift_t(lines, row, by):
    lines[row][0] = repr(float(lines[row][0]) + by)
    return lines


def _short_row(lines, row):
    lines[row] = lines[row][:2]
    return lines


# (id, mutation of the lines, required fragments of the message)
BAD = [
    ("missing-column", lambda L: _drop_column(L, "F_T"), ["missing column", "'F_T'"]),
    ("missing-t", lambda L: _drop_column(L, "t"), ["missing column", "'t'"]),
    ("nan", lambda L: _set(L, 7, "x", "nan"), ["row 7", "'x'", "nan", "not finite"]),
    ("inf", lambda L: _set(L, 9, "F_T", "inf"), ["row 9", "'F_T'", "inf", "not finite"]),
    ("minus-inf", lambda L: _set(L, 3, "x", "-inf"), ["row 3", "'x'", "-inf"]),
    ("non-numeric", lambda L: _set(L, 4, "x", "abc"), ["row 4", "'x'", "'abc'", "not a number"]),
    ("empty-cell", lambda L: _set(L, 12, "F_T", ""), ["row 12", "'F_T'", "not a number"]),
    ("ragged-row", lambda L: _short_row(L, 5), ["row 5", "2 fields", "expected 3"]),
    ("non-increasing-t", lambda L: _repeat_t(L, 10), ["row 10", "'t'", "does not increase"]),
    ("decreasing-t", lambda L: _shift_t(L, 30, -5 * DT), ["row 30", "'t'", "does not increase"]),
    ("non-uniform-t", lambda L: _shift_t(L, 20, 0.3 * DT), ["row 20", "'t'", "uniform"]),
    ("flat-x", lambda L: _flat(L, "x"), ["'x'", "flat", "0.25"]),
    ("flat-F_T", lambda L: _flat(L, "F_T"), ["'F_T'", "flat", "0.25"]),
]


@pytest.mark.parametrize("mutate, fragments", [b[1:] for b in BAD], ids=[b[0] for b in BAD])
def test_bad_record_raises_naming_file_row_column(tmp_path, mutate, fragments):
    path = _write(tmp_path / "bad.csv", mutate(_csv_lines()))
    with pytest.raises(RecordError) as info:
        read_record(path)
    msg = str(info.value)
    assert str(path) in msg
    for frag in fragments:
        assert frag in msg, (frag, msg)
    assert "np.float64" not in msg  # plain numbers in user-facing messages
    assert "\n" not in msg


def test_the_named_row_is_the_bad_one(tmp_path):
    # The same defect at different rows must name different rows.
    for row in (2, 17, N):
        path = _write(tmp_path / f"nan{row}.csv", _set(_csv_lines(), row, "F_T", "nan"))
        with pytest.raises(RecordError, match=rf"row {row}, column 'F_T'"):
            read_record(path)


def test_too_few_samples(tmp_path):
    path = _write(tmp_path / "short.csv", _csv_lines(N))
    with pytest.raises(RecordError) as info:
        read_record(path, min_samples=N + 1)
    msg = str(info.value)
    assert str(path) in msg and f"{N} samples" in msg and str(N + 1) in msg
    assert len(read_record(path, min_samples=N)) == N
    one = _write(tmp_path / "one.csv", _csv_lines(1))
    with pytest.raises(RecordError, match="1 samples"):
        read_record(one)


def test_empty_file(tmp_path):
    path = tmp_path / "empty.csv"
    path.write_text("")
    with pytest.raises(RecordError) as info:
        read_record(path)
    assert str(path) in str(info.value) and "empty" in str(info.value)


def test_header_only(tmp_path):
    path = tmp_path / "header.csv"
    path.write_text("t,x,F_T\n")
    with pytest.raises(RecordError, match="0 samples"):
        read_record(path)


def test_missing_file(tmp_path):
    path = tmp_path / "nope.csv"
    with pytest.raises(RecordError) as info:
        read_record(path)
    assert str(path) in str(info.value) and "not found" in str(info.value)


def test_required_columns_are_configurable(tmp_path):
    path = _write(tmp_path / "r.csv", _csv_lines())
    with pytest.raises(RecordError, match="missing column 'p_a'"):
        read_record(path, required=("t", "x", "F_T", "p_a"))


def test_record_error_hierarchy():
    assert issubclass(RecordError, ValueError) and issubclass(RecordError, MountEnvError)


# --------------------------------------------------------------------------- atomic writes


def _leftovers(folder: pathlib.Path, keep: set[str]) -> list[str]:
    return sorted(p.name for p in folder.iterdir() if p.name not in keep)


def _boom(*args, **kwargs):
    raise OSError("disk full (simulated)")


@pytest.mark.parametrize("existing", [False, True], ids=["absent", "existing"])
def test_write_atomic_when_formatting_fails(tmp_path, monkeypatch, existing):
    dest = tmp_path / "rec.csv"
    if existing:
        dest.write_text("old contents\n")
    monkeypatch.setattr(records.np, "savetxt", _boom)
    with pytest.raises(OSError, match="simulated"):
        write_record(dest, _columns())
    if existing:
        assert dest.read_text() == "old contents\n"
    else:
        assert not dest.exists()
    assert _leftovers(tmp_path, {"rec.csv"}) == []


@pytest.mark.parametrize("existing", [False, True], ids=["absent", "existing"])
def test_write_atomic_when_the_text_writer_fails_half_way(tmp_path, monkeypatch, existing):
    dest = tmp_path / "rec.csv"
    if existing:
        dest.write_text("old contents\n")
    real_write_text = pathlib.Path.write_text

    def half_then_fail(self, data, *args, **kwargs):
        real_write_text(self, data[: len(data) // 2], *args, **kwargs)
        raise OSError("disk full (simulated)")

    monkeypatch.setattr(pathlib.Path, "write_text", half_then_fail)
    with pytest.raises(OSError, match="simulated"):
        write_record(dest, _columns())
    monkeypatch.undo()
    if existing:
        assert dest.read_text() == "old contents\n"
    else:
        assert not dest.exists()
    assert _leftovers(tmp_path, {"rec.csv"}) == []


def test_write_atomic_when_the_rename_fails(tmp_path, monkeypatch):
    dest = tmp_path / "rec.csv"
    dest.write_text("old contents\n")
    monkeypatch.setattr(files.os, "replace", _boom)
    with pytest.raises(OSError, match="simulated"):
        write_record(dest, _columns())
    monkeypatch.undo()
    assert dest.read_text() == "old contents\n"
    assert _leftovers(tmp_path, {"rec.csv"}) == []


def test_successful_write_replaces_leaves_no_temp_and_has_normal_mode(tmp_path):
    dest = tmp_path / "sub" / "rec.csv"  # the folder is created
    write_record(dest, _columns())
    write_record(dest, _columns(N + 5))  # overwrite
    assert len(read_record(dest)) == N + 5
    assert _leftovers(dest.parent, {"rec.csv"}) == []
    assert stat.S_IMODE(os.stat(dest).st_mode) == default_file_mode()


def test_rows_keep_their_file_numbers_across_blank_lines(tmp_path):
    path = tmp_path / "blank.csv"
    path.write_text("t,x,F_T\n0,1,2\n\n0.1,2,3\n0.2,nan,4\n")
    with pytest.raises(RecordError, match=r"row 4, column 'x'"):
        read_record(path)
