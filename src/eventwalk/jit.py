"""The compiled kernels of the 1 kHz loop: the numba decorator and fused multiply-add.

:data:`jit` compiles scalar code in nopython mode with IEEE arithmetic as in Python (no
fast-math, so no contraction of ``a * b + c``), cached on disk (a fresh process loads the
machine code), one cache directory per version of the package's sources.

:func:`fma` is ``a * b + c`` rounded once (IEEE 754 fused multiply-add): in a kernel the
processor's instruction (LLVM's ``llvm.fma.f64``), interpreted (``NUMBA_DISABLE_JIT=1``) the
exact sum rounded once. The small matrix products of the pattern's sample
(:mod:`~eventwalk.planning.bspline`, :mod:`~eventwalk.planning.swing_foot`) are chains of
:func:`fma` from ``0.0`` in order of the inner index: exactly what the BLAS kernel behind
NumPy's ``@`` computes for those shapes (OpenBLAS's small ``dgemm``; measured, and
``benchmarks/regress_walk.py`` bit-identical), without the overhead of building the
matrices and calling BLAS.
"""

from __future__ import annotations

import contextlib
import hashlib
import math
import os
import shutil
from fractions import Fraction
from pathlib import Path
from typing import Any

import numba
from numba import types
from numba.extending import intrinsic, overload

__all__ = ["fma", "jit"]

_PACKAGE = Path(__file__).resolve().parent
_KEEP = 4
"""How many cache directories of other source versions are kept (the newest used)."""


def _source_digest(package: Path = _PACKAGE) -> str:
    """SHA-256 (16 hex digits) of every ``.py`` file of the package, by relative path."""
    h = hashlib.sha256()
    for path in sorted(package.rglob("*.py")):
        h.update(path.relative_to(package).as_posix().encode() + b"\0")
        h.update(path.read_bytes() + b"\0")
    return h.hexdigest()[:16]


def _cache_dir() -> Path:
    """Where this source version's kernels are cached: ``numba-<digest>`` under the user's
    ``NUMBA_CACHE_DIR`` if set, else under the package's ``__pycache__``.

    numba checks a cached kernel against its own file only: a kernel that inlines one of
    another module (estimation's of leg_fk's, the stabilizer's step of the admittance's
    laws) or reads a constant imported from one would load stale machine code after an
    edit there. One directory per digest of the whole package's sources rules that out.
    """
    root = Path(os.environ["NUMBA_CACHE_DIR"]) if os.environ.get("NUMBA_CACHE_DIR") else (
        _PACKAGE / "__pycache__")
    here = root / f"numba-{_source_digest()}"
    with contextlib.suppress(OSError):  # a read-only install: numba falls back on its own
        here.mkdir(parents=True, exist_ok=True)
        os.utime(here)
        others = sorted((d for d in root.glob("numba-*") if d != here and d.is_dir()),
                        key=lambda d: d.stat().st_mtime, reverse=True)
        for old in others[_KEEP:]:
            shutil.rmtree(old, ignore_errors=True)
    return here


_CACHE_DIR = str(_cache_dir())


def jit(func: Any) -> Any:
    """The control loop's compiled scalar kernels (module doc): ``numba.njit(cache=True)``,
    cached under :func:`_cache_dir` (numba reads its cache directory when a kernel is
    decorated; the setting is restored after, for any other numba code in the process)."""
    saved = numba.config.CACHE_DIR  # type: ignore[attr-defined]
    numba.config.CACHE_DIR = _CACHE_DIR  # type: ignore[attr-defined]
    try:
        return numba.njit(cache=True)(func)
    finally:
        numba.config.CACHE_DIR = saved  # type: ignore[attr-defined]


def fma(a: float, b: float, c: float) -> float:
    """``a * b + c`` with one rounding (module doc)."""
    if not (math.isfinite(a) and math.isfinite(b) and math.isfinite(c)):
        return a * b + c  # inf/nan: as the instruction (an infinite product or sum wins)
    exact = Fraction(a) * Fraction(b) + Fraction(c)
    if exact == 0:  # the sign of an exact zero: as IEEE addition of a * b and c
        return (a * b) + c
    try:
        return float(exact)
    except OverflowError:
        return math.inf if exact > 0 else -math.inf


@intrinsic
def _fma_f64(typingctx: Any, a: Any, b: Any, c: Any) -> Any:
    sig = types.float64(types.float64, types.float64, types.float64)

    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        return builder.fma(*args)

    return sig, codegen


@overload(fma)
def _fma_overload(a: Any, b: Any, c: Any) -> Any:
    if all(isinstance(x, types.Float) for x in (a, b, c)):

        def impl(a: Any, b: Any, c: Any) -> Any:  # (the same signature as the typing's)
            return _fma_f64(a, b, c)  # type: ignore[call-arg]

        return impl
    return None
