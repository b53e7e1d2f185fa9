"""``eventwalk.jit``: fused multiply-add, compiled and interpreted, rounds once."""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np

from eventwalk.jit import fma, jit


@jit
def _compiled_fma(a: float, b: float, c: float) -> float:
    return fma(a, b, c)


def _exact(a: float, b: float, c: float) -> float:
    return float(Fraction(a) * Fraction(b) + Fraction(c))


def test_fma_rounds_once_where_multiply_then_add_does_not() -> None:
    a, b, c = 1.0 + 2.0**-30, 1.0 - 2.0**-30, -1.0  # a b = 1 - 2^-60 rounds to 1
    assert a * b + c == 0.0
    assert fma(a, b, c) == -(2.0**-60)
    assert _compiled_fma(a, b, c) == -(2.0**-60)


def test_compiled_and_interpreted_fma_equal_the_exact_sum_rounded() -> None:
    rng = np.random.default_rng(11)
    x = rng.normal(size=(2000, 3)) * 10.0 ** rng.integers(-8, 8, size=(2000, 3))
    for a, b, c in x.tolist():
        ref = _exact(a, b, c)
        assert fma(a, b, c) == ref
        assert _compiled_fma(a, b, c) == ref


def test_fma_of_zeros_and_non_finite_values() -> None:
    for f in (fma, _compiled_fma):
        assert math.copysign(1.0, f(0.0, -1.0, 0.0)) == 1.0  # -0 + +0 = +0
        assert math.copysign(1.0, f(-0.0, 1.0, -0.0)) == -1.0
        assert f(math.inf, 2.0, 1.0) == math.inf
        assert math.isnan(f(math.inf, 0.0, 1.0))
        assert math.isnan(f(math.nan, 1.0, 1.0))
        assert f(1e308, 10.0, -1e308) == math.inf  # 9e308 overflows
        assert f(1e308, 2.0, -1.5e308) == _exact(1e308, 2.0, -1.5e308)  # only the product does
