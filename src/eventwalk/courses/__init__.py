"""Seeded benchmark courses (issue 9): blind ground of eight families.

:func:`generate` gives course ``seed`` of ``family``: a
:class:`~eventwalk.sim.terrain.Terrain` whose :attr:`~eventwalk.sim.terrain.Terrain.course`
holds the gait and nuisances (:class:`~eventwalk.sim.course_table.CourseTable`). A course
is a pure function of ``(family, seed, GENERATOR_VERSION)`` (:mod:`eventwalk.courses.base`).
"""

from __future__ import annotations

from eventwalk.config import ConfigError
from eventwalk.courses.base import GENERATOR_VERSION, CourseFamily
from eventwalk.courses.edges import Drop, StairsDown, StairsUp, StepUp
from eventwalk.courses.lateral import Diagonal, Split
from eventwalk.courses.obstacle import DropObstacle
from eventwalk.courses.rough import Rough
from eventwalk.sim.terrain import Terrain

FAMILIES: dict[str, CourseFamily] = {
    f.name: f
    for f in (Drop(), StepUp(), StairsDown(), StairsUp(), Split(), Diagonal(), Rough(),
              DropObstacle())
}
"""The families, in the issue's order."""

__all__ = ["FAMILIES", "GENERATOR_VERSION", "CourseFamily", "family", "generate"]


def family(name: str) -> CourseFamily:
    """The family called ``name`` (:class:`~eventwalk.config.ConfigError` if unknown)."""
    try:
        return FAMILIES[name]
    except KeyError:
        raise ConfigError(
            f"course family {name!r} is not one of {', '.join(FAMILIES)}"
        ) from None


def generate(name: str, seed: int) -> Terrain:
    """Course ``seed`` of family ``name``."""
    return family(name).generate(seed)
