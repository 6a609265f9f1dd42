"""Typed, validated parameter objects loaded from YAML.

Three kinds of parameter file, each in its own folder under ``configs/``:

============  ===========================  =========================================
kind          class                        shipped file
============  ===========================  =========================================
``mount``     :class:`MountParams`         ``configs/mount/nominal.yaml``
``actuator``  :class:`ActuatorParams`      ``configs/actuator/pneumatic.yaml``
``nonlinear`` :class:`NonlinearParams`     ``configs/nonlinear/off.yaml``, ``true.yaml``
============  ===========================  =========================================

All values are SI. Loading checks every key: a missing or unknown key, a value that is not
a number, not finite or out of range raises :class:`~mount_env.errors.ConfigError` whose
message names the file, the key, the value and what was expected.
"""

from __future__ import annotations

import dataclasses
import os
import re
import sys
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar, TypeVar

import yaml

from .errors import ConfigError
from .files import check_regular, read_text, write_text_atomic
from .validation import check_value, cut, describe, flag, nonnegative, number, positive, shown, spec_field

__all__ = [
    "MountParams",
    "ActuatorParams",
    "NonlinearParams",
    "config_dir",
    "resolve_config",
    "shipped_configs",
    "load_yaml_mapping",
    "write_yaml_atomic",
    "yaml_text",
]

#: The range of every mount parameter [SI], see _CHECKS["mount"].
MOUNT_LOW, MOUNT_HIGH = 1e-9, 1e9

# Checks a field can ask for by name (see _param).
_CHECKS = {
    "positive": lambda unit, doc: positive(unit, doc),
    "nonnegative": lambda unit, doc: nonnegative(unit, doc),
    "unit_interval": lambda unit, doc: number(unit, doc, low=0.0, high=1.0, low_open=True, high_open=True),
    "small_fraction": lambda unit, doc: number(unit, doc, low=0.0, high=0.1, low_open=True, high_open=True),
    "bool": lambda unit, doc: flag(doc),
    "duration": lambda unit, doc: number(unit, doc, low=0.0, high=3600.0, low_open=True),
    # an absolute pressure of a vehicle's air or vacuum supply: above 100 bar is no such supply
    "pressure": lambda unit, doc: number(unit, doc, low=0.0, high=1e7, low_open=True),
    # a lumped parameter of an engine mount (the nominal one's span 0.0032 kg to 1e5 N/m): far
    # beyond 1e-9 ... 1e9 SI is a unit mistake, not a mount, and the model's products of a few
    # of them (k_p A_1 / A_p^2 m_1) would leave the float range
    "mount": lambda unit, doc: number(unit, doc, low=MOUNT_LOW, high=MOUNT_HIGH),
}


def _param(unit: str, doc: str, check: str = "positive", default: Any = dataclasses.MISSING):
    """A dataclass field carrying its unit, meaning and validity check (a name in ``_CHECKS``)."""
    return spec_field(_CHECKS[check](unit, doc), default)


T = TypeVar("T", bound="_Params")


