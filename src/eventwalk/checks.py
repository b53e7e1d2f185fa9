"""Validation of the configuration records: ranges declared beside the fields.

Every field of a configuration dataclass carries its rule in its annotation::

    step_length: Annotated[float, Range(-0.3, 0.6, "m")] = 0.30
    mode: Annotated[str, OneOf(MODES)] = "normal"
    glide_lateral: bool = True

and one validator, :func:`validate_fields`, reads them: the declared type is checked
(``bool`` is only ``bool``; an ``int`` field takes Python or numpy integers, never floats or
bools; a ``float`` field takes any real number but ``bool``, numpy scalars included;
``tuple[float, ...]`` fields and numpy arrays are checked element-wise), NaN and infinities
are refused, the value must lie in the closed interval ``[lo, hi]``, and dataclass-typed
fields are validated recursively under their dotted name. Checks that involve several
fields live in a record's ``cross_check(prefix)`` method, called after its fields passed.

Why a small layer of our own and not pydantic: the records are frozen dataclasses that the
controller reads in its 1 ms loop and builds with ``dataclasses.replace``; pydantic would
validate on every construction (the controller and the tests build intermediate,
deliberately out-of-range records), change the classes' construction semantics and add a
compiled dependency, while the rules here are a hundred closed intervals. The declarations
are read once per class (:func:`field_specs`, cached) and also drive the TOML dump and load
(:mod:`eventwalk.config_file`) and the generated tests.

Errors are :class:`ConfigError`, one line naming the dotted field, its range and unit.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import numbers
import typing
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Annotated, Any

import numpy as np

SHOW_CHARS = 60
"""Longest value quoted in a message."""


class ConfigError(ValueError):
    """A configuration value outside its allowed range (one-line message)."""


@dataclass(frozen=True)
class Range:
    """The closed interval ``[lo, hi]`` a number must lie in, and its unit."""

    lo: float
    hi: float
    unit: str = ""

    def text(self) -> str:
        """``[lo, hi] unit``."""
        return f"[{self.lo:g}, {self.hi:g}]" + (f" {self.unit}" if self.unit else "")


@dataclass(frozen=True)
class OneOf:
    """The strings a field may take."""

    choices: tuple[str, ...]

    def text(self) -> str:
        return "one of " + ", ".join(self.choices)


Rule = Range | OneOf | None


@dataclass(frozen=True)
class FieldSpec:
    """One field's declaration: its name, scalar kind, rule and nested record type."""

    name: str
    kind: type
    """``float``, ``int``, ``bool``, ``str`` or, for a nested record, the dataclass."""
    rule: Rule
    elementwise: bool = False
    """A ``tuple[kind, ...]`` field: the kind and the rule apply to each element."""

    @property
    def nested(self) -> bool:
        return dataclasses.is_dataclass(self.kind)

    def describe(self, element: bool = False) -> str:
        """The allowed values in words (for messages and the TOML dump); ``element``: of
        one element of a list field."""
        many = self.elementwise and not element
        words = {bool: ("true or false", "booleans"), int: ("an integer", "integers"),
                 float: ("a number", "numbers"), str: ("a string", "strings")}
        one, several = words.get(self.kind, (self.kind.__name__, self.kind.__name__))
        base = ("a list of " + several) if many else one
        if isinstance(self.rule, Range):
            base += " in " + self.rule.text()
        elif isinstance(self.rule, OneOf):
            base = ("a list, each " if many else "") + self.rule.text()
        return base

    def nearest_outside(self) -> tuple[float, ...]:
        """The values next to the range's ends that it refuses (the interval is closed):
        ``lo - 1`` and ``hi + 1`` for integers, the adjacent floats for numbers."""
        if not isinstance(self.rule, Range):
            return ()
        lo, hi = self.rule.lo, self.rule.hi
        if self.kind is int:
            return (int(lo) - 1, int(hi) + 1)
        return (math.nextafter(lo, -math.inf), math.nextafter(hi, math.inf))


_SPECS: dict[type, tuple[FieldSpec, ...]] = {}


def field_specs(cls: type) -> tuple[FieldSpec, ...]:
    """The declarations of a configuration dataclass, in field order (read once)."""
    if cls in _SPECS:
        return _SPECS[cls]
    hints = typing.get_type_hints(cls, include_extras=True)
    specs = []
    for f in dataclasses.fields(cls):
        hint, rule = hints[f.name], None
        if typing.get_origin(hint) is Annotated:
            hint, *extras = typing.get_args(hint)
            rules = [e for e in extras if isinstance(e, (Range, OneOf))]
            rule = rules[0] if rules else None
        elementwise = typing.get_origin(hint) is tuple
        if elementwise:
            hint = typing.get_args(hint)[0]
        if not isinstance(hint, type):
            raise TypeError(f"{cls.__name__}.{f.name}: unsupported annotation {hint!r}")
        specs.append(FieldSpec(f.name, hint, rule, elementwise))
    _SPECS[cls] = tuple(specs)
    return _SPECS[cls]


def leaf_specs(cls: type, prefix: str = "") -> Iterator[tuple[str, FieldSpec]]:
    """Every non-record field of ``cls`` and its nested records: ``(dotted name, spec)``."""
    for spec in field_specs(cls):
        name = joined(prefix, spec.name)
        if spec.nested:
            yield from leaf_specs(spec.kind, name)
        else:
            yield name, spec


