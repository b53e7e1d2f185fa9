"""The legs' constants per robot: the default pose, the knee's range, the cache."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from eventwalk.control import leg_geometry
from eventwalk.robot.params import JOINT_NAMES, LEG_JOINTS, RobotParams

P = RobotParams()
IDX = {n: i for i, n in enumerate(JOINT_NAMES)}


def test_default_pose_relaxed_arms_inside_the_software_ranges() -> None:
    d = leg_geometry.default_q(P)
    for name, v in leg_geometry.RELAXED_ARM_POSE.items():
        assert d[IDX[name]] == v, name
    for name in JOINT_NAMES:
        if name[2:] in LEG_JOINTS:
            assert d[IDX[name]] == 0.0, name
    # the default pelvis/arm/head pose lies inside the software ranges
    for name in JOINT_NAMES:
        if name[2:] not in LEG_JOINTS:
            lo, hi = P.software_range(name)
            assert lo <= d[IDX[name]] <= hi, name
    d[:] = 1.0  # a copy: the cached pose is not changed
    assert leg_geometry.default_q(P)[IDX["l_elbow"]] == leg_geometry.RELAXED_ARM_POSE["l_elbow"]


def test_constants_follow_the_robot() -> None:
    g = leg_geometry._geom(P)
    assert leg_geometry._geom(P) is g  # built once
    other = dataclasses.replace(P, thigh_length=P.thigh_length + 0.01)
    c = leg_geometry._geom(other).consts
    assert c[leg_geometry._L1] == pytest.approx(P.thigh_length + 0.01)
    assert c[leg_geometry._L2] == P.shank_length
    assert np.array_equal(leg_geometry._geom(P).consts, g.consts)


def test_a_knee_range_without_a_flexed_leg_is_rejected() -> None:
    bad = dataclasses.replace(P, software_margin_deg=125.0)  # knee range (.., -5 deg)
    with pytest.raises(ValueError, match="flexed leg"):
        leg_geometry.default_q(bad)
