"""Courses whose edge is not square to the walk: a split platform and a diagonal edge.

* ``split``: a platform of height ``h ~ U(2, 6)`` cm whose left half (``y >= 0``) and right
  half (``y <= 0``) end at different ``x``: the half under the leading side (left or right,
  drawn) at ``x_e``, the other ``d ~ U(0.1, 0.6)`` m later, so the ground ends under one
  foot first, then under both.
* ``diagonal``: a platform of height ``h ~ U(2, 6)`` cm ending at the straight edge
  ``x(y) = x_e + y tan(phi)``, ``phi = s theta``, ``theta ~ U(10, 40)`` deg, ``s = +-1``
  drawn: the edge is turned by ``theta`` from square to the walking direction. The
  platform is one box turned by ``yaw = -phi`` about the vertical (its front face is the
  edge; its outward normal ``n = (cos phi, -sin phi)``): centre
  ``c = (x_e, 0) - n l / 2`` with length ``l = x_e cos(theta) + 1.5`` m (the start lies
  1.5 m in front of its back face) and half width ``x_e sin(theta) + 0.6`` m.

The difficulty is ``h``.
"""

from __future__ import annotations

import math

import numpy as np

from eventwalk.courses.base import BACK, HALF_WIDTH, CourseFamily, Draw, Geometry
from eventwalk.sim.terrain_types import Box

SPLIT_LEAD = (0.1, 0.6)
ANGLE_DEG = (10.0, 40.0)
PLATFORM_BEHIND = 1.5
"""Length of the diagonal platform behind the start point [m]."""
FEET_HALF_SPAN = 0.25
"""The feet stay within ``|y| <= 0.17`` m (half the step width plus half a sole): the
unknown ground ends where the edge crosses ``|y| = 0.25``."""


class Split(CourseFamily):
    name = "split"
    difficulty_range = (0.02, 0.06)

    def build(self, rng: np.random.Generator, draw: Draw) -> Geometry:
        h = float(rng.uniform(*self.difficulty_range))
        left_first = bool(rng.integers(0, 2))
        lead = float(rng.uniform(*SPLIT_LEAD))
        early, late = draw.first_edge, draw.first_edge + lead
        left_end, right_end = (early, late) if left_first else (late, early)
        boxes = (
            draw.box((BACK, 0.0, 0.0), (left_end, HALF_WIDTH, h)),
            draw.box((BACK, -HALF_WIDTH, 0.0), (right_end, 0.0, h)),
        )
        return Geometry(boxes, h, late)


class Diagonal(CourseFamily):
    name = "diagonal"
    difficulty_range = (0.02, 0.06)

    def build(self, rng: np.random.Generator, draw: Draw) -> Geometry:
        h = float(rng.uniform(*self.difficulty_range))
        theta = math.radians(float(rng.uniform(*ANGLE_DEG)))
        phi = theta if rng.integers(0, 2) else -theta
        e = draw.first_edge
        length = e * math.cos(theta) + PLATFORM_BEHIND
        half_width = e * math.sin(theta) + HALF_WIDTH
        cx = e - 0.5 * length * math.cos(phi)
        cy = 0.5 * length * math.sin(phi)
        box = Box((cx - 0.5 * length, cy - half_width, 0.0),
                  (cx + 0.5 * length, cy + half_width, h), draw.friction,
                  yaw_deg=-math.degrees(phi))
        x_end = e + FEET_HALF_SPAN * math.tan(theta)
        return Geometry((box,), h, x_end)
