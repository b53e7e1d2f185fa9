"""The paper's Fig. 10 case, drawn: a platform, then a low box at a random distance.

A platform of height ``h ~ U(2, 8)`` cm ends at ``x_e`` (:mod:`eventwalk.courses.base`);
a box of height ``b ~ U(1, 3)`` cm and :data:`OBSTACLE_LENGTH` m long, across the whole
width, starts ``d ~ U(0.2, 0.9)`` m beyond the edge (the paper's obstacle: 2 cm, 0.3 m long,
0.6 m beyond the edge). The difficulty is ``h``.
"""

from __future__ import annotations

import numpy as np

from eventwalk.courses.base import BACK, HALF_WIDTH, CourseFamily, Draw, Geometry

OBSTACLE_HEIGHT = (0.01, 0.03)
OBSTACLE_DISTANCE = (0.2, 0.9)
OBSTACLE_LENGTH = 0.3


class DropObstacle(CourseFamily):
    name = "drop+obstacle"
    difficulty_range = (0.02, 0.08)

    def build(self, rng: np.random.Generator, draw: Draw) -> Geometry:
        h = float(rng.uniform(*self.difficulty_range))
        b = float(rng.uniform(*OBSTACLE_HEIGHT))
        d = float(rng.uniform(*OBSTACLE_DISTANCE))
        e = draw.first_edge
        x0, x1 = e + d, e + d + OBSTACLE_LENGTH
        boxes = (
            draw.box((BACK, -HALF_WIDTH, 0.0), (e, HALF_WIDTH, h)),
            draw.box((x0, -HALF_WIDTH, 0.0), (x1, HALF_WIDTH, b)),
        )
        return Geometry(boxes, h, x1)
