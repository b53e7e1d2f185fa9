"""The MuJoCo model generated from RobotParams: structure, dimensions, conventions."""

from __future__ import annotations

import json
import math
import xml.etree.ElementTree as ET

import mujoco
import numpy as np
import pytest

from eventwalk.robot.bodies import sole_geom_names, standing_height
from eventwalk.robot.model import (
    build_mjcf,
    compile_model,
    describe,
    geom_height_extent,
    standing_pose,
)
from eventwalk.robot.params import JOINT_AXIS, JOINT_NAMES, RobotParams, base_joint
from eventwalk.robot.sensors import joint_slice, sensor_slices
from eventwalk.sim.scene import compile_scene

P = RobotParams()


@pytest.fixture(scope="module")
def model() -> mujoco.MjModel:
    """The robot in the simulation's scene (on the ground plane)."""
    return compile_scene(P)


def forward(model: mujoco.MjModel, q: np.ndarray | None = None) -> mujoco.MjData:
    data = mujoco.MjData(model)
    if q is not None:
        data.qpos[7:] = q
    mujoco.mj_forward(model, data)
    return data


def test_joints_actuators_in_joint_names_order(model: mujoco.MjModel) -> None:
    # per joint a position servo and its velocity (damping) loop
    assert model.njnt == 1 + 24 and model.nu == 48 and model.nq == 31 and model.nv == 30
    assert model.jnt_type[0] == mujoco.mjtJoint.mjJNT_FREE
    for i, name in enumerate(JOINT_NAMES):
        j = model.joint(name)
        assert j.id == i + 1
        assert j.type[0] == mujoco.mjtJoint.mjJNT_HINGE
        assert j.qposadr[0] == 7 + i and j.dofadr[0] == 6 + i
        a = model.actuator(i)
        assert a.name == name
        assert a.trntype[0] == mujoco.mjtTrn.mjTRN_JOINT and a.trnid[0] == j.id
        damp = model.actuator(24 + i)
        assert damp.name == f"{name}_damp" and damp.trnid[0] == j.id


def test_mass_and_standing_height(model: mujoco.MjModel) -> None:
    d = describe(model)
    assert d["total_mass_kg"] == pytest.approx(P.total_mass, abs=1e-9)
    assert 58.0 < d["total_mass_kg"] < 62.0
    assert d["height_m"] == pytest.approx(1.80, abs=0.03)
    assert d["pelvis_height_m"] == pytest.approx(standing_height(P), abs=1e-9)
    masses = d["body_masses"]
    assert masses["l_thigh"] == P.mass_thigh and masses["r_toe"] == P.mass_toe
    assert masses["upper_body"] == P.mass_upper_body and masses["pelvis"] == P.mass_pelvis


def test_joint_ranges_are_hardware_ranges(model: mujoco.MjModel) -> None:
    for name in JOINT_NAMES:
        lo, hi = P.hardware_range(name)
        j = model.joint(name)
        assert j.limited[0] == 1
        np.testing.assert_allclose(j.range, [lo, hi], atol=1e-9)
        np.testing.assert_allclose(model.actuator(name).ctrlrange, [lo, hi], atol=1e-9)
    # the left side mirrors roll and yaw joints
    lo, hi = model.joint("l_hip_roll").range
    rlo, rhi = model.joint("r_hip_roll").range
    assert lo == pytest.approx(-rhi) and hi == pytest.approx(-rlo)
    np.testing.assert_allclose(model.joint("l_knee").range, model.joint("r_knee").range)


