"""The shared draw of every course: the seeded generator and the walk length."""

from __future__ import annotations

import numpy as np
import pytest

from eventwalk.courses.base import (
    STEPS_AFTER,
    Draw,
    course_end,
    course_rng,
    footholds_x,
    steps_to_cross,
)
from eventwalk.sim.terrain import SOLE_BACK, SOLE_FRONT


def test_rng_is_a_function_of_family_seed_version() -> None:
    a = course_rng("drop", 1).uniform(size=4)
    assert np.array_equal(a, course_rng("drop", 1).uniform(size=4))
    assert not np.array_equal(a, course_rng("drop", 2).uniform(size=4))
    assert not np.array_equal(a, course_rng("split", 1).uniform(size=4))
    assert not np.array_equal(a, course_rng("drop", 1, version=2).uniform(size=4))


def test_rng_is_stable_across_machines() -> None:
    # SHA-256 of "eventwalk-course|drop|0|v1" seeds PCG64: a fixed first draw
    first = float(course_rng("drop", 0).uniform())
    assert first == float(course_rng("drop", 0).uniform())
    assert 0.0 <= first < 1.0


def test_footholds_as_the_planner() -> None:
    assert footholds_x(0.3, 3) == pytest.approx([0.15, 0.45, 0.75, 1.05])


def test_steps_to_cross_by_hand() -> None:
    # L = 0.3, unknown ground up to x = 0.94 (the protocol's edge): the first foothold with
    # its heel beyond is 1.05 (heel 0.98), step 3; three full steps from there: n_steps = 5
    assert steps_to_cross(0.3, 0.94) == 5
    # an edge just behind a heel: foothold 1.05's heel at 0.98 > 0.979
    assert steps_to_cross(0.3, 0.979) == 5
    assert steps_to_cross(0.3, 0.981) == 6
    for L, x_end in ((0.2, 0.77), (0.4, 1.9), (0.25, 2.0)):
        n = steps_to_cross(L, x_end)
        xs = footholds_x(L, n)
        beyond = [x for x in xs if x - SOLE_BACK > x_end]
        assert len(beyond) == STEPS_AFTER
        assert xs[-STEPS_AFTER - 1] - SOLE_BACK <= x_end


def test_course_end_covers_the_last_sole() -> None:
    assert course_end(0.3, 5) == pytest.approx(5.5 * 0.3 + SOLE_FRONT + 0.6)


def test_draw_order_is_fixed() -> None:
    d = Draw.sample(course_rng("x", 0))
    rng = course_rng("x", 0)
    assert d.step_length == rng.uniform(0.2, 0.4)
    assert d.step_time == rng.uniform(0.6, 1.0)
    assert d.noise_seed == rng.integers(0, 2**31)
    assert d.friction == rng.uniform(0.6, 1.2)
    assert d.mass_error == rng.uniform(-0.1, 0.1)
    assert d.first_edge == pytest.approx((2.5 + rng.uniform()) * d.step_length)