class _Params:
    """Shared loading, validation and export of the parameter dataclasses."""

    kind: ClassVar[str] = ""
    #: Top-level sections a file may carry beside the parameters; loading skips them.
    METADATA_KEYS: ClassVar[tuple[str, ...]] = ()
    #: Whether a file (``typed`` values) may leave out the keys that have defaults; where not,
    #: a file names every key, as the shipped files do (a default is for the Python API).
    FILE_DEFAULTS: ClassVar[bool] = True

    @classmethod
    def from_mapping(cls: type[T], data: Any, source: str = "<mapping>", from_text: bool = True,
                     typed: bool = False) -> T:
        """Build and validate from a mapping of key -> value.

        Arguments:
            data: mapping with exactly the class's keys (keys with defaults may be left out).
            source: name used in error messages (usually the file path).
            from_text: a string holding a plain number is that number (values written as
                text); ``False`` for values typed already, given in Python or read from a
                YAML file (:class:`StrictLoader` reads numbers by YAML 1.2), where a number
                is a number and text is refused.
            typed: the values come from a YAML file: text where a number is due
                (``"1.0e+5"``, ``!!str 100000``) is refused as text (implies ``from_text=False``).

        Raises:
            ConfigError: naming ``source``, the key, the value and what was expected.
        """
        if not isinstance(data, Mapping):
            raise ConfigError(
                f"{source}: expected a mapping of {cls.kind} parameters (key: value), "
                f"got {type(data).__name__}"
            )
        fields = {f.name: f for f in dataclasses.fields(cls)}
        unknown = [k for k in data if k not in fields]
        if unknown:
            raise ConfigError(
                f"{source}: unknown key {shown(unknown[0])} (value {shown(data[unknown[0]])}); "
                f"expected only: {', '.join(fields)}"
            )
        values = {}
        for name, f in fields.items():
            if name not in data:
                if f.default is dataclasses.MISSING or (typed and not cls.FILE_DEFAULTS):
                    raise ConfigError(_missing(source, f))
                continue
            values[name] = check_value(source, name, data[name], f.metadata["spec"], label="key", from_text=from_text,
                                       typed=typed)
        obj = cls(**values)
        obj._check_consistency(source)
        return obj

    @classmethod
    def from_yaml(cls: type[T], path: str | os.PathLike) -> T:
        """Load from a YAML file, or a shipped config name (see :func:`resolve_config`).

        The file holds the keys at its top level, or in a section named after the kind
        (``mount:``, ``actuator:``, ``nonlinear:``), as a virtual-rig truth file does.
        """
        resolved = resolve_config(path, cls.kind)
        data = load_yaml_mapping(resolved)
        if isinstance(data.get(cls.kind), Mapping):
            cls._check_metadata(data[cls.kind], f"{resolved} [{cls.kind}]")
            return cls.from_mapping(data[cls.kind], f"{resolved} [{cls.kind}]", from_text=False, typed=True)
        cls._check_metadata(data, str(resolved))
        data = {k: v for k, v in data.items() if k not in cls.METADATA_KEYS}
        return cls.from_mapping(data, str(resolved), from_text=False, typed=True)

    @classmethod
    def from_partial_yaml(
        cls: type[T], path: str | os.PathLike, required: tuple[str, ...], defaults: T
    ) -> T:
        """Load a file that must hold ``required`` keys; other keys fall back to ``defaults``.

        Every key present is validated as in :meth:`from_mapping` (unknown keys are errors).
        """
        resolved = resolve_config(path, cls.kind)
        data = load_yaml_mapping(resolved)
        source = str(resolved)
        if isinstance(data.get(cls.kind), Mapping):
            data, source = data[cls.kind], f"{resolved} [{cls.kind}]"
        cls._check_metadata(data, source)
        data = {k: v for k, v in data.items() if k not in cls.METADATA_KEYS}
        missing = [k for k in required if k not in data]
        if missing:
            f = {f.name: f for f in dataclasses.fields(cls)}[missing[0]]
            raise ConfigError(f"{_missing(source, f)} (required: {', '.join(required)})")
        return cls.from_mapping({**defaults.to_dict(), **data}, source, from_text=False, typed=True)

    @classmethod
    def _check_metadata(cls, data: Mapping[str, Any], source: str) -> None:
        """Check the METADATA_KEYS sections a file carries (loading skips them, readers may
        not); overridden where a kind has such sections."""

    def _check_consistency(self, source: str) -> None:
        """Cross-field checks; overridden where fields constrain each other."""

    def to_dict(self) -> dict[str, Any]:
        """Plain mapping of key -> value, loadable again by :meth:`from_mapping`."""
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}

    def replace(self: T, **changes: Any) -> T:
        """A validated copy with some values changed."""
        data = self.to_dict()
        data.update(changes)
        return type(self).from_mapping(data, f"{type(self).__name__}.replace", from_text=False)

    def describe(self) -> list[tuple[str, Any, str, str]]:
        """Rows of (key, value, unit, meaning), for reports and docs."""
        return describe(self)


