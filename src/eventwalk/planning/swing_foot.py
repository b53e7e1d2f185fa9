"""Swing-foot trajectories from quintic polynomials (method.md §4, §5).

A quintic ``p(tau) = sum_k c_k tau^k`` on ``[0, T]`` is fixed by position, velocity and
acceleration at both ends (:func:`quintic_coeffs`). With ``D = p1 - p0``:

    c0 = p0,  c1 = v0,  c2 = a0 / 2,
    c3 = ( 20 D - (8 v1 + 12 v0) T - (3 a0 - a1) T^2) / (2 T^3),
    c4 = (-30 D + (14 v1 + 16 v0) T + (3 a0 - 2 a1) T^2) / (2 T^4),
    c5 = ( 12 D - 6 (v1 + v0) T + (a1 - a0) T^2) / (2 T^5).

The swing trajectory (:func:`swing_trajectory`) moves horizontally rest-to-rest in one quintic
and vertically in two: up to an apex ``height`` above the higher foothold at ``T/2`` and down,
each half rest-to-rest (zero velocity and acceleration at both ends and at the apex), so the
motion is C2. The impact phase's *stop trajectory* (paper eq. 2, :func:`stop_trajectory`) is a
quintic from the current position, velocity and acceleration to rest.

Outside ``[0, T]`` a trajectory holds the boundary state (for a trajectory ending at rest: it
stays at rest at the end point).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from eventwalk.jit import fma, jit
from eventwalk.types import FloatArray

_POW6 = np.arange(6.0)


def quintic_coeffs(
    p0: ArrayLike,
    v0: ArrayLike,
    a0: ArrayLike,
    p1: ArrayLike,
    v1: ArrayLike,
    a1: ArrayLike,
    T: float,
) -> FloatArray:
    """Coefficients ``c`` (6, d) of the quintic meeting the boundary conditions (module doc).

    Scalars give ``(6, 1)``; every argument is broadcast to a common ``(d,)``.
    """
    if not T > 0.0:
        raise ValueError(f"quintic duration must be > 0, got {T}")
    p0a, v0a, a0a, p1a, v1a, a1a = np.broadcast_arrays(
        *(np.atleast_1d(np.asarray(x, dtype=np.float64)) for x in (p0, v0, a0, p1, v1, a1))
    )
    d = p1a - p0a
    T2 = T * T
    c = np.empty((6,) + p0a.shape)
    c[0] = p0a
    c[1] = v0a
    c[2] = 0.5 * a0a
    c[3] = (20.0 * d - (8.0 * v1a + 12.0 * v0a) * T - (3.0 * a0a - a1a) * T2) / (2.0 * T2 * T)
    c[4] = (-30.0 * d + (14.0 * v1a + 16.0 * v0a) * T + (3.0 * a0a - 2.0 * a1a) * T2) / (
        2.0 * T2 * T2
    )
    c[5] = (12.0 * d - 6.0 * (v1a + v0a) * T + (a1a - a0a) * T2) / (2.0 * T2 * T2 * T)
    return c


def quintic_eval(c: FloatArray, tau: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Position, velocity and acceleration of the quintic ``c`` (6, d) at ``tau``.

    ``tau`` scalar gives three ``(d,)`` arrays, ``tau`` of shape ``(m,)`` three ``(m, d)``.
    No clamping (see :class:`PiecewiseQuintic` for that).
    """
    t = np.asarray(tau, dtype=np.float64)
    t2 = t * t
    t3 = t2 * t
    one = np.ones_like(t)
    zero = np.zeros_like(t)
    P = np.stack([one, t, t2, t3, t2 * t2, t3 * t2], axis=-1)
    V = np.stack([zero, one, 2.0 * t, 3.0 * t2, 4.0 * t3, 5.0 * t2 * t2], axis=-1)
    A = np.stack([zero, zero, 2.0 * one, 6.0 * t, 12.0 * t2, 20.0 * t3], axis=-1)
    return P @ c, V @ c, A @ c


