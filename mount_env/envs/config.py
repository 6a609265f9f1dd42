"""The environments' construction arguments, validated once for the single and the batched env.

Each field's unit, meaning and valid values are its :class:`~mount_env.validation.Spec`
(:meth:`EnvConfig.describe` lists them); :func:`~mount_env.validation.validate_dataclass`
checks them all, and ``__post_init__`` adds the checks that involve two arguments.
"""

from __future__ import annotations

import dataclasses
import os
from dataclasses import dataclass

from ..errors import ConfigError
from ..params import ActuatorParams, MountParams, NonlinearParams
from ..scenarios import ScenarioParams, load_scenario
from ..validation import (
    check_value,
    choice,
    describe,
    field_spec,
    integer,
    mapping,
    name,
    nonnegative,
    number,
    positive,
    spec_field,
    validate_dataclass,
)
from .observation import OBSERVERS

__all__ = ["EnvConfig"]

_SOURCE = "HydroMount"


@dataclass(frozen=True)
class EnvConfig:
    """Validated construction arguments shared by the single and the batched environment.

    Numbers are stored as ``float`` and whole numbers as ``int`` (NumPy scalars are accepted).
    Bad arguments raise :class:`~mount_env.errors.ConfigError` naming the argument, the value
    and what was expected.
    """

    scenario: str | ScenarioParams | list | tuple = spec_field(
        name(
            "engine scenario: a name in configs/scenarios/ (idle, idle-random, idle-load, runup, road, runup-full), "
            "a YAML path or a ScenarioParams object; or several (a list, or names joined by commas: "
            "'idle,runup'), one drawn per episode, uniformly",
            objects=(ScenarioParams, list, tuple),
        ),
        "idle",
    )
    model: str | MountParams | None = spec_field(
        name(
            "the mount the observer (and every model-based controller) knows: a mount file or a mount-env "
            "identify result; None: the shipped identified mount",
            optional=True,
            objects=(MountParams,),
        ),
        None,
    )
    plant: str | MountParams = spec_field(
        name(
            "the mount simulated: 'model' (the model itself), 'identified' (the shipped identified mount), "
            "'true' (the virtual rig's own mount: nominal, nonlinear aspects on), a mount file or a MountParams",
            objects=(MountParams,),
        ),
        "model",
    )
    params: str | None = spec_field(
        name("earlier form of model=FILE with plant='model' (the plant 'true' keeps its nonlinear aspects)",
             optional=True),
        None,
    )
    actuator: str | ActuatorParams = spec_field(
        name("actuator parameter file or ActuatorParams (the plant's; the observer reads its A_a, p_atm)",
             objects=(ActuatorParams,)),
        "pneumatic",
    )
    nonlinear: str | NonlinearParams | None = spec_field(
        name("nonlinear aspects ('off', 'true', a path, a NonlinearParams); default per plant", optional=True,
             objects=(NonlinearParams,)),
        None,
    )
    action_type: str = spec_field(
        choice("action space (set by the registered id)", ("continuous", "onoff", "cycle")), "continuous"
    )
    observer: str = spec_field(
        choice("the observer: 'states' (the slug states, with the model's parameters held) or 'joint' (the slug "
               "states and the five unknown parameters, online; 5 more observation rows)", OBSERVERS),
        "states",
    )
    control_rate: float = spec_field(positive("Hz", "control and sensor rate"), 1000.0)
    sim_multiple: int = spec_field(integer("1", "simulation steps per control step", low=1), 5)
    reward_lambda: float = spec_field(nonnegative("1", "weight of the valve-activity penalty"), 0.1)
    reward_tau: float = spec_field(
        nonnegative("s", "time constant of the running mean taken off F_T in the reward (0: none)"), 0.1
    )
    preroll_command: float = spec_field(
        number("1", "valve command held over the 0.2 s pre-roll (continuous type only)", low=0.0, high=1.0), 0.0
    )
    # bounded: noise beyond these (1 cm, 10 kN, 1 bar) is no sensor, and squares of it overflow
    sensor_sigma_x: float = spec_field(
        nonnegative("m", "sensor noise of the displacement x (1 sigma)", high=0.01), 1e-6)
    sensor_sigma_F: float = spec_field(
        nonnegative("N", "sensor noise of the transmitted force F_T (1 sigma)", high=1e4), 0.1)
    sensor_sigma_p: float = spec_field(
        nonnegative("Pa", "sensor noise of the chamber pressure p_a (1 sigma)", high=1e5), 50.0)
    randomize: str | None = spec_field(
        choice(
            "domain randomisation per episode: 'sigma' (log-normal with the identification result's 1-sigma) "
            "or 'ranges' (uniform within randomize_ranges)",
            ("sigma", "ranges"),
            optional=True,
        ),
        None,
    )
    randomize_scale: float = spec_field(nonnegative("1", "multiplies the sigmas or ranges"), 1.0)
    randomize_nonlinear: float = spec_field(
        number("1", "nonlinear aspects per episode: 0 off; f >= 1: orifice turbulence and rubber stiffening on, "
               "each strength (c_q1, c_q2, beta) log-uniform in [1/f, f] x the env's (the 'true' plant's where "
               "the env's are off)", low=0.0, high=100.0),
        0.0,
    )
    randomize_actuator: float = spec_field(
        number("1", "actuator per episode: relative half-range h of p_vac, V_a, C and tau_v, each uniform in "
               "[1 - h, 1 + h] x the env's (0: off)", low=0.0, high=0.5),
        0.0,
    )
    randomize_ranges: dict | None = spec_field(
        mapping(
            "{parameter: relative half-range}, e.g. {'k_p': 0.1}; read with randomize='ranges'",
            number("1", "relative half-range", low=0.0, high=1.0, high_open=True),
            keys=MountParams.UNKNOWN + MountParams.KNOWN,
            optional=True,
            expected="a mapping parameter -> relative half-range, e.g. {'k_p': 0.1}",
        ),
        None,
    )

    def __post_init__(self):
        # randomize_ranges is read (and so checked) only when randomize is 'ranges'.
        validate_dataclass(self, _SOURCE, skip=("randomize_ranges",))
        scenario, loaded = _scenarios(self.scenario)
        object.__setattr__(self, "scenario", scenario)
        object.__setattr__(self, "_loaded", loaded)  # not a field: the files as read, not an argument
        if 0.0 < self.randomize_nonlinear < 1.0:
            raise ConfigError(
                f"{_SOURCE}: argument 'randomize_nonlinear': got {self.randomize_nonlinear!r}, expected 0 (off) "
                "or a spread factor f >= 1 (strengths log-uniform in [1/f, f] x nominal)"
            )
        if self.params is not None and self.model is not None:
            raise ConfigError(f"{_SOURCE}: argument 'params': got {self.params!r} beside model={self.model!r}; "
                              "expected one of them (params is the earlier name of model)")
        if self.preroll_command != 0.0 and self.action_type != "continuous":
            raise ConfigError(
                f"{_SOURCE}: argument 'preroll_command': got {self.preroll_command!r}, expected 0 for the "
                "on/off and cycle types (a held command needs the continuous type)"
            )
        if self.randomize == "ranges":
            required = dataclasses.replace(field_spec(self, "randomize_ranges"), optional=False)
            ranges = check_value(_SOURCE, "randomize_ranges", self.randomize_ranges, required)
            object.__setattr__(self, "randomize_ranges", ranges)
            widest = max(ranges.values())
            if self.randomize_scale * widest >= 1.0:  # 1 + scale h U(-1, 1) would reach 0 or below
                raise ConfigError(
                    f"{_SOURCE}: argument 'randomize_scale': got {self.randomize_scale!r}, expected "
                    f"randomize_scale x the widest range ({widest!r}) below 1, so that no parameter can be "
                    "drawn at or below zero"
                )

    def describe(self) -> list[tuple[str, object, str, str]]:
        """Rows of (argument, value, unit, meaning), for reports and docs."""
        return describe(self)

    @classmethod
    def of(cls, kwargs: dict, source: str = _SOURCE) -> EnvConfig:
        """The config of an env's keyword arguments; an unknown one is a ConfigError listing
        the known (not the dataclass's TypeError)."""
        known = [f.name for f in dataclasses.fields(cls)]
        unknown = [k for k in kwargs if k not in known]
        if unknown:
            raise ConfigError(f"{source}: unknown argument(s) {', '.join(map(repr, unknown))}; known: "
                              f"{', '.join(known)}, render_mode")
        return cls(**kwargs)

    @property
    def scenarios(self) -> tuple[str | ScenarioParams, ...]:
        """The scenarios episodes are drawn from (one: every episode plays it)."""
        return self.scenario if isinstance(self.scenario, tuple) else (self.scenario,)

    @property
    def loaded_scenarios(self) -> tuple[tuple[str, ScenarioParams], ...]:
        """:attr:`scenarios` loaded, as ``(name, params)`` (read when the config was made)."""
        return self._loaded


