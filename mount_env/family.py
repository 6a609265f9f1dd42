"""A family of held-out plants: mounts drawn around the nominal one, to score controllers on
mounts they were not designed on.

Member ``i`` of ``family(n, seed)`` is drawn from its own random stream
(``SeedSequence(seed).spawn(n)[i]``), so member 3 is the same in a family of 4 and of 40,
and any benchmark row can be rerun from the member's file.

The distribution (all independent; sizes ASSUMED: plausible production scatter and ageing of
a hydraulic mount and of its vacuum supply, not measured):

=====================================  ========================================================
what                                   drawn
=====================================  ========================================================
``c_1, k_1, c_2, k_2, k_p``            each log-uniform in [1/1.25, 1.25] x nominal (about
                                       +-25 %); the known parameters (``k_r``, areas, masses)
                                       stay nominal: a rig measures them
turbulent orifice loss ``c_q1, c_q2``  on; each log-uniform in [0.5, 2] x the "true" plant's
rubber stiffening ``beta``             on; log-uniform in [0.5, 2] x the "true" plant's
chamber volume ``V_a``                 uniform in [0.85, 1.15] x nominal
vacuum level ``p_vac``                 uniform in [0.85, 1.15] x nominal (absolute pressure)
=====================================  ========================================================

A member file (:func:`write_family`) has the sections ``mount:``, ``actuator:`` and
``nonlinear:``, so the same file loads as each: ``plant=FILE, actuator=FILE, nonlinear=FILE``.
"""

from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .errors import ConfigError
from .params import ActuatorParams, MountParams, NonlinearParams, write_yaml_atomic
from .validation import shown

__all__ = ["FamilyMember", "family", "write_family", "parse_family", "FAMILY_MAX", "MOUNT_SPREAD"]

#: log-uniform half-width of the mount's unknown parameters (factor)
MOUNT_SPREAD = 1.25
#: log-uniform half-width of the nonlinear strengths (factor)
NONLINEAR_SPREAD = 2.0
#: uniform relative half-width of the chamber volume and the vacuum level
ACTUATOR_SPREAD = 0.15
#: the largest family a command accepts
FAMILY_MAX = 64


@dataclass(frozen=True)
class FamilyMember:
    """One held-out plant: its index in the family, and its three parameter sets."""

    index: int
    mount: MountParams
    actuator: ActuatorParams
    nonlinear: NonlinearParams

    @property
    def name(self) -> str:
        return f"family-{self.index:02d}"


def _log_uniform(rng: np.random.Generator, spread: float) -> float:
    return float(math.exp(rng.uniform(-math.log(spread), math.log(spread))))


def family(n: int, seed: int = 0, mount: MountParams | None = None, actuator: ActuatorParams | None = None,
           nonlinear: NonlinearParams | None = None) -> list[FamilyMember]:
    """``n`` members drawn around ``mount`` (default the nominal one), ``actuator`` (default
    the shipped pneumatic one) and ``nonlinear`` (default the "true" plant's strengths).

    Raises:
        ConfigError: ``n`` not a whole number in [1, FAMILY_MAX] or ``seed`` not >= 0.
    """
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or not 1 <= n <= FAMILY_MAX:
        raise ConfigError(f"family: size {n!r}, expected a whole number from 1 to {FAMILY_MAX}")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ConfigError(f"family: seed {seed!r}, expected a whole number >= 0")
    mount = mount if mount is not None else MountParams.from_yaml("nominal")
    actuator = actuator if actuator is not None else ActuatorParams.from_yaml("pneumatic")
    nonlinear = nonlinear if nonlinear is not None else NonlinearParams.from_yaml("true")
    members = []
    for i, ss in enumerate(np.random.SeedSequence(int(seed)).spawn(int(n))):
        rng = np.random.default_rng(ss)
        m = mount.replace(**{k: getattr(mount, k) * _log_uniform(rng, MOUNT_SPREAD) for k in MountParams.UNKNOWN})
        nl = nonlinear.replace(
            orifice_turbulence=True, rubber_stiffening=True,
            c_q1=nonlinear.c_q1 * _log_uniform(rng, NONLINEAR_SPREAD),
            c_q2=nonlinear.c_q2 * _log_uniform(rng, NONLINEAR_SPREAD),
            beta=nonlinear.beta * _log_uniform(rng, NONLINEAR_SPREAD),
        )
        a = actuator.replace(
            V_a=actuator.V_a * (1.0 + rng.uniform(-ACTUATOR_SPREAD, ACTUATOR_SPREAD)),
            p_vac=actuator.p_vac * (1.0 + rng.uniform(-ACTUATOR_SPREAD, ACTUATOR_SPREAD)),
        )
        members.append(FamilyMember(i, m, a, nl))
    return members


def write_family(folder: str | os.PathLike, members: list[FamilyMember]) -> list[Path]:
    """One file per member, ``<folder>/family-XX.yaml``, each written whole; returns the paths."""
    out = Path(folder)
    paths = []
    for m in members:
        p = out / f"{m.name}.yaml"
        write_yaml_atomic(
            p, {"mount": m.mount.to_dict(), "actuator": m.actuator.to_dict(), "nonlinear": m.nonlinear.to_dict()},
            header=f"Held-out plant {m.index} of a mount-env family (mount_env/family.py): load it as\n"
            f"plant=, actuator= and nonlinear= of an environment. SI units.",
        )
        paths.append(p)
    return paths


_SPEC = re.compile(r"^family:(\d+)$")


def parse_family(spec: str) -> int | None:
    """The size ``N`` of a ``family:N`` plant spec, None for any other spec.

    Raises:
        ConfigError: ``family:`` with a size that is not a whole number in [1, FAMILY_MAX].
    """
    if not isinstance(spec, str) or not spec.startswith("family:"):
        return None
    m = _SPEC.match(spec)
    # (len first: int() refuses more than 4,300 digits with a ValueError of its own)
    if not m or len(m.group(1)) > 6 or not 1 <= int(m.group(1)) <= FAMILY_MAX:
        raise ConfigError(f"--plant: got {shown(spec)}, expected family:N with N a whole number from 1 to "
                          f"{FAMILY_MAX}")
    return int(m.group(1))