class PiecewiseQuintic:
    """Quintic pieces on ``[b_0, b_1], ..., [b_{n-1}, b_n]`` (local time ``tau``, from 0).

    Each piece's coefficients are in its own local time ``tau - b_i``. Outside ``[0, T]``
    (``T = b_n``; ``b_0 = 0``) the boundary state is held: position, velocity and acceleration
    of the end it is nearest to.
    """

    def __init__(self, breaks: ArrayLike, coeffs: ArrayLike) -> None:
        b = np.array(breaks, dtype=np.float64).reshape(-1)
        c = np.array(coeffs, dtype=np.float64)
        if c.ndim == 2:
            c = c[None]
        if c.ndim != 3 or c.shape[1] != 6 or b.size != c.shape[0] + 1:
            raise ValueError(f"need n+1 breaks and (n, 6, d) coefficients: {b.shape}, {c.shape}")
        if b[0] != 0.0 or np.any(np.diff(b) <= 0):
            raise ValueError("breaks must start at 0 and increase")
        self.breaks: FloatArray = b
        self.coeffs: FloatArray = c
        self.dim = c.shape[2]
        self.duration = float(b[-1])
        self._blist = [float(x) for x in b]
        self._end = tuple(x.copy() for x in quintic_eval(c[-1], b[-1] - b[-2]))
        # [position | velocity | acceleration] coefficients on the powers tau^0..tau^5
        d = c.shape[2]
        full = np.zeros((c.shape[0], 6, 3 * d))
        full[:, :, :d] = c
        full[:, :5, d : 2 * d] = c[:, 1:] * np.arange(1.0, 6.0)[None, :, None]
        full[:, :4, 2 * d :] = c[:, 2:] * np.array([2.0, 6.0, 12.0, 20.0])[None, :, None]
        self._full = full
        for arr in (self.breaks, self.coeffs):
            arr.setflags(write=False)

    def eval(self, tau: float | ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Position, velocity, acceleration at local time ``tau``: ``(d,)`` each for a float
        (the 1 kHz path: one compiled call, :func:`_eval_rows`), ``(m, d)`` for ``(m,)``
        times (:meth:`eval_sorted` in increasing order).

        The two paths compute the same polynomial with matrix products of different shapes,
        which round differently in the last bits: with the float path's arithmetic for the
        arrays too, a closed-loop walk's log moves by up to 4e-6 (measured with
        ``benchmarks/regress_walk.py``), so each keeps its own until a change may move
        numbers.
        """
        if not isinstance(tau, float):  # the 1 kHz caller's type first
            ta = np.asarray(tau, dtype=np.float64)
            if ta.ndim != 0:
                order = np.argsort(ta, kind="stable")
                out = tuple(np.empty((ta.size, self.dim)) for _ in range(3))
                for dst, src in zip(out, self.eval_sorted(ta[order]), strict=True):
                    dst[order] = src
                return out[0], out[1], out[2]
            tau = float(ta)
        if tau >= self.duration:
            p, v, a = self._end
            return p.copy(), v.copy(), a.copy()
        r = np.empty((3, self.dim))
        _eval_rows(self.breaks, self.coeffs, tau, r)
        return r[0], r[1], r[2]

    def eval_sorted(self, tau: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Position, velocity, acceleration ``(m, d)`` at increasing ``tau`` of shape
        ``(m,)``: one product per piece."""
        t = np.minimum(np.maximum(tau, 0.0), self.duration)
        d = self.dim
        out = np.empty((t.size, 3 * d))
        cuts = [0, *np.searchsorted(t, self.breaks[1:-1], side="left").tolist(), t.size]
        for i in range(len(cuts) - 1):
            lo, hi = cuts[i], cuts[i + 1]
            if hi > lo:
                out[lo:hi] = ((t[lo:hi] - self._blist[i])[:, None] ** _POW6) @ self._full[i]
        late = tau > self.duration
        if late[-1:].any():
            out[late] = np.concatenate(self._end)
        return out[:, :d], out[:, d : 2 * d], out[:, 2 * d :]

    def start_state(self) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Position, velocity and acceleration at ``tau = 0``."""
        return self.eval(0.0)

    def end_state(self) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Position, velocity and acceleration at ``tau = T``."""
        p, v, a = self._end
        return p.copy(), v.copy(), a.copy()


@jit
def _eval_rows(breaks: FloatArray, coeffs: FloatArray, tau: float, out: FloatArray) -> None:
    """Position, velocity and acceleration ``(3, d)`` into ``out`` at local time ``tau < T`` of
    the pieces ``coeffs`` (n, 6, d) on ``breaks`` (clamped at 0): the powers of
    ``s = tau - b_i`` and their derivatives times the piece's coefficients, each product a
    chain of :func:`~eventwalk.jit.fma` (NumPy's ``@`` for ``d >= 2``, its BLAS ``dgemm``;
    for ``d = 1`` NumPy called ``gemv``, which sums in another order)."""
    if tau < 0.0:
        tau = 0.0
    i = 0
    n = breaks.size - 1
    while i < n - 1 and tau >= breaks[i + 1]:
        i += 1
    s = tau - breaks[i]
    s2 = s * s
    s3 = s2 * s
    m = (
        (1.0, s, s2, s3, s2 * s2, s3 * s2),
        (0.0, 1.0, 2.0 * s, 3.0 * s2, 4.0 * s3, 5.0 * s2 * s2),
        (0.0, 0.0, 2.0, 6.0 * s, 12.0 * s2, 20.0 * s3),
    )
    for r in range(3):
        row = m[r]
        for col in range(coeffs.shape[2]):
            acc = 0.0
            for k in range(6):
                acc = fma(row[k], coeffs[i, k, col], acc)
            out[r, col] = acc


