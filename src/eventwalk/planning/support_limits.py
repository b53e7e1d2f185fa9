"""The stance ZMP kept on the supported part of a sole (partial footholds).

Beyond the paper (``EventConfig.partial_foothold``). When the controller finds that only the
part ``[lo, hi]`` of a standing foot's sole (along its length, relative to its ground point
``p_x``; :mod:`eventwalk.control.foot_support`) carries load, the ZMP points planned on that
foot (the SSP's heel and toe points of :func:`~eventwalk.planning.zmp.stance_zmp`, the DSP's
target) are clamped into it, less a margin ``m``::

    a = p_x + lo + m,   b = p_x + hi - m                                    (S3)
    x_zmp* = min(max(x_zmp, a), b)        (a > b: x_zmp* = (a + b) / 2)

The limit belongs to one placement of the foot (the footstep that put it down): the next
placement of that foot is planned on the whole sole again.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from eventwalk.types import FloatArray


class FootSupport(NamedTuple):
    """The supported part of a sole along its length, relative to the foot's ground point
    (``lo <= hi``, metres; ``-heel_back .. sole_length - heel_back`` is the whole sole), as
    :mod:`eventwalk.control.foot_support` measures it."""

    lo: float
    hi: float


class SupportLimit(NamedTuple):
    """The supported interval of one foot placement, margin included (eq. S3)."""

    placement: int
    """The footstep index that placed the foot (-1: where it stood at the start)."""
    lo: float
    """Relative to the foot's ground point [m]: the smallest ZMP x allowed."""
    hi: float
    """The largest ZMP x allowed, relative [m]."""

    @classmethod
    def with_margin(cls, placement: int, lo: float, hi: float, margin: float) -> SupportLimit:
        a, b = lo + margin, hi - margin
        if a > b:
            a = b = 0.5 * (a + b)
        return cls(placement, a, b)


def clamp_zmp(point: FloatArray, foot_x: float, limit: SupportLimit) -> FloatArray:
    """``point`` (x, y) with its x clamped into the limit about ``foot_x`` (eq. S3)."""
    out = np.array(point, dtype=np.float64)
    out[0] = min(max(float(out[0]), foot_x + limit.lo), foot_x + limit.hi)
    return out
