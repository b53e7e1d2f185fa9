"""Cubic B-spline collocation of linear second-order BVPs (method.md §3).

Problem on ``[t0, t1]`` (k right-hand sides sharing ``a`` and ``b``, e.g. the x and y axes):

    a(t) x''(t) + b(t) x(t) = r(t),
    x(t0) = x0, x'(t0) = v0                       (hard: met exactly),
    x''(t0) = acc0                                (optional, soft),
    alpha x(t1) + beta x'(t1) + gamma x''(t1) = c (optional soft rows, e.g. x(t1), x'(t1),
                                                   or the divergent component x + x'/omega).

The ansatz is a uniform cubic B-spline, knots ``t0 + i h`` (``h <= knot_spacing``, ``n``
intervals), ``x(t) = sum_{i=0}^{n+2} c_i N_i(t)``. On interval ``j`` with ``u = (t - t0)/h - j``
the four non-zero basis functions (coefficients ``c_j .. c_{j+3}``) are, in closed form,

    N = [(1-u)^3, 3u^3 - 6u^2 + 4, -3u^3 + 3u^2 + 3u + 1, u^3] / 6,
    N' = [-(1-u)^2, 3u^2 - 4u, -3u^2 + 2u + 1, u^2] / (2h),
    N'' = [1-u, 3u-2, 1-3u, u] / h^2.

The ODE is required at ``p = points_per_interval`` Gauss-Legendre points per interval
(``n p`` rows, over-determined for ``p > 1``) and solved in the weighted least-squares sense
(Buschmann et al. 2007; Seiwald et al. 2020). The two hard conditions fix
``c_0 = 3 x0 - 2 c_1 - h v0`` and ``c_2 = 3 x0 - 2 c_1 + h v0``; the remaining unknowns
``(c_1, c_3, ..., c_{n+2})`` keep the band structure, so the normal equations are a symmetric
positive definite band matrix of half-bandwidth 3, built directly in band storage (O(n), no
dense matrix) and solved by a banded Cholesky factorization (``scipy.linalg.solveh_banded``)
for all right-hand sides at once.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.linalg import solveh_banded

from eventwalk.config import CollocationConfig

FloatArray = NDArray[np.float64]


def bspline_basis(u: ArrayLike, deriv: int = 0) -> FloatArray:
    """The four non-zero uniform cubic B-spline basis values at ``u in [0, 1]``.

    Derivatives are with respect to ``u`` (divide by ``h^deriv`` for time). Shape
    ``shape(u) + (4,)``.
    """
    ua = np.asarray(u, dtype=np.float64)
    if deriv == 0:
        w = 1.0 - ua
        u2 = ua * ua
        u3 = u2 * ua
        cols = (w * w * w, 3.0 * u3 - 6.0 * u2 + 4.0, -3.0 * u3 + 3.0 * u2 + 3.0 * ua + 1.0, u3)
        return np.stack(cols, axis=-1) / 6.0
    if deriv == 1:
        w = 1.0 - ua
        u2 = ua * ua
        cols = (-w * w, 3.0 * u2 - 4.0 * ua, -3.0 * u2 + 2.0 * ua + 1.0, u2)
        return np.stack(cols, axis=-1) / 2.0
    if deriv == 2:
        return np.stack((1.0 - ua, 3.0 * ua - 2.0, 1.0 - 3.0 * ua, ua), axis=-1)
    if deriv == 3:
        one = np.ones_like(ua)
        return np.stack((-one, 3.0 * one, -3.0 * one, one), axis=-1)
    raise ValueError(f"deriv must be 0..3, got {deriv}")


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

    def state(self, t: float) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Position, velocity, acceleration ``(k,)`` each at one time (fast scalar path)."""
        s = (t - self.t0) * self._inv_h
        n = self.n_intervals
        j = int(math.floor(s))
        if j < 0:
            j, u = 0, 0.0
        elif j >= n:
            j, u = n - 1, 1.0
        else:
            u = s - j
        w = 1.0 - u
        u2 = u * u
        u3 = u2 * u
        ih = self._inv_h
        ih2 = ih * ih
        M = np.array(
            (
                (w * w * w / 6.0, (3.0 * u3 - 6.0 * u2 + 4.0) / 6.0,
                 (-3.0 * u3 + 3.0 * u2 + 3.0 * u + 1.0) / 6.0, u3 / 6.0),
                (-0.5 * w * w * ih, (1.5 * u2 - 2.0 * u) * ih,
                 (-1.5 * u2 + u + 0.5) * ih, 0.5 * u2 * ih),
                (w * ih2, (3.0 * u - 2.0) * ih2, (1.0 - 3.0 * u) * ih2, u * ih2),
            )
        )  # fmt: skip
        r = M @ self.coeffs[j : j + 4]
        return r[0], r[1], r[2]


