"""The state estimator: synthetic records, and the MuJoCo model's own contact forces."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest
from fk_fixture import forward_feet

from eventwalk.control import leg_geometry
from eventwalk.control.estimation import StateEstimator
from eventwalk.control.kinematics import matrix_to_quat, rpy_to_matrix
from eventwalk.records import SensorRecord, Wrench
from eventwalk.robot.model import compile_model, standing_pose
from eventwalk.robot.params import JOINT_NAMES, RobotParams
from eventwalk.robot.sensors import joint_slice, sensor_slices
from eventwalk.sim.scene import compile_scene

P = RobotParams()
I3 = np.eye(3)


NO_LOAD = Wrench(np.zeros(3), np.zeros(3))


# --- StateEstimator on synthetic records ----------------------------------------------


@pytest.fixture(scope="module")
def estimator() -> StateEstimator:
    return StateEstimator(P)


def record(q: np.ndarray, rot: np.ndarray, wl: Wrench, wr: Wrench) -> SensorRecord:
    z = np.zeros(3)
    return SensorRecord(
        t=1.5, q=q, qd=np.zeros(24), imu_quat=matrix_to_quat(rot), imu_gyro=z, imu_accel=z,
        ft_left=wl, ft_right=wr, sole_left=np.zeros(2), sole_right=np.zeros(2),
    )  # fmt: skip


def walking_q() -> np.ndarray:
    q = leg_geometry.default_q(P)
    vals = {"l_hip_pitch": -0.5, "l_knee": 0.8, "l_ankle_pitch": -0.25, "l_hip_roll": 0.05,
            "r_hip_pitch": -0.1, "r_knee": 0.4, "r_ankle_pitch": -0.3, "r_hip_yaw": -0.05,
            "pelvis_yaw": 0.05, "pelvis_roll": -0.03}  # fmt: skip
    for k, v in vals.items():
        q[JOINT_NAMES.index(k)] = v
    return q


def test_base_anchored_at_the_stance_foot(estimator: StateEstimator) -> None:
    q = walking_q()
    rot = rpy_to_matrix(0.04, -0.07, 0.6)
    base = np.array([1.2, -0.4, 0.93])
    pl, rl, pr, rr = forward_feet(q, base, rot)
    none = NO_LOAD
    rec = record(q, rot, none, none)
    for stance, anchor in (("l", {"l": pl}), ("r", {"r": pr}), ("both", {"l": pl, "r": pr})):
        est = estimator.update(rec, stance, anchor)
        np.testing.assert_allclose(est.base_pos, base, atol=1e-12)
        np.testing.assert_allclose(np.reshape(est.base_rot, (3, 3)), rot, atol=1e-12)
        np.testing.assert_allclose(est.ankle_left, pl, atol=1e-12)
        np.testing.assert_allclose(est.ankle_right, pr, atol=1e-12)
        np.testing.assert_allclose(np.reshape(est.foot_rot_left, (3, 3)), rl, atol=1e-12)
        np.testing.assert_allclose(np.reshape(est.foot_rot_right, (3, 3)), rr, atol=1e-12)
        drop = P.ankle_height - P.ft_sensor_height
        np.testing.assert_allclose(est.ft_left, pl - drop * rl[:, 2], atol=1e-12)
        assert est.roll_deg == pytest.approx(math.degrees(0.04))
        assert est.pitch_deg == pytest.approx(math.degrees(-0.07))
        assert est.t == 1.5 and est.stance == stance
    # anchored on the left foot alone, the ground is under that foot
    est = estimator.update(rec, "l", {"l": pl})
    assert est.ground_z == pytest.approx(pl[2] - P.ankle_height)
    # inconsistent anchors in double support: the mean of both
    est = estimator.update(rec, "both", {"l": pl + [0.01, 0, 0], "r": pr + [0, 0.02, 0]})
    np.testing.assert_allclose(est.base_pos, base + [0.005, 0.01, 0.0], atol=1e-12)
    with pytest.raises(ValueError):
        estimator.update(rec, "x", {"l": pl})


def test_com_matches_mujoco_subtree_com(estimator: StateEstimator) -> None:
    model = compile_model(P)
    data = mujoco.MjData(model)
    q = walking_q()
    rot = rpy_to_matrix(0.1, 0.05, -0.3)
    base = np.array([0.3, 0.1, 1.0])
    data.qpos[:3], data.qpos[3:7], data.qpos[7:] = base, matrix_to_quat(rot), q
    mujoco.mj_forward(model, data)
    pl = data.body("l_foot").xpos.copy()
    est = estimator.update(record(q, rot, NO_LOAD, NO_LOAD),
                           "l", {"l": pl})  # fmt: skip
    np.testing.assert_allclose(est.com, data.subtree_com[model.body("upper_body").id], atol=1e-12)
    np.testing.assert_allclose(estimator.com(q, base, matrix_to_quat(rot)), est.com, atol=1e-12)
    assert mujoco.mj_getTotalmass(model) == pytest.approx(P.total_mass)


def test_zmp_of_a_synthetic_stance_with_foot_weight(estimator: StateEstimator) -> None:
    """Readings built like the real sensor's (ground wrench minus the foot's weight)."""
    _, _, q = standing_pose(P, knee=0.3)
    rot = I3
    pl, _, pr, _ = forward_feet(q, np.zeros(3), rot)
    anchors = {"l": np.array([0.0, 0.095, P.ankle_height]), "r": np.array([0.0, -0.095, 0.09])}
    drop = P.ankle_height - P.ft_sensor_height
    est0 = estimator.update(record(q, rot, NO_LOAD, NO_LOAD),
                            "both", anchors)  # fmt: skip
    model, data = estimator.model, estimator.data  # foot CoMs at this pose (just computed)
    mg = 2.0 * 9.81  # foot + toe
    readings = {}
    for side, load, c in (("l", 400.0, (0.03, 0.09)), ("r", 192.5, (-0.01, -0.1))):
        ps = anchors[side] - [0, 0, drop]
        cf = sum(model.body_mass[b] * data.xipos[b] for b in
                 (model.body(f"{side}_foot").id, model.body(f"{side}_toe").id)) / 2.0  # fmt: skip
        weight = np.array([0, 0, -mg])
        f = np.array([0, 0, load]) + weight
        t = np.cross(np.array([c[0], c[1], 0.0]) - ps, [0, 0, load]) + np.cross(cf - ps, weight)
        readings[side] = Wrench(f, t)
    est = estimator.update(record(q, rot, readings["l"], readings["r"]), "both", anchors)
    assert est.ground_z == pytest.approx(0.0, abs=1e-12)
    np.testing.assert_allclose(est.cop_left, (0.03, 0.09), atol=1e-12)
    np.testing.assert_allclose(est.cop_right, (-0.01, -0.1), atol=1e-12)
    want = (400.0 * np.array([0.03, 0.09]) + 192.5 * np.array([-0.01, -0.1])) / 592.5
    np.testing.assert_allclose(est.zmp, want, atol=1e-12)
    assert est.fz_total == pytest.approx(592.5)
    assert est.fz_left == pytest.approx(400.0) and est.fz_right == pytest.approx(192.5)
    np.testing.assert_allclose(est.com, est0.com, atol=1e-15)
    raw = StateEstimator(P, model=model, compensate_foot_mass=False)
    est = raw.update(record(q, rot, readings["l"], readings["r"]), "both", anchors)
    assert est.fz_total == pytest.approx(592.5 - 2 * mg)


# --- against the MuJoCo model's own contact forces ------------------------------------


def contact_cop(model: mujoco.MjModel, data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray]:
    """Total contact force on the robot and its CoP on ``z = 0``, from MuJoCo's contacts."""
    force, moment = np.zeros(3), np.zeros(3)
    f6 = np.zeros(6)
    for i in range(data.ncon):
        con = data.contact[i]
        mujoco.mj_contactForce(model, data, i, f6)
        f = con.frame.reshape(3, 3).T @ f6[:3]  # geom1 -> geom2; the robot is geom2
        assert model.geom_bodyid[con.geom2] != 0 and model.geom_bodyid[con.geom1] == 0
        force += f
        moment += np.cross(con.pos, f)
    # the moment about the CoP on z = 0 has no horizontal part (small shear: ~1e-7 m)
    return force, np.array([-moment[1], moment[0]]) / force[2]


