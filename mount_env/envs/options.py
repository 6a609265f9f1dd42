"""``reset(options=...)``: what the episodes a reset starts play instead of drawing it.

======================  =====================================================================
key                     value
======================  =====================================================================
``scenario``            a scenario name, a YAML path or a ``ScenarioParams`` (one the env was
                        not made with is added; its buffers grow if it is longer)
``plant``               the plant's mount: a ``MountParams``, a mount file, or a mapping of
                        ``MountParams`` fields replacing the env's plant's (``{"k_p": 2.4e5}``)
``nonlinear``           the plant's nonlinear aspects: a ``NonlinearParams``, a name or file
                        (``"true"``, ``"off"``), or a mapping of its fields
``actuator``            the actuator unit: an ``ActuatorParams`` or a mapping of its fields;
                        only ``p_vac``, ``V_a``, ``C`` and ``tau_v`` may differ from the env's
======================  =====================================================================

A value given replaces what the config would draw for the episode (the domain randomisation
of that part is skipped); the rest is drawn as usual. The batched env takes either one value
for every sub-env or a list with one per sub-env (``None``: as configured). Options apply to
the episodes that reset starts; autoresets after them draw as configured again.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from ..actuator import check_unit
from ..errors import ConfigError
from ..params import ActuatorParams, NonlinearParams
from ..validation import shown
from .core import Episode, MountBatch, _as_params, _load_mount

__all__ = ["RESET_OPTIONS", "episodes_from_options", "options_mapping", "plain_seed"]

#: the keys ``reset(options=...)`` reads
RESET_OPTIONS = ("scenario", "plant", "nonlinear", "actuator")


def options_mapping(options: Any, source: str = "HydroMount") -> dict[str, Any]:
    """``reset``'s ``options`` as a new dict (``{}`` for None); anything but a mapping (a list,
    a string) is a ConfigError naming them."""
    if options is None:
        return {}
    if not isinstance(options, Mapping):
        raise ConfigError(f"{source}: reset options: got {shown(options)}, expected a mapping with keys among "
                          f"{', '.join(RESET_OPTIONS)} (or None)")
    return dict(options)


def episodes_from_options(core: MountBatch, options: Mapping[str, Any] | None, n: int,
                          source: str = "HydroMount") -> list[Episode | None]:
    """One :class:`~mount_env.envs.core.Episode` (or ``None``: nothing fixed) per env.

    A bad option (an unknown key, a list of the wrong length, a value that does not load) is
    a :class:`ConfigError` naming it; nothing is changed then.
    """
    options = options_mapping(options, source)
    if not options:
        return [None] * n
    unknown = [k for k in options if k not in RESET_OPTIONS]
    if unknown:
        raise ConfigError(f"{source}: reset options: unknown key(s) {', '.join(map(repr, unknown))}; "
                          f"known: {', '.join(RESET_OPTIONS)}")
    per_key = {k: _per_env(source, k, v, n) for k, v in options.items()}
    # every value is checked before the batch is changed (a new scenario grows its buffers)
    resolved = {k: [_resolve(core, source, k, v) for v in vals] for k, vals in per_key.items()}
    if "plant" in resolved or "nonlinear" in resolved:
        _check_simulates(core, source, resolved, per_key, n)
    if "scenario" in resolved:
        resolved["scenario"] = [None if v is None else core.scenario_index(*v) for v in resolved["scenario"]]
    out: list[Episode | None] = []
    for i in range(n):
        fields = {k: vals[i] for k, vals in resolved.items() if vals[i] is not None}
        out.append(Episode(**fields) if fields else None)
    return out


def _check_simulates(core: MountBatch, source: str, resolved: dict[str, list[Any]], given: dict[str, list[Any]],
                     n: int) -> None:
    """Refuse a given plant (or nonlinear aspects) that overflows the simulation, as the
    constructor refuses its own: its passive force over the episode's scenario (excitation of
    seed 0, valve at rest) must be finite, and not zero."""
    from ..plant import Plant
    from ..scenarios import realise

    seen = set()
    for i in range(n):
        mount = resolved.get("plant", [None] * n)[i]
        nonlinear = resolved.get("nonlinear", [None] * n)[i]
        if mount is None and nonlinear is None:
            continue
        scenario = resolved.get("scenario", [None] * n)[i] or core.scenarios[int(core.current[i])]
        key = (mount, nonlinear, scenario[0])
        if key in seen:
            continue
        seen.add(key)
        mount, nonlinear = mount or core.mount, nonlinear or core.nonlinear
        name, params = scenario
        t = np.arange(int(round(params.duration / core.dt_sim))) * core.dt_sim
        with np.errstate(all="ignore"):
            x = realise(params, t, np.random.default_rng(0)).x
            F = Plant(mount, core.dt_sim, nonlinear=nonlinear).simulate(x).F_T
            rms = float(np.sqrt(np.mean((F - F.mean()) ** 2)))
        if not (math.isfinite(rms) and rms > 0):
            what = "plant" if resolved.get("plant", [None] * n)[i] is not None else "nonlinear"
            raise ConfigError(f"{source}: reset option {what!r}: got {given[what][i]!r}: on scenario {name!r} the "
                              f"passive force is {rms!r}, the parameters overflow the simulation; expected a mount "
                              "of physical size")


def _per_env(source: str, key: str, value: Any, n: int) -> list[Any]:
    if isinstance(value, (list, tuple)):
        if len(value) != n:
            raise ConfigError(f"{source}: reset option {key!r}: got a list of {len(value)}, expected one value "
                              f"or {n} (one per env)")
        return list(value)
    return [value] * n


def _resolve(core: MountBatch, source: str, key: str, value: Any) -> Any:
    """The option's value as the episode takes it (a scenario as ``(name, params)``, its index
    found once every option has been checked)."""
    if value is None:
        return None
    try:
        if key == "scenario":
            from ..scenarios import load_scenario

            return load_scenario(value)  # refused here, before anything changes
        if key == "plant":
            if isinstance(value, Mapping):
                return core.mount.replace(**dict(value))
            return _load_mount(value, "plant")[0]
        if key == "nonlinear":
            if isinstance(value, Mapping):
                return core.nonlinear.replace(**dict(value))
            return _as_params(NonlinearParams, value)
        unit = core.actuator.replace(**dict(value)) if isinstance(value, Mapping) else value
        if not isinstance(unit, ActuatorParams):
            raise ConfigError(f"got {value!r}, expected an ActuatorParams or a mapping of its fields")
        check_unit(unit, core.actuator)
        return unit
    except (ConfigError, TypeError, ValueError) as e:
        raise ConfigError(f"{source}: reset option {key!r}: {e}") from None



def plain_seed(seed: Any) -> Any:
    """``seed`` with a NumPy integer (``np.int64(3)``, an element of a seed array) as the Python
    int it is: Gymnasium's seeding takes Python ints only, and a NumPy scalar is a valid input.
    Anything else is handed on as it is, for Gymnasium to accept or refuse."""
    if isinstance(seed, np.integer):
        return int(seed)
    return seed