#: the most scenarios one env draws from
SCENARIOS_MAX = 64


def _scenarios(value: object) -> tuple[str | ScenarioParams | tuple, tuple[tuple[str, ScenarioParams], ...]]:
    """One scenario as given, or several as a tuple (from a list or a comma-joined string),
    and each loaded (``(name, params)`` as :func:`~mount_env.scenarios.load_scenario` gives
    them): a bad one is refused naming it, here (a run folder's ``env_kwargs`` are checked
    through this config without building the env), and the env plays the loaded ones
    (:attr:`EnvConfig.loaded_scenarios`) without reading the files again. One in a list is
    kept as that one."""
    if isinstance(value, str) and "," in value:
        value = [v.strip() for v in value.split(",")]
    if not isinstance(value, (list, tuple)):  # its type checked by the field's metadata
        try:
            return value, (load_scenario(value),)
        except ConfigError as e:
            raise ConfigError(f"{_SOURCE}: argument 'scenario': {e}") from None
    items = list(value)
    if not items or len(items) > SCENARIOS_MAX:
        raise ConfigError(f"{_SOURCE}: argument 'scenario': got {len(items)} scenarios, expected 1 to "
                          f"{SCENARIOS_MAX} (a name, a path, a ScenarioParams, or a list of them)")
    loaded = []
    for k, item in enumerate(items):
        if isinstance(item, os.PathLike):  # a Path in a list, as a Path alone is taken
            item = items[k] = os.fspath(item)
        if not isinstance(item, (str, ScenarioParams)) or item == "":
            raise ConfigError(f"{_SOURCE}: argument 'scenario': item {k} is {item!r}, expected a scenario name, "
                              "a YAML path or a ScenarioParams")
        try:
            loaded.append(load_scenario(item))
        except ConfigError as e:
            raise ConfigError(f"{_SOURCE}: argument 'scenario': item {k} ({item!r}): {e}") from None
    return (items[0] if len(items) == 1 else tuple(items)), tuple(loaded)
