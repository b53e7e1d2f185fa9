"""Leg FK: the closed-form chain agrees with the MuJoCo model's own forward kinematics
(robot/model.py), frame by frame."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest
from fk_fixture import assert_model_feet, forward_feet

from eventwalk.control import leg_fk
from eventwalk.control.kinematics import rpy_to_matrix
from eventwalk.robot.model import compile_model, standing_pose
from eventwalk.robot.params import JOINT_NAMES, RobotParams

P = RobotParams()


def test_feet_and_frames_match_the_mujoco_model() -> None:
    """Every joint uniform inside its software range, a random base: the ankle points, sole
    rotations, F/T sites and the intermediate frames are MuJoCo's bodies."""
    model = compile_model(P)
    data = mujoco.MjData(model)
    rng = np.random.default_rng(11)
    lo, hi = np.array([P.software_range(n) for n in JOINT_NAMES]).T
    drop = P.ankle_height - P.ft_sensor_height
    for _ in range(100):
        q = rng.uniform(lo, hi)
        bp, br = rng.normal(size=3), rpy_to_matrix(*rng.uniform(-math.pi, math.pi, 3))
        assert_model_feet(model, data, q, bp, br, forward_feet(q, bp, br), drop)
        # the intermediate frames agree with the model's bodies too
        rot_p, left, right = leg_fk.leg_frames(P, q, bp, br)
        np.testing.assert_allclose(data.body("pelvis").xmat.reshape(3, 3), rot_p, atol=1e-12)
        for side, fr in (("l", left), ("r", right)):
            frames = [("thigh", fr.hip, fr.thigh_rot), ("shank", fr.knee, fr.shank_rot)]
            for body, pos, rot in [*frames, ("foot", fr.ankle, fr.foot_rot)]:
                np.testing.assert_allclose(data.body(f"{side}_{body}").xpos, pos, atol=1e-9)
                np.testing.assert_allclose(
                    data.body(f"{side}_{body}").xmat.reshape(3, 3), rot, atol=1e-9
                )


def test_standing_pose_of_the_model_puts_the_soles_on_the_ground() -> None:
    bp, bq, q = standing_pose(P, knee=0.3)
    pl, rl, pr, rr = forward_feet(q, bp, np.eye(3))
    for p_a, r_a in ((pl, rl), (pr, rr)):
        assert p_a[2] == pytest.approx(P.ankle_height, abs=1e-12)
        assert p_a[0] == pytest.approx(0.0, abs=1e-12)
        np.testing.assert_allclose(r_a, np.eye(3), atol=1e-12)
    assert pl[1] == pytest.approx(P.hip_spacing / 2) and pr[1] == pytest.approx(-P.hip_spacing / 2)


def test_a_joint_vector_of_the_wrong_length_is_rejected() -> None:
    with pytest.raises(ValueError, match="24 entries"):
        leg_fk.forward_feet(P, np.zeros(5), np.zeros(3), np.eye(3))
    with pytest.raises(ValueError, match="24 entries"):
        leg_fk.leg_frames(P, np.zeros(25), np.zeros(3), np.eye(3))
