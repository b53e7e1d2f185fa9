"""The declarative validation layer (eventwalk.checks) on small records of its own."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Annotated

import numpy as np
import pytest

from eventwalk.checks import (
    ConfigError,
    OneOf,
    Range,
    check_int,
    check_range,
    differing_fields,
    field_specs,
    leaf_specs,
    replaced,
    validate_fields,
)


@dataclass(frozen=True)
class Inner:
    gain: Annotated[float, Range(0.0, 10.0, "N m/rad")] = 1.0
    count: Annotated[int, Range(1, 5)] = 2
    on: bool = True
    kind: Annotated[str, OneOf(("a", "b"))] = "a"
    free: float = 0.0
    pair: Annotated[tuple[float, ...], Range(-1.0, 1.0, "m")] = (0.0, 0.5)

    def cross_check(self, prefix: str) -> None:
        if self.count > 3 and self.gain > 5.0:
            raise ConfigError(f"{prefix}.gain = {self.gain} is out of range [0, 5] with count > 3")


@dataclass(frozen=True)
class Outer:
    inner: Inner = field(default_factory=Inner)
    rate: Annotated[float, Range(0.5, 2.0, "s")] = 1.0


def check(record: object) -> None:
    validate_fields(record, "top")


def test_defaults_pass_and_specs_follow_the_declarations() -> None:
    check(Outer())
    specs = {s.name: s for s in field_specs(Inner)}
    assert specs["gain"].kind is float and specs["gain"].rule == Range(0.0, 10.0, "N m/rad")
    assert specs["count"].kind is int and specs["on"].kind is bool and specs["on"].rule is None
    assert specs["pair"].elementwise and specs["pair"].kind is float
    assert [n for n, _ in leaf_specs(Outer, "top")] == [
        "top.inner.gain", "top.inner.count", "top.inner.on", "top.inner.kind", "top.inner.free",
        "top.inner.pair", "top.rate",
    ]


@pytest.mark.parametrize(
    ("path", "value", "message"),
    [
        ("inner.gain", -0.1, "top.inner.gain = -0.1 is out of range [0, 10] N m/rad"),
        ("inner.gain", 10.5, "top.inner.gain = 10.5 is out of range [0, 10] N m/rad"),
        ("inner.gain", math.nan, "top.inner.gain = nan is out of range [0, 10] N m/rad"),
        ("inner.gain", math.inf, "top.inner.gain = inf is out of range"),
        ("inner.gain", True, "top.inner.gain must be a number in [0, 10] N m/rad, got True"),
        ("inner.gain", np.bool_(True), "top.inner.gain must be a number"),
        ("inner.gain", "1.0", "top.inner.gain must be a number in [0, 10] N m/rad, got '1.0'"),
        ("inner.gain", None, "top.inner.gain must be a number"),
        ("inner.gain", np.float64(11.0), "top.inner.gain = 11.0 is out of range"),
        ("inner.count", 2.0, "top.inner.count must be an integer in [1, 5], got 2.0"),
        ("inner.count", np.float64(2.0), "top.inner.count must be an integer"),
        ("inner.count", False, "top.inner.count must be an integer"),
        ("inner.count", 6, "top.inner.count = 6 is out of range [1, 5]"),
        ("inner.count", 10**400, "top.inner.count = 1000000000"),
        ("inner.gain", 10**400, "top.inner.gain = 1000000000"),
        ("inner.gain", "x" * 500, "top.inner.gain must be a number in [0, 10] N m/rad, got 'xxx"),
        ("inner.count", np.int64(0), "top.inner.count = 0 is out of range [1, 5]"),
        ("inner.on", 1, "top.inner.on must be true or false, got 1"),
        ("inner.on", "yes", "top.inner.on must be true or false, got 'yes'"),
        ("inner.kind", "c", "top.inner.kind = 'c' is not one of a, b"),
        ("inner.kind", 3, "top.inner.kind must be a string, got 3"),
        ("inner.free", math.nan, "top.inner.free = nan is not finite"),
        ("inner.free", -math.inf, "top.inner.free = -inf is not finite"),
        ("inner.pair", (0.0, 1.5), "top.inner.pair[1] = 1.5 is out of range [-1, 1] m"),
        ("inner.pair", np.array([0.0, math.nan]), "top.inner.pair[1] = nan is out of range"),
        ("inner.pair", (0.0, "x"), "top.inner.pair[1] must be a number in [-1, 1] m, got 'x'"),
        ("inner.pair", 0.5, "top.inner.pair must be a list of numbers in [-1, 1] m, got 0.5"),
        ("inner", 3, "top.inner must be a Inner, got 3"),
        ("rate", 0.4, "top.rate = 0.4 is out of range [0.5, 2] s"),
        ("inner.free", np.array([1.0, 2.0]), "top.inner.free must be a number, got an array"),
    ],
)
def test_bad_values_name_the_field_and_the_range(path: str, value: object, message: str) -> None:
    with pytest.raises(ConfigError) as e:
        check(replaced(Outer(), path, value))
    assert message in str(e.value)
    assert "\n" not in str(e.value)


@pytest.mark.parametrize(
    ("path", "value"),
    [
        ("inner.gain", np.float32(2.5)),
        ("inner.gain", np.int64(3)),
        ("inner.gain", 3),
        ("inner.gain", 0.0),
        ("inner.gain", 10.0),
        ("inner.count", np.int32(4)),
        ("inner.on", np.bool_(False)),
        ("inner.pair", np.array([-1.0, 1.0])),
        ("inner.pair", [0.25]),
        ("inner.free", np.array(2.0)),
        ("inner.free", -1e300),
    ],
)
def test_numpy_scalars_arrays_and_bounds_pass(path: str, value: object) -> None:
    check(replaced(Outer(), path, value))


def test_long_values_are_cut_short() -> None:
    with pytest.raises(ConfigError) as e:
        check(replaced(Outer(), "inner.gain", "x" * 500))
    assert len(str(e.value)) < 130 and str(e.value).endswith("xx...")


def test_cross_check_runs_after_the_fields() -> None:
    check(replaced(Outer(), "inner.count", 5))
    with pytest.raises(ConfigError, match=r"top.inner.gain = 6.0 is out of range \[0, 5\]"):
        check(replaced(replaced(Outer(), "inner.count", 5), "inner.gain", 6.0))
    # a field's own range is reported before the cross check sees the record
    with pytest.raises(ConfigError, match="top.inner.count = 9"):
        check(replaced(replaced(Outer(), "inner.count", 9), "inner.gain", 6.0))


def test_differing_fields() -> None:
    o = Outer()
    assert differing_fields(o, o) == []
    r = replaced(replaced(o, "inner.gain", 2.0), "rate", 1.5)
    assert differing_fields(o, r) == ["inner.gain", "rate"]


def test_replaced_leaves_the_original() -> None:
    o = Outer()
    r = replaced(o, "inner.gain", 2.0)
    assert o.inner.gain == 1.0 and r.inner.gain == 2.0 and r.rate == o.rate


def test_unsupported_annotation_is_a_programming_error() -> None:
    @dataclass
    class Bad:
        x: float | None = None

    with pytest.raises(TypeError, match="unsupported annotation"):
        field_specs(Bad)


def test_check_range_and_check_int() -> None:
    check_range("x", 0.5, 0.0, 1.0)
    check_int("n", 3, 1, 5)
    with pytest.raises(ConfigError, match=r"x = 1.5 is out of range \[0, 1\] m"):
        check_range("x", 1.5, 0.0, 1.0, "m")
    with pytest.raises(ConfigError, match="x must be a number"):
        check_range("x", True, 0.0, 1.0)
    with pytest.raises(ConfigError, match=r"n = 6 is out of range \[1, 5\]"):
        check_int("n", 6, 1, 5)
    with pytest.raises(ConfigError, match="n must be an integer"):
        check_int("n", 2.0, 1, 5)  # type: ignore[arg-type]
