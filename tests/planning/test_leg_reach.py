"""The legs' reach (R1-R3) and the physical limit of a blind step down."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from eventwalk.planning.leg_reach import (
    REACH_MARGIN,
    LegReach,
    drop_limit,
    hip_ankle_distance,
    margins,
    sagittal_joints,
)
from eventwalk.robot.params import RobotParams

ROBOT = RobotParams()
HIP = 0.795
"""The nominal hip height above the ankles of the default gait [m] (knees bent ~50 deg)."""


def test_hip_ankle_distance_is_the_law_of_cosines() -> None:
    l1, l2 = ROBOT.thigh_length, ROBOT.shank_length
    assert hip_ankle_distance(ROBOT, 0.0) == pytest.approx(l1 + l2)
    assert hip_ankle_distance(ROBOT, math.pi / 2) == pytest.approx(math.hypot(l1, l2))


@pytest.mark.parametrize(("dx", "dz"), [(0.0, 0.8), (0.15, 0.78), (-0.2, 0.7), (0.05, 0.55)])
def test_sagittal_joints_put_the_ankle_there_with_the_foot_flat(dx: float, dz: float) -> None:
    hip, knee, ankle, ok = sagittal_joints(ROBOT, dx, dz)
    assert bool(ok)
    # a link at pitch b points along (-sin b, -cos b) (x forward, z up)
    b_thigh, b_shank = float(hip), float(hip + knee)
    x = -ROBOT.thigh_length * math.sin(b_thigh) - ROBOT.shank_length * math.sin(b_shank)
    z = -ROBOT.thigh_length * math.cos(b_thigh) - ROBOT.shank_length * math.cos(b_shank)
    assert (x, z) == pytest.approx((dx, -dz), abs=1e-12)
    assert float(hip + knee + ankle) == pytest.approx(0.0, abs=1e-12)  # foot level
    assert float(knee) > 0.0  # the flexed branch


def test_out_of_reach_is_flagged() -> None:
    assert not bool(sagittal_joints(ROBOT, 0.0, 0.95)[3])


def test_the_table_bounds_are_the_stretched_leg_and_a_joint_limit() -> None:
    reach = LegReach(ROBOT)
    knee_lo = max(ROBOT.software_range("l_knee")[0], 0.0)
    assert reach.swing_slack(0.0, 0.0) == pytest.approx(
        hip_ankle_distance(ROBOT, knee_lo + REACH_MARGIN)
    )
    # at the lowest hip some joint of R2 is at its range (0.5 mm lower it is out)
    dx = -0.15
    low = HIP - reach.stance_room(dx, HIP)
    names = ("l_hip_pitch", "l_knee", "l_ankle_pitch")
    inside = [sagittal_joints(ROBOT, dx, low)[i] for i in range(3)]
    below = [sagittal_joints(ROBOT, dx, low - 0.001)[i] for i in range(3)]
    rng = [ROBOT.software_range(n) for n in names]
    assert all(lo <= float(q) <= hi for q, (lo, hi) in zip(inside, rng, strict=True))
    assert any(not lo <= float(q) <= hi for q, (lo, hi) in zip(below, rng, strict=True))


def test_the_drop_limit_adds_both_legs_and_grows_with_the_joint_ranges() -> None:
    lim = drop_limit(ROBOT, 0.30, HIP)
    assert lim.depth == pytest.approx(lim.swing_reach + lim.stance_room)
    assert 0.05 < lim.swing_reach < 0.1 and 0.03 < lim.stance_room < 0.12
    wider = drop_limit(replace(ROBOT, software_margin_deg=0.0), 0.30, HIP)
    assert wider.depth > lim.depth
    longer = drop_limit(ROBOT, 0.40, HIP)  # a longer step: both legs reach less far
    assert longer.depth < lim.depth


def test_margins_of_a_command() -> None:
    reach = LegReach(ROBOT)
    hip = (0.0, 0.095, HIP + 0.09)
    m = margins(reach, hip, (0.15, 0.095, 0.09), (0.0, -0.095, HIP + 0.09), (-0.15, -0.095, 0.09))
    assert m.swing_slack == pytest.approx(reach.swing_slack(0.15, HIP))
    assert m.stance_room == pytest.approx(reach.stance_room(-0.15, HIP))
    assert np.isfinite(m.swing_slack) and m.stance_room > 0.0


def test_a_lifted_stance_heel_gives_the_stance_leg_more_room() -> None:
    flat_foot = drop_limit(ROBOT, 0.30, HIP)
    lifted = drop_limit(ROBOT, 0.30, HIP, heel_lift=math.radians(8.0))
    assert lifted.swing_reach == flat_foot.swing_reach
    assert lifted.stance_room > flat_foot.stance_room + 0.03
