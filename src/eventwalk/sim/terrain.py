"""The terrains of the experiments (method.md §8): flat ground, the platform, the obstacle.

A :class:`Terrain` is the ground plane ``z = 0`` plus a set of axis-aligned boxes
(:class:`~eventwalk.sim.terrain_types.Box`). The robot starts standing at ``x = 0, y = 0``
facing ``+x``; :attr:`Terrain.start_height` is the surface it stands on.

Geometry of the built-in terrains
---------------------------------
With the default gait (steps of 0.3 m, the start step half as long) the ankle footholds are
at ``x = 0, 0.15, 0.45, 0.75, 1.05, 1.35, 1.65, 1.95, ...``. The sole extends
``SOLE_FRONT = 0.15`` m ahead of and ``SOLE_BACK = 0.07`` m behind the ankle, so a foothold
at ``x`` covers ``[x - 0.07, x + 0.15]``.

* :func:`platform`: a box with its top at ``z = height`` spanning ``x`` in
  ``[-1.0, edge]`` and ``y`` in ``[-0.6, 0.6]``, then the ground plane. The default edge
  ``DEFAULT_EDGE = 0.94`` lies in the middle of the gap between the foothold at 0.75 (toe
  at 0.90, fully on the platform) and the one at 1.05 (heel at 0.98, fully below), 4 cm
  from each: the third full step lands 0.3 m ahead of the last one on the platform, at the
  ground a height ``height`` below the planned one (the paper's late contact).
* :func:`obstacle`: the platform, then a low box on the ground (default 2 cm high) at
  ``x`` in ``DEFAULT_OBSTACLE_X = (1.54, 1.84)``, across the whole width: the foothold at
  1.65 (two steps after the drop, sole ``[1.58, 1.80]``) lands fully on it, 4 cm from
  each of its ends, while its neighbours at 1.35 (toe 1.50) and 1.95 (heel 1.88) stay on
  the ground, 4 cm clear of it (late contact at 1.05, then an early contact at 1.65:
  paper Fig. 10-11). The trailing foot's toe is only 4 cm from the box when it lifts off
  to step over it, which a higher box catches: 2 cm is cleared.

Terrain files (TOML) and the CLI's ``--terrain`` value: :mod:`eventwalk.sim.terrain_file`.
No box may rise into the robot's start pose or float under it (:func:`check_start_pose`).
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass, field
from typing import Any

from eventwalk.config import ConfigError, GaitConfig
from eventwalk.robot.params import RobotParams
from eventwalk.sim.course_table import CourseTable
from eventwalk.sim.terrain_types import Box, surface_height_at

_ROBOT = RobotParams()
SOLE_BACK: float = _ROBOT.heel_back
"""Sole behind the ankle [m] (0.07 with Lola's parameters)."""
SOLE_FRONT: float = _ROBOT.sole_length - _ROBOT.heel_back
"""Sole ahead of the ankle [m] (0.15 with Lola's parameters)."""

DEFAULT_EDGE = 0.94
"""Platform edge [m]: between the footholds at 0.75 (toe 0.90) and 1.05 (heel 0.98)."""
PLATFORM_BACK = -1.0
"""Platform's back end [m]."""
PLATFORM_HALF_WIDTH = 0.6
"""Platform (and obstacle) half width in ``y`` [m]."""
DEFAULT_OBSTACLE_HEIGHT = 0.02
"""Height of the unexpected obstacle [m]."""
DEFAULT_OBSTACLE_X = (1.54, 1.84)
"""Obstacle's extent in ``x`` [m]: the foothold at 1.65 (sole 1.58 to 1.80) lands on it."""
MAX_BOX_SIZE = 100.0
"""Largest box edge accepted from a terrain file or a builder [m]."""

START_FOOT_Y = 0.5 * GaitConfig().step_width
"""The feet's lateral positions at the start, ``y = +-START_FOOT_Y`` [m] (default gait)."""
START_HEIGHT_ABOVE_GROUND = (
    _ROBOT.ankle_height + _ROBOT.shank_length + _ROBOT.thigh_length + _ROBOT.pelvis_to_hip
    + _ROBOT.neck_height + 0.25
)
"""The standing robot's height above its ground, head included [m] (about 1.8 m)."""
START_FOOTPRINT = (
    (-SOLE_BACK, SOLE_FRONT),
    (-START_FOOT_Y - 0.5 * _ROBOT.sole_width, START_FOOT_Y + 0.5 * _ROBOT.sole_width),
)
"""``(x range, y range)`` covered by the soles at the start pose [m]."""
_EPS = 1e-9

class TerrainError(ConfigError):
    """A bad terrain file or terrain specification (one-line message).

    A :class:`ValueError` (through :class:`~eventwalk.config.ConfigError`).
    """


@dataclass(frozen=True)
class Terrain:
    """The ground plane ``z = 0`` plus axis-aligned boxes."""

    name: str
    boxes: tuple[Box, ...] = ()
    course: CourseTable | None = None
    """The gait and nuisances of a benchmark course (``None``: a plain terrain)."""
    start_height: float = field(init=False)
    """The highest surface at ``x = 0, y = 0`` (where the robot starts) [m]."""

    def __post_init__(self) -> None:
        object.__setattr__(self, "boxes", tuple(self.boxes))
        object.__setattr__(self, "start_height", surface_height_at(self.boxes, 0.0, 0.0))

    def surface_height(self, x: float, y: float) -> float:
        """The highest surface at ``(x, y)`` (the ground plane is 0) [m]."""
        return surface_height_at(self.boxes, x, y)

    def to_dict(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "start_height": self.start_height,
            "boxes": [
                {
                    "min": [float(v) for v in b.min],
                    "max": [float(v) for v in b.max],
                    "friction": float(b.friction),
                    **({"yaw_deg": b.yaw_deg} if b.yaw_deg else {}),
                }
                for b in self.boxes
            ],
        }

    def digest(self) -> str:
        """A stable hash of the boxes (corners and friction; not the name), for cache keys."""
        text = json.dumps(self.to_dict()["boxes"], sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()[:16]


def surface_height(terrain: Terrain, x: float, y: float) -> float:
    """The highest surface of ``terrain`` at ``(x, y)`` (the ground plane is 0) [m]."""
    return terrain.surface_height(x, y)


def _check_number(name: str, value: float, lo: float, hi: float, lo_open: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise TerrainError(f"{name} must be a number, got {value!r}")
    v = float(value)
    bad_lo = v <= lo if lo_open else v < lo
    if not math.isfinite(v) or bad_lo or v > hi:
        left = "(" if lo_open else "["
        raise TerrainError(f"{name} = {value!r} is out of range {left}{lo:g}, {hi:g}]")
    return v


def flat() -> Terrain:
    """The ground plane alone."""
    return Terrain("flat", ())


def _platform_box(height: float, edge: float) -> Box:
    w = PLATFORM_HALF_WIDTH
    return Box((PLATFORM_BACK, -w, 0.0), (edge, w, height))


def platform(height: float, length_ahead: float = DEFAULT_EDGE) -> Terrain:
    """A platform of ``height`` whose edge is ``length_ahead`` ahead of the start point.

    The robot starts at ``x = 0, y = 0`` on the platform (top at ``z = height``, ``x`` from
    -1.0 to ``length_ahead``, ``y`` from -0.6 to 0.6); beyond the edge is the ground plane.
    ``height`` 0 gives :func:`flat`. See the module docstring for the default edge.
    """
    height = _check_number("platform height", height, 0.0, 1.0)
    length_ahead = _check_number("platform edge", length_ahead, 0.0, MAX_BOX_SIZE, lo_open=True)
    if height == 0.0:
        return flat()
    return Terrain("platform", (_platform_box(height, length_ahead),))


def obstacle(
    height: float,
    obstacle_height: float = DEFAULT_OBSTACLE_HEIGHT,
    edge: float = DEFAULT_EDGE,
    obstacle_x: tuple[float, float] = DEFAULT_OBSTACLE_X,
) -> Terrain:
    """The platform (``height``, ``edge``), then an obstacle box on the ground.

    The obstacle is ``obstacle_height`` high, spans ``x`` in ``obstacle_x`` and the whole
    width; by default the foothold two steps after the drop lands fully on it (module
    docstring). ``height`` 0 gives flat ground with the obstacle.
    """
    height = _check_number("platform height", height, 0.0, 1.0)
    edge = _check_number("platform edge", edge, 0.0, MAX_BOX_SIZE, lo_open=True)
    obstacle_height = _check_number("obstacle height", obstacle_height, 0.0, 1.0, lo_open=True)
    x0 = _check_number("obstacle start x", obstacle_x[0], -MAX_BOX_SIZE, MAX_BOX_SIZE)
    x1 = _check_number("obstacle end x", obstacle_x[1], -MAX_BOX_SIZE, MAX_BOX_SIZE)
    if not edge < x0 < x1:
        raise TerrainError(
            f"the obstacle x = ({x0:g}, {x1:g}) must lie beyond the platform edge {edge:g} "
            "with start < end"
        )
    w = PLATFORM_HALF_WIDTH
    boxes = [] if height == 0.0 else [_platform_box(height, edge)]
    boxes.append(Box((x0, -w, 0.0), (x1, w, obstacle_height)))
    return Terrain("obstacle", tuple(boxes))


# -- terrain files -----------------------------------------------------------------------

def _over_footprint(b: Box) -> bool:
    (x0, x1), (y0, y1) = START_FOOTPRINT
    return b.min[0] < x1 and b.max[0] > x0 and b.min[1] < y1 and b.max[1] > y0


def _carried(b: Box, boxes: tuple[Box, ...]) -> bool:
    """Whether ``b`` stands on the ground or on another box."""
    if b.min[2] <= _EPS:
        return True
    return any(
        o is not b and o.min[2] < b.min[2] <= o.max[2] + _EPS
        and o.min[0] < b.max[0] and o.max[0] > b.min[0]
        and o.min[1] < b.max[1] and o.max[1] > b.min[1]
        for o in boxes
    )


def check_start_pose(boxes: tuple[Box, ...], head: str = "terrain") -> None:
    """:class:`TerrainError` naming the box (1-based) that rises into the robot's start
    pose (the legs and feet above :data:`START_FOOTPRINT`), floats above the ground under
    it, or leaves a sole without ground at the start height."""
    start = surface_height_at(boxes, 0.0, 0.0)
    top = start + START_HEIGHT_ABOVE_GROUND
    (x0, x1), (y0, y1) = START_FOOTPRINT
    where = f"x in [{x0:g}, {x1:g}], y in [{y0:g}, {y1:g}]"
    for k, b in enumerate(boxes, start=1):
        if not _over_footprint(b):
            continue
        if b.max[2] > start + _EPS and b.min[2] < top:
            raise TerrainError(
                f"{head}: box {k} (z {b.min[2]:g} to {b.max[2]:g}) rises into the robot's "
                f"start pose (its feet at {where}, standing at z = {start:g})"
            )
        if not _carried(b, boxes):
            raise TerrainError(
                f"{head}: box {k} floats above the ground under the robot's start (its "
                f"bottom is at z = {b.min[2]:g} m and no box carries it)"
            )
    for side, y in (("left", START_FOOT_Y), ("right", -START_FOOT_Y)):
        for cx in (x0, x1):
            for cy in (y - 0.5 * _ROBOT.sole_width, y + 0.5 * _ROBOT.sole_width):
                z = surface_height_at(boxes, cx, cy)
                if abs(z - start) > _EPS:
                    raise TerrainError(
                        f"{head}: the {side} sole at the start has ground at z = {z:g} under "
                        f"its corner ({cx:g}, {cy:g}), not the start height z = {start:g}: "
                        "a box must carry both feet"
                    )