def test_servo_parameters(model: mujoco.MjModel) -> None:
    for name in JOINT_NAMES:
        s = P.servo(name)
        a = model.actuator(name)
        assert a.gainprm[0] == pytest.approx(s.kp)
        assert a.biasprm[1] == pytest.approx(-s.kp) and a.biasprm[2] == pytest.approx(0.0)
        damp = model.actuator(f"{name}_damp")  # kv (qd_cmd - qd)
        assert damp.gainprm[0] == pytest.approx(s.kv) and damp.biasprm[2] == pytest.approx(-s.kv)
        assert damp.biasprm[1] == pytest.approx(0.0)
        frc = model.jnt_actfrcrange[model.joint(name).id]
        np.testing.assert_allclose(frc, [-s.torque_limit, s.torque_limit])
        np.testing.assert_allclose(a.forcerange, [-s.torque_limit, s.torque_limit])
        assert a.forcelimited[0] == 1
        assert a.dyntype[0] == mujoco.mjtDyn.mjDYN_FILTEREXACT
        assert a.dynprm[0] == pytest.approx(s.time_constant)
        assert model.joint(name).armature[0] == pytest.approx(s.armature)
    assert model.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    assert model.opt.timestep == pytest.approx(0.0005)
    assert compile_model(P, physics_dt=0.001).opt.timestep == pytest.approx(0.001)


def test_kinematic_dimensions(model: mujoco.MjModel) -> None:
    d = forward(model)
    ub = d.xpos[model.body("upper_body").id]
    assert ub[2] == pytest.approx(standing_height(P))
    np.testing.assert_allclose(d.xpos[model.body("pelvis").id], ub)
    for side, sgn in (("l", 1.0), ("r", -1.0)):
        hip = ub + [0.0, sgn * P.hip_spacing / 2, -P.pelvis_to_hip]
        for body in ("hip_yaw_link", "hip_roll_link", "thigh"):
            np.testing.assert_allclose(d.xpos[model.body(f"{side}_{body}").id], hip, atol=1e-12)
        knee = hip - [0, 0, P.thigh_length]
        np.testing.assert_allclose(d.xpos[model.body(f"{side}_shank").id], knee, atol=1e-12)
        ankle = knee - [0, 0, P.shank_length]
        for body in ("ankle_link", "foot"):
            np.testing.assert_allclose(d.xpos[model.body(f"{side}_{body}").id], ankle, atol=1e-12)
        assert ankle[2] == pytest.approx(P.ankle_height)
        toe = ankle + [P.sole_length - P.heel_back - P.toe_length, 0, -P.ankle_height]
        np.testing.assert_allclose(d.xpos[model.body(f"{side}_toe").id], toe, atol=1e-12)
        # the two sole boxes: x from -heel_back to sole_length - heel_back, bottom at z = 0
        heel, toe_g = (model.geom(g).id for g in sole_geom_names(side))
        x_lo = d.geom_xpos[heel, 0] - model.geom_size[heel, 0] - ankle[0]
        x_mid = d.geom_xpos[heel, 0] + model.geom_size[heel, 0] - ankle[0]
        x_hi = d.geom_xpos[toe_g, 0] + model.geom_size[toe_g, 0] - ankle[0]
        assert x_lo == pytest.approx(-P.heel_back)
        assert x_mid == pytest.approx(P.sole_length - P.heel_back - P.toe_length)
        assert x_hi == pytest.approx(P.sole_length - P.heel_back)
        for g in (heel, toe_g):
            assert d.geom_xpos[g, 2] - model.geom_size[g, 2] == pytest.approx(0.0, abs=1e-12)
            assert 2 * model.geom_size[g, 1] == pytest.approx(P.sole_width)
            assert 2 * model.geom_size[g, 2] == pytest.approx(P.sole_thickness)
        ft = d.site_xpos[model.site(f"{side}_ft").id]
        np.testing.assert_allclose(ft, [ankle[0], ankle[1], P.ft_sensor_height], atol=1e-12)
        assert model.site(f"{side}_ft").bodyid[0] == model.body(f"{side}_foot").id
    imu = d.site_xpos[model.site("imu").id]
    np.testing.assert_allclose(imu, ub + [0, 0, P.imu_height], atol=1e-12)
    assert model.site("imu").bodyid[0] == model.body("upper_body").id


