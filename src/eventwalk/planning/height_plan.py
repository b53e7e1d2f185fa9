"""The upper body's height plan beyond the support height: lowering into a glide (issue 10).

The pattern's upper-body height is ``z_b(t) = z_s(t) + h + dz(t)``: the support height plan
``z_s`` of the timeline, the nominal CoG height ``h`` and the offset ``dz`` of this plan
(zero unless ``impact+glide+height`` lowers the body). The pattern generator adds ``dz`` and
``dzdd`` to ``z_b`` and ``zdd_b`` wherever it evaluates eq. (1) (the collocation's ODE rows
``a = -(z_b - z_p)``, ``b = zdd_b + g``, the glide phase's integration, the 1 kHz sample), so
the ZMP the three masses imply stays the reference while the body moves vertically.

The offset is one quintic piece, rest-to-rest at its end (before ``t0`` it holds its start
value, after ``t1`` its end value)::

    dz(t0 + u) = sum_k c_k u^k,   (c_0, c_1, 2 c_2) = (dz_0, dzd_0, dzdd_0),
    dz(t1) = dz_1,  dzd(t1) = dzdd(t1) = 0                                         (H1)

After a touchdown the body is planned back to the nominal height above the new ground
``z_new`` (:meth:`HeightPlan.return_to`): the *body's* height ``z_b`` follows H1 from where it
is to ``z_new + h`` while the support height blends to ``z_new`` over the same window, so
the offset is the quintic less the support blend still to come::

    dz(t) = P(t) - (z_s(t) - z_new),   P: H1 from z_b(t0) - z_new - h to 0          (H2)

(``P`` starts with the body's height and speed, at zero acceleration: the touchdown ends
the lowering's acceleration, which carried into the return would throw the body up; one ramp
of the body, ``dz = 0`` once both have ended).

:meth:`HeightPlan.ramp` replaces it from the running state, so the height is C2 through
every replan. Its duration for a change ``D`` is at least ``sqrt(c D / a_max)`` (``c = 10 /
sqrt(3)``, the rest-to-rest quintic's peak acceleration ``c D / T^2``), so ``|zdd|`` stays
about ``a_max`` (``b = g + zdd`` then stays well positive).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any, overload

import numpy as np

from eventwalk.types import FloatArray

QUINTIC_PEAK = 10.0 / math.sqrt(3.0)
"""Peak acceleration of the rest-to-rest quintic over ``[0, T]`` is ``QUINTIC_PEAK D / T^2``."""
STOP_FACTOR = 4.0
"""A quintic from speed ``v_0`` to rest over ``T`` (no net change) peaks at about ``3.5 v_0 / T``
in acceleration; with this factor its peak stays below ``a_max``."""


def ramp_duration(change: float, max_acc: float, min_time: float, speed: float = 0.0) -> float:
    """The shortest duration >= ``min_time`` whose quintic over ``change``, starting at
    ``speed``, keeps ``|zdd|`` about ``max_acc`` (H1): ``sqrt(c |D| / a_max)`` for the change,
    ``STOP_FACTOR |v_0| / a_max`` to bring the speed to rest."""
    return max(
        min_time,
        math.sqrt(QUINTIC_PEAK * abs(change) / max_acc),
        STOP_FACTOR * abs(speed) / max_acc,
    )


Support = Callable[[Any], tuple[Any, Any, Any]]
"""The support height plan ``z_s, zd_s, zdd_s`` at a time or times (the timeline's)."""


class HeightPlan:
    """The offset ``dz(t)`` of the upper body's height (module doc); zero when made.

    Args:
        support: the support height plan (for H2).
    """

    def __init__(self, support: Support) -> None:
        self.support = support
        self.ground: float | None = None
        """``z_new`` of a running H2 return (``None``: the piece is H1 alone)."""
        self.t0 = 0.0
        self.t1 = 0.0
        self.coef: FloatArray = np.zeros(6)
        """``c_0 .. c_5`` of H1 in ``u = t - t0``."""

    @property
    def target(self) -> float:
        """The offset the running piece ends at [m]."""
        return self._value(self.t1 - self.t0)

    def _value(self, u: float) -> float:
        return float(np.polynomial.polynomial.polyval(u, self.coef))

    @overload
    def evaluate(self, t: float) -> tuple[float, float, float]: ...

    @overload
    def evaluate(self, t: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]: ...

    def evaluate(
        self, t: float | FloatArray
    ) -> tuple[float, float, float] | tuple[FloatArray, FloatArray, FloatArray]:
        """``dz``, ``dzd``, ``dzdd`` at ``t`` (floats for a float, arrays for an array)."""
        c = self.coef
        scalar = isinstance(t, float)
        u: Any = np.clip(np.asarray(t, dtype=np.float64) - self.t0, 0.0, self.t1 - self.t0)
        inside: Any = (np.asarray(t) >= self.t0) & (np.asarray(t) < self.t1)
        z = ((((c[5] * u + c[4]) * u + c[3]) * u + c[2]) * u + c[1]) * u + c[0]
        zd = (((5.0 * c[5] * u + 4.0 * c[4]) * u + 3.0 * c[3]) * u + 2.0 * c[2]) * u + c[1]
        zdd = ((20.0 * c[5] * u + 12.0 * c[4]) * u + 6.0 * c[3]) * u + 2.0 * c[2]
        zd = np.where(inside, zd, 0.0)
        zdd = np.where(inside, zdd, 0.0)
        if self.ground is not None:  # H2: less the support blend still to come
            zs, zsd, zsdd = self.support(t)
            z = z - np.where(inside, zs - self.ground, 0.0)
            zd = zd - np.where(inside, zsd, 0.0)
            zdd = zdd - np.where(inside, zsdd, 0.0)
        if scalar:
            return float(z), float(zd), float(zdd)
        return z, zd, zdd

    def ramp(self, t: float, end: float, duration: float) -> None:
        """Replace the plan from ``t`` on by H1 from the running state to ``end``, at rest
        after ``duration`` [s]."""
        z0, v0, a0 = self.evaluate(float(t))
        self.ground = None
        self._quintic(t, (z0, v0, a0), end, duration)

    def return_to(self, t: float, ground: float, duration: float) -> None:
        """Replace the plan from ``t`` on by H2: the body back at the nominal height above
        ``ground`` after ``duration`` [s] (the support height blending there meanwhile),
        continuous in height and speed."""
        z0, v0, _ = self.evaluate(float(t))
        zs, zsd, _ = self.support(float(t))
        self._quintic(t, (z0 + zs - ground, v0 + zsd, 0.0), 0.0, duration)
        self.ground = ground

    def _quintic(
        self, t: float, start: tuple[float, float, float], end: float, duration: float
    ) -> None:
        z0, v0, a0 = start
        T = max(duration, 1e-6)
        lhs = np.array(
            [[T**3, T**4, T**5], [3 * T**2, 4 * T**3, 5 * T**4], [6 * T, 12 * T**2, 20 * T**3]]
        )
        rhs = np.array([end - z0 - v0 * T - 0.5 * a0 * T * T, -v0 - a0 * T, -a0])
        c345 = np.linalg.solve(lhs, rhs)
        self.coef = np.array([z0, v0, 0.5 * a0, *c345.tolist()])
        self.t0 = float(t)
        self.t1 = float(t) + T
