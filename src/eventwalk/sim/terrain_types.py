"""The one terrain primitive the model builder understands: a static box, upright.

:mod:`eventwalk.sim.terrain` builds scenarios (platforms, drops, obstacles) as tuples of
:class:`Box`; :func:`eventwalk.sim.scene.build_scene` adds each as a static box geom to the
world, next to the ground plane ``z = 0`` that is always there.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

Vec3 = tuple[float, float, float]


def _vec3(value: Sequence[float], name: str) -> Vec3:
    try:
        vals = tuple(float(v) for v in value)
    except (TypeError, ValueError):
        raise ValueError(f"Box.{name} must be 3 numbers, got {value!r}") from None
    if len(vals) != 3 or not all(math.isfinite(v) for v in vals):
        raise ValueError(f"Box.{name} must be 3 finite numbers, got {value!r}")
    return (vals[0], vals[1], vals[2])


@dataclass(frozen=True)
class Box:
    """An axis-aligned box from corner ``min`` to corner ``max`` (world frame) [m], static.

    ``friction`` is the sliding friction coefficient of contacts with this box: the terrain's
    value is the one used (the world geoms have the higher contact priority, see
    :func:`eventwalk.sim.scene.build_scene`). Any 3-sequence is accepted for the corners and
    stored as a tuple of floats, so boxes compare and hash by value.
    """

    min: Vec3
    max: Vec3
    friction: float = 1.0
    yaw_deg: float = 0.0
    """Rotation of the box about the vertical through its centre [deg], in ``(-90, 90]``:
    the box is the axis-aligned box ``min``..``max`` turned by this angle (0: axis-aligned;
    the top stays level)."""

    def __post_init__(self) -> None:
        lo = _vec3(self.min, "min")
        hi = _vec3(self.max, "max")
        if not all(h > lo_ for lo_, h in zip(lo, hi, strict=True)):
            raise ValueError(f"Box.max must exceed Box.min on every axis, got {lo} / {hi}")
        f = float(self.friction)
        if not (math.isfinite(f) and f > 0.0):
            raise ValueError(f"Box.friction must be a positive number, got {self.friction!r}")
        yaw = float(self.yaw_deg)
        if not (math.isfinite(yaw) and -90.0 < yaw <= 90.0):
            raise ValueError(f"Box.yaw_deg must be in (-90, 90], got {self.yaw_deg!r}")
        object.__setattr__(self, "min", lo)
        object.__setattr__(self, "max", hi)
        object.__setattr__(self, "friction", f)
        object.__setattr__(self, "yaw_deg", yaw)

    def covers(self, x: float, y: float) -> bool:
        """Whether the point ``(x, y)`` lies over the box (its edges included).

        For a turned box: ``|R(-yaw) (p - c)| <= half size`` per axis, ``c`` the centre.
        """
        lo, hi = self.min, self.max
        if self.yaw_deg == 0.0:
            return lo[0] <= x <= hi[0] and lo[1] <= y <= hi[1]
        a = math.radians(self.yaw_deg)
        dx, dy = x - 0.5 * (lo[0] + hi[0]), y - 0.5 * (lo[1] + hi[1])
        u = math.cos(a) * dx + math.sin(a) * dy
        v = -math.sin(a) * dx + math.cos(a) * dy
        return abs(u) <= 0.5 * (hi[0] - lo[0]) and abs(v) <= 0.5 * (hi[1] - lo[1])

    @property
    def center(self) -> Vec3:
        lo, hi = self.min, self.max
        return (0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2]))

    @property
    def half_size(self) -> Vec3:
        lo, hi = self.min, self.max
        return (0.5 * (hi[0] - lo[0]), 0.5 * (hi[1] - lo[1]), 0.5 * (hi[2] - lo[2]))

    @property
    def top(self) -> float:
        """Height of the top face [m]."""
        return self.max[2]


def surface_height_at(boxes: Sequence[Box], x: float, y: float) -> float:
    """The highest terrain surface at ``(x, y)`` (the ground plane is 0) [m]."""
    top = 0.0
    for b in boxes:
        if b.covers(x, y):
            top = max(top, float(b.max[2]))
    return top
