"""Rig records on disk: a CSV with a header, one column per signal, SI units.

Required columns ``t, x, F_T`` (s, m, N). A virtual-rig record adds ``p_a, u`` (air-chamber
pressure [Pa], valve command [1]) and the true slug displacements ``x_1, x_2`` [m], which a
real rig cannot measure. Other columns are kept and ignored unless asked for.

Reading validates what every user of a record relies on; a problem raises
:class:`~mount_env.errors.RecordError` naming the file, the column and the row (1-based data
row, as a spreadsheet shows it below the header). What is read:

- UTF-8 text (a byte-order mark, as spreadsheets write, is skipped), LF or CRLF line ends;
- a header naming each column once;
- numbers as :func:`~mount_env.validation.number_from_text` reads them (``8_00`` is no number);
- signals of physical size (:data:`SIGNAL_BOUNDS`: a record in mm or kN is refused, not
  identified 1000x off) on a uniform time axis of step :data:`STEP_BOUNDS`;
- at most :data:`~mount_env.validation.MAX_SAMPLES` samples, :data:`MAX_VALUES` numbers in
  all and lines of :data:`MAX_LINE_CHARS`: a hostile file is refused before it fills memory.

Writing checks the same bounds, so that a record written is a record that can be read.
"""

from __future__ import annotations

import codecs
import csv
import io
import os
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import BinaryIO

import numpy as np

from .errors import RecordError
from .files import check_regular, write_text_atomic
from .validation import MAX_SAMPLES, Spec, check_finite_output, cut, number, number_from_text, shown

__all__ = [
    "Record", "read_record", "write_record", "REQUIRED_COLUMNS", "SIGNAL_BOUNDS", "STEP_BOUNDS", "MAX_VALUES",
    "MAX_LINE_CHARS",
]

REQUIRED_COLUMNS = ("t", "x", "F_T")

#: The signals a record's columns may hold, by column: what a mount on a rig can do, with
#: margin (mount deflections are millimetres, forces kilonewtons; an absolute pressure above
#: 100 bar is no vehicle's supply). A value beyond is a unit mistake or a broken sensor, and
#: would overflow the identification's squares and covariances.
SIGNAL_BOUNDS: dict[str, Spec] = {
    "x": number("m", "an engine-side displacement", low=-1.0, high=1.0),
    "F_T": number("N", "a transmitted force", low=-1e6, high=1e6),
    "x_1": number("m", "a slug displacement", low=-1.0, high=1.0),
    "x_2": number("m", "a slug displacement", low=-1.0, high=1.0),
    "p_a": number("Pa", "an absolute air-chamber pressure", low=0.0, high=1e7),
    "u": number("1", "a valve command", low=0.0, high=1.0),
}
#: The time step a record may have [s]: a sample rate from 1 Hz to 1 GHz.
STEP_BOUNDS = number("s", "a time step (sample rate 1 Hz to 1 GHz)", low=1e-9, high=1.0)
#: The most numbers a record may hold in all (samples x columns): 10^8 is 800 MB of arrays,
#: the rig's seven columns of MAX_SAMPLES samples.
MAX_VALUES = 100_000_000
#: The longest line of a record, characters: a row is a few numbers (the rig's is about 130).
MAX_LINE_CHARS = 10_000


@dataclass
class Record:
    """A validated rig record.

    Attributes:
        name: file name it was read from.
        columns: column name -> (T,) float array.
        dt: sample interval [s] (the time axis is uniform).
    """

    name: str
    columns: dict[str, np.ndarray]
    dt: float

    def __getitem__(self, key: str) -> np.ndarray:
        return self.columns[key]

    def __contains__(self, key: str) -> bool:
        return key in self.columns

    def __len__(self) -> int:
        return self.columns["t"].size

    @property
    def rate(self) -> float:
        """Sample rate [Hz]."""
        return 1.0 / self.dt


