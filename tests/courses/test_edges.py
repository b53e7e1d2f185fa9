"""Drop, step up, stairs: the surface heights of the generated courses."""

from __future__ import annotations

import pytest

from eventwalk.courses import generate


def _edges(t, y: float = 0.0, x0: float = -0.5, x1: float = 4.0, dx: float = 0.002):
    out, prev, x = [], t.surface_height(x0, y), x0
    while x < x1:
        x += dx
        h = t.surface_height(x, y)
        if abs(h - prev) > 1e-9:
            out.append((x, h - prev))
        prev = h
    return out


@pytest.mark.parametrize("seed", range(10))
def test_drop_is_one_step_down_of_the_difficulty(seed: int) -> None:
    t = generate("drop", seed)
    assert t.course is not None
    e = _edges(t)
    assert len(e) == 1 and e[0][1] == pytest.approx(-t.course.difficulty_m)
    assert t.start_height == pytest.approx(t.course.difficulty_m)


@pytest.mark.parametrize("seed", range(10))
def test_step_up_is_one_step_up_from_the_ground(seed: int) -> None:
    t = generate("step-up", seed)
    assert t.course is not None and t.start_height == 0.0
    e = _edges(t, x1=t.boxes[0].max[0] - 0.01)
    assert len(e) == 1 and e[0][1] == pytest.approx(t.course.difficulty_m)


@pytest.mark.parametrize("seed", range(10))
def test_stairs(seed: int) -> None:
    down, up = generate("stairs-down", seed), generate("stairs-up", seed)
    for t, sign in ((down, -1.0), (up, 1.0)):
        assert t.course is not None
        end = min(b.max[0] for b in t.boxes) if sign > 0 else 10.0
        e = _edges(t, x1=min(end, 4.0) - 0.01) if sign > 0 else _edges(t)
        assert 2 <= len(e) <= 4
        assert all(d == pytest.approx(sign * t.course.difficulty_m) for _, d in e)
        treads = [b[0] - a[0] for a, b in zip(e[:-1], e[1:], strict=True)]
        assert all(0.25 - 0.004 <= w <= 0.7 + 0.004 for w in treads)
        assert max(treads) - min(treads) < 0.005  # one tread per course
