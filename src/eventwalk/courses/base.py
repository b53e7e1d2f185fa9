"""What every course family shares: the seeded draw, the nuisances, the walk length.

A course is a pure function of ``(family, seed, GENERATOR_VERSION)``: :func:`course_rng`
seeds a :class:`numpy.random.Generator` (PCG64) from a SHA-256 of the three, so the same
course comes out on any machine. From it, in this order, every course draws

* its gait: step length ``L ~ U(0.2, 0.4)`` m, step time ``T ~ U(0.6, 1.0)`` s;
* its nuisances: the sensor-noise seed, the friction ``mu ~ U(0.6, 1.2)`` of the ground and
  of every box, the upper-body mass error ``e ~ U(-0.1, 0.1)`` (the simulated trunk weighs
  ``(1 + e) m``; the controller plans with ``m``);
* the phase of the unknown ground: its first edge at ``x_e = (2.5 + u) L``, ``u ~ U(0, 1)``,
  i.e. anywhere in one step period after foothold 2 (footholds are at ``x_k = (k + 1/2) L``,
  so heel, mid-foot or toe on the edge all happen; the paper's protocol, ``L = 0.3``, edge
  0.94, is ``u = 0.63``);

and then its family's geometry (:meth:`CourseFamily.build`). The robot plans for flat ground
at its start height. The walk is cut to what the course needs (:func:`steps_to_cross`):
the unknown ground, then :data:`STEPS_AFTER` full steps beyond it, the stop step and
:data:`STAND_TIME` of standing.
"""

from __future__ import annotations

import hashlib
import math
from abc import ABC, abstractmethod
from dataclasses import dataclass

import numpy as np

from eventwalk.sim.course_table import CourseTable
from eventwalk.sim.terrain import SOLE_BACK, SOLE_FRONT, Terrain
from eventwalk.sim.terrain_types import Box

GENERATOR_VERSION = 1
"""Bumped whenever a family's draws change: a course is a function of this too."""
STEP_LENGTH = (0.2, 0.4)
STEP_TIME = (0.6, 1.0)
FRICTION = (0.6, 1.2)
MASS_ERROR = (-0.1, 0.1)
STEPS_AFTER = 3
"""Full steps whose whole sole lies beyond the unknown ground, before the stop step."""
STAND_TIME = 1.0
"""Standing time after the stop step [s] (a robot toppling after it falls within it)."""
HALF_WIDTH = 0.6
"""Half width in ``y`` of every course's boxes [m]."""
BACK = -1.0
"""Rear end of every course's boxes [m]."""
RUN_OUT = 0.6
"""Ground beyond the last foothold that boxes ending the course extend to [m]."""


def course_rng(family: str, seed: int, version: int = GENERATOR_VERSION) -> np.random.Generator:
    """The generator of course ``(family, seed, version)``: seeded by a SHA-256 of the three."""
    text = f"eventwalk-course|{family}|{int(seed)}|v{int(version)}".encode()
    digest = hashlib.sha256(text).digest()
    return np.random.default_rng(int.from_bytes(digest[:16], "little"))


def footholds_x(step_length: float, n_steps: int) -> list[float]:
    """Planned ankle ``x`` of steps ``0 .. n_steps`` (the start step is half as long)."""
    return [(k + 0.5) * step_length for k in range(n_steps + 1)]


def steps_to_cross(step_length: float, x_end: float, after: int = STEPS_AFTER) -> int:
    """``n_steps`` so that ``after`` footholds' whole soles lie beyond ``x = x_end``.

    The first foothold ``k`` with ``x_k - SOLE_BACK > x_end`` is
    ``k* = floor((x_end + SOLE_BACK) / L - 1/2) + 1``; walking steps ``k* .. k* + after - 1``
    are then beyond the unknown ground: ``n_steps = k* + after - 1``.
    """
    k_first = math.floor((x_end + SOLE_BACK) / step_length - 0.5) + 1
    return max(1, k_first + after - 1)


def course_end(step_length: float, n_steps: int) -> float:
    """``x`` up to which the ground of a course must reach: the last sole plus a run-out."""
    return footholds_x(step_length, n_steps)[-1] + SOLE_FRONT + RUN_OUT


@dataclass(frozen=True)
class Draw:
    """The draws every course makes before its geometry (module docstring)."""

    step_length: float
    step_time: float
    noise_seed: int
    friction: float
    mass_error: float
    first_edge: float
    """``x_e = (2.5 + u) L`` [m]."""

    @classmethod
    def sample(cls, rng: np.random.Generator) -> Draw:
        step_length = float(rng.uniform(*STEP_LENGTH))
        step_time = float(rng.uniform(*STEP_TIME))
        noise_seed = int(rng.integers(0, 2**31))
        friction = float(rng.uniform(*FRICTION))
        mass_error = float(rng.uniform(*MASS_ERROR))
        first_edge = (2.5 + float(rng.uniform(0.0, 1.0))) * step_length
        return cls(step_length, step_time, noise_seed, friction, mass_error, first_edge)

    def box(self, lo: tuple[float, float, float], hi: tuple[float, float, float]) -> Box:
        """A box of the course (with the course's friction)."""
        return Box(lo, hi, self.friction)


@dataclass(frozen=True)
class Geometry:
    """What a family's :meth:`~CourseFamily.build` gives: boxes, difficulty, where it ends."""

    boxes: tuple[Box, ...]
    difficulty_m: float
    """The family's main parameter [m] (the x axis of the benchmark figure)."""
    x_end: float
    """``x`` beyond which the ground is the expected level (of the last known surface)."""


class CourseFamily(ABC):
    """A family of courses; :meth:`generate` is the pure function of the seed."""

    name: str
    difficulty_range: tuple[float, float]
    """Range of the difficulty [m] (for the figure's axes and the tests)."""

    @abstractmethod
    def build(self, rng: np.random.Generator, draw: Draw) -> Geometry:
        """The family's geometry; may extend boxes to :meth:`end_x` (a function of ``x_end``)."""

    def generate(self, seed: int) -> Terrain:
        """Course ``seed`` of this family: a terrain with its :class:`CourseTable`."""
        rng = course_rng(self.name, seed, GENERATOR_VERSION)
        draw = Draw.sample(rng)
        geo = self.build(rng, draw)
        n_steps = steps_to_cross(draw.step_length, geo.x_end)
        table = CourseTable(
            family=self.name, seed=int(seed), generator=GENERATOR_VERSION,
            difficulty_m=geo.difficulty_m, step_length=draw.step_length,
            step_time=draw.step_time, n_steps=n_steps, stand_time=STAND_TIME,
            noise_seed=draw.noise_seed, friction=draw.friction, mass_error=draw.mass_error,
        )
        return Terrain(f"{self.name}-{seed}", geo.boxes, table)

    @staticmethod
    def end_x(draw: Draw, x_end: float) -> float:
        """Where boxes that run to the end of the course end (:func:`course_end`)."""
        return course_end(draw.step_length, steps_to_cross(draw.step_length, x_end))
