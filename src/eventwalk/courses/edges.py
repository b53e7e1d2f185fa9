"""Courses with straight edges across the walk: a drop, a step up, stairs down and up.

Every edge spans the course's width (``y`` in ``[-0.6, 0.6]``); the first lies at
``x_e = (2.5 + u) L`` (:mod:`eventwalk.courses.base`), anywhere relative to the footholds.

* ``drop``: a platform of height ``h ~ U(1, 8)`` cm from ``x = -1`` to ``x_e``, then the
  ground plane. The robot starts on it.
* ``step-up``: the ground plane, then a box of height ``h ~ U(1, 5)`` cm from ``x_e`` to the
  end of the course.
* ``stairs-down``: ``n ~ {2, 3, 4}`` steps of ``h ~ U(2, 6)`` cm each and tread
  ``t ~ U(0.25, 0.7)`` m: boxes ``j = 0 .. n-1`` from ``x = -1`` to ``x_e + j t``, of height
  ``(n - j) h`` (the robot starts at ``n h``).
* ``stairs-up``: ``n ~ {2, 3, 4}`` steps of ``h ~ U(1, 4)`` cm, tread as above: boxes
  ``j = 1 .. n`` from ``x_e + (j - 1) t`` to the end, of height ``j h``.

The difficulty is ``h`` (per step for the stairs).
"""

from __future__ import annotations

import numpy as np

from eventwalk.courses.base import BACK, HALF_WIDTH, CourseFamily, Draw, Geometry

TREAD = (0.25, 0.7)
STAIR_STEPS = (2, 4)


class Drop(CourseFamily):
    name = "drop"
    difficulty_range = (0.01, 0.08)

    def build(self, rng: np.random.Generator, draw: Draw) -> Geometry:
        h = float(rng.uniform(*self.difficulty_range))
        e = draw.first_edge
        box = draw.box((BACK, -HALF_WIDTH, 0.0), (e, HALF_WIDTH, h))
        return Geometry((box,), h, e)


class StepUp(CourseFamily):
    name = "step-up"
    difficulty_range = (0.01, 0.05)

    def build(self, rng: np.random.Generator, draw: Draw) -> Geometry:
        h = float(rng.uniform(*self.difficulty_range))
        e = draw.first_edge
        box = draw.box((e, -HALF_WIDTH, 0.0), (self.end_x(draw, e), HALF_WIDTH, h))
        return Geometry((box,), h, e)


def _stairs(
    rng: np.random.Generator, rise: tuple[float, float], first_edge: float
) -> tuple[int, float, list[float]]:
    """A flight of stairs: its number of steps, their rise and the ``x`` of each step's
    edge from ``first_edge`` (drawn in this order: steps, tread, rise)."""
    n = int(rng.integers(STAIR_STEPS[0], STAIR_STEPS[1] + 1))
    tread = float(rng.uniform(*TREAD))
    h = float(rng.uniform(*rise))
    return n, h, [first_edge + j * tread for j in range(n)]


class StairsDown(CourseFamily):
    name = "stairs-down"
    difficulty_range = (0.02, 0.06)

    def build(self, rng: np.random.Generator, draw: Draw) -> Geometry:
        n, h, edges = _stairs(rng, self.difficulty_range, draw.first_edge)
        boxes = tuple(
            draw.box((BACK, -HALF_WIDTH, 0.0), (edges[j], HALF_WIDTH, (n - j) * h))
            for j in range(n)
        )
        return Geometry(boxes, h, edges[-1])


class StairsUp(CourseFamily):
    name = "stairs-up"
    difficulty_range = (0.01, 0.04)

    def build(self, rng: np.random.Generator, draw: Draw) -> Geometry:
        n, h, edges = _stairs(rng, self.difficulty_range, draw.first_edge)
        end = self.end_x(draw, edges[-1])
        boxes = tuple(
            draw.box((edges[j - 1], -HALF_WIDTH, 0.0), (end, HALF_WIDTH, j * h))
            for j in range(1, n + 1)
        )
        return Geometry(boxes, h, edges[-1])