def test_estimate_of_the_robot_standing_in_mujoco() -> None:
    """Stand the model in MuJoCo; the estimated ZMP is the CoP of the contact forces.

    The MuJoCo force/torque sensors give the wrench of the parent on the foot; the record
    convention is the foot's on the leg, so the readings are negated (the simulator's job).
    """
    model = compile_scene(P)
    data = mujoco.MjData(model)
    base, quat, q = standing_pose(P, knee=0.3)
    data.qpos[:3], data.qpos[3:7], data.qpos[7:] = base, quat, q
    data.ctrl[:24] = q
    data.act[:] = q
    for _ in range(1000):
        mujoco.mj_step(model, data)
    mujoco.mj_forward(model, data)
    sl, s = sensor_slices(model), data.sensordata
    rec = SensorRecord(
        t=data.time, q=s[joint_slice(model, "q")].copy(), qd=s[joint_slice(model, "qd")].copy(),
        imu_quat=s[sl["imu_quat"]].copy(), imu_gyro=s[sl["imu_gyro"]].copy(),
        imu_accel=s[sl["imu_accel"]].copy(),
        ft_left=Wrench(-s[sl["l_ft_force"]], -s[sl["l_ft_torque"]]),
        ft_right=Wrench(-s[sl["r_ft_force"]], -s[sl["r_ft_torque"]]),
        sole_left=np.zeros(2), sole_right=np.zeros(2),
    )  # fmt: skip
    force, cop = contact_cop(model, data)
    anchors = {side: data.body(f"{side}_foot").xpos.copy() for side in "lr"}
    est = StateEstimator(P).update(rec, "both", anchors, ground_z=0.0)
    assert force[2] == pytest.approx(P.total_mass * 9.81, rel=1e-3)
    assert est.fz_total == pytest.approx(force[2], abs=0.05)
    np.testing.assert_allclose(est.zmp, cop, atol=2e-5)
    np.testing.assert_allclose(est.base_pos, data.qpos[:3], atol=1e-9)
    mujoco.mj_comPos(model, data)
    np.testing.assert_allclose(est.com, data.subtree_com[1], atol=1e-9)
    np.testing.assert_allclose(est.ft_left, data.site("l_ft").xpos, atol=1e-9)