@dataclass(frozen=True)
class EndRow:
    """A soft terminal row ``pos x(t1) + vel x'(t1) + acc x''(t1) = target`` (target (k,))."""

    pos: float
    vel: float
    target: ArrayLike
    acc: float = 0.0
    weight: float | None = None
    """Row weight; ``None``: ``CollocationConfig.boundary_weight``."""


_B0_AT0 = np.array([1.0, 4.0, 1.0, 0.0]) / 6.0
_B1_AT0 = np.array([-0.5, 0.0, 0.5, 0.0])
_B2_AT0 = np.array([1.0, -2.0, 1.0, 0.0])
_B0_AT1 = np.array([0.0, 1.0, 4.0, 1.0]) / 6.0
_B1_AT1 = np.array([0.0, -0.5, 0.0, 0.5])
_B2_AT1 = np.array([0.0, 1.0, -2.0, 1.0])
_S = np.array([-2.0, 1.0, -2.0])  # d(c_0, c_1, c_2)/d c_1 after eliminating c_0, c_2


def _add_row(
    ab: FloatArray, rhs: FloatArray, col0: int, vals: FloatArray, target: FloatArray, w: float
) -> None:
    """Add the weighted row ``vals . c[col0:col0+4] = target`` to the band normal equations."""
    v = vals * w
    for i in range(4):
        for m in range(i, 4):
            ab[3 - (m - i), col0 + m] += v[i] * v[m]
        rhs[col0 + i] += v[i] * w * target


