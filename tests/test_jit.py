"""``eventwalk.jit``: fused multiply-add, compiled and interpreted, rounds once; the kernel
cache is one directory per version of the package's sources."""

from __future__ import annotations

import math
import os
from fractions import Fraction
from pathlib import Path

import numba
import numpy as np
import pytest

from eventwalk import jit as jit_module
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


def test_source_digest_follows_every_file_of_the_package(tmp_path: Path) -> None:
    pkg = tmp_path / "pkg"
    (pkg / "sub").mkdir(parents=True)
    (pkg / "a.py").write_text("X = 1\n")
    (pkg / "sub" / "b.py").write_text("Y = 2\n")
    first = jit_module._source_digest(pkg)
    assert jit_module._source_digest(pkg) == first and len(first) == 16
    (pkg / "sub" / "b.py").write_text("Y = 3\n")  # a constant another kernel may read
    second = jit_module._source_digest(pkg)
    assert second != first
    (pkg / "sub" / "b.py").write_text("Y = 2\n")
    assert jit_module._source_digest(pkg) == first
    (pkg / "c.txt").write_text("not a source")
    assert jit_module._source_digest(pkg) == first


def test_cache_dir_is_the_digests_and_keeps_the_newest_others(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path))
    for i in range(6):  # other source versions, numba-v0 the oldest
        old = tmp_path / f"numba-v{i}"
        old.mkdir()
        os.utime(old, (1000.0 + i, 1000.0 + i))
    (tmp_path / "theirs").mkdir()  # not ours: left alone
    here = jit_module._cache_dir()
    assert here == tmp_path / f"numba-{jit_module._source_digest()}" and here.is_dir()
    kept = sorted(p.name for p in tmp_path.iterdir())
    assert kept == sorted([here.name, "numba-v2", "numba-v3", "numba-v4", "numba-v5", "theirs"])


def test_jit_leaves_numbas_cache_setting_as_it_found_it() -> None:
    before = numba.config.CACHE_DIR  # type: ignore[attr-defined]

    @jit
    def twice(x: float) -> float:
        return 2.0 * x

    assert twice(1.5) == 3.0
    assert numba.config.CACHE_DIR == before  # type: ignore[attr-defined]
