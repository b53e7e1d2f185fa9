"""Cubic B-spline collocation of linear second-order BVPs (method.md §3).

Problem on ``[t0, t1]`` (k right-hand sides sharing ``a`` and ``b``, e.g. the x and y axes):

    a(t) x''(t) + b(t) x(t) = r(t),
    x(t0) = x0, x'(t0) = v0                       (hard: met exactly),
    x''(t0) = acc0                                (optional, soft),
    alpha x(t1) + beta x'(t1) + gamma x''(t1) = c (optional soft rows, e.g. x(t1), x'(t1),
                                                   or the divergent component x + x'/omega).

The ansatz is a uniform cubic B-spline (:mod:`~eventwalk.planning.bspline`: knots ``k_0 + i h``,
``h <= knot_spacing``, ``n`` intervals, ``k_0 = t0`` unless the grid is shifted to align knots
with given times, see :class:`CollocationGrid`; ``x(t) = sum_{i=0}^{n+2} c_i N_i(t)``).

The ODE is required at ``p = points_per_interval`` Gauss-Legendre points per interval
(``n p`` rows, over-determined for ``p > 1``) and solved in the weighted least-squares sense
(Buschmann et al. 2007; Seiwald et al. 2020). The two hard conditions at ``t0`` (``u0`` in the
first interval) are solved for a pair of the first four coefficients (``c_0, c_1`` for
``u0 <= 1/2``, else ``c_1, c_2``: ``c_e = s_0 + B c_f``, ``B`` 2x2; for ``u0 = 0``:
``c_0 = 3 x0 - 2 c_1 - h v0``, ``c_2 = 3 x0 - 2 c_1 + h v0``), so they hold exactly. The
normal equations are built directly in band storage (O(n), no dense matrix); eliminating the
pair changes only their 4x4 top-left block, so the reduced matrix stays symmetric positive
definite with half-bandwidth 3 and is solved by a banded Cholesky factorization
(``scipy.linalg.solveh_banded``) for all right-hand sides at once.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike
from scipy.linalg import solveh_banded

from eventwalk.config import CollocationConfig
from eventwalk.planning.bspline import SplineTrajectory, basis_columns, bspline_basis
from eventwalk.types import FloatArray


@dataclass(frozen=True)
class EndRow:
    """A soft terminal row ``pos x(t1) + vel x'(t1) + acc x''(t1) = target`` (target (k,))."""

    pos: float
    vel: float
    target: ArrayLike
    acc: float = 0.0
    weight: float | None = None
    """Row weight; ``None``: ``CollocationConfig.boundary_weight``."""


_B0_AT1 = np.array([0.0, 1.0, 4.0, 1.0]) / 6.0
_B1_AT1 = np.array([0.0, -0.5, 0.0, 0.5])
_B2_AT1 = np.array([0.0, 1.0, -2.0, 1.0])


def _add_row(
    ab: FloatArray, rhs: FloatArray, col0: int, vals: FloatArray, target: FloatArray, w: float
) -> None:
    """Add the weighted row ``vals . c[col0:col0+4] = target`` to the band normal equations."""
    v = vals * w
    ab[_ROW_BAND, col0 + _ROW_M] += v[_ROW_I] * v[_ROW_M]
    rhs[col0 : col0 + 4, : target.size] += np.outer(v * w, target)


# the 10 upper entries (i <= m) of a 4x4 row outer product, and their band row 3 - (m - i)
_ROW_I, _ROW_M = np.triu_indices(4)
_ROW_BAND = 3 - (_ROW_M - _ROW_I)


