"""The ZMP reference (method.md §4): piecewise-linear functions and the ZMP waypoints.

* SSP: the ZMP moves linearly along the stance foot, in the foot frame (aligned with the
  world frame: straight walking, no yaw) from ``(zmp_heel_offset, inward)`` to
  ``(zmp_toe_offset, inward)`` relative to the ankle's ground point, where ``inward`` is
  ``zmp_inward_offset`` towards the body centre (``-y`` for the left foot, ``+y`` for the
  right).
* DSP: linearly from where the last SSP left it (the old stance foot's toe point) to the new
  stance foot's heel point.
* Standing: between the feet (the mid-point of the two ankles' ground points).

:class:`PiecewiseLinear` is the general container: breakpoints ``t_0 <= ... <= t_{n-1}``,
values ``v_i`` (d components each); linear in between, constant outside; repeated
breakpoints are jumps (right-continuous).
"""

from __future__ import annotations

from bisect import bisect_right

import numpy as np
from numpy.typing import ArrayLike, NDArray

from eventwalk.config import GaitConfig
from eventwalk.types import FloatArray, Side


class PiecewiseLinear:
    """A vector-valued piecewise-linear function of time, held constant outside its range.

    ``f(t) = v_i + (t - t_i) (v_{i+1} - v_i) / (t_{i+1} - t_i)`` for ``t_i <= t < t_{i+1}``;
    ``f(t) = v_0`` for ``t < t_0`` and ``v_{n-1}`` for ``t >= t_{n-1}``. A zero-length
    interval (``t_i == t_{i+1}``) is a jump, the function takes the right value.
    """

    def __init__(self, times: ArrayLike, values: ArrayLike) -> None:
        t = np.array(times, dtype=np.float64).reshape(-1)
        v = np.array(values, dtype=np.float64)
        if v.ndim == 1:
            v = v.reshape(-1, 1)
        if t.size == 0 or v.ndim != 2 or v.shape[0] != t.size:
            raise ValueError(f"need n times and (n, d) values, got {t.shape} and {v.shape}")
        if np.any(np.diff(t) < 0) or not np.all(np.isfinite(t)) or not np.all(np.isfinite(v)):
            raise ValueError("times must be finite and non-decreasing, values finite")
        self.times: FloatArray = t
        self.values: FloatArray = v
        self.dim = v.shape[1]
        dt = np.diff(t)
        dv = np.diff(v, axis=0)
        with np.errstate(divide="ignore", invalid="ignore"):
            slope = np.where(dt[:, None] > 0, dv / np.where(dt > 0, dt, 1.0)[:, None], 0.0)
        self.slopes: FloatArray = slope  # (n-1, d)
        self._tlist = [float(x) for x in t]
        for arr in (self.times, self.values, self.slopes):
            arr.setflags(write=False)

    @property
    def t0(self) -> float:
        return self._tlist[0]

    @property
    def t1(self) -> float:
        return self._tlist[-1]

    def _index(self, t: FloatArray) -> tuple[NDArray[np.intp], FloatArray]:
        n = self.times.size
        if n == 1:
            return np.zeros(t.shape, dtype=np.intp), np.zeros(t.shape)
        i = np.clip(np.searchsorted(self.times, t, side="right") - 1, 0, n - 2)
        tt = np.clip(t, self.times[0], self.times[-1])
        return i, tt - self.times[i]

    def eval(self, t: float | ArrayLike) -> FloatArray:
        """Values at ``t``: ``(d,)`` for a scalar ``t``, ``(m, d)`` for ``m`` times.

        One rule for both, elementwise the same arithmetic (so bit-identical): ``v_0`` at
        or before ``t_0``, ``v_{n-1}`` at or after ``t_{n-1}``, else
        ``v_i + s_i (t - t_i)``. A float takes no vectorized search (the 1 kHz path).
        """
        if isinstance(t, float):  # the 1 kHz caller's type first
            tl = self._tlist
            if t >= tl[-1]:
                return self.values[-1].copy()
            if t <= tl[0]:
                return self.values[0].copy()
            i = bisect_right(tl, t) - 1
            return self.values[i] + self.slopes[i] * (t - tl[i])
        ta = np.asarray(t, dtype=np.float64)
        if ta.ndim == 0:
            return self.eval(float(ta))
        if self.times.size == 1:
            return np.broadcast_to(self.values[0], ta.shape + (self.dim,)).copy()
        k = np.clip(np.searchsorted(self.times, ta, side="right") - 1, 0, self.times.size - 2)
        out: FloatArray = self.values[k] + self.slopes[k] * (ta - self.times[k])[..., None]
        out[ta <= self.times[0]] = self.values[0]
        out[ta >= self.times[-1]] = self.values[-1]  # after: all times equal -> the last
        return out

    def deriv(self, t: ArrayLike) -> FloatArray:
        """Time derivative at ``t`` (right derivative at breakpoints, 0 outside the range)."""
        ta = np.asarray(t, dtype=np.float64)
        if self.times.size == 1:
            return np.zeros(ta.shape + (self.dim,))
        i, _ = self._index(ta)
        out: FloatArray = self.slopes[i].copy()
        outside = (ta < self.times[0]) | (ta >= self.times[-1])
        out[outside] = 0.0
        return out

    def shifted(self, dt: float) -> PiecewiseLinear:
        """The same function, ``dt`` later."""
        return PiecewiseLinear(self.times + dt, self.values)


def inward_sign(side: Side | str) -> float:
    """Lateral direction towards the body centre from foot ``side``: -1 (left), +1 (right)."""
    return -Side(side).sign


def stance_zmp(stance_pos: ArrayLike, side: str, gait: GaitConfig) -> tuple[FloatArray, FloatArray]:
    """ZMP at the start (heel point) and the end (toe point) of an SSP on foot ``side``.

    ``p_heel = (x + zmp_heel_offset, y + s * zmp_inward_offset)``,
    ``p_toe = (x + zmp_toe_offset, y + s * zmp_inward_offset)``, ``s`` = :func:`inward_sign`.
    """
    p = np.asarray(stance_pos, dtype=np.float64)
    y = p[1] + inward_sign(side) * gait.zmp_inward_offset
    return (
        np.array([p[0] + gait.zmp_heel_offset, y]),
        np.array([p[0] + gait.zmp_toe_offset, y]),
    )


def between_feet(left: ArrayLike, right: ArrayLike) -> FloatArray:
    """The standing ZMP: the mid-point of the two ankles' ground points, (x, y)."""
    lf = np.asarray(left, dtype=np.float64)
    rf = np.asarray(right, dtype=np.float64)
    return np.array([0.5 * (lf[0] + rf[0]), 0.5 * (lf[1] + rf[1])])