def _missing(source: str, f: dataclasses.Field) -> str:
    spec = f.metadata["spec"]
    return f"{source}: missing key {f.name!r}; expected {spec.expected_text}: {spec.doc}"


@dataclass(frozen=True)
class MountParams(_Params):
    """Lumped parameters of the hydraulic mount, paper Eqs. (1)-(5).

    Known from geometry and static tests: ``k_r, A_p, A_1, A_2, m_1, m_2``.
    Unknown, to identify: ``k_p, c_1, c_2, k_1, k_2``. Each is in [MOUNT_LOW, MOUNT_HIGH]
    (1e-9 ... 1e9 in its SI unit).
    """

    kind: ClassVar[str] = "mount"
    # An identification result is a mount file with these two extra sections.
    METADATA_KEYS: ClassVar[tuple[str, ...]] = ("sigma", "identification")
    KNOWN: ClassVar[tuple[str, ...]] = ("k_r", "A_p", "A_1", "A_2", "m_1", "m_2")
    UNKNOWN: ClassVar[tuple[str, ...]] = ("k_p", "c_1", "c_2", "k_1", "k_2")

    k_r: float = _param("N/m", "main rubber spring constant", check="mount")
    k_p: float = _param("N/m", "bulge spring constant of the primary rubber", check="mount")
    A_p: float = _param("m^2", "equivalent piston area of the upper chamber", check="mount")
    A_1: float = _param("m^2", "cross-section of orifice 1 (inertia track)", check="mount")
    A_2: float = _param("m^2", "cross-section of orifice 2", check="mount")
    m_1: float = _param("kg", "equivalent fluid mass in orifice 1", check="mount")
    m_2: float = _param("kg", "equivalent fluid mass in orifice 2", check="mount")
    c_1: float = _param("N s/m", "damping of the orifice-1 slug", check="mount")
    c_2: float = _param("N s/m", "damping of the orifice-2 slug", check="mount")
    k_1: float = _param("N/m", "compliance (lower chamber) seen by slug 1", check="mount")
    k_2: float = _param("N/m", "compliance (working chamber, decoupler) seen by slug 2", check="mount")

    @classmethod
    def sigma_of(cls, data: Mapping[str, Any], source: str) -> dict[str, float]:
        """The ``sigma`` section of an identification result in ``data`` (``{}`` if none): each
        key one of UNKNOWN, each value a non-negative finite 1-sigma in the parameter's unit.

        Raises:
            ConfigError: naming ``source`` and the key (``sigma.k_p``).
        """
        raw = data.get("sigma", {})
        if not isinstance(raw, Mapping):
            raise ConfigError(f"{source}: key 'sigma': got {shown(raw)}, expected a mapping of parameter: 1-sigma "
                              f"(parameters among {', '.join(cls.UNKNOWN)})")
        units = {f.name: f.metadata["unit"] for f in dataclasses.fields(cls)}
        sigma = {}
        for k, v in raw.items():
            if k not in cls.UNKNOWN:
                raise ConfigError(f"{source}: key {shown(f'sigma.{k}')}: unknown parameter (value {shown(v)}), "
                                  f"expected the 1-sigma of one of {', '.join(cls.UNKNOWN)}")
            sigma[k] = check_value(source, f"sigma.{k}", v, nonnegative(units[k], f"1-sigma of {k}"), label="key",
                                   typed=True)
        return sigma

    @classmethod
    def _check_metadata(cls, data: Mapping[str, Any], source: str) -> None:
        cls.sigma_of(data, source)  # every reader of a result file refuses a bad sigma, not only load_result


