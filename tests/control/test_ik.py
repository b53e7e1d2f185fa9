"""Leg IK: exact on reachable targets, clipped and flagged otherwise, same conventions as
the MuJoCo model (robot/model.py)."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest
from fk_fixture import assert_model_feet, forward_feet

from eventwalk.control import ik, leg_geometry
from eventwalk.control.kinematics import rot_x, rot_y, rot_z, rpy_to_matrix
from eventwalk.robot.model import compile_model, standing_pose
from eventwalk.robot.params import JOINT_NAMES, LEG_JOINTS, RobotParams

P = RobotParams()
IDX = {n: i for i, n in enumerate(JOINT_NAMES)}
LEG6 = LEG_JOINTS[:6]


def random_q(rng: np.random.Generator, margin: float = 0.02) -> np.ndarray:
    """Legs and pelvis uniform inside the software ranges, rest the default pose."""
    q = leg_geometry.default_q(P)
    for name in [f"{s}_{j}" for s in "lr" for j in LEG6] + ["pelvis_yaw", "pelvis_roll"]:
        lo, hi = P.software_range(name)
        q[IDX[name]] = rng.uniform(lo + margin, hi - margin)
    return q


def random_base(rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    return rng.normal(size=3), rpy_to_matrix(*rng.uniform(-math.pi, math.pi, 3))


def test_reachable_targets_are_met_exactly() -> None:
    rng = np.random.default_rng(0)
    for _ in range(300):
        q = random_q(rng)
        bp, br = random_base(rng)
        targets = forward_feet(q, bp, br)
        res = ik.solve(P, bp, br, *targets, q_upper=q)
        assert res.reachable and not res.limited and res.limited_joints == ()
        assert res.q.shape == (24,)
        for got, want in zip(forward_feet(res.q, bp, br), targets, strict=True):
            np.testing.assert_allclose(got, want, atol=1e-9)
        np.testing.assert_allclose(res.q, q, atol=1e-9)  # the unique in-range solution


def test_standing_targets_give_the_symmetric_flexed_pose() -> None:
    """Ankles straight below the hips: hip pitch = -knee/2 = ankle pitch, no yaw or roll."""
    bp, _, q_ref = standing_pose(P, knee=0.4)
    hs = P.hip_spacing / 2
    z = -(bp[2] - P.ankle_height)
    res = ik.solve(P, np.zeros(3), np.eye(3), [0, hs, z], np.eye(3), [0, -hs, z], np.eye(3))
    assert res.reachable and not res.limited
    for s in "lr":
        for j in LEG6:
            assert res.q[IDX[f"{s}_{j}"]] == pytest.approx(q_ref[IDX[f"{s}_{j}"]], abs=1e-12), j
    assert res.q[IDX["l_knee"]] == pytest.approx(0.4)


@pytest.mark.parametrize(("pitch", "max_yaw"), [(0.0, 1e-12), (0.05, 5e-3)])
def test_straight_walking_is_continuous_with_zero_hip_yaw(pitch: float, max_yaw: float) -> None:
    hs = P.hip_spacing / 2
    prev = None
    for t in np.linspace(0.0, 1.0, 201):
        body = np.array([0.3 * t, 0.03 * math.sin(2 * math.pi * t), 0.0])
        # left foot swings from 0 to 0.3 m while the right one stands at 0.15 m
        s = 0.5 * (1.0 - math.cos(math.pi * t))
        lf = [0.3 * s, hs, -0.85 + 0.05 * math.sin(math.pi * t)]
        rf = [0.15, -hs, -0.86]
        res = ik.solve(P, body, rot_y(pitch), lf, np.eye(3), rf, np.eye(3))
        assert res.reachable and not res.limited
        assert abs(res.q[IDX["l_hip_yaw"]]) < max_yaw and abs(res.q[IDX["r_hip_yaw"]]) < max_yaw
        if prev is not None:
            assert np.abs(res.q - prev).max() < 0.03  # no branch flip between samples
        prev = res.q


def test_target_beyond_reach_is_clipped_at_the_knee_limit_and_flagged() -> None:
    hs = P.hip_spacing / 2
    far = np.array([0.05, hs + 0.02, -(P.pelvis_to_hip + 0.95)])
    ok = [0.0, -hs, -0.85]
    res = ik.solve(P, np.zeros(3), np.eye(3), far, np.eye(3), ok, np.eye(3))
    assert not res.reachable and res.limited
    assert res.limited_joints == ("l_knee",)
    knee_lo = P.software_range("l_knee")[0]
    assert res.q[IDX["l_knee"]] == pytest.approx(knee_lo)
    # the ankle sits on the hip -> target line at the longest reachable distance
    pl, rl, pr, _ = forward_feet(res.q, np.zeros(3), np.eye(3))
    hip = np.array([0.0, hs, -P.pelvis_to_hip])
    l1, l2 = P.thigh_length, P.shank_length
    reach = math.sqrt(l1 * l1 + l2 * l2 + 2 * l1 * l2 * math.cos(knee_lo))
    direction = (far - hip) / np.linalg.norm(far - hip)
    np.testing.assert_allclose(pl, hip + reach * direction, atol=1e-9)
    np.testing.assert_allclose(rl, np.eye(3), atol=1e-9)  # the sole orientation is kept
    np.testing.assert_allclose(pr, ok, atol=1e-9)  # the other leg is untouched
    lo_hi = [P.software_range(n) for n in JOINT_NAMES]
    assert all(lo - 1e-12 <= v <= hi + 1e-12 for v, (lo, hi) in zip(res.q, lo_hi, strict=True))


def test_target_too_close_folds_the_knee_to_its_limit() -> None:
    hs = P.hip_spacing / 2
    res = ik.solve(P, np.zeros(3), np.eye(3), [0, -hs, -0.3], np.eye(3), [0, -hs, -0.13], np.eye(3))
    assert not res.reachable and "r_knee" in res.limited_joints
    assert res.q[IDX["r_knee"]] == pytest.approx(P.software_range("r_knee")[1])


@pytest.mark.parametrize(
    ("rot", "joint", "bound"),
    [
        (rot_z(math.radians(40)), "l_hip_yaw", 1),
        (rot_z(math.radians(-40)), "l_hip_yaw", 0),
        (rot_x(math.radians(30)), "l_ankle_roll", 1),
        (rot_y(math.radians(-50)), "l_ankle_pitch", 0),
    ],
)
def test_joint_beyond_software_range_is_clipped_and_named(
    rot: np.ndarray, joint: str, bound: int
) -> None:
    hs = P.hip_spacing / 2
    res = ik.solve(P, np.zeros(3), np.eye(3), [0, hs, -0.85], rot, [0, -hs, -0.85], np.eye(3))
    assert res.limited and res.reachable
    assert res.limited_joints == (joint,)
    assert res.q[IDX[joint]] == pytest.approx(P.software_range(joint)[bound])


def test_upper_joints_toes_and_pelvis_enter_as_given() -> None:
    rng = np.random.default_rng(3)
    q = random_q(rng)
    bp, br = random_base(rng)
    targets = forward_feet(q, bp, br)
    upper = {"pelvis_yaw": q[0], "pelvis_roll": q[1], "head_pan": 0.5, "r_elbow": -1.0}
    res = ik.solve(P, bp, br, *targets, q_upper=upper, toe_left=-0.3, toe_right=0.1)
    assert not res.limited
    assert res.q[IDX["head_pan"]] == 0.5 and res.q[IDX["r_elbow"]] == -1.0
    assert res.q[IDX["l_toe"]] == -0.3 and res.q[IDX["r_toe"]] == 0.1
    np.testing.assert_allclose(
        res.q[IDX["l_shoulder_roll"]], leg_geometry.RELAXED_ARM_POSE["l_shoulder_roll"]
    )
    for got, want in zip(forward_feet(res.q, bp, br), targets, strict=True):
        np.testing.assert_allclose(got, want, atol=1e-9)


def test_upper_joint_beyond_range_is_flagged_and_bad_names_rejected() -> None:
    hs = P.hip_spacing / 2
    feet = ([0, hs, -0.85], np.eye(3), [0, -hs, -0.85], np.eye(3))
    res = ik.solve(P, np.zeros(3), np.eye(3), *feet, q_upper={"pelvis_roll": 0.5}, toe_left=0.5)
    assert res.limited_joints == ("pelvis_roll", "l_toe")
    assert res.q[IDX["pelvis_roll"]] == pytest.approx(P.software_range("pelvis_roll")[1])
    # the legs still reach with the clipped pelvis roll
    pl, _, pr, _ = forward_feet(res.q, np.zeros(3), np.eye(3))
    np.testing.assert_allclose(pl, feet[0], atol=1e-9)
    np.testing.assert_allclose(pr, feet[2], atol=1e-9)
    with pytest.raises(ValueError, match="l_knee"):
        ik.solve(P, np.zeros(3), np.eye(3), *feet, q_upper={"l_knee": 0.3})
    with pytest.raises(ValueError):
        ik.solve(P, np.zeros(3), np.eye(3), *feet, q_upper=np.zeros(5))


def test_round_trip_through_the_mujoco_model() -> None:
    """IK targets -> joints -> MuJoCo's own forward kinematics lands on the targets."""
    model = compile_model(P)
    data = mujoco.MjData(model)
    rng = np.random.default_rng(7)
    drop = P.ankle_height - P.ft_sensor_height
    for _ in range(100):
        bp, br = random_base(rng)
        q = random_q(rng)
        targets = forward_feet(q, bp, br)
        res = ik.solve(P, bp, br, *targets, q_upper=q)
        assert res.reachable and not res.limited
        assert_model_feet(model, data, res.q, bp, br, targets, drop)
        # the upper_body origin is the pelvis joint point
        np.testing.assert_allclose(data.body("pelvis").xpos, bp, atol=1e-12)