def test_estimate_from_the_simulator_records_matches_its_ground_truth() -> None:
    """The simulator's records (its F/T sign conversion) give the truth back: the two
    engineers' conventions agree."""
    from eventwalk.config import SimConfig
    from eventwalk.sim.simulator import Simulator

    cfg = SimConfig(imu_noise_deg=0.0, ft_noise=0.0, ft_torque_noise=0.0)
    sim = Simulator(P, cfg)
    for _ in range(300):
        sim.step()
    truth = sim.truth()
    rec = sim.read_sensors()
    est = StateEstimator(P).update(
        rec, "both", {"l": truth.foot_left, "r": truth.foot_right}, ground_z=0.0
    )
    # the readings lag the truth by one physics step; the robot stands nearly still
    np.testing.assert_allclose(est.base_pos, truth.base_pos, atol=1e-5)
    np.testing.assert_allclose(est.com, truth.com, atol=1e-5)
    assert math.radians(est.roll_deg) == pytest.approx(truth.base_rpy[0], abs=1e-5)
    assert math.radians(est.pitch_deg) == pytest.approx(truth.base_rpy[1], abs=1e-5)
    assert est.fz_total == pytest.approx(P.total_mass * 9.81, rel=5e-3)
    assert est.fz_left == pytest.approx(est.fz_right, rel=1e-3)
    # the contacts of the step that computed the readings
    force, cop = contact_cop(sim.model, sim.data)
    assert est.fz_total == pytest.approx(force[2], abs=0.05)
    np.testing.assert_allclose(est.zmp, cop, atol=2e-5)
    assert est.cop_left[1] > 0.05 and est.cop_right[1] < -0.05