def write_record(path: str | os.PathLike, columns: Mapping[str, np.ndarray]) -> None:
    """Write columns (equal lengths) as CSV with a header; atomic (never half-written).

    Raises:
        RecordError: a required column missing, or a record that :func:`read_record` would
            refuse for its values (a signal beyond :data:`SIGNAL_BOUNDS`, a step beyond
            :data:`STEP_BOUNDS`).
        ConfigError: a value not finite (the computation that made it overflowed).
    """
    names = list(columns)
    for req in REQUIRED_COLUMNS:
        if req not in columns:
            raise RecordError(f"{path}: cannot write a record without column {req!r}")
    data = np.column_stack([np.asarray(columns[n], dtype=float) for n in names])
    cols = {n: data[:, j] for j, n in enumerate(names)}
    check_finite_output(str(path), **{f"column {n!r}": v for n, v in cols.items()})
    rows = range(1, data.shape[0] + 1)  # as read_record numbers them
    _check_signals(str(path), cols, rows)
    _check_steps(str(path), cols["t"], rows)
    buf = io.StringIO()
    np.savetxt(buf, data, delimiter=",", header=",".join(names), comments="", fmt="%.12g")
    write_text_atomic(path, buf.getvalue())


def read_record(
    path: str | os.PathLike,
    required: Sequence[str] = REQUIRED_COLUMNS,
    min_samples: int = 2,
    uniform_rtol: float = 1e-6,
    max_samples: int | None = None,
) -> Record:
    """Read and validate a record (see the module docstring for what is accepted).

    Arguments:
        path: the CSV file.
        required: columns that must be present.
        min_samples: fewest rows accepted.
        uniform_rtol: how far (relative to the mean step) a time step may differ from the mean.
        max_samples: most rows accepted (default :data:`~mount_env.validation.MAX_SAMPLES`).

    Raises:
        RecordError: file missing, unreadable or not UTF-8, a line too long, a missing or
            repeated column, a non-numeric, NaN or infinite value or one beyond its signal's
            bounds (with its row), a non-increasing, non-uniform or out-of-range time step
            (with its row), too few or too many samples, or a required signal that is flat.
    """
    p = Path(path)
    limit = MAX_SAMPLES if max_samples is None else max_samples
    check_regular(p, RecordError)
    try:
        with open(p, "rb") as fh:
            header, row_no, values = _parse(p, fh, required, limit)
    except FileNotFoundError:
        raise RecordError(f"{p}: file not found") from None
    except OSError as exc:
        raise RecordError(f"{p}: cannot read file ({exc.strerror or exc})") from None
    min_samples = max(min_samples, 2)  # a time axis needs two samples
    if len(row_no) < min_samples:
        raise RecordError(f"{p}: {len(row_no)} samples, expected at least {min_samples}")
    bad_rows, bad_cols = np.nonzero(~np.isfinite(values))
    if bad_rows.size:
        i, j = bad_rows[0], bad_cols[0]
        raise RecordError(
            f"{p}: row {row_no[i]}, column {header[j]!r}: {float(values[i, j])!r} is not finite"
        )
    columns = {h: values[:, j].copy() for j, h in enumerate(header)}
    _check_signals(str(p), columns, row_no)
    t = columns["t"]
    dts = _check_steps(str(p), t, row_no)
    dt = (t[-1] - t[0]) / (t.size - 1)
    off = np.nonzero(np.abs(dts - dt) > uniform_rtol * dt)[0]
    if off.size:
        i = off[0] + 1
        raise RecordError(
            f"{p}: row {row_no[i]}, column 't': step {float(dts[off[0]])!r} s differs from the mean step "
            f"{float(dt)!r} s; expected a uniform time axis"
        )
    for c in required:
        with np.errstate(over="ignore"):  # the span of a column with no bounds may overflow: not flat
            flat = c != "t" and np.ptp(columns[c]) == 0.0
        if flat:
            raise RecordError(f"{p}: column {c!r} is flat (constant {float(columns[c][0])!r}); nothing to fit")
    return Record(p.name, columns, float(dt))


def _lines(p: Path, fh: BinaryIO) -> Iterator[str]:
    """The file's lines as text, each refused beyond MAX_LINE_CHARS bytes before it is read
    whole, or when it is not UTF-8 (a byte-order mark before the first is skipped)."""
    n = 0
    while True:
        raw = fh.readline(MAX_LINE_CHARS + 1)
        if not raw:
            return
        n += 1
        if len(raw) > MAX_LINE_CHARS:
            raise RecordError(f"{p}: line {n}: longer than {MAX_LINE_CHARS:,} characters; expected a row of "
                              "a few numbers")
        if n == 1 and raw.startswith(codecs.BOM_UTF8):
            raw = raw[len(codecs.BOM_UTF8):]
        try:
            yield raw.decode("utf-8")
        except UnicodeDecodeError as exc:
            raise RecordError(f"{p}: line {n}: not UTF-8 text (byte 0x{raw[exc.start]:02x} at column "
                              f"{exc.start + 1}); expected a UTF-8 text file") from None