@dataclass(frozen=True)
class ActuatorParams(_Params):
    """Pneumatic actuator: 3/2 solenoid valve, ISO 6358 flow paths, polytropic air chamber.

    The valve position follows the command ``u in [0, 1]`` with a
    first-order lag; conductance to vacuum is ``s C``, to atmosphere ``(1 - s) C``.
    """

    kind: ClassVar[str] = "actuator"

    p_atm: float = _param("Pa", "atmospheric (absolute) pressure", check="pressure")
    p_vac: float = _param("Pa", "vacuum tank (absolute) pressure", check="pressure")
    V_a: float = _param("m^3", "air chamber volume")
    C: float = _param("m^3/(s Pa)", "ISO 6358 sonic conductance of each valve path")
    b: float = _param("1", "ISO 6358 critical pressure ratio", check="unit_interval")
    rho_0: float = _param("kg/m^3", "ISO 6358 reference air density")
    n: float = _param("1", "polytropic exponent of the chamber air")
    T: float = _param("K", "air temperature")
    tau_v: float = _param("s", "valve time constant (first-order lag)")
    A_a: float = _param("m^2", "area through which chamber pressure acts on slug 2")
    dead_time: float = _param("s", "valve dead time", check="nonnegative", default=0.0)
    R: float = _param("J/(kg K)", "specific gas constant of air", default=287.05)
    r_lin: float = _param(
        "1",
        "pressure-difference fraction below which ISO 6358 flow is made linear (laminar end)",
        check="small_fraction",
        default=1e-3,
    )

    def _check_consistency(self, source: str) -> None:
        if not self.p_vac < self.p_atm:
            raise ConfigError(
                f"{source}: key 'p_vac': got {self.p_vac!r}, expected a pressure below "
                f"p_atm = {self.p_atm!r} (Pa)"
            )


@dataclass(frozen=True)
class NonlinearParams(_Params):
    """Switchable nonlinear aspects of the "true" plant.

    With both switches off the plant is exactly the linear model of Eqs. (1)-(5).
    """

    #: a file names all five keys: a coefficient beside a switch left out (off by default) would
    #: be ignored without a word
    FILE_DEFAULTS: ClassVar[bool] = False
    kind: ClassVar[str] = "nonlinear"

    orifice_turbulence: bool = _param(
        "-", "turbulent orifice loss c_i -> c_i + c_qi |x_i'|", check="bool", default=False
    )
    c_q1: float = _param("N s^2/m^2", "quadratic loss of slug 1", check="nonnegative", default=0.0)
    c_q2: float = _param("N s^2/m^2", "quadratic loss of slug 2", check="nonnegative", default=0.0)
    rubber_stiffening: bool = _param(
        "-", "main rubber k_r x -> k_r x (1 + beta x^2)", check="bool", default=False
    )
    beta: float = _param("1/m^2", "rubber stiffening coefficient", check="nonnegative", default=0.0)

    @property
    def active(self) -> bool:
        """True when any nonlinear aspect changes the plant."""
        return (self.orifice_turbulence and (self.c_q1 > 0 or self.c_q2 > 0)) or (
            self.rubber_stiffening and self.beta > 0
        )


# --------------------------------------------------------------------------- files


def config_dir() -> Path:
    """The folder of shipped configs.

    Looked for in order: ``$MOUNT_ENV_CONFIG_DIR``; ``configs/`` beside the package (a
    source checkout or editable install); ``<prefix>/share/mount-env/configs`` (a wheel).
    """
    env = os.environ.get("MOUNT_ENV_CONFIG_DIR")
    candidates = [Path(env)] if env else []
    candidates += [
        Path(__file__).resolve().parent.parent / "configs",
        Path(sys.prefix) / "share" / "mount-env" / "configs",
    ]
    for c in candidates:
        if c.is_dir():
            return c
    raise ConfigError(
        "shipped configs not found; looked in " + ", ".join(str(c) for c in candidates)
    )


def shipped_configs(kind: str) -> list[str]:
    """Names of the shipped configs of a kind (``mount``, ``actuator``, ...)."""
    folder = config_dir() / kind
    return sorted(p.stem for p in folder.glob("*.yaml")) if folder.is_dir() else []


