"""The compiled kernels of the 1 kHz loop: the numba decorator and fused multiply-add.

:data:`jit` compiles scalar code in nopython mode with IEEE arithmetic as in Python (no
fast-math, so no contraction of ``a * b + c``), cached on disk (a fresh process loads the
machine code).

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

import math
from fractions import Fraction
from typing import Any

import numba
from numba import types
from numba.extending import intrinsic, overload

__all__ = ["fma", "jit"]

jit = numba.njit(cache=True)
"""The control loop's compiled scalar kernels (module doc)."""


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