class CollocationGrid:
    """Knots and collocation points for ``[t0, t1]``; :meth:`solve` for given coefficients.

    ``n = ceil((t1 - t0) / knot_spacing)`` uniform intervals of ``h = (t1 - t0) / n``; ``points``
    holds the ``n * points_per_interval`` collocation times (interval-major, increasing), at
    which the caller evaluates ``a``, ``b`` and ``r``.
    """

    def __init__(self, t0: float, t1: float, config: CollocationConfig) -> None:
        if not t1 > t0:
            raise ValueError(f"need t1 > t0, got [{t0}, {t1}]")
        self.t0 = float(t0)
        self.t1 = float(t1)
        self.config = config
        n = max(1, math.ceil((t1 - t0) / config.knot_spacing - 1e-9))
        self.n = n
        self.h = (t1 - t0) / n
        p = config.points_per_interval
        self.p = p
        x, _ = np.polynomial.legendre.leggauss(p)
        self.u: FloatArray = 0.5 * (x + 1.0)
        self.points: FloatArray = self.t0 + (np.arange(n)[:, None] + self.u[None, :]).reshape(
            -1
        ) * self.h
        self._B0 = bspline_basis(self.u, 0)  # (p, 4)
        self._B2 = bspline_basis(self.u, 2) / self.h**2

    @property
    def n_coeffs(self) -> int:
        return self.n + 3

    def solve(
        self,
        a: ArrayLike,
        b: ArrayLike,
        r: ArrayLike,
        x0: ArrayLike,
        v0: ArrayLike,
        *,
        weights: ArrayLike | None = None,
        acc0: ArrayLike | None = None,
        acc_weight: float | None = None,
        x1: ArrayLike | None = None,
        v1: ArrayLike | None = None,
        end_rows: Sequence[EndRow] = (),
    ) -> SplineTrajectory:
        """Least-squares collocation solution (module doc).

        Args:
            a, b: ODE coefficients at :attr:`points`, shape ``(m,)``.
            r: right sides at :attr:`points`, ``(m,)`` or ``(m, k)``.
            x0, v0: hard initial position and velocity (scalar or ``(k,)``).
            weights: per-point row weights ``(m,)`` (default 1).
            acc0: optional soft initial acceleration ``(k,)``, weight ``acc_weight``
                (default ``boundary_weight``).
            x1, v1: optional soft terminal position / velocity ``(k,)``, weight
                ``boundary_weight``.
            end_rows: further soft terminal rows.

        Returns:
            The spline, ``k`` components (1 for a 1-D ``r``).

        Raises:
            numpy.linalg.LinAlgError: the rows do not determine the spline (e.g. one point
                per interval and no terminal row).
        """
        n, p, h = self.n, self.p, self.h
        m = n * p
        N = n + 3
        aa = np.asarray(a, dtype=np.float64).reshape(m)
        bb = np.asarray(b, dtype=np.float64).reshape(m)
        rr = np.asarray(r, dtype=np.float64)
        rr = rr.reshape(m, -1)
        k = rr.shape[1]
        if weights is not None:
            w = np.asarray(weights, dtype=np.float64).reshape(m)
            aa = aa * w
            bb = bb * w
            rr = rr * w[:, None]
        # rows: V[j, q] . c[j:j+4] = rr[j, q]
        V = aa.reshape(n, p, 1) * self._B2[None] + bb.reshape(n, p, 1) * self._B0[None]
        L = np.einsum("npi,npj->nij", V, V)
        R = np.einsum("npi,npk->nik", V, rr.reshape(n, p, k))
        ab = np.zeros((4, N))
        rhs = np.zeros((N, k))
        for i in range(4):
            rhs[i : i + n] += R[:, i]
            for mm in range(i, 4):
                ab[3 - (mm - i), mm : mm + n] += L[:, i, mm]

        bw = self.config.boundary_weight

        def vec(x: ArrayLike) -> FloatArray:
            return np.broadcast_to(np.asarray(x, dtype=np.float64).reshape(-1), (k,)).copy()

        if acc0 is not None:
            wa = bw if acc_weight is None else acc_weight
            _add_row(ab, rhs, 0, _B2_AT0 / h**2, vec(acc0), wa)
        c_end = n - 1
        if x1 is not None:
            _add_row(ab, rhs, c_end, _B0_AT1, vec(x1), bw)
        if v1 is not None:
            _add_row(ab, rhs, c_end, _B1_AT1 / h, vec(v1), bw)
        for row in end_rows:
            vals = row.pos * _B0_AT1 + (row.vel / h) * _B1_AT1 + (row.acc / h**2) * _B2_AT1
            _add_row(ab, rhs, c_end, vals, vec(row.target), bw if row.weight is None else row.weight)

        # eliminate the hard conditions: c0 = 3 x0 - 2 c1 - h v0, c2 = 3 x0 - 2 c1 + h v0
        p0 = vec(x0)
        q0 = vec(v0)
        s00 = 3.0 * p0 - h * q0
        s02 = 3.0 * p0 + h * q0
        nb = min(N, 6)
        G = np.zeros((nb, nb))
        for rI in range(nb):
            for cI in range(rI, min(rI + 4, nb)):
                G[rI, cI] = G[cI, rI] = ab[3 + rI - cI, cI]
        Gs0 = np.outer(G[:, 0], s00) + np.outer(G[:, 2], s02)  # (nb, k): G s0, rows 0..nb-1
        nr = N - 2
        abr = np.zeros((4, nr))
        abr[:, 1:] = ab[:, 3:]
        abr[3, 0] = _S @ G[:3, :3] @ _S
        for j in range(1, min(4, nr)):
            abr[3 - j, j] = _S @ G[:3, j + 2]
        for j in range(min(3, nr)):
            abr[: 3 - j, j] = 0.0
        rhsr = np.empty((nr, k))
        rhsr[1:] = rhs[3:]
        rhsr[1 : nb - 2] -= Gs0[3:nb]
        rhsr[0] = _S @ (rhs[:3] - Gs0[:3])
        z = solveh_banded(abr, rhsr, check_finite=False)
        c = np.empty((N, k))
        c[1] = z[0]
        c[3:] = z[1:]
        c[0] = s00 - 2.0 * z[0]
        c[2] = s02 - 2.0 * z[0]
        return SplineTrajectory(self.t0, h, c)


Coefficient = Callable[[FloatArray], ArrayLike] | float


def _evaluate(f: Coefficient, t: FloatArray) -> FloatArray:
    if callable(f):
        return np.asarray(f(t), dtype=np.float64)
    return np.full(t.shape, float(f))


def solve_bvp(
    t0: float,
    t1: float,
    a: Coefficient,
    b: Coefficient,
    r: Callable[[FloatArray], ArrayLike],
    x0: ArrayLike,
    v0: ArrayLike,
    config: CollocationConfig,
    **kwargs: object,
) -> SplineTrajectory:
    """Convenience: :class:`CollocationGrid` ``(t0, t1)`` with ``a``, ``b`` (callables of
    time or constants) and ``r`` (callable, ``(m,)`` or ``(m, k)``) evaluated at the points;
    keyword arguments go to :meth:`CollocationGrid.solve`."""
    grid = CollocationGrid(t0, t1, config)
    ts = grid.points
    return grid.solve(_evaluate(a, ts), _evaluate(b, ts), r(ts), x0, v0, **kwargs)  # type: ignore[arg-type]