def _aligned_grid(
    t0: float, t1: float, spacing: float, align: FloatArray, free_end: bool
) -> tuple[int, float, float]:
    """``(n, h, delta)`` of a uniform grid with knots ``t0 - delta + i h`` putting most
    ``align`` times on knots (earlier ones weigh more).

    Fixed end (``delta = 0``, the last knot at ``t1``): ``h = (t1 - t0) / n`` for ``n`` in
    ``n_min .. 2 n_min`` (ties: the fewest intervals). Free end: ``h`` in
    ``[spacing / 2, spacing]`` from the first offsets ``d_1`` (then ``delta = 0``) and the
    differences ``d_i - d_1`` (then the grid is shifted, ``0 <= delta < h``, so that ``d_1``
    is a knot and ``t0`` lies inside the first interval), ``n`` covering ``t1`` (ties: the
    largest ``h``, then ``delta = 0``).
    """
    T = t1 - t0
    n_min = max(1, math.ceil(T / spacing - 1e-9))
    d = align[(align > t0 + 1e-3 * spacing) & (align < t1 - 1e-9)] - t0
    if d.size == 0:
        return n_min, T / n_min, 0.0
    wts = 0.5 ** np.arange(d.size)
    if not free_end:
        n = np.arange(n_min, 2 * n_min + 1)
        frac = d[None, :] * (n[:, None] / T)
        score = (np.abs(frac - np.round(frac)) > 1e-6) @ wts
        best = int(n[int(np.argmin(score))])
        return best, T / best, 0.0
    cands = [T / n_min]
    for base in (d[0], *(d[1:3] - d[0])):
        k = np.arange(max(1, math.ceil(base / spacing - 1e-9)), math.floor(2 * base / spacing) + 1)
        cands.extend(base / k)
    h = np.array(cands)
    delta = np.mod(-d[0], h)  # knots at d_1 - m h
    delta[(delta > h - 1e-9) | (delta < 1e-9)] = 0.0
    delta[0] = 0.0  # the plain grid
    frac = (d[None, :] + delta[:, None]) / h[:, None]
    score = (np.abs(frac - np.round(frac)) > 1e-6) @ wts - 1e-9 * h + 1e-12 * (delta > 0)
    i = int(np.argmin(score))
    hb, db = float(h[i]), float(delta[i])
    return max(1, math.ceil((T + db) / hb - 1e-9)), hb, db