def _axis_angle(r: np.ndarray) -> tuple[np.ndarray, float]:
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, r.reshape(9))
    angle = 2 * math.acos(min(1.0, abs(quat[0])))
    axis = np.sign(quat[0]) * quat[1:] / max(np.linalg.norm(quat[1:]), 1e-12)
    return axis, angle


def test_joint_axes_are_right_handed_about_params_axes(model: mujoco.MjModel) -> None:
    d0 = forward(model)
    unit = {"x": [1.0, 0, 0], "y": [0, 1.0, 0], "z": [0, 0, 1.0]}
    for i, name in enumerate(JOINT_NAMES):
        q = np.zeros(24)
        q[i] = 0.2
        d1 = forward(model, q)
        body = model.jnt_bodyid[model.joint(name).id]
        r_rel = d0.xmat[body].reshape(3, 3).T @ d1.xmat[body].reshape(3, 3)
        axis, angle = _axis_angle(r_rel)
        assert angle == pytest.approx(0.2, abs=1e-9), name
        np.testing.assert_allclose(axis, unit[JOINT_AXIS[base_joint(name)]], atol=1e-9)


def test_joint_sign_conventions(model: mujoco.MjModel) -> None:
    def pos(q: dict[str, float], body: str) -> np.ndarray:
        vec = np.zeros(24)
        for k, v in q.items():
            vec[JOINT_NAMES.index(k)] = v
        d = forward(model, vec)
        return d.xpos[model.body(body).id].copy()

    zero = pos({}, "l_foot")
    assert pos({"l_knee": 0.3}, "l_foot")[0] < zero[0] - 0.1  # knee flexion: foot backwards
    assert pos({"l_hip_pitch": -0.3}, "l_foot")[0] > zero[0] + 0.2  # hip flexion: forward
    assert pos({"l_hip_roll": 0.2}, "l_foot")[1] > zero[1] + 0.1  # left roll +: outwards
    assert pos({"r_hip_roll": -0.2}, "r_foot")[1] < -P.hip_spacing / 2 - 0.1  # mirrored
    toe0 = pos({}, "l_toe")
    assert pos({"l_ankle_pitch": -0.3}, "l_toe")[2] > toe0[2] + 0.02  # dorsiflexion: toes up
    assert pos({"l_toe": -0.3}, "l_toe")[2] == pytest.approx(toe0[2])  # the hinge point
    hand0 = pos({}, "l_forearm")
    assert pos({"l_shoulder_pitch": -0.5}, "l_forearm")[0] > hand0[0] + 0.1  # arm forward


def test_no_self_collision(model: mujoco.MjModel) -> None:
    q = np.zeros(24)
    q[JOINT_NAMES.index("l_hip_roll")] = -0.35  # legs crossed
    q[JOINT_NAMES.index("r_hip_roll")] = 0.35
    q[JOINT_NAMES.index("l_shoulder_roll")] = -0.02  # arms into the trunk
    q[JOINT_NAMES.index("r_shoulder_roll")] = 0.02
    d = mujoco.MjData(model)
    d.qpos[2] = 2.0  # in the air
    d.qpos[7:] = q
    mujoco.mj_forward(model, d)
    g1, g2 = model.geom("l_thigh_geom").id, model.geom("r_thigh_geom").id
    assert mujoco.mj_geomDistance(model, d, g1, g2, 1.0, None) < -0.01  # they do overlap
    assert d.ncon == 0
    # and the robot does collide with the world
    d.qpos[2] = standing_height(P) - 0.001
    d.qpos[7:] = 0.0
    mujoco.mj_forward(model, d)
    assert d.ncon > 0