def resolve_config(name_or_path: str | os.PathLike, kind: str) -> Path:
    """Turn a shipped config name (``nominal``) or a file path into an existing path.

    A value that names an existing file, or looks like a path (has a folder separator or a
    ``.yaml``/``.yml`` ending), is taken as a path; anything else as a shipped name.

    Raises:
        ConfigError: the file does not exist, or no shipped config has that name.
    """
    text = os.fspath(name_or_path)
    p = Path(text)
    looks_like_path = p.suffix in (".yaml", ".yml") or os.sep in text or "/" in text
    if p.exists() and not p.is_dir():  # a pipe or a device of that name is no "file not found"
        check_regular(p, ConfigError)
    if p.is_file():
        return p
    if looks_like_path:
        raise ConfigError(f"{text}: file not found (expected a YAML {kind} parameter file)")
    shipped = config_dir() / kind / f"{text}.yaml"
    if shipped.is_file():
        return shipped
    raise ConfigError(
        f"{text}: no such file, and no shipped {kind} config of that name; "
        f"expected a path or one of: {', '.join(shipped_configs(kind)) or '(none)'}"
    )


#: The largest config file read, bytes: configs are a few hundred lines.
YAML_MAX_BYTES = 1_000_000
#: The deepest nesting of a config: a file is parameters, sections of them, and small lists.
YAML_MAX_DEPTH = 20


#: YAML 1.2 core schema numerals (https://yaml.org/spec/1.2.2/#1032-tag-resolution). PyYAML
#: resolves by YAML 1.1, where ``7_50`` is 750, ``12:30`` is 750 (base 60), ``017`` is 15
#: (octal), ``0b11`` is 3 and ``1e5`` (no dot) is text: a value one YAML reader takes for a
#: number and another for text, or for another number, is not a clear number in a config. So
#: an integer is one both YAMLs read alike: decimal without leading zeros, or ``0x`` hex
#: (YAML 1.2's ``0o17`` is text to 1.1, ``017`` 17 to one and 15 to the other: both text
#: here). A float is YAML 1.2's (``1e5`` too: the package has always read it as that number).
_INT_12 = re.compile(r"[-+]?(?:0|[1-9][0-9]*)|0x[0-9a-fA-F]+", re.ASCII)
_FLOAT_12 = re.compile(
    # YAML 1.2's, less its plain integers (a float has a dot or an exponent): 017 is no float either
    r"[-+]?(?:\.[0-9]+|[0-9]+\.[0-9]*|[0-9]+(?=[eE]))(?:[eE][-+]?[0-9]+)?|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN)",
    re.ASCII,
)
_INT_TAG, _FLOAT_TAG = "tag:yaml.org,2002:int", "tag:yaml.org,2002:float"


def _int_12(text: str) -> int:
    """A YAML 1.2 core-schema integer as _INT_12 takes it (``!!int`` or a plain one); anything else
    is a ValueError."""
    if not _INT_12.fullmatch(text):
        raise ValueError(f"not a YAML 1.2 integer: {text!r}")
    return int(text[2:], 16) if text.startswith("0x") else int(text, 10)


def _float_12(text: str) -> float:
    """A YAML 1.2 core-schema float (``!!float`` or a plain one); anything else is a ValueError."""
    if not (_FLOAT_12.fullmatch(text) or (_INT_12.fullmatch(text) and not text.startswith("0x"))):  # !!float 1
        raise ValueError(f"not a YAML 1.2 float: {text!r}")
    if text.lstrip("+-").startswith(".") and text[-1].isalpha():  # .inf, -.Inf, .nan
        return float(text.replace(".", "", 1))
    return float(text)


