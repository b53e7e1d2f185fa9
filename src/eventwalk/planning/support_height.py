"""The support height ``z_s(t)`` of the walking timeline (:mod:`~eventwalk.planning.timeline`)
and its blends, one per step.

Support height ``z_s(t)`` (the upper body's height is ``z_s + cog_height``): starts at the
standing feet's mean ground height and blends, rest-to-rest with the quintic smoothstep
``q(s) = 10 s^3 - 15 s^4 + 6 s^5``, to the new stance foot's ground height over each whole
step (from the DSP's start to the end of its SSP; over the final DSP and the standing at the
end of the walk). On flat ground it is constant.

The blends are laid out with the segments (:mod:`~eventwalk.planning.segment`: ``height_from``,
``height_to``, ``blend_t1`` of a DSP); :func:`height_blends` collects them and
:func:`blend_height` evaluates ``z_s`` and its two derivatives.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, TypeVar, overload

import numpy as np

from eventwalk.planning.segment import Segment
from eventwalk.types import FloatArray

__all__ = ["Blend", "blend_height", "height_blends"]

Blend = tuple[float, float, float]
"""One blend ``(t0, t1, dz)``: the height changes by ``dz`` from ``t0`` to ``t1``."""


def height_blends(segments: Sequence[Segment]) -> list[Blend]:
    """The height blends of ``segments`` (the DSPs that change the height over a positive
    duration), in their order."""
    return [
        (s.t0, s.blend_t1, s.height_to - s.height_from)
        for s in segments
        if s.kind == "DSP" and s.height_to != s.height_from and s.blend_t1 > s.t0
    ]


def _clip01(s: float) -> float:
    return min(max(s, 0.0), 1.0)


def _clip01_array(s: FloatArray) -> FloatArray:
    return np.clip(s, 0.0, 1.0)


T = TypeVar("T", float, FloatArray)


def _smoothstep(s: T) -> tuple[T, T, T]:
    """``q = 10 s^3 - 15 s^4 + 6 s^5`` and its first two derivatives at ``s`` in [0, 1] (a
    float or an array: the same arithmetic)."""
    s2 = s * s
    return (
        s2 * s * (10.0 - 15.0 * s + 6.0 * s2),
        30.0 * s2 * (1.0 - s) ** 2,
        60.0 * s * (1.0 - s) * (1.0 - 2.0 * s),
    )


@overload
def blend_height(
    base: float, blends: Sequence[Blend], t: float
) -> tuple[float, float, float]: ...


@overload
def blend_height(
    base: float, blends: Sequence[Blend], t: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray]: ...


def blend_height(
    base: float, blends: Sequence[Blend], t: float | FloatArray
) -> tuple[float, float, float] | tuple[FloatArray, FloatArray, FloatArray]:
    """``z_s``, ``zd_s``, ``zdd_s`` at ``t`` (module doc) from the height ``base`` and the
    ``blends``: floats for a float, arrays of the shape of ``t`` for an array (the same
    arithmetic)."""
    z: Any
    zd: Any
    zdd: Any
    clip: Any
    if isinstance(t, float):
        tt: Any = t
        z, zd, zdd = base, 0.0, 0.0
        clip = _clip01
    else:
        tt = np.asarray(t, dtype=np.float64)
        z, zd, zdd = np.full(tt.shape, base), np.zeros(tt.shape), np.zeros(tt.shape)
        clip = _clip01_array
    for t0, t1, dz in blends:
        d = t1 - t0
        q, dq, ddq = _smoothstep(clip((tt - t0) / d))
        z = z + dz * q
        zd = zd + (dz / d) * dq
        zdd = zdd + (dz / (d * d)) * ddq
    return z, zd, zdd
