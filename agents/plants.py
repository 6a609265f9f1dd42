"""The plants a benchmark scores controllers on, from the command line's ``--plant`` spec.

Controllers are designed, tuned or trained on a *model* (``--model``, default the shipped
identified mount); they are scored on a *plant*:

=================  ==========================================================================
``--plant``        scored on
=================  ==========================================================================
``model``          the model itself (linear): what the controllers were designed on
``identified``     the shipped identified mount (linear)
``true``           the virtual rig's own mount (nominal, nonlinear aspects on)
``FILE``           a mount file (``--nonlinear`` adds nonlinear aspects; default off); a file
                   with ``actuator:`` and ``nonlinear:`` sections (a family member's) brings
                   those too
``family:N``       N held-out plants of :mod:`mount_env.family` (mount, actuator and nonlinear
                   aspects drawn around the nominal ones); their files are written beside the
                   results, so any row can be rerun with ``--plant FILE``
=================  ==========================================================================
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from mount_env.errors import ConfigError
from mount_env.family import FamilyMember, family, parse_family, write_family
from mount_env.params import MountParams, NonlinearParams, load_yaml_mapping, resolve_config

__all__ = ["PlantSpec", "resolve_plants", "write_member_files", "FAMILY_SEED"]

#: The family's seed: the held-out plants are the same in every benchmark.
FAMILY_SEED = 0


@dataclass(frozen=True)
class PlantSpec:
    """One plant: its label in the results, its group (the ``--plant`` spec it came from),
    the env arguments that make it (hashable items; a family member's as parameter objects)
    and, for a family member, the member (to write its file beside the results)."""

    label: str
    group: str
    env_items: tuple[tuple[str, object], ...]
    member: FamilyMember | None = None

    @property
    def env_kwargs(self) -> dict[str, object]:
        return dict(self.env_items)


def resolve_plants(spec: str, nonlinear: str | None = None) -> list[PlantSpec]:
    """The plants of ``spec`` (see the module docstring); nothing is written.

    Arguments:
        spec: ``model``, ``identified``, ``true``, a mount file or ``family:N``.
        nonlinear: nonlinear aspects of a plant file (a name or a file); None: off.

    Raises:
        ConfigError: an unknown spec, a file that does not load, a family size out of range,
            ``--nonlinear`` with a spec that has its own.
    """
    if not isinstance(spec, str) or not spec.strip():
        raise ConfigError(f"--plant: got {spec!r}, expected model, identified, true, a mount file or family:N")
    n = parse_family(spec)
    if nonlinear is not None and (n is not None or spec in ("model", "identified", "true")):
        raise ConfigError(f"--nonlinear: applies to a plant file only, not to --plant {spec}")
    if n is not None:
        return [
            PlantSpec(m.name, spec, (("plant", m.mount), ("actuator", m.actuator), ("nonlinear", m.nonlinear)), m)
            for m in family(n, FAMILY_SEED)
        ]
    if spec in ("model", "identified", "true"):
        return [PlantSpec(spec, spec, (("plant", spec),))]
    try:
        path = resolve_config(spec, "mount")
        MountParams.from_yaml(path)
        if nonlinear is not None:
            NonlinearParams.from_yaml(nonlinear)
    except ConfigError as e:
        raise ConfigError(f"--plant: got {spec!r}, expected model, identified, true, a mount file or family:N "
                          f"({e})") from None
    file = str(Path(path).resolve())
    items: tuple[tuple[str, object], ...] = (("plant", file),)
    sections = load_yaml_mapping(path)
    if isinstance(sections.get("actuator"), dict):  # a family member's file: its own actuator too
        items += (("actuator", file),)
    if nonlinear is not None:
        items += (("nonlinear", nonlinear),)
    elif isinstance(sections.get("nonlinear"), dict):
        items += (("nonlinear", file),)
    return [PlantSpec(Path(path).stem, spec, items)]


def write_member_files(plants: list[PlantSpec], folder: str | os.PathLike) -> list[Path]:
    """The family members' files (``family-XX.yaml``, each loads as plant, actuator and
    nonlinear) into ``folder``, so that any row can be rerun with ``--plant FILE``."""
    members = [p.member for p in plants if p.member is not None]
    return write_family(folder, members) if members else []
