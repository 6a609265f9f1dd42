"""The virtual test rig: records that look like a real rig's.

A real rig preloads the mount with the engine's weight (800 N in the paper), then drives the
engine side with a shaker and records the displacement ``x`` and the transmitted force
``F_T`` with noisy sensors. The virtual rig does the same with a :class:`~mount_env.plant.Plant`:

1. simulate the dynamic response to the excitation, starting ``preroll`` seconds before the
   record for periodic excitations (so the record starts in steady state);
2. add the static preload: ``F_T += preload``, ``x += preload / A(0)`` (static deflection);
3. add white Gaussian noise to ``x`` and ``F_T``, each at ``snr_db`` against the RMS of its
   own dynamic part.

Extra columns ``p_a, u, x_1, x_2`` are the noise-free truth (a real rig has none of them).
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from .errors import ConfigError
from .excitation import RIG_EXCITATIONS, rig_excitation
from .files import outputs_together
from .model import static_stiffness
from .params import ActuatorParams, MountParams, NonlinearParams, write_yaml_atomic
from .records import SIGNAL_BOUNDS, STEP_BOUNDS, write_record
from .validation import (
    check_samples,
    choice,
    describe,
    integer,
    nonnegative,
    number,
    positive,
    spec_field,
    validate_dataclass,
)

if TYPE_CHECKING:
    from .plant import Trajectory

__all__ = ["RigSettings", "RigRecord", "run_rig", "sidecar_path", "save_rig_record"]


@dataclass(frozen=True)
class RigSettings:
    """How the rig runs; each field's unit and meaning is its spec (:meth:`describe` lists them).

    Bad values raise :class:`~mount_env.errors.ConfigError` naming the setting, the value and
    what was expected; the record must have at least 2 samples.
    """

    excitation: str = spec_field(choice("shaker excitation", RIG_EXCITATIONS), "multisine")
    duration: float = spec_field(positive("s", "record length"), 3.0)
    # rate and preload bounded as a record's time step and force are (records.STEP_BOUNDS,
    # SIGNAL_BOUNDS): the rig refuses at once what reading its record would refuse
    rate: float = spec_field(number("Hz", "sample rate (the simulation step is 1/rate)",
                                    low=float(round(1.0 / STEP_BOUNDS.high)),
                                    high=float(round(1.0 / STEP_BOUNDS.low))), 10_000.0)
    # bounded: below -40 dB the noise is 100 x the signal, a record of noise (and at -100 dB,
    # 10 m on a 0.1 mm engine signal, past the record's own bounds); above 300 dB the noise is
    # below float resolution (and 10^(dB/20) overflows past 6000 dB); inf: none
    snr_db: float = spec_field(
        number("dB", "sensor signal-to-noise ratio, each channel; inf: none", low=-40.0, high=300.0, inf=True), 40.0)
    seed: int = spec_field(integer("1", "noise seed", low=0), 0)
    preload: float = spec_field(number("N", "static preload (engine weight on the mount)", low=0.0,
                                       high=SIGNAL_BOUNDS["F_T"].high), 800.0)
    preroll: float = spec_field(nonnegative("s", "simulated before the record (periodic excitations only)"), 0.5)

    def __post_init__(self):
        validate_dataclass(self, "rig")
        check_samples("rig", f"--duration {self.duration:g} s with the preroll {self.preroll:g} s at --rate "
                      f"{self.rate:g} Hz", (self.duration + self.preroll) * self.rate)
        n = int(round(self.duration * self.rate))
        if n < 2:
            raise ConfigError(
                f"rig: --duration: got {self.duration!r} s, {n} samples at --rate {self.rate!r} Hz, "
                "expected at least 2 samples"
            )

    def describe(self) -> list[tuple[str, Any, str, str]]:
        """Rows of (setting, value, unit, meaning), for reports and docs."""
        return describe(self)


@dataclass
class RigRecord:
    """A virtual-rig record: measured columns, the truth behind them, and what made it."""

    columns: dict[str, np.ndarray]
    trajectory: Trajectory  # the dynamic simulation over the record (noise-free)
    truth: dict[str, Any] = field(default_factory=dict)


def run_rig(
    settings: RigSettings,
    mount: MountParams,
    actuator: ActuatorParams,
    nonlinear: NonlinearParams | None = None,
) -> RigRecord:
    """Run the virtual rig; see the module docstring for what it does."""
    from .plant import Plant  # here, so that RigSettings (the CLI's parser) needs no numba

    dt = 1.0 / settings.rate
    n = int(round(settings.duration * settings.rate))
    periodic = settings.excitation != "chirp"
    n_pre = int(round(settings.preroll * settings.rate)) if periodic else 0
    t_sim = (np.arange(n_pre + n) - n_pre) * dt
    x_dyn = rig_excitation(settings.excitation, t_sim, settings.duration)
    plant = Plant(mount, dt, actuator=actuator, nonlinear=nonlinear)
    traj = plant.simulate(x_dyn)
    traj = _tail(traj, n_pre)
    traj.t = traj.t - traj.t[0]

    x_static = settings.preload / static_stiffness(mount)
    rng = np.random.default_rng(settings.seed)
    x_meas = x_static + traj.x + _noise(rng, traj.x, settings.snr_db)
    F_meas = settings.preload + traj.F_T + _noise(rng, traj.F_T, settings.snr_db)
    columns = {
        "t": traj.t,
        "x": x_meas,
        "F_T": F_meas,
        "p_a": traj.p_a,
        "u": traj.u,
        "x_1": traj.x_1,
        "x_2": traj.x_2,
    }
    truth = {
        "mount": mount.to_dict(),
        "actuator": actuator.to_dict(),
        "nonlinear": plant.nonlinear.to_dict(),
        "record": {
            "excitation": settings.excitation,
            "duration": settings.duration,
            "rate": settings.rate,
            "snr_db": settings.snr_db,
            "seed": settings.seed,
            "preload": settings.preload,
            "static_deflection": x_static,
            "noise_sigma_x": _sigma(traj.x, settings.snr_db),
            "noise_sigma_F_T": _sigma(traj.F_T, settings.snr_db),
        },
    }
    return RigRecord(columns, traj, truth)


def sidecar_path(record_path: str | os.PathLike) -> Path:
    """Where the truth of a record is written: ``rec.csv`` -> ``rec.truth.yaml``."""
    p = Path(record_path)
    return p.with_name(p.stem + ".truth.yaml")


def save_rig_record(rec: RigRecord, path: str | os.PathLike) -> Path:
    """Write the record CSV and its truth sidecar (both atomically); returns the sidecar path.

    The sidecar has sections ``mount`` (loadable as a mount parameter file),
    ``actuator``, ``nonlinear`` and ``record`` (settings and noise levels).
    """
    side = sidecar_path(path)
    with outputs_together():  # no record without its truth, and a failure leaves an earlier pair as it was
        write_record(path, rec.columns)
        write_yaml_atomic(
            side,
            rec.truth,
            header="Virtual-rig truth: the parameters and settings that made "
            f"{Path(path).name}.\nSI units.",
        )
    return side


def _sigma(signal: np.ndarray, snr_db: float) -> float:
    if np.isinf(snr_db) and snr_db > 0:
        return 0.0
    rms = float(np.sqrt(np.mean((signal - signal.mean()) ** 2)))
    return rms / 10.0 ** (snr_db / 20.0)


def _noise(rng: np.random.Generator, signal: np.ndarray, snr_db: float) -> np.ndarray:
    return rng.normal(0.0, 1.0, signal.size) * _sigma(signal, snr_db)


def _tail(traj: Trajectory, start: int) -> Trajectory:
    """The part of a trajectory from sample ``start`` on."""
    from .plant import Trajectory

    return Trajectory(**{k: v[start:] for k, v in vars(traj).items()})