@functools.lru_cache(maxsize=16)
def _gauss_basis(p: int) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Gauss-Legendre nodes on [0, 1] and the basis values and second derivatives (in u)
    there (read-only, cached)."""
    x, _ = np.polynomial.legendre.leggauss(p)
    u: FloatArray = 0.5 * (x + 1.0)
    out = (u, bspline_basis(u, 0), bspline_basis(u, 2))
    for arr in out:
        arr.setflags(write=False)
    return out


# band storage (upper, 3 super-diagonals) -> dense 6x6 block: G[r, c] = ab[3 + r - c, c]
_BLK_R, _BLK_C = np.triu_indices(6)
_BLK_SEL = _BLK_C - _BLK_R <= 3
_BLK_R, _BLK_C = _BLK_R[_BLK_SEL], _BLK_C[_BLK_SEL]


class CollocationGrid:
    """Knots and collocation points for ``[t0, t1]``; :meth:`solve` for given coefficients.

    ``n >= ceil((t1 - t0) / knot_spacing)`` uniform intervals of ``h = (t1 - t0) / n``;
    ``points`` holds the ``n * points_per_interval`` collocation times (Gauss-Legendre points
    per interval, interval-major, increasing, all ``>= t0``), at which the caller evaluates
    ``a``, ``b`` and ``r``.

    ``align``: times inside ``(t0, t1)`` that should fall on knots, earliest first (e.g. the
    kinks of a piecewise-linear ZMP: a cubic spline's ``x''`` is linear between knots, so a
    kink between knots costs a ZMP error of about ``slope change * h / 8``). With a fixed end,
    of ``n_min .. 2 n_min`` intervals the count aligning the most of them is taken (earlier
    ones weigh more; ties: the fewest intervals). With ``free_end`` the spacing is chosen
    from the first kinks (``h in [knot_spacing / 2, knot_spacing]``), the knots may be
    shifted (first knot :attr:`knot0` ``<= t0``, ``t0`` inside the first interval, whose
    collocation points are then spread over ``[t0, knot0 + h]``) and the grid may end after
    ``t1`` by less than one interval (:attr:`t1` is the actual end). This keeps kinks on
    knots when replanning at any time (e.g. every cycle in the glide phase).
    """

    def __init__(
        self,
        t0: float,
        t1: float,
        config: CollocationConfig,
        align: Sequence[float] = (),
        free_end: bool = False,
    ) -> None:
        if not t1 > t0:
            raise ValueError(f"need t1 > t0, got [{t0}, {t1}]")
        self.t0 = float(t0)
        self.config = config
        n, h, delta = _aligned_grid(
            self.t0, float(t1), config.knot_spacing, np.asarray(align, dtype=np.float64), free_end
        )
        self.n, self.h = n, h
        self.knot0 = self.t0 - delta
        """The first knot (``t0`` unless the grid is shifted for alignment)."""
        self.u0 = delta / h
        """``t0`` in the first interval's local coordinate, in [0, 1)."""
        self.t1 = float(t1) if not free_end else self.knot0 + n * h
        p = config.points_per_interval
        self.p = p
        ug, B0, B2 = _gauss_basis(p)
        u = np.broadcast_to(ug, (n, p)).copy()
        self._B0 = B0  # (p, 4), regular intervals
        self._B2 = B2 / h**2
        if self.u0 > 0.0:  # the first interval: points only from t0 on
            u[0] = self.u0 + (1.0 - self.u0) * ug
            self._B0_first = bspline_basis(u[0], 0)
            self._B2_first = bspline_basis(u[0], 2) / h**2
        else:
            self._B0_first, self._B2_first = self._B0, self._B2
        self.u: FloatArray = u
        """Local coordinates of the collocation points, ``(n, p)``."""
        self.points: FloatArray = self.knot0 + (np.arange(n)[:, None] + u).reshape(-1) * h

    @property
    def n_coeffs(self) -> int:
        return self.n + 3

    def solve(
        self, a: ArrayLike, b: ArrayLike, r: ArrayLike, x0: ArrayLike, v0: ArrayLike,
        **rows: Any,
    ) -> SplineTrajectory:
        """Least-squares collocation solution (module doc).

        Args:
            a, b: ODE coefficients at :attr:`points`, shape ``(m,)``.
            r: right sides at :attr:`points`, ``(m,)`` or ``(m, k)``.
            x0, v0: hard initial position and velocity (scalar or ``(k,)``).
            rows: the keyword options of :meth:`solve_free`:
            weights: per-point row weights ``(m,)`` (default 1).
            acc0: optional soft initial acceleration ``(k,)``, weight ``acc_weight``
                (default ``boundary_weight``).
            x1, v1: optional soft terminal position / velocity ``(k,)``, weight
                ``boundary_weight``.
            end_rows: further soft terminal rows.
            free: optional ``(m, q)`` columns ``rho_l``: the right sides become
                ``r_k + sum_l C[l, k] rho_l`` with the ``C`` (q, k) free, found in the same
                least-squares problem (bordered normal equations, Schur complement; see
                :meth:`solve_free`).

        Returns:
            The spline, ``k`` components (1 for a 1-D ``r``).

        Raises:
            numpy.linalg.LinAlgError: the rows do not determine the spline (e.g. one point
                per interval and no terminal row).
        """
        return self.solve_free(a, b, r, x0, v0, **rows)[0]

    def solve_free(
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
        free: ArrayLike | None = None,
    ) -> tuple[SplineTrajectory, FloatArray]:
        """:meth:`solve`, also returning the free right-side parameters ``C`` (q, k).

        With ``free`` columns the unknowns are the spline ``z`` and ``C``; the normal
        equations are bordered, ``[G g; g^T Gamma] [z; C] = [f; phi]`` with
        ``g = -A^T W rho``, ``Gamma = rho^T W rho``; they are solved through the band
        factorization of ``G``: ``C = (Gamma - g^T G^-1 g)^-1 (phi - g^T G^-1 f)``,
        ``z = G^-1 (f - g C)``. ``C`` is ``(0, k)`` without free columns.
        """
        n, p, h = self.n, self.p, self.h
        m = n * p
        N = n + 3
        aa = np.asarray(a, dtype=np.float64).reshape(m)
        bb = np.asarray(b, dtype=np.float64).reshape(m)
        rr = np.asarray(r, dtype=np.float64)
        rr = rr.reshape(m, -1)
        k = rr.shape[1]
        rho = (
            np.zeros((m, 0)) if free is None else np.asarray(free, dtype=np.float64).reshape(m, -1)
        )
        q = rho.shape[1]
        if weights is not None:
            w = np.asarray(weights, dtype=np.float64).reshape(m)
            aa = aa * w
            bb = bb * w
            rr = rr * w[:, None]
            rho = rho * w[:, None]
        # rows: V[j, q] . c[j:j+4] = rr[j, q]
        V = aa.reshape(n, p, 1) * self._B2[None] + bb.reshape(n, p, 1) * self._B0[None]
        V[0] = aa[:p, None] * self._B2_first + bb[:p, None] * self._B0_first
        L = np.einsum("npi,npj->nij", V, V)
        R = np.einsum("npi,npk->nik", V, np.hstack((rr, rho)).reshape(n, p, k + q))
        ab = np.zeros((4, N))
        rhs = np.zeros((N, k + q))  # [A^T W r | A^T W rho]
        for i in range(4):
            rhs[i : i + n] += R[:, i]
            for mm in range(i, 4):
                ab[3 - (mm - i), mm : mm + n] += L[:, i, mm]

        bw = self.config.boundary_weight

        def vec(x: ArrayLike) -> FloatArray:
            xa = np.asarray(x, dtype=np.float64).reshape(-1)
            if xa.size == k:
                return xa
            if xa.size != 1:
                raise ValueError(f"boundary value of size {xa.size} for {k} right-hand sides")
            return np.full(k, xa[0])

        N0, N1, N2 = (np.array(basis_columns(self.u0, d)) for d in (0, 1, 2))

        if acc0 is not None:
            wa = bw if acc_weight is None else acc_weight
            _add_row(ab, rhs, 0, N2 / h**2, vec(acc0), wa)
        c_end = n - 1
        if x1 is not None:
            _add_row(ab, rhs, c_end, _B0_AT1, vec(x1), bw)
        if v1 is not None:
            _add_row(ab, rhs, c_end, _B1_AT1 / h, vec(v1), bw)
        for row in end_rows:
            vals = row.pos * _B0_AT1 + (row.vel / h) * _B1_AT1 + (row.acc / h**2) * _B2_AT1
            _add_row(
                ab, rhs, c_end, vals, vec(row.target), bw if row.weight is None else row.weight
            )
        rhs, g_full = rhs[:, :k], -rhs[:, k:]  # boundary rows carry no free parameter

        # hard conditions at t0 (u0 in the first interval): eliminate the coefficient pair
        # e = (a, a+1) (a = 0 for u0 <= 1/2, else 1: the better conditioned 2x2 block) by
        # c_e = s0 + B c_f, f the other two of c_0..c_3; unknowns z = (c_f, c_4, c_5, ...)
        u0 = self.u0
        e0 = 0 if u0 <= 0.5 else 1
        el = [e0, e0 + 1]
        fr = [i for i in range(4) if i not in el]
        N1 = N1 / h
        m00, m01, m10, m11 = N0[el[0]], N0[el[1]], N1[el[0]], N1[el[1]]
        det = m00 * m11 - m01 * m10
        Minv = np.array([[m11, -m01], [-m10, m00]]) / det
        B = -Minv @ np.array([N0[fr], N1[fr]])  # (2, 2)
        s0 = Minv @ np.stack([vec(x0), vec(v0)])  # (2, k)
        nb = min(N, 6)
        G6 = np.zeros((6, 6))
        sel = _BLK_C < nb
        rI, cI = _BLK_R[sel], _BLK_C[sel]
        G6[rI, cI] = G6[cI, rI] = ab[3 + rI - cI, cI]
        G = G6[:nb, :nb]
        Gs0 = G[:, el] @ s0  # G s0 in rows 0..nb-1 (all its non-zero rows)
        nr = N - 2
        keep = np.array(fr + list(range(4, N)))
        Sd = np.zeros((nb, nb - 2))  # c[0:nb] = Sd z[0:nb-2] + (s0 on el)
        Sd[keep[: nb - 2], np.arange(nb - 2)] = 1.0
        Sd[el[0], :2] = B[0]
        Sd[el[1], :2] = B[1]
        R = Sd.T @ G @ Sd  # the reduced matrix's top-left block (exact for z < 4)
        abr = np.zeros((4, nr))
        abr[:, 4:] = ab[:, 6:]
        for j in range(min(4, nr)):
            for i in range(j + 1):
                abr[3 - (j - i), j] = R[i, j]

        def reduce(v: FloatArray) -> FloatArray:
            out = v[keep]
            out[:2] += B.T @ v[el]
            return out

        vr = rhs.copy()
        vr[:nb] -= Gs0
        rhsr = np.empty((nr, k + q))  # [f | g] reduced
        rhsr[:, :k] = reduce(vr)
        rhsr[:, k:] = reduce(g_full)
        sol = solveh_banded(abr, rhsr, check_finite=False)
        z = sol[:, :k]
        C = np.zeros((q, k))
        if q:
            gr = rhsr[:, k:]
            Yg = sol[:, k:]
            gamma = rho.T @ rho
            phi = -rho.T @ rr - g_full[el].T @ s0
            C = np.linalg.solve(gamma - gr.T @ Yg, phi - gr.T @ z)
            z = z - Yg @ C
        c = np.empty((N, k))
        c[keep] = z
        c[el] = s0 + B @ z[:2]
        return SplineTrajectory(self.knot0, h, c), C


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
    return grid.solve(_evaluate(a, ts), _evaluate(b, ts), r(ts), x0, v0, **kwargs)