class StrictLoader(yaml.SafeLoader):
    """Safe YAML that refuses what a config never needs and an attacker would use: aliases
    (an alias bomb grows exponentially) and anchors (``&name``: only an alias uses one),
    nesting deeper than YAML_MAX_DEPTH, a key given twice (with plain YAML the last one wins,
    silently) and a key that is not text (``1:``, ``null:``: every config's keys are names, and
    code joins and compares them as such). A value its tag cannot be made from (``!!float
    abc``, a 5000-digit integer, ``2001-02-30``) is a YAML error at that value.

    Integers and floats are resolved, and made, by the YAML 1.2 core schema (``_INT_12``,
    ``_FLOAT_12``): ``1e5`` is a number, ``7_50``, ``12:30`` (base 60), ``0b11``, ``0o17`` and
    ``017`` are text; ``.inf`` and ``.nan`` are floats (for the checks to refuse as not finite).
    A quoted number (``"1.0e+5"``) or ``!!str 100000`` is text, and a number key refuses it.
    Booleans are YAML 1.2's, ``true`` and ``false`` (any case): ``yes``/``no``/``on``/``off``
    are text; a flag key takes only a boolean, a number key never one."""

    def compose_node(self, parent: Any, index: Any) -> Any:  # PyYAML's hook
        if self.check_event(yaml.AliasEvent):
            event = self.peek_event()
            raise yaml.constructor.ConstructorError(None, None, "aliases (*name) are not allowed in a config",
                                                    event.start_mark)
        event = self.peek_event()
        if getattr(event, "anchor", None) is not None:  # &name: a config names no node to repeat
            raise yaml.constructor.ConstructorError(
                None, None, f"anchors (&{cut(event.anchor)}) and aliases (*name) are not allowed in a config",
                event.start_mark)
        self._depth = getattr(self, "_depth", 0) + 1
        try:
            if self._depth > YAML_MAX_DEPTH:
                raise yaml.constructor.ConstructorError(
                    None, None, f"nested deeper than {YAML_MAX_DEPTH} levels", self.peek_event().start_mark
                )
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1

    def construct_object(self, node: yaml.Node, deep: bool = False) -> Any:  # PyYAML's hook
        # deep: a mapping or list is filled here, not later, so that a failure inside it is
        # caught at its own node (aliases are refused, so nothing is shared or recursive)
        try:
            return super().construct_object(node, deep=True)
        except (ValueError, TypeError, KeyError, OverflowError):
            what = shown(node.value) if isinstance(node, yaml.ScalarNode) else f"a {node.id}"
            tag = node.tag.rsplit(":", 1)[-1] if node.tag.startswith("tag:yaml.org,2002:") else node.tag
            raise yaml.constructor.ConstructorError(None, None, f"cannot read {what} as {tag}",
                                                    node.start_mark) from None

    def construct_yaml_int(self, node: yaml.Node) -> int:  # PyYAML's constructor of !!int
        return _int_12(self.construct_scalar(node))

    def construct_yaml_float(self, node: yaml.Node) -> float:  # PyYAML's constructor of !!float
        return _float_12(self.construct_scalar(node))

    def construct_mapping(self, node: Any, deep: bool = False) -> dict:  # PyYAML's hook
        seen = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=deep)
            if not isinstance(key, str):  # every config's keys are names; 1:, null:, [a, b]: are typos
                raise yaml.constructor.ConstructorError(
                    None, None, f"key {shown(key)} is {type(key).__name__}, expected a name (text)",
                    key_node.start_mark)
            if key in seen:
                raise yaml.constructor.ConstructorError(None, None, f"key {shown(key)} given twice",
                                                        key_node.start_mark)
            seen.add(key)
        return super().construct_mapping(node, deep=deep)


# YAML 1.1's int, float and boolean resolvers out, YAML 1.2 core's in (nulls, timestamps as before):
# yes/no/on/off are text in 1.2 (and so refused where a flag is due), only true/false are booleans
_BOOL_TAG = "tag:yaml.org,2002:bool"
StrictLoader.yaml_implicit_resolvers = {
    first: [(tag, rx) for tag, rx in resolvers if tag not in (_INT_TAG, _FLOAT_TAG, _BOOL_TAG)]
    for first, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()
}
StrictLoader.add_implicit_resolver(_BOOL_TAG, re.compile(r"^(?:true|True|TRUE|false|False|FALSE)\Z"), list("tTfF"))
StrictLoader.add_implicit_resolver(_INT_TAG, re.compile(rf"^(?:{_INT_12.pattern})\Z", re.ASCII), list("-+0123456789"))
StrictLoader.add_implicit_resolver(_FLOAT_TAG, re.compile(rf"^(?:{_FLOAT_12.pattern})\Z", re.ASCII),
                                   list("-+0123456789."))