def _parse(p: Path, fh: BinaryIO, required: Sequence[str], limit: int) -> tuple[list[str], list[int], np.ndarray]:
    """Header, file row numbers (header = row 0) and values of the data rows; blank rows are
    skipped but keep their number."""
    reader = csv.reader(_lines(p, fh))
    try:
        first = next(reader, None)
        if first is None:
            raise RecordError(f"{p}: empty file; expected a header with columns {', '.join(required)}")
        header = [h.strip() for h in first]
        missing = [c for c in required if c not in header]
        if missing:
            raise RecordError(
                f"{p}: missing column {missing[0]!r}; header has {cut(', '.join(header)) or '(nothing)'}, "
                f"expected at least {', '.join(required)}"
            )
        seen: dict[str, int] = {}
        for j, h in enumerate(header):
            if h in seen:
                raise RecordError(f"{p}: column {shown(h)} appears twice in the header (fields {seen[h] + 1} and "
                                  f"{j + 1}); expected each column once")
            seen[h] = j
        width = len(header)
        most = min(limit, MAX_VALUES // width)
        values = np.empty((min(most, 4096), width))
        row_no: list[int] = []
        for n, r in enumerate(reader, 1):
            if not any(c.strip() for c in r):
                continue
            if len(r) != width:
                raise RecordError(f"{p}: row {n}: {len(r)} fields, expected {width} like the header")
            k = len(row_no)
            if k == most:
                raise RecordError(f"{p}: row {n}: more than {most:,} samples of {width} columns; expected at most "
                                  f"{limit:,} samples and {MAX_VALUES:,} numbers in all")
            if k == values.shape[0]:
                values = np.concatenate([values, np.empty((min(most, 2 * k) - k, width))])
            try:
                values[k] = [number_from_text(c) for c in r]
            except ValueError:
                j = next(j for j, c in enumerate(r) if not _is_number(c))
                raise RecordError(f"{p}: row {n}, column {header[j]!r}: {shown(r[j])} is not a number") from None
            row_no.append(n)
    except csv.Error as exc:
        raise RecordError(f"{p}: line {reader.line_num}: not a CSV row ({exc})") from None
    return header, row_no, values[: len(row_no)]


def _check_signals(source: str, columns: Mapping[str, np.ndarray], row_no: Sequence[int]) -> None:
    """Refuse a value beyond its signal's bounds (:data:`SIGNAL_BOUNDS`), naming the first."""
    for name, spec in SIGNAL_BOUNDS.items():
        if name not in columns:
            continue
        v = columns[name]
        out = np.flatnonzero((v < spec.low) | (v > spec.high))
        if out.size:
            i = int(out[0])
            raise RecordError(f"{source}: row {row_no[i]}, column {name!r}: got {float(v[i])!r}, expected "
                              f"{spec.expected_text}, {spec.doc} of physical size (check the column's unit)")


def _check_steps(source: str, t: np.ndarray, row_no: Sequence[int]) -> np.ndarray:
    """The time steps; refused where one does not increase or is beyond :data:`STEP_BOUNDS`."""
    with np.errstate(over="ignore", invalid="ignore"):  # a step between huge times: inf, refused below
        dts = np.diff(t)
    nonpos = np.nonzero(~(dts > 0))[0]
    if nonpos.size:
        i = nonpos[0] + 1
        raise RecordError(
            f"{source}: row {row_no[i]}, column 't': time {float(t[i])!r} does not increase "
            f"(previous row {float(t[i - 1])!r})"
        )
    out = np.flatnonzero((dts < STEP_BOUNDS.low) | (dts > STEP_BOUNDS.high))
    if out.size:
        i = int(out[0]) + 1
        raise RecordError(f"{source}: row {row_no[i]}, column 't': step {float(dts[i - 1])!r} s, expected "
                          f"{STEP_BOUNDS.expected_text}, {STEP_BOUNDS.doc}")
    return dts


def _is_number(s: str) -> bool:
    try:
        number_from_text(s)
        return True
    except ValueError:
        return False
