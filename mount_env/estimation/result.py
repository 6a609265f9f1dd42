"""What an identification produces, and how it is written to disk.

A result file is a complete mount parameter file (the keys of ``configs/mount/nominal.yaml``
at the top level, loadable by everything that loads that file) plus two sections that
:class:`~mount_env.params.MountParams` skips when loading:

- ``sigma:`` the 1-sigma [SI] of each identified parameter;
- ``identification:`` method, record name, fit error, which parameters the record could not
  determine, and the identifiability figures.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import MountEnvError
from ..params import MountParams, load_yaml_mapping, resolve_config, write_yaml_atomic

__all__ = [
    "IdentificationError",
    "ParameterTrace",
    "IdentificationResult",
    "load_result",
]


class IdentificationError(MountEnvError):
    """The estimator failed (diverged, ran away, or the record cannot support it)."""


@dataclass
class ParameterTrace:
    """Estimates over time, for the report's parameter plots.

    Attributes:
        t: (T,) time [s].
        values: parameter name -> (T,) estimate [SI].
        sigma: parameter name -> (T,) 1-sigma [SI].
    """

    t: np.ndarray
    values: dict[str, np.ndarray]
    sigma: dict[str, np.ndarray]


@dataclass
class IdentificationResult:
    """An identified mount with its uncertainty and everything the report plots.

    Attributes:
        method: ``"joint"`` or ``"paper"``.
        record: name of the record file.
        mount: the identified mount (known values plus the identified ones).
        initial: the initial guess the estimator started from.
        sigma: identified parameter name -> 1-sigma [SI].
        fit_error: RMS of (measured - model) dynamic ``F_T`` over RMS of the measured one.
        undetermined: parameters this record cannot determine (their sigma stays large).
        identifiability: figures of the sensitivity (Fisher) analysis, YAML-friendly.
        t: (T,) time [s] (from 0).
        x: (T,) measured dynamic displacement [m] (mean removed).
        F_T: (T,) measured dynamic transmitted force [N] (mean removed).
        F_T_model: (T,) the identified model's transmitted force for the measured ``x`` [N].
        slug_est: (T, 4) estimated ``[x_1, x_1', x_2, x_2']`` (the filter's states).
        slug_true: (T, 2) the record's simulated ``x_1, x_2`` where it has them, else None.
        trace: the estimates over time.
        notes: remarks worth showing a user (one line each).
    """

    method: str
    record: str
    mount: MountParams
    initial: MountParams
    sigma: dict[str, float]
    fit_error: float
    undetermined: list[str]
    identifiability: dict[str, Any]
    t: np.ndarray
    x: np.ndarray
    F_T: np.ndarray
    F_T_model: np.ndarray
    slug_est: np.ndarray
    slug_true: np.ndarray | None
    trace: ParameterTrace
    notes: list[str] = field(default_factory=list)

    @property
    def x_p_est(self) -> np.ndarray:
        """Primary-rubber displacement from the estimated slugs, Eq. (2) [m]."""
        p = self.mount
        return (p.A_1 * self.slug_est[:, 0] + p.A_2 * self.slug_est[:, 2]) / p.A_p

    def to_yaml_dict(self) -> dict[str, Any]:
        """The result file's content (see the module docstring)."""
        out: dict[str, Any] = dict(self.mount.to_dict())
        out["sigma"] = {k: float(v) for k, v in self.sigma.items()}
        out["identification"] = {
            "method": self.method,
            "record": self.record,
            "samples": int(self.t.size),
            "fit_error": float(self.fit_error),
            "undetermined": list(self.undetermined),
            "initial_guess": {k: float(getattr(self.initial, k)) for k in self.sigma},
            "identifiability": self.identifiability,
            "notes": list(self.notes),
        }
        return out

    def save(self, path: str | os.PathLike) -> None:
        """Write the result file atomically."""
        write_yaml_atomic(
            path,
            self.to_yaml_dict(),
            header=(
                f"Mount identified by mount-env ({self.method} method) from {self.record}.\n"
                "SI units. Top-level keys: a complete mount parameter file; 'sigma': 1-sigma of\n"
                "each identified parameter; 'identification': how it was obtained."
            ),
        )


def load_result(path: str | os.PathLike) -> tuple[MountParams, dict[str, float], dict[str, Any]]:
    """Read a result file: the mount, its sigma mapping and the identification section."""
    resolved = resolve_config(path, "mount")
    data = load_yaml_mapping(resolved)
    mount = MountParams.from_yaml(resolved)  # checks the sigma section too
    sigma = MountParams.sigma_of(data, str(resolved))
    meta = data.get("identification", {})
    return mount, sigma, meta if isinstance(meta, dict) else {}
