"""Rig records on disk: a CSV with a header, one column per signal, SI units.

Required columns ``t, x, F_T`` (s, m, N). A virtual-rig record adds ``p_a, u`` (air-chamber
pressure [Pa], valve command [1]) and the true slug displacements ``x_1, x_2`` [m], which a
real rig cannot measure. Other columns are kept and ignored unless asked for.

Reading validates what every user of a record relies on; a problem raises
:class:`~mount_env.errors.RecordError` naming the file, the column and the row (1-based data
row, as a spreadsheet shows it below the header).
"""

from __future__ import annotations

import csv
import io
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .errors import RecordError
from .files import read_text, write_text_atomic
from .validation import check_finite_output

__all__ = ["Record", "read_record", "write_record", "REQUIRED_COLUMNS"]

REQUIRED_COLUMNS = ("t", "x", "F_T")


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
    """Write columns (equal lengths) as CSV with a header; atomic (never half-written)."""
    names = list(columns)
    for req in REQUIRED_COLUMNS:
        if req not in columns:
            raise RecordError(f"{path}: cannot write a record without column {req!r}")
    data = np.column_stack([np.asarray(columns[n], dtype=float) for n in names])
    check_finite_output(str(path), **{f"column {n!r}": data[:, j] for j, n in enumerate(names)})
    buf = io.StringIO()
    np.savetxt(buf, data, delimiter=",", header=",".join(names), comments="", fmt="%.12g")
    write_text_atomic(path, buf.getvalue())


def read_record(
    path: str | os.PathLike,
    required: Sequence[str] = REQUIRED_COLUMNS,
    min_samples: int = 2,
    uniform_rtol: float = 1e-6,
) -> Record:
    """Read and validate a record.

    Arguments:
        path: the CSV file.
        required: columns that must be present.
        min_samples: fewest rows accepted.
        uniform_rtol: how far (relative to the mean step) a time step may differ from the mean.

    Raises:
        RecordError: file missing or unreadable, missing column, a non-numeric, NaN or
            infinite value (with its row), a non-increasing or non-uniform time axis (with
            its row), too few samples, or a required signal that is flat.
    """
    p = Path(path)
    text = read_text(p, RecordError)
    rows = list(csv.reader(io.StringIO(text)))
    if not rows:
        raise RecordError(f"{p}: empty file; expected a header with columns {', '.join(required)}")
    header = [h.strip() for h in rows[0]]
    missing = [c for c in required if c not in header]
    if missing:
        raise RecordError(
            f"{p}: missing column {missing[0]!r}; header has {', '.join(header) or '(nothing)'}, "
            f"expected at least {', '.join(required)}"
        )
    # Blank lines are skipped, but rows keep their number in the file (header = row 0).
    numbered = [(n, r) for n, r in enumerate(rows[1:], 1) if r and any(c.strip() for c in r)]
    row_no = [n for n, _ in numbered]
    body = [r for _, r in numbered]
    min_samples = max(min_samples, 2)  # a time axis needs two samples
    if len(body) < min_samples:
        raise RecordError(f"{p}: {len(body)} samples, expected at least {min_samples}")
    width = len(header)
    values = np.empty((len(body), width))
    for i, r in enumerate(body):
        if len(r) != width:
            raise RecordError(f"{p}: row {row_no[i]}: {len(r)} fields, expected {width} like the header")
        try:
            values[i] = [float(c) for c in r]
        except ValueError:
            bad = next(c for c in r if not _is_float(c))
            col = header[r.index(bad)]
            raise RecordError(f"{p}: row {row_no[i]}, column {col!r}: {bad!r} is not a number") from None
    bad_rows, bad_cols = np.nonzero(~np.isfinite(values))
    if bad_rows.size:
        i, j = bad_rows[0], bad_cols[0]
        raise RecordError(
            f"{p}: row {row_no[i]}, column {header[j]!r}: {float(values[i, j])!r} is not finite"
        )
    columns = {h: values[:, j].copy() for j, h in enumerate(header)}
    t = columns["t"]
    dts = np.diff(t)
    nonpos = np.nonzero(dts <= 0)[0]
    if nonpos.size:
        i = nonpos[0] + 1
        raise RecordError(
            f"{p}: row {row_no[i]}, column 't': time {float(t[i])!r} does not increase "
            f"(previous row {float(t[i - 1])!r})"
        )
    dt = (t[-1] - t[0]) / (t.size - 1)
    off = np.nonzero(np.abs(dts - dt) > uniform_rtol * dt)[0]
    if off.size:
        i = off[0] + 1
        raise RecordError(
            f"{p}: row {row_no[i]}, column 't': step {float(dts[off[0]])!r} s differs from the mean step "
            f"{float(dt)!r} s; expected a uniform time axis"
        )
    for c in required:
        if c != "t" and np.ptp(columns[c]) == 0.0:
            raise RecordError(f"{p}: column {c!r} is flat (constant {float(columns[c][0])!r}); nothing to fit")
    return Record(p.name, columns, float(dt))


def _is_float(s: str) -> bool:
    try:
        float(s)
        return True
    except ValueError:
        return False