StrictLoader.add_constructor(_INT_TAG, StrictLoader.construct_yaml_int)
StrictLoader.add_constructor(_FLOAT_TAG, StrictLoader.construct_yaml_float)


def load_yaml_mapping(path: str | os.PathLike, loader: type[StrictLoader] = StrictLoader) -> dict[str, Any]:
    """Read a YAML file that must hold a mapping; errors name the file.

    The file is read strictly (see :class:`StrictLoader`; ``loader``: a subclass of it, with
    constructors of its own) and at most YAML_MAX_BYTES long."""
    p = Path(path)
    try:
        size = p.stat().st_size
    except OSError:
        size = 0  # read_text names the problem
    if size > YAML_MAX_BYTES:
        raise ConfigError(f"{p}: {size:,} bytes, expected a config file of at most {YAML_MAX_BYTES:,}")
    text = read_text(p, ConfigError)
    try:
        data = yaml.load(text, Loader=loader)  # a SafeLoader subclass: no arbitrary objects
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        what = "YAML that a config may not use" if "not allowed" in problem else "malformed YAML"
        raise ConfigError(f"{p}: {what}{where}: {problem}") from None
    except (ValueError, RecursionError, MemoryError) as exc:  # e.g. a whole number of 5,000 digits
        why = str(exc).split(";")[0].strip() or type(exc).__name__
        raise ConfigError(f"{p}: a value that cannot be read ({why})") from None
    if not isinstance(data, dict):
        got = "nothing (an empty file, only comments or null)" if data is None else type(data).__name__
        raise ConfigError(f"{p}: expected a mapping (key: value lines), got {got}")
    return data


def yaml_text(data: Mapping[str, Any], header: str = "") -> str:
    """A mapping as YAML text (NumPy scalars and tuples made plain), ``header`` as comments."""
    text = ""
    if header:
        text += "".join(f"# {line}\n" if line else "#\n" for line in header.splitlines())
    return text + yaml.dump(_plain(data), Dumper=_Dumper, sort_keys=False, default_flow_style=False)


class _Dumper(yaml.SafeDumper):
    """PyYAML's safe dumper, which also quotes text that YAML 1.2 reads as a number (``1e5``:
    plain to YAML 1.1, a float to :class:`StrictLoader`), so that a file written reads back as
    it was by either YAML."""

    def resolve(self, kind: Any, value: Any, implicit: Any) -> str:  # PyYAML's hook
        tag = super().resolve(kind, value, implicit)
        if (kind is yaml.ScalarNode and implicit[0] and tag == "tag:yaml.org,2002:str"
                and (_INT_12.fullmatch(value) or _FLOAT_12.fullmatch(value))):
            return _FLOAT_TAG
        return tag


def write_yaml_atomic(path: str | os.PathLike, data: Mapping[str, Any], header: str = "") -> None:
    """Write a mapping as YAML, via a temporary file renamed into place (never half-written)."""
    write_text_atomic(path, yaml_text(data, header))


def _plain(obj: Any) -> Any:
    """Convert NumPy scalars and tuples to plain YAML-safe types, and classes (an activation
    in recorded hyperparameters) to their names."""
    if isinstance(obj, type):
        return f"{obj.__module__}.{obj.__qualname__}"
    if isinstance(obj, Mapping):
        return {str(k): _plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_plain(v) for v in obj]
    if hasattr(obj, "item") and callable(obj.item):
        return obj.item()
    return obj
