"""One way to describe and check a setting: a field spec, and the functions that apply it.

Every setting the package takes from a user (a key of a parameter file, an argument of an
environment or of the virtual rig, a number on the command line) is described by a
:class:`Spec` (unit, meaning, what values are valid) and checked by the same code, so a bad
value is refused the same way everywhere with one message naming where it came from, the
setting, the value and what was expected::

    configs/mount/x.yaml: key 'k_p': got -3.0, expected a positive finite number (N/m)
    HydroMount: argument 'control_rate': got nan, expected a positive finite number (Hz)
    mount-env stiffness: error: argument --fmin: got '0', expected a positive finite number (Hz)

A dataclass declares its fields with :func:`spec_field` and calls :func:`validate_dataclass`
in ``__post_init__``; a mapping is checked key by key with :func:`check_value`; an argparse
option takes ``type=arg_type(spec)``. Example::

    @dataclass(frozen=True)
    class Settings:
        rate: float = spec_field(positive("Hz", "sample rate"), 1000.0)
        seed: int = spec_field(integer("1", "noise seed", low=0), 0)

        def __post_init__(self):
            validate_dataclass(self, "settings")

    Settings(rate=np.float32(500.0)).rate   # 500.0, a float
    Settings(seed=True)                     # ConfigError: settings: argument 'seed': got True, ...

Numbers: any real number (Python or NumPy scalar) except ``bool``, stored as ``float``;
``nan`` is always refused, ``inf`` unless the spec allows it. Whole numbers: any integral
number (Python or NumPy) except ``bool``, stored as ``int``; a float such as ``5.0`` is refused.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import numbers
import os
import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from .errors import ConfigError

__all__ = [
    "Spec",
    "number",
    "positive",
    "nonnegative",
    "integer",
    "flag",
    "choice",
    "name",
    "mapping",
    "spec_field",
    "field_spec",
    "check_value",
    "validate_dataclass",
    "describe",
    "arg_type",
    "check_samples",
    "check_finite_output",
    "MAX_SAMPLES",
    "MAX_BATCH_SAMPLES",
    "shown",
    "cut",
    "SHOWN_MAX_CHARS",
    "number_from_text",
]

KINDS = ("number", "integer", "flag", "choice", "name", "mapping")

# A whole number written as text (a number is read by number_from_text).
_INTEGER_RE = re.compile(r"^[+-]?\d+$", re.ASCII)


@dataclass(frozen=True)
class Spec:
    """What a setting means and which values it takes.

    Attributes:
        unit: SI unit (``"1"`` or ``"-"`` for none); error messages append it to numbers.
        doc: meaning, one line.
        kind: ``number``, ``integer``, ``flag`` (true/false), ``choice`` (one of ``choices``),
            ``name`` (a shipped config name or a file path), ``mapping`` (see ``keys``, ``values``).
        low, high: bounds of a number or integer (None: unbounded).
        low_open, high_open: the bound itself is refused.
        inf: a number may be ``+inf`` (``-inf`` and ``nan`` are refused all the same).
        choices: the strings a ``choice`` takes.
        optional: ``None`` is accepted (and kept).
        keys: the keys a ``mapping`` may have (empty: any).
        values: the spec of a ``mapping``'s values.
        expected: wording of what was expected, instead of the one made from the bounds.
        objects: classes whose instances a ``name`` also takes as they are (a scenario object).
    """

    unit: str
    doc: str
    kind: str = "number"
    low: float | None = None
    high: float | None = None
    low_open: bool = False
    high_open: bool = False
    inf: bool = False
    choices: tuple[str, ...] = ()
    optional: bool = False
    keys: tuple[str, ...] = ()
    values: Spec | None = None
    expected: str = ""
    objects: tuple[type, ...] = ()

    def __post_init__(self):
        if self.kind not in KINDS:
            raise ValueError(f"Spec: kind {self.kind!r}, expected one of {', '.join(KINDS)}")
        if self.kind == "choice" and not (self.choices and all(isinstance(c, str) for c in self.choices)):
            raise ValueError(f"Spec: a choice needs string choices, got {self.choices!r}")
        if self.kind == "mapping" and self.values is None:
            raise ValueError("Spec: a mapping needs the spec of its values")

    @property
    def expected_text(self) -> str:
        """What a valid value is, as an error message says it (with the unit)."""
        text = self.expected or self._made_text()
        if self.kind in ("number", "integer") and self.unit not in ("", "-", "1"):
            text += f" ({self.unit})"
        if self.optional and self.kind != "choice":
            text = "None or " + text
        return text

    def _made_text(self) -> str:
        if self.kind == "number":
            return _number_text(self)
        if self.kind == "integer":
            return "a whole number" + _bounds_text(self)
        if self.kind == "flag":
            return "true or false"
        if self.kind == "choice":
            names = [repr(c) for c in self.choices]
            if self.optional:
                names.insert(0, "None")
            return names[0] if len(names) == 1 else f"{', '.join(names[:-1])} or {names[-1]}"
        if self.kind == "name":
            others = "".join(f" or a {c.__name__}" for c in self.objects)
            return "a shipped config name or a file path (not empty)" + others
        return f"a non-empty mapping of key -> {self.values.expected_text}"


def _number_text(s: Spec) -> str:
    if s.inf:
        return "a number" + _bounds_text(s) + " or inf"
    if s.low == 0 and s.high is None:
        return "a positive finite number" if s.low_open else "a non-negative finite number"
    if s.low is not None and s.high is not None and s.low_open and s.high_open:
        return f"a number strictly between {s.low:g} and {s.high:g}"
    return "a finite number" + _bounds_text(s)


def _bounds_text(s: Spec) -> str:
    def f(v: float) -> str:  # whole numbers in full (a seed's 4294967295, not 4.29497e+09)
        return str(v) if isinstance(v, int) and not isinstance(v, bool) else f"{v:g}"

    if s.low is not None and s.high is not None:
        return f" in {'(' if s.low_open else '['}{f(s.low)}, {f(s.high)}{')' if s.high_open else ']'}"
    if s.low is not None:
        return f" {'>' if s.low_open else '>='} {f(s.low)}"
    if s.high is not None:
        return f" {'<' if s.high_open else '<='} {f(s.high)}"
    return ""


# --------------------------------------------------------------------------- constructors


def number(unit: str, doc: str, *, low: float | None = None, high: float | None = None, low_open: bool = False,
           high_open: bool = False, inf: bool = False, optional: bool = False, expected: str = "") -> Spec:
    """A real number (stored as float), finite unless ``inf``, within the bounds."""
    return Spec(unit, doc, "number", low, high, low_open, high_open, inf, optional=optional, expected=expected)


def positive(unit: str, doc: str, **kw: Any) -> Spec:
    """A positive finite number."""
    return number(unit, doc, low=0.0, low_open=True, **kw)


def nonnegative(unit: str, doc: str, **kw: Any) -> Spec:
    """A non-negative finite number."""
    return number(unit, doc, low=0.0, **kw)


def integer(unit: str, doc: str, *, low: int | None = None, high: int | None = None, optional: bool = False) -> Spec:
    """A whole number (stored as int) within ``[low, high]``."""
    return Spec(unit, doc, "integer", low, high, optional=optional)


def flag(doc: str) -> Spec:
    """True or false (a bool; 0 and 1 are refused)."""
    return Spec("-", doc, "flag")


def choice(doc: str, choices: tuple[str, ...], *, optional: bool = False) -> Spec:
    """One of the strings ``choices`` (case matters)."""
    return Spec("-", doc, "choice", choices=tuple(choices), optional=optional)


def name(doc: str, *, optional: bool = False, objects: tuple[type, ...] = ()) -> Spec:
    """A shipped config name or a file path (a str or os.PathLike; resolved where it is used),
    or an instance of one of ``objects`` (taken as it is)."""
    return Spec("-", doc, "name", optional=optional, objects=objects)


def mapping(doc: str, values: Spec, *, keys: tuple[str, ...] = (), optional: bool = False, expected: str = "") -> Spec:
    """A non-empty mapping whose keys are among ``keys`` (if given) and whose values fit ``values``."""
    return Spec("-", doc, "mapping", optional=optional, keys=tuple(keys), values=values, expected=expected)


# --------------------------------------------------------------------------- checking


class _Refused(Exception):
    """A value does not fit its spec; ``detail`` replaces "got ..., expected ..." when set."""

    def __init__(self, detail: str = ""):
        super().__init__(detail)
        self.detail = detail


#: The longest echo of a user's value in a message: a 200,000-character cell or a 1 MB string in
#: a config is named by its start and its length, so an error stays one readable line.
SHOWN_MAX_CHARS = 60


def shown(value: Any) -> str:
    """``repr(value)`` for a message, cut to SHOWN_MAX_CHARS with the full length said."""
    try:
        text = repr(value)
    except ValueError:  # an integer beyond Python's 4300-digit limit of int -> str
        return f"an integer of {math.floor(abs(value).bit_length() * math.log10(2)) + 1:,} digits"
    return cut(text, len(value) if isinstance(value, str) else None)


def cut(text: str, length: int | None = None) -> str:
    """``text`` for a message, cut to SHOWN_MAX_CHARS with the full length (``length``, else
    the text's own) said."""
    if len(text) <= SHOWN_MAX_CHARS:
        return text
    return f"{text[:SHOWN_MAX_CHARS - 3]}... ({len(text) if length is None else length:,} characters)"


def number_from_text(text: str) -> float:
    """A number written as text, in the one syntax the package reads: ASCII digits with a dot
    and an exponent or not, inf, infinity, nan, surrounding blanks ignored. The command line
    gives nothing but text, a record is text (a YAML file types its numbers itself).
    Not Python's wider ``float()``, which takes ``8_00`` as 800 and non-ASCII digits.

    Raises:
        ValueError: the text is not such a number.
    """
    # float() with its two extensions to the syntax refused (at float()'s speed: a record has
    # millions of cells)
    if "_" in text or not text.isascii():
        raise ValueError(f"not a number: {shown(text)}")
    return float(text)


def _got(value: Any, spec: Spec) -> str:
    return f"got {shown(value)}, expected {spec.expected_text}"


def _is_bool(value: Any) -> bool:
    return isinstance(value, (bool, np.bool_))


def _not_text(value: Any, spec: Spec, typed: bool) -> None:
    """Text where a number is due in a file that types its values (YAML's ``"1.0e+5"`` or
    ``!!str 100000``: a quoted number is text there) is refused, and said to be text."""
    if typed and isinstance(value, str):
        raise _Refused(f"got the text {shown(value)}, expected {spec.expected_text}")


def _to_number(value: Any, spec: Spec, from_text: bool, typed: bool) -> float:
    if from_text and isinstance(value, str):
        try:
            value = number_from_text(value)
        except ValueError:
            raise _Refused from None
    _not_text(value, spec, typed)
    if _is_bool(value) or not isinstance(value, numbers.Real):
        raise _Refused
    try:
        v = float(value)
    except (OverflowError, ValueError, TypeError):  # e.g. an integer too large for a float
        raise _Refused from None
    if math.isnan(v) or (math.isinf(v) and not (spec.inf and v > 0)):
        raise _Refused
    if not math.isinf(v):  # +inf, where the spec allows it, stands for "none" beyond any bound
        _check_bounds(v, spec)
    return v


def _to_integer(value: Any, spec: Spec, from_text: bool, typed: bool) -> int:
    if from_text and isinstance(value, str) and _INTEGER_RE.match(value.strip()):
        value = int(value.strip())
    _not_text(value, spec, typed)
    if _is_bool(value) or not isinstance(value, numbers.Integral):
        raise _Refused
    v = int(value)
    _check_bounds(v, spec)
    return v


def _check_bounds(v: float, spec: Spec) -> None:
    if spec.low is not None and (v < spec.low or (spec.low_open and v == spec.low)):
        raise _Refused
    if spec.high is not None and (v > spec.high or (spec.high_open and v == spec.high)):
        raise _Refused


def _to_mapping(value: Any, spec: Spec, from_text: bool, typed: bool) -> dict:
    if not isinstance(value, Mapping) or not value:
        raise _Refused
    out = {}
    for k, v in value.items():
        if spec.keys and k not in spec.keys:
            raise _Refused(f"got unknown key {shown(k)}, expected keys among: {', '.join(spec.keys)}")
        try:
            out[k] = _accept(v, spec.values, from_text, typed)
        except _Refused as exc:
            raise _Refused(f"{shown(k)}: {exc.detail or _got(v, spec.values)}") from None
    return out


def _accept(value: Any, spec: Spec, from_text: bool = False, typed: bool = False) -> Any:
    """The value as stored (float, int, bool, ...); raises _Refused."""
    if value is None:
        if spec.optional:
            return None
        raise _Refused
    if spec.kind == "number":
        return _to_number(value, spec, from_text, typed)
    if spec.kind == "integer":
        return _to_integer(value, spec, from_text, typed)
    if spec.kind == "flag":
        if not _is_bool(value):
            raise _Refused
        return bool(value)
    if spec.kind == "choice":
        if not isinstance(value, str) or value not in spec.choices:
            raise _Refused
        return value
    if spec.kind == "name":
        if not isinstance(value, (str, os.PathLike, *spec.objects)) or (isinstance(value, str) and not value.strip()):
            raise _Refused
        return value
    return _to_mapping(value, spec, from_text, typed)


#: The most samples one simulated record or episode may have (a rig record, one env's
#: episode at the simulation rate): 10^7 is 1000 s at 10 kHz, and about 1 GB of arrays.
MAX_SAMPLES = 10_000_000
#: The most samples a batch of envs may hold in all (its episodes' signals, about 24 bytes a
#: sample): 2 x 10^8 is 4.8 GB.
MAX_BATCH_SAMPLES = 200_000_000


def check_finite_output(source: str, **arrays: Any) -> None:
    """Refuse to write or print a non-finite number: the first array (by keyword) holding one
    is named with the position and what probably overflowed.

    Raises:
        ConfigError: ``"{source}: {name} is not finite at index i (got v): ..."``.
    """
    import numpy as np

    for name, values in arrays.items():
        a = np.asarray(values, dtype=float)
        bad = ~np.isfinite(a)
        if bad.any():
            i = int(np.flatnonzero(bad.ravel())[0])
            got = float(a.ravel()[i])
            raise ConfigError(f"{source}: {name} is not finite at index {i} (got {got!r}): the parameters or "
                              "settings overflow the computation; expected values of physical size")


def check_samples(source: str, what: str, n: float, limit: int = MAX_SAMPLES) -> int:
    """``n`` samples to be allocated, refused above ``limit`` naming ``what`` made them."""
    if not (math.isfinite(n) and n <= limit):
        raise ConfigError(f"{source}: {what} makes {n:.3g} samples, expected at most {limit:,} "
                          "(lower the duration or the rate)")
    return int(n)


def check_value(source: str, key: str, value: Any, spec: Spec, *, label: str = "argument",
                from_text: bool = False, typed: bool = False) -> Any:
    """Check ``value`` against ``spec``; return it as stored (a float for a number, an int for a
    whole number, a plain dict for a mapping).

    Arguments:
        source: where the value came from (a file path, ``"HydroMount"``, ``"rig"``).
        key: the setting's name.
        label: what the setting is called in the message (``"argument"``, ``"key"``).
        from_text: a string holding a plain number is read as that number (a command-line
            value, a record's cell); ``False`` (values given in Python, or typed by a YAML
            file): text where a number is due is refused.
        typed: the value comes from a file that types its values itself (YAML): text where a
            number is due is refused as "got the text '1.0e+5'" (with ``from_text`` False).

    Raises:
        ConfigError: ``"{source}: {label} {key!r}: got {value!r}, expected {what}"``.
    """
    try:
        return _accept(value, spec, from_text and not typed, typed)
    except _Refused as exc:
        raise ConfigError(f"{source}: {label} {shown(key)}: {exc.detail or _got(value, spec)}") from None


def spec_field(spec: Spec, default: Any = dataclasses.MISSING) -> Any:
    """A dataclass field carrying ``spec`` (and its unit and meaning) in its metadata."""
    meta = {"spec": spec, "unit": spec.unit, "doc": spec.doc}
    if default is dataclasses.MISSING:
        return dataclasses.field(metadata=meta)
    return dataclasses.field(default=default, metadata=meta)


def field_spec(cls_or_obj: Any, key: str) -> Spec:
    """The spec of a dataclass field declared with :func:`spec_field`."""
    for f in dataclasses.fields(cls_or_obj):
        if f.name == key:
            return f.metadata["spec"]
    raise KeyError(key)


def validate_dataclass(obj: Any, source: str, *, label: str = "argument", skip: tuple[str, ...] = ()) -> None:
    """Check every field of ``obj`` that has a spec (except ``skip``), in declaration order, and
    store each value as :func:`check_value` returns it (also on a frozen dataclass).

    Raises:
        ConfigError: on the first bad field, as :func:`check_value` words it.
    """
    for f in dataclasses.fields(obj):
        spec = f.metadata.get("spec")
        if spec is None or f.name in skip:
            continue
        value = check_value(source, f.name, getattr(obj, f.name), spec, label=label)
        object.__setattr__(obj, f.name, value)


def describe(obj: Any) -> list[tuple[str, Any, str, str]]:
    """Rows of (name, value, unit, meaning) of a dataclass's spec'd fields: an instance's values, or a
    class's defaults (None where a field has none), for reports and docs."""
    rows = []
    for f in dataclasses.fields(obj):
        if "spec" not in f.metadata:
            continue
        if isinstance(obj, type):
            value = None if f.default is dataclasses.MISSING else f.default
        else:
            value = getattr(obj, f.name)
        rows.append((f.name, value, f.metadata["unit"], f.metadata["doc"]))
    return rows


def arg_type(spec: Spec) -> Callable[[str], Any]:
    """An argparse ``type=`` that reads the option's text by ``spec``: the same check and wording
    as :func:`check_value`; argparse prefixes the option (``argument --fmin: got '0', expected ...``)."""
    if spec.kind in ("flag", "mapping"):
        raise ValueError(f"arg_type: no command-line text for a {spec.kind} (use an action or a file)")

    def parse(text: str) -> Any:
        try:
            return _accept(text, spec, from_text=True)
        except _Refused:
            raise argparse.ArgumentTypeError(_got(text, spec)) from None

    parse.__name__ = spec.kind
    return parse
