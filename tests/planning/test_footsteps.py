"""Footstep planning: a straight walk's footholds."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from eventwalk.config import GaitConfig
from eventwalk.planning.footsteps import Footstep, check_footsteps, other_side, plan_straight

LEFT0 = np.array([0.1, 0.095, 0.02])
RIGHT0 = np.array([0.1, -0.095, 0.02])


def test_plan_straight_geometry() -> None:
    gait = replace(GaitConfig(), n_steps=6, step_length=0.25, step_width=0.2)
    steps = plan_straight(gait, LEFT0, RIGHT0)
    assert len(steps) == gait.n_steps + 2
    assert [s.index for s in steps] == list(range(len(steps)))
    # the right foot swings first, then the feet alternate
    assert [s.side for s in steps] == ["r", "l"] * 4
    # start step: half a step length ahead of the standing feet
    assert steps[0].pos[0] == pytest.approx(0.1 + 0.125)
    # every walking step places its foot one step length ahead of the other foot
    for k in range(1, gait.n_steps + 1):
        assert steps[k].pos[0] - steps[k - 1].pos[0] == pytest.approx(gait.step_length)
    # the stop step brings the trailing foot beside the leading one
    assert steps[-1].pos[0] == pytest.approx(steps[-2].pos[0])
    assert steps[-1].side != steps[-2].side
    for s in steps:
        assert s.pos[1] == pytest.approx(0.1 if s.side == "l" else -0.1)
        assert s.pos[2] == pytest.approx(0.02)  # the standing feet's ground height


def test_plan_straight_walks_the_expected_distance() -> None:
    gait = replace(GaitConfig(), n_steps=10)
    steps = plan_straight(gait, LEFT0, RIGHT0)
    final = steps[-1].pos[0]
    assert final - LEFT0[0] == pytest.approx((gait.n_steps + 0.5) * gait.step_length)


def test_footstep_is_a_read_only_copy() -> None:
    p = np.array([1.0, 2.0, 3.0])
    fs = Footstep(0, "l", p)
    p[0] = 5.0
    assert fs.pos[0] == 1.0
    with pytest.raises(ValueError):
        fs.pos[0] = 2.0
    moved = fs.with_pos([0.0, 0.0, -0.1])
    assert moved.pos[2] == -0.1 and fs.pos[2] == 3.0 and moved.side == "l"


def test_footstep_validation() -> None:
    with pytest.raises(ValueError):
        Footstep(0, "x", np.zeros(3))
    with pytest.raises(ValueError):
        Footstep(0, "l", np.zeros(2))
    with pytest.raises(ValueError):
        check_footsteps([Footstep(1, "l", np.zeros(3))])
    assert other_side("l") == "r" and other_side("r") == "l"
    with pytest.raises(ValueError):
        other_side("both")
