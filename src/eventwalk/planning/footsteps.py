"""Footstep planning (method.md §1): the footholds of a straight walk.

A :class:`Footstep` is one foot placement: the foot ``side`` that is placed and the ground
point under its ankle axis, in the world frame (x forward, y left, z up; ``z`` is the ground
height). Steps are numbered from 0 in the order they are taken; the foot of step ``k`` swings
during the SSP of step ``k`` (see :mod:`eventwalk.planning.timeline`).

Straight walking along +x (:func:`plan_straight`), from the standing feet at ``left0`` and
``right0`` (mid-point ``c``):

* step 0, the start step: the right foot to ``c_x + L/2``;
* steps ``1 .. n_steps``: alternating left, right, ..., each foothold ``L`` ahead of the
  other foot's (``L = gait.step_length``; a foot travels ``2 L`` per step);
* step ``n_steps + 1``, the stop step: the trailing foot beside the leading one.

Laterally the footholds are at ``c_y +- gait.step_width / 2``; vertically at the standing feet's
ground height (their mean, ``z0``).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from eventwalk.config import GaitConfig
from eventwalk.types import LEFT, RIGHT, FloatArray, Side


def other_side(side: Side | str) -> Side:
    """The other foot (a side's value ``'l'``/``'r'`` is accepted)."""
    return Side(side).other


def as_point(p: ArrayLike, name: str = "point") -> FloatArray:
    """A read-only float copy of a 3-vector."""
    a = np.array(p, dtype=np.float64).reshape(-1)
    if a.shape != (3,) or not np.all(np.isfinite(a)):
        raise ValueError(f"{name} must be a finite 3-vector, got {p!r}")
    a.setflags(write=False)
    return a


@dataclass(frozen=True, eq=False)
class Footstep:
    """One foot placement.

    Attributes:
        index: the step number (0 = the first step taken).
        side: the foot that is placed (it swings in this step's SSP); ``'l'``/``'r'`` are
            accepted and stored as the :class:`~eventwalk.types.Side`.
        pos: (3,) ground point under the ankle axis, world frame; ``pos[2]`` is the ground
            height. Stored as a read-only copy.
    """

    index: int
    side: Side
    pos: FloatArray

    def __post_init__(self) -> None:
        try:
            side = Side(self.side)
        except ValueError:
            raise ValueError(f"Footstep.side must be 'l' or 'r', got {self.side!r}") from None
        object.__setattr__(self, "side", side)
        object.__setattr__(self, "pos", as_point(self.pos, "Footstep.pos"))

    def with_pos(self, pos: ArrayLike) -> Footstep:
        """A copy at another foothold."""
        return Footstep(self.index, self.side, as_point(pos, "Footstep.pos"))

    def __repr__(self) -> str:
        x, y, z = (float(v) for v in self.pos)
        return f"Footstep({self.index}, {self.side.value!r}, ({x:.4f}, {y:.4f}, {z:.4f}))"


def plan_straight(gait: GaitConfig, left0: ArrayLike, right0: ArrayLike) -> list[Footstep]:
    """Footholds of a straight walk along +x from standing feet at ``left0``/``right0``.

    Returns ``gait.n_steps + 2`` footsteps: the half-length start step (right foot first),
    ``n_steps`` steps of ``step_length`` and the stop step that brings the trailing foot
    beside the leading one. See the module docstring for the geometry.
    """
    lf = as_point(left0, "left0")
    rf = as_point(right0, "right0")
    cx = 0.5 * (lf[0] + rf[0])
    cy = 0.5 * (lf[1] + rf[1])
    z0 = 0.5 * (lf[2] + rf[2])
    half_w = 0.5 * gait.step_width
    lateral = {LEFT: cy + half_w, RIGHT: cy - half_w}
    length = gait.step_length

    steps: list[Footstep] = []
    x = cx + 0.5 * length
    side = RIGHT
    steps.append(Footstep(0, side, np.array([x, lateral[side], z0])))
    for k in range(1, gait.n_steps + 1):
        side = other_side(side)
        x += length
        steps.append(Footstep(k, side, np.array([x, lateral[side], z0])))
    side = other_side(side)
    steps.append(Footstep(gait.n_steps + 1, side, np.array([x, lateral[side], z0])))
    return steps


def check_footsteps(footsteps: Sequence[Footstep]) -> None:
    """Raise ``ValueError`` unless the steps are numbered ``0, 1, 2, ...`` in order."""
    if len(footsteps) == 0:
        raise ValueError("at least one footstep is needed")
    for k, fs in enumerate(footsteps):
        if fs.index != k:
            raise ValueError(f"footstep {k} has index {fs.index}; expected {k}")
