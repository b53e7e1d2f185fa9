"""Uniform cubic B-splines: the basis in closed form and a spline trajectory.

A uniform cubic B-spline with knots ``k_0 + i h`` (``n`` intervals of length ``h``) is
``x(t) = sum_{i=0}^{n+2} c_i N_i(t)``. On interval ``j`` with
``u = (t - k_0)/h - j`` the four non-zero basis functions (coefficients ``c_j .. c_{j+3}``)
are, in closed form,

    N = [(1-u)^3, 3u^3 - 6u^2 + 4, -3u^3 + 3u^2 + 3u + 1, u^3] / 6,
    N' = [-(1-u)^2, 3u^2 - 4u, -3u^2 + 2u + 1, u^2] / (2h),
    N'' = [1-u, 3u-2, 1-3u, u] / h^2.

The collocation (:mod:`~eventwalk.planning.collocation`) solves for the coefficients ``c_i``.
"""

from __future__ import annotations

import math
from typing import TypeVar

import numpy as np
from numba.extending import register_jitable
from numpy.typing import ArrayLike, NDArray

from eventwalk.jit import fma, jit
from eventwalk.types import FloatArray

T = TypeVar("T", float, FloatArray)


@register_jitable
def basis_columns(u: T, deriv: int = 0) -> tuple[T, T, T, T]:
    """The four non-zero uniform cubic B-spline basis values at ``u in [0, 1]`` (module
    doc), a float or an array (the same arithmetic); derivatives with respect to ``u``
    (divide by ``h^deriv`` for time). Compiled kernels call it too."""
    if deriv == 0:
        w = 1.0 - u
        u2 = u * u
        u3 = u2 * u
        return (
            w * w * w / 6.0, (3.0 * u3 - 6.0 * u2 + 4.0) / 6.0,
            (-3.0 * u3 + 3.0 * u2 + 3.0 * u + 1.0) / 6.0, u3 / 6.0,
        )  # fmt: skip
    if deriv == 1:
        w = 1.0 - u
        u2 = u * u
        return (
            (-w * w) / 2.0, (3.0 * u2 - 4.0 * u) / 2.0, (-3.0 * u2 + 2.0 * u + 1.0) / 2.0,
            u2 / 2.0,
        )  # fmt: skip
    if deriv == 2:
        return 1.0 - u, 3.0 * u - 2.0, 1.0 - 3.0 * u, u
    if deriv == 3:
        one = u * 0.0 + 1.0
        return -one, 3.0 * one, -3.0 * one, one
    raise ValueError(f"deriv must be 0..3, got {deriv}")


def bspline_basis(u: ArrayLike, deriv: int = 0) -> FloatArray:
    """:func:`basis_columns` at the points ``u``, shape ``shape(u) + (4,)``."""
    return np.stack(basis_columns(np.asarray(u, dtype=np.float64), deriv), axis=-1)


class SplineTrajectory:
    """A uniform cubic B-spline ``x(t)`` with ``k`` components on ``[t0, t1]``.

    Outside ``[t0, t1]`` the boundary state is held (position and derivatives at the nearest
    end).
    """

    def __init__(self, t0: float, h: float, coeffs: ArrayLike) -> None:
        c = np.array(coeffs, dtype=np.float64)
        if c.ndim == 1:
            c = c[:, None]
        if c.ndim != 2 or c.shape[0] < 4 or not h > 0.0:
            raise ValueError(f"need (n+3, k) coefficients with n >= 1 and h > 0: {c.shape}, {h}")
        self.t0 = float(t0)
        self.h = float(h)
        self.coeffs: FloatArray = c
        self.coeffs.setflags(write=False)
        self.n_intervals = c.shape[0] - 3
        self.t1 = self.t0 + self.n_intervals * self.h
        self.dim = c.shape[1]
        self._inv_h = 1.0 / self.h

    def _locate(self, t: FloatArray) -> tuple[NDArray[np.intp], FloatArray]:
        s = (t - self.t0) * self._inv_h
        j = np.clip(np.floor(s), 0, self.n_intervals - 1).astype(np.intp)
        u = np.clip(s - j, 0.0, 1.0)
        return j, u

    def eval(self, t: ArrayLike, deriv: int = 0) -> FloatArray:
        """``d^deriv x / dt^deriv`` at ``t``: ``(k,)`` for a scalar, ``(m, k)`` for ``(m,)``."""
        ta = np.asarray(t, dtype=np.float64)
        scalar = ta.ndim == 0
        ta = np.atleast_1d(ta)
        j, u = self._locate(ta)
        B = bspline_basis(u, deriv) * self._inv_h**deriv  # (m, 4)
        idx = j[:, None] + np.arange(4)
        out: FloatArray = np.einsum("mi,mik->mk", B, self.coeffs[idx])
        return out[0] if scalar else out

    def state_rows(self, t: float, out: FloatArray | None = None) -> FloatArray:
        """:meth:`state` as one ``(3, k)`` array (rows: position, velocity, acceleration), or
        written into the first ``k`` columns of ``out`` (shape ``(3, >= k)``, returned)."""
        if out is None:
            out = np.empty((3, self.dim))
        _state_rows(self.coeffs, self.t0, self._inv_h, self.n_intervals, t, out)
        return out

    def state(self, t: float) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Position, velocity, acceleration ``(k,)`` each at one time (fast scalar path)."""
        r = self.state_rows(t)
        return r[0], r[1], r[2]


@jit
def _state_rows(
    c: FloatArray, t0: float, inv_h: float, n: int, t: float, out: FloatArray
) -> None:
    """Position, velocity and acceleration ``(3, k)`` into ``out`` of the spline with
    coefficients ``c`` at ``t`` (held outside ``[t0, t0 + n h]``): the three rows of
    :func:`basis_columns` (scaled by ``1/h``, ``1/h^2``) times ``c[j : j + 4]``, each product
    a chain of :func:`~eventwalk.jit.fma` (NumPy's ``@`` for ``k >= 2``, its BLAS
    ``dgemm``; for ``k = 1`` NumPy called ``gemv``, which sums in another order)."""
    s = (t - t0) * inv_h
    j = int(math.floor(s))
    if j < 0:
        j, u = 0, 0.0
    elif j >= n:
        j, u = n - 1, 1.0
    else:
        u = s - j
    ih2 = inv_h * inv_h
    b0, b1, b2 = basis_columns(u, 0), basis_columns(u, 1), basis_columns(u, 2)
    m = (
        (b0[0], b0[1], b0[2], b0[3]),
        (b1[0] * inv_h, b1[1] * inv_h, b1[2] * inv_h, b1[3] * inv_h),
        (b2[0] * ih2, b2[1] * ih2, b2[2] * ih2, b2[3] * ih2),
    )
    for r in range(3):
        row = m[r]
        for col in range(c.shape[1]):
            acc = 0.0
            for i in range(4):
                acc = fma(row[i], c[j + i, col], acc)
            out[r, col] = acc
