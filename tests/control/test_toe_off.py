"""Toe-off: a trailing swing foot behind the body pitches about its toe joint."""

from __future__ import annotations

import math

import numpy as np
import pytest

from eventwalk.control import ik, leg_fk
from eventwalk.control.kinematics import rpy_to_matrix
from eventwalk.control.toe_off import ACCEPT, TOE_OFF_MARGIN, ToeOff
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


@pytest.mark.parametrize("side", [LEFT, RIGHT])
def test_a_leg_out_of_reach_stands_on_its_toe_at_the_reach_eq_h1(side: Side) -> None:
    # a foot 5 cm low, 25 cm behind a body 5 cm high: out of its leg's reach, the IK
    # locks the knee at its limit; eq. (H1)'s toe-off brings the ankle to L_max exactly
    toe_off = ToeOff(P)
    left, right = feet(side, 0.25)
    low = (left[0], left[1], left[2] - 0.05) if side is LEFT else left
    low_r = right if side is LEFT else (right[0], right[1], right[2] - 0.05)
    body = (BODY[0], BODY[1], BODY[2] + 0.05)
    res = ik.solve(P, body, I9, low, I9, low_r, I9)
    assert toe_off.needs_reach(res, side) and not toe_off.needs_reach(res, side.other)
    ankle = low if side is LEFT else low_r
    theta = toe_off.reach_pitch(side, body, ankle)
    assert 0.0 < theta < 0.7
    sx, sz = toe_off._shift(theta)
    hip = np.array([body[0], body[1] + side.sign * HS, body[2] - P.pelvis_to_hip])
    shifted = np.array(ankle) + np.array([sx, 0.0, sz])
    assert np.linalg.norm(hip - shifted) == pytest.approx(toe_off.reach, abs=1e-5)
    out = toe_off.solve(res, side, body, low, I9, low_r, I9, theta)
    assert out.reachable and not out.limited
    # the knee at the margin (near straight, 1e-5 m of length is 1e-3 rad of knee)
    assert out.q[IDX[f"{side}_knee"]] == pytest.approx(toe_off.knee_min, abs=1e-3)
    assert out.q[IDX[f"{side}_toe"]] == pytest.approx(-theta)


def test_a_leg_within_reach_needs_no_reach_pitch() -> None:
    left, right = feet(LEFT, 0.1)
    toe_off = ToeOff(P)
    res = ik.solve(P, BODY, I9, left, I9, right, I9)
    assert not toe_off.needs_reach(res, LEFT)
    assert toe_off.reach_pitch(LEFT, BODY, left) == 0.0


def toes_up(deg: float) -> tuple[float, ...]:
    """A sole target pitched toes-up by ``deg`` (the ankle must flex that much more)."""
    return tuple(rpy_to_matrix(0.0, -math.radians(deg), 0.0).ravel())


@pytest.mark.parametrize("deg", [10.0, 15.0, 20.0])
def test_an_ankle_the_ik_clipped_still_reaches_the_margin(deg: float) -> None:
    # a trailing foot 0.3 m behind, its sole pitched toes-up: the IK clips the ankle at its
    # software limit, so the first deficit (3 deg) understates the need (16-28 deg): four
    # such steps, as before eq. (S2), fell short
    toe_off = ToeOff(P)
    left, right = feet(LEFT, 0.3)
    rot = toes_up(deg)
    res = ik.solve(P, BODY, I9, left, rot, right, I9)
    ankle = IDX["l_ankle_pitch"]
    assert res.limited_joints == ("l_ankle_pitch",)
    assert res.q[ankle] == pytest.approx(toe_off.ankle_clip)
    out = toe_off.solve(res, LEFT, BODY, left, rot, right, I9)
    assert not out.limited
    assert toe_off.ankle_min - 1e-3 <= out.q[ankle] <= toe_off.ankle_min + ACCEPT
    assert -out.q[IDX["l_toe"]] > math.radians(deg)  # more than the sole's own pitch


def test_the_toe_off_stays_in_range_where_the_ik_starts_to_clip() -> None:
    # the trailing foot moves back 5 mm at a time through the point where the IK first
    # clips its ankle and on to where four 3-deg steps no longer lift it out of the clip:
    # no solution is clipped, and the toe-off never jumps by more than the ankle's margin
    # (where the plain steps stop sufficing, eq. S2 of control/limit_search.py)
    toe_off = ToeOff(P)
    rot = toes_up(10.0)
    thetas, clipped = [], []
    for behind in np.arange(0.0, 0.35, 0.005):
        left, right = feet(LEFT, float(behind))
        res = ik.solve(P, BODY, I9, left, rot, right, I9)
        clipped.append(res.limited)
        out = res
        if toe_off.needed(res, LEFT):
            out = toe_off.solve(res, LEFT, BODY, left, rot, right, I9)
        assert not out.limited
        thetas.append(-float(out.q[IDX["l_toe"]]))
    assert not clipped[0] and clipped[-1]  # the sweep crosses the clip
    assert max(thetas) > math.radians(15.0)  # past four 3-deg steps
    jumps = np.abs(np.diff(thetas))
    assert max(jumps) < TOE_OFF_MARGIN + math.radians(1.0)
    assert np.sum(jumps > math.radians(1.0)) == 1  # one step of the margin, else smooth
