"""Toe-off: a trailing swing foot behind the body pitches about its toe joint."""

from __future__ import annotations

import numpy as np
import pytest

from eventwalk.control import ik, leg_fk
from eventwalk.control.toe_off import ToeOff
from eventwalk.robot.params import JOINT_NAMES, RobotParams
from eventwalk.types import LEFT, RIGHT, Side

P = RobotParams()
I9 = (1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0)
HS = P.hip_spacing / 2
BODY = (0.0, 0.0, 0.95)
IDX = {n: i for i, n in enumerate(JOINT_NAMES)}


def feet(trailing: Side, behind: float) -> tuple[tuple[float, float, float], ...]:
    """The ankle targets: the ``trailing`` foot ``behind`` m back, the other under its hip."""
    z = P.ankle_height
    back, under = (-behind, trailing.sign * HS, z), (0.0, -trailing.sign * HS, z)
    return (back, under) if trailing is LEFT else (under, back)


def test_a_foot_under_the_body_needs_no_toe_off() -> None:
    left, right = feet(LEFT, 0.0)
    res = ik.solve(P, BODY, I9, left, I9, right, I9)
    assert not ToeOff(P).needed(res, LEFT) and not ToeOff(P).needed(res, RIGHT)


@pytest.mark.parametrize("side", [LEFT, RIGHT])
def test_a_trailing_foot_pitches_about_its_toe_and_keeps_the_ankle_in_range(side: Side) -> None:
    toe_off = ToeOff(P)
    left, right = feet(side, 0.3)
    res = ik.solve(P, BODY, I9, left, I9, right, I9)
    ankle = IDX[f"{side}_ankle_pitch"]
    assert toe_off.needed(res, side) and res.q[ankle] < toe_off.ankle_min
    out = toe_off.solve(res, side, BODY, left, I9, right, I9)
    assert out.reachable and not out.limited
    # at the margin, to the 4 iterations' accuracy (the deficit shrinks each solve)
    assert out.q[ankle] == pytest.approx(toe_off.ankle_min, abs=1e-3)
    assert abs(out.q[ankle] - toe_off.ankle_min) < 0.01 * abs(res.q[ankle] - toe_off.ankle_min)
    assert out.q[IDX[f"{side}_toe"]] < 0.0  # the toe segment bends back up
    # the other leg is untouched
    other = IDX[f"{side.other}_hip_yaw"]
    np.testing.assert_allclose(out.q[other : other + 6], res.q[other : other + 6], atol=1e-12)
    # the foot turned about its toe joint's axis: that point is where the plan has it
    pl, rl, pr, rr = leg_fk.forward_feet(P, out.q, BODY, I9)
    ankle_pos, rot = (pl, rl) if side is LEFT else (pr, rr)
    planned = left if side is LEFT else right
    toe_point = np.array([P.sole_length - P.heel_back - P.toe_length, 0.0, -P.ankle_height])
    np.testing.assert_allclose(
        np.array(ankle_pos) + np.reshape(rot, (3, 3)) @ toe_point,
        np.array(planned) + toe_point,
        atol=1e-9,
    )
