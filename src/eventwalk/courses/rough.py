"""Rough ground: square tiles, each uniformly off the expected level.

The robot starts on a pad at level ``a`` (the expected level) that ends at ``x_e``; from
there :data:`ROUGH_LENGTH` m of tiles of side ``s ~ U(0.15, 0.4)`` m (the grid's ``y``
phase drawn too) follow, tile ``(i, j)`` with its top at ``a + d_ij``,
``d_ij ~ U(-a, a)``, ``a ~ U(0.5, 2.5)`` cm; after them the ground is at level ``a`` again
to the end. A tile lower than 0.1 mm is left out (the ground plane, ``z = 0 = a - a``, is
there). The difficulty is ``a``.
"""

from __future__ import annotations

import math

import numpy as np

from eventwalk.courses.base import BACK, HALF_WIDTH, CourseFamily, Draw, Geometry
from eventwalk.sim.terrain_types import Box

TILE = (0.15, 0.4)
ROUGH_LENGTH = 1.2
"""Length in ``x`` of the tiled stretch [m]."""
MIN_TILE_TOP = 1e-4


class Rough(CourseFamily):
    name = "rough"
    difficulty_range = (0.005, 0.025)

    def build(self, rng: np.random.Generator, draw: Draw) -> Geometry:
        a = float(rng.uniform(*self.difficulty_range))
        s = float(rng.uniform(*TILE))
        y_phase = float(rng.uniform(0.0, s))
        x0 = draw.first_edge
        x1 = x0 + ROUGH_LENGTH
        nx = math.ceil(ROUGH_LENGTH / s)
        xs = [x0 + i * s for i in range(nx)] + [x1]
        ny = math.ceil((2 * HALF_WIDTH + y_phase) / s)
        ys = [max(-HALF_WIDTH, -HALF_WIDTH - y_phase + j * s) for j in range(ny)] + [HALF_WIDTH]
        tops = rng.uniform(-a, a, size=(len(xs) - 1, len(ys) - 1)) + a
        boxes: list[Box] = [draw.box((BACK, -HALF_WIDTH, 0.0), (x0, HALF_WIDTH, a))]
        for i in range(len(xs) - 1):
            for j in range(len(ys) - 1):
                top = float(tops[i, j])
                if top >= MIN_TILE_TOP and ys[j + 1] > ys[j]:
                    boxes.append(draw.box((xs[i], ys[j], 0.0), (xs[i + 1], ys[j + 1], top)))
        end = self.end_x(draw, x1)
        boxes.append(draw.box((x1, -HALF_WIDTH, 0.0), (end, HALF_WIDTH, a)))
        return Geometry(tuple(boxes), a, x1)