def test_only_soles_touch_when_standing(model: mujoco.MjModel) -> None:
    d = mujoco.MjData(model)
    pos, quat, q = standing_pose(P, knee=0.4)
    d.qpos[:3], d.qpos[3:7], d.qpos[7:] = pos - [0, 0, 0.0005], quat, q
    mujoco.mj_forward(model, d)
    soles = {model.geom(g).id for s in "lr" for g in sole_geom_names(s)}
    assert d.ncon >= 8
    for g1, g2 in d.contact.geom:
        assert {int(g1), int(g2)} - soles == {model.geom("ground").id}
        assert int(g1) in soles or int(g2) in soles


def test_sensors_and_slices(model: mujoco.MjModel) -> None:
    sl = sensor_slices(model)
    assert len(sl) == model.nsensor
    dims = {"l_ft_force": 3, "r_ft_torque": 3, "l_heel_touch": 1, "r_toe_touch": 1}
    dims |= {"imu_quat": 4, "imu_gyro": 3, "imu_accel": 3}
    for name, dim in dims.items():
        assert sl[name].stop - sl[name].start == dim
    q = joint_slice(model, "q")
    qd = joint_slice(model, "qd")
    assert q.stop - q.start == 24 and qd.stop - qd.start == 24
    sensor = model.sensor(f"q_{JOINT_NAMES[3]}")
    assert sensor.objid[0] == model.joint(JOINT_NAMES[3]).id
    assert model.sensor("l_toe_touch").type[0] == mujoco.mjtSensor.mjSENS_TOUCH
    touch_site = model.site("l_toe_touch")
    assert touch_site.bodyid[0] == model.body("l_toe").id
    assert model.site("l_heel_touch").bodyid[0] == model.body("l_foot").id


def test_build_mjcf_is_generated_xml() -> None:
    text = build_mjcf(P, physics_dt=0.001)
    root = ET.fromstring(text)
    assert root.tag == "mujoco"
    option = root.find("option")
    assert option is not None and float(option.attrib["timestep"]) == pytest.approx(0.001)
    assert len(root.findall("./actuator/position")) == 24
    # a parameter change goes through to the model
    m = compile_model(RobotParams(thigh_length=0.5, mass_thigh=6.0))
    d = forward(m)
    knee = d.xpos[m.body("l_shank").id][2] - d.xpos[m.body("l_thigh").id][2]
    assert knee == pytest.approx(-0.5)
    assert mujoco.mj_getTotalmass(m) == pytest.approx(P.total_mass + 2.0)


def test_describe_is_json(model: mujoco.MjModel) -> None:
    d = describe(model)
    text = json.dumps(d)
    assert "l_knee" in text
    assert [j["name"] for j in d["joints"]] == list(JOINT_NAMES)
    for j in d["joints"]:
        assert 3.0 < j["servo_hz"] < 60.0


@pytest.mark.parametrize(("knee", "ground"), [(0.0, 0.0), (0.3, 0.0), (0.6, 0.12)])
def test_standing_pose_feet_flat_under_hips(knee: float, ground: float) -> None:
    m = compile_model(P)
    d = mujoco.MjData(m)
    pos, quat, q = standing_pose(P, knee=knee, ground=ground)
    d.qpos[:3], d.qpos[3:7], d.qpos[7:] = pos, quat, q
    mujoco.mj_forward(m, d)
    for side in "lr":
        foot = m.body(f"{side}_foot").id
        np.testing.assert_allclose(d.xmat[foot], np.eye(3).reshape(9), atol=1e-12)
        hip = d.xpos[m.body(f"{side}_thigh").id]
        assert d.xpos[foot][0] == pytest.approx(hip[0], abs=1e-12)
        for g in sole_geom_names(side):
            gid = m.geom(g).id
            assert d.geom_xpos[gid, 2] - m.geom_size[gid, 2] == pytest.approx(ground, abs=1e-12)
    zmin, _ = geom_height_extent(m, d)
    assert zmin == pytest.approx(ground, abs=1e-9)
    assert q[JOINT_NAMES.index("l_knee")] == pytest.approx(knee)
