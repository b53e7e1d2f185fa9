"""Courses whose edge is not square to the walk: a split platform and a diagonal edge.

* ``split``: a platform of height ``h ~ U(2, 6)`` cm whose left half (``y >= 0``) and right
  half (``y <= 0``) end at different ``x``: the half under the leading side (left or right,
  drawn) at ``x_e``, the other ``d ~ U(0.1, 0.6)`` m later, so the ground ends under one
  foot first, then under both.
* ``diagonal``: a platform of height ``h ~ U(2, 6)`` cm ending at the straight edge
  ``x(y) = x_e + y tan(s theta)``, ``theta ~ U(10, 40)`` deg, ``s = +-1`` drawn: the edge is
  turned by ``theta`` from square to the walking direction. The terrain's boxes are
  axis-aligned, so the edge is made of strips of width ``w = 1 cm`` across ``y`` in
  ``[-0.4, 0.4]``, strip ``i`` ending at the edge's ``x`` at its centre line: a staircase
  within ``w tan(theta) / 2 <= 4.2 mm`` of the straight edge.

The difficulty is ``h``.
"""

from __future__ import annotations

import math

import numpy as np

from eventwalk.courses.base import BACK, HALF_WIDTH, CourseFamily, Draw, Geometry

SPLIT_LEAD = (0.1, 0.6)
ANGLE_DEG = (10.0, 40.0)
STRIP_WIDTH = 0.01
STRIP_HALF_SPAN = 0.4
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
        sign = 1.0 if rng.integers(0, 2) else -1.0
        slope = sign * math.tan(theta)
        n = round(2 * STRIP_HALF_SPAN / STRIP_WIDTH)
        ys = np.linspace(-STRIP_HALF_SPAN, STRIP_HALF_SPAN, n + 1)
        boxes = []
        for y0, y1 in zip(ys[:-1], ys[1:], strict=True):
            x = draw.first_edge + 0.5 * (y0 + y1) * slope
            boxes.append(draw.box((BACK, float(y0), 0.0), (x, float(y1), h)))
        x_end = draw.first_edge + FEET_HALF_SPAN * abs(slope)
        return Geometry(tuple(boxes), h, x_end)