def replaced(record: Any, dotted: str, value: Any) -> Any:
    """A copy of ``record`` with the field at the dotted path ``dotted`` set to ``value``."""
    head, _, rest = dotted.partition(".")
    if rest:
        value = replaced(getattr(record, head), rest, value)
    return dataclasses.replace(record, **{head: value})


def differing_fields(a: Any, b: Any) -> list[str]:
    """The dotted names of the fields in which two records of one type differ."""
    return [name for name, _ in leaf_specs(type(a))
            if functools.reduce(getattr, name.split("."), a)
            != functools.reduce(getattr, name.split("."), b)]


def show(value: Any) -> str:
    """A value as the user wrote it (numpy scalars as plain numbers)."""
    if isinstance(value, np.generic):
        value = value.item()
    text = repr(value)
    return text if len(text) <= SHOW_CHARS else text[: SHOW_CHARS - 3] + "..."


def _is_real(value: Any) -> bool:
    return isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_))


def _is_integer(value: Any) -> bool:
    return isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_))


def check_scalar(name: str, value: Any, spec: FieldSpec) -> None:
    """Raise :class:`ConfigError` unless ``value`` is of ``spec``'s kind and in its range."""
    kind, rule = spec.kind, spec.rule
    if kind is bool:
        if not isinstance(value, (bool, np.bool_)):
            raise ConfigError(f"{name} must be true or false, got {show(value)}")
        return
    if kind is str:
        if not isinstance(value, str):
            raise ConfigError(f"{name} must be a string, got {show(value)}")
        if isinstance(rule, OneOf) and value not in rule.choices:
            raise ConfigError(f"{name} = {value!r} is not {rule.text()}")
        return
    ok = _is_integer(value) if kind is int else _is_real(value)
    if not ok:
        raise ConfigError(f"{name} must be {spec.describe(element=True)}, got {show(value)}")
    if isinstance(rule, Range):
        finite = _is_integer(value) or math.isfinite(value)  # (a huge int overflows a float)
        if not (finite and rule.lo <= value <= rule.hi):
            raise ConfigError(f"{name} = {show(value)} is out of range {rule.text()}")
    elif not (_is_integer(value) or math.isfinite(value)):
        raise ConfigError(f"{name} = {show(value)} is not finite")


def check_field(name: str, value: Any, spec: FieldSpec) -> None:
    """Check one (non-record) field's value, element-wise for tuples and arrays."""
    if spec.elementwise or isinstance(value, np.ndarray):
        if isinstance(value, np.ndarray):
            items = list(value.ravel())
        elif isinstance(value, (tuple, list)):
            items = list(value)
        else:
            raise ConfigError(f"{name} must be {spec.describe()}, got {show(value)}")
        if not spec.elementwise and len(items) != 1:
            raise ConfigError(f"{name} must be {spec.describe()}, got an array")
        for i, item in enumerate(items):
            check_scalar(f"{name}[{i}]" if spec.elementwise else name, item, spec)
        return
    check_scalar(name, value, spec)


def validate_fields(record: object, prefix: str) -> None:
    """Validate every field of ``record`` (recursively), then its ``cross_check``.

    ``prefix`` is the record's dotted name (``gait``, ``robot.servo_hip``), used in the
    messages.
    """
    for spec in field_specs(type(record)):
        name = f"{prefix}.{spec.name}" if prefix else spec.name
        value = getattr(record, spec.name)
        if spec.nested:
            if not isinstance(value, spec.kind):
                raise ConfigError(f"{name} must be a {spec.kind.__name__}, got {show(value)}")
            validate_fields(value, name)
        else:
            check_field(name, value, spec)
    cross = getattr(record, "cross_check", None)
    if cross is not None:
        cross(prefix)


def within(name: str, value: float, lo: float, hi: float, unit: str, why: str) -> None:
    """A cross-field check: ``value`` must lie in ``[lo, hi]``, bounds that other fields set.

    The message names the field, the range it may take given the other fields, and why.
    """
    tol = 1e-9 * max(1.0, abs(lo), abs(hi))  # bounds computed from other fields round
    if not lo - tol <= value <= hi + tol:
        lo, hi = round(lo, 9), round(hi, 9)
        rng = Range(lo, hi, unit).text() if lo <= hi else f"empty ([{lo:g}, {hi:g}] {unit})"
        raise ConfigError(f"{name} = {show(value)} is out of range {rng} ({why})")


def joined(prefix: str, name: str) -> str:
    """``prefix.name`` (or ``name`` without a prefix)."""
    return f"{prefix}.{name}" if prefix else name


def check_range(name: str, value: float, lo: float, hi: float, unit: str = "") -> None:
    """Raise :class:`ConfigError` unless ``value`` is a finite number in ``[lo, hi]``."""
    check_scalar(name, value, FieldSpec(name, float, Range(lo, hi, unit)))


def check_int(name: str, value: int, lo: int, hi: int) -> None:
    """Raise :class:`ConfigError` unless ``value`` is an integer in ``[lo, hi]``."""
    check_scalar(name, value, FieldSpec(name, int, Range(lo, hi)))