def quintic(
    p0: ArrayLike,
    v0: ArrayLike,
    a0: ArrayLike,
    p1: ArrayLike,
    v1: ArrayLike,
    a1: ArrayLike,
    T: float,
) -> PiecewiseQuintic:
    """One quintic piece meeting general boundary conditions, as a trajectory object."""
    return PiecewiseQuintic([0.0, T], quintic_coeffs(p0, v0, a0, p1, v1, a1, T))


def stop_trajectory(
    p0: ArrayLike,
    v0: ArrayLike,
    a0: ArrayLike,
    T: float,
    end: ArrayLike | None = None,
) -> PiecewiseQuintic:
    """The impact phase's stop trajectory (method.md §5): from ``(p0, v0, a0)`` to rest in ``T``.

    ``end`` defaults to ``p0 + v0 T / 2 + a0 T^2 / 12``, the end point of least integrated
    squared jerk (the free-end optimum: the quintic degenerates to a quartic, ``c5 = 0``).
    """
    p = np.atleast_1d(np.asarray(p0, dtype=np.float64))
    v = np.atleast_1d(np.asarray(v0, dtype=np.float64))
    a = np.atleast_1d(np.asarray(a0, dtype=np.float64))
    p1 = least_jerk_end(p, v, a, T) if end is None else np.asarray(end, dtype=float)
    return quintic(p, v, a, p1, 0.0, 0.0, T)


def least_jerk_end(p0: ArrayLike, v0: ArrayLike, a0: ArrayLike, T: float) -> FloatArray:
    """The free end point of least integrated squared jerk from ``(p0, v0, a0)`` to rest
    in ``T``: ``p0 + v0 T / 2 + a0 T^2 / 12``."""
    p = np.atleast_1d(np.asarray(p0, dtype=np.float64))
    v = np.atleast_1d(np.asarray(v0, dtype=np.float64))
    a = np.atleast_1d(np.asarray(a0, dtype=np.float64))
    return p + 0.5 * T * v + (T * T / 12.0) * a


def swing_trajectory(start: ArrayLike, end: ArrayLike, T: float, height: float) -> PiecewiseQuintic:
    """Swing foot from foothold ``start`` to ``end`` (3-vectors, ground points) in ``T``.

    x, y: one rest-to-rest quintic over ``[0, T]`` (re-expanded on both halves, the same
    polynomial). z: rest-to-rest quintics ``z_start -> z_apex`` on ``[0, T/2]`` and
    ``z_apex -> z_end`` on ``[T/2, T]``, ``z_apex = max(z_start, z_end) + height``.
    """
    p0 = np.asarray(start, dtype=np.float64).reshape(3)
    p1 = np.asarray(end, dtype=np.float64).reshape(3)
    if height < 0.0:
        raise ValueError(f"swing height must be >= 0, got {height}")
    half = 0.5 * T
    cxy = quintic_coeffs(p0[:2], 0.0, 0.0, p1[:2], 0.0, 0.0, T)
    pm, vm, am = quintic_eval(cxy, half)
    cxy2 = quintic_coeffs(pm, vm, am, p1[:2], 0.0, 0.0, half)
    apex = max(p0[2], p1[2]) + height
    cz1 = quintic_coeffs(p0[2], 0.0, 0.0, apex, 0.0, 0.0, half)
    cz2 = quintic_coeffs(apex, 0.0, 0.0, p1[2], 0.0, 0.0, half)
    # first half of x, y: the full quintic restricted to [0, T/2] (same local time)
    coeffs = np.empty((2, 6, 3))
    coeffs[0, :, :2] = cxy
    coeffs[0, :, 2:] = cz1
    coeffs[1, :, :2] = cxy2
    coeffs[1, :, 2:] = cz2
    return PiecewiseQuintic([0.0, half, T], coeffs)
