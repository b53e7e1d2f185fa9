"""Split platform and diagonal edge: where the ground ends under each foot."""

from __future__ import annotations

import math

import pytest

from eventwalk.courses import generate
from eventwalk.courses.lateral import ANGLE_DEG


def _edge_x(t, y: float) -> float:
    x = 0.0
    while t.surface_height(x, y) > 1e-9:
        x += 0.0005
    return x


@pytest.mark.parametrize("seed", range(12))
def test_split_ends_under_one_foot_first(seed: int) -> None:
    t = generate("split", seed)
    assert t.course is not None
    left, right = _edge_x(t, 0.095), _edge_x(t, -0.095)
    assert 0.1 - 0.001 <= abs(left - right) <= 0.6 + 0.001
    assert t.surface_height(min(left, right) - 0.01, 0.095) == pytest.approx(
        t.course.difficulty_m)


def test_split_both_sides_come_first() -> None:
    sides = set()
    for s in range(20):
        t = generate("split", s)
        sides.add(_edge_x(t, 0.095) < _edge_x(t, -0.095))
    assert sides == {True, False}


@pytest.mark.parametrize("seed", range(12))
def test_diagonal_edge_is_straight_at_10_to_40_deg(seed: int) -> None:
    t = generate("diagonal", seed)
    assert t.course is not None and len(t.boxes) == 1
    ys = [-0.3 + 0.05 * i for i in range(13)]
    xs = [_edge_x(t, y) for y in ys]
    slope = (xs[-1] - xs[0]) / (ys[-1] - ys[0])
    angle = math.degrees(math.atan(abs(slope)))
    assert ANGLE_DEG[0] - 0.2 <= angle <= ANGLE_DEG[1] + 0.2
    assert angle == pytest.approx(abs(t.boxes[0].yaw_deg), abs=0.2)
    fit = [xs[0] + slope * (y - ys[0]) for y in ys]
    assert max(abs(a - b) for a, b in zip(xs, fit, strict=True)) < 0.001  # straight
    assert t.start_height == pytest.approx(t.course.difficulty_m)
    for y in (-0.2, 0.2):  # behind the start
        assert t.surface_height(-0.2, y) == pytest.approx(t.course.difficulty_m)


def test_diagonal_turns_both_ways() -> None:
    assert {generate("diagonal", s).boxes[0].yaw_deg > 0 for s in range(20)} == {True, False}
