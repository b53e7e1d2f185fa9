"""Simulator: reset, stepping, standing still, failure detection, ground truth."""

from __future__ import annotations

import math
from pathlib import Path

import mujoco
import numpy as np
import pytest
from conftest import QUIET, P, hold, make_sim

from eventwalk.config import SimConfig
from eventwalk.records import CommandRecord
from eventwalk.robot.bodies import sole_geom_names
from eventwalk.robot.model import standing_pose
from eventwalk.robot.params import JOINT_NAMES
from eventwalk.sim.simulator import SimulationDiverged, mat_to_rpy, surface_height_at
from eventwalk.sim.terrain_types import Box


def _quat_about(axis: str, angle: float) -> np.ndarray:
    q = np.zeros(4)
    q[0] = math.cos(angle / 2)
    q["xyz".index(axis) + 1] = math.sin(angle / 2)
    return q


def test_reset_sets_state_and_servos_still() -> None:
    sim = make_sim()
    pos, quat, q = standing_pose(P, knee=0.4)
    q[JOINT_NAMES.index("l_elbow")] = -0.3
    sim.reset(pos + [0.1, 0.2, 0.0], _quat_about("z", 0.3), q)
    d = sim.data
    np.testing.assert_allclose(d.qpos[:3], pos + [0.1, 0.2, 0.0])
    np.testing.assert_allclose(d.qpos[3:7], _quat_about("z", 0.3))
    np.testing.assert_allclose(d.qpos[7:], q)
    np.testing.assert_array_equal(d.qvel, 0.0)
    np.testing.assert_allclose(d.ctrl[:24], q)
    np.testing.assert_allclose(d.ctrl[24:], 0.0)  # no velocity feedforward
    np.testing.assert_allclose(d.act, q)  # the motor-lag filters start at the command
    assert sim.time == 0.0 and sim.start_height == pytest.approx(pos[2])
    # a command out of the hardware range is clipped, not passed to the filter
    q[JOINT_NAMES.index("l_knee")] = 3.0
    sim.reset(pos, quat, q)
    assert d.act[JOINT_NAMES.index("l_knee")] == pytest.approx(P.hardware_range("l_knee")[1])
    with pytest.raises(ValueError, match="non-finite"):
        sim.reset(pos, quat, np.full(24, np.nan))


def test_step_is_one_control_cycle() -> None:
    sim = make_sim(SimConfig(control_dt=0.001, physics_substeps=2))
    assert sim.model.opt.timestep == pytest.approx(0.0005)
    for _ in range(10):
        sim.step()
    assert sim.time == pytest.approx(0.010)
    assert sim.read_sensors().t == pytest.approx(0.010)
    sim4 = make_sim(SimConfig(control_dt=0.002, physics_substeps=4))
    sim4.step()
    assert sim4.time == pytest.approx(0.002) and sim4.model.opt.timestep == pytest.approx(0.0005)


def test_apply_moves_a_joint_through_the_servo() -> None:
    sim = make_sim()
    _, _, q = standing_pose(P, knee=0.3)
    target = q.copy()
    i = JOINT_NAMES.index("r_elbow")
    target[i] = -0.5
    r = hold(sim, target, 0.5)
    assert r.q[i] == pytest.approx(-0.5, abs=0.02)
    np.testing.assert_allclose(sim.data.ctrl[:24], target)
    np.testing.assert_allclose(sim.data.ctrl[24:], 0.0)


def test_stands_still_for_two_seconds() -> None:
    sim = make_sim()
    start = sim.truth()
    _, _, q = standing_pose(P, knee=0.3)
    hold(sim, q, 2.0)
    end = sim.truth()
    assert sim.time == pytest.approx(2.0)
    assert np.linalg.norm(end.base_pos - start.base_pos) < 0.005
    assert np.abs(end.base_rpy[:2]).max() < math.radians(0.5)
    assert np.linalg.norm(end.foot_left[:2] - start.foot_left[:2]) < 0.001  # no sliding
    assert np.abs(sim.data.qvel).max() < 0.05
    # only the soles touch the ground, and they sink less than 2 mm
    m, d = sim.model, sim.data
    soles = {m.geom(g).id for s in "lr" for g in sole_geom_names(s)}
    assert d.ncon >= 8
    assert len(d.contact) == d.ncon  # check() reads d.contact's pairs without a slice
    assert {int(g) for pair in d.contact.geom for g in pair} - soles == {m.geom("ground").id}
    for g in soles:
        bottom = d.geom_xpos[g, 2] - m.geom_size[g, 2]
        assert -0.002 < bottom < 0.0


def test_stands_on_a_platform() -> None:
    box = Box((-1.0, -0.6, 0.0), (0.9, 0.6, 0.1))
    sim = make_sim(terrain_boxes=(box,))
    assert surface_height_at((box,), 0.0, 0.0) == pytest.approx(0.1)
    assert sim.start_height == pytest.approx(standing_pose(P, knee=0.3, ground=0.1)[0][2])
    _, _, q = standing_pose(P, knee=0.3)
    hold(sim, q, 0.5)
    assert sim.truth().foot_left[2] == pytest.approx(0.1 + P.ankle_height, abs=0.002)


def test_fall_detected_when_dropped_tilted() -> None:
    sim = make_sim()
    pos, _, q = standing_pose(P, knee=0.3)
    sim.reset(pos + [0, 0, 0.2], _quat_about("x", math.radians(25)), q)
    assert sim.check() is None
    cmd = CommandRecord(q_des=q)
    reason = None
    for _ in range(3000):
        sim.apply(cmd)
        sim.step()
        reason = sim.check()
        if reason:
            break
    assert reason is not None and reason.startswith("fell:"), reason
    assert sim.time < 3.0


def test_fall_reasons() -> None:
    sim = make_sim()
    pos, _, q = standing_pose(P, knee=0.3)
    # tilted past 45 deg (in the air, no contact yet)
    sim.reset(pos + [0, 0, 1.0], _quat_about("y", math.radians(50)), q)
    reason = sim.check()
    assert reason is not None and reason.startswith("fell: upper body tilted 50 deg"), reason
    sim.reset(pos + [0, 0, 1.0], _quat_about("y", math.radians(40)), q)
    assert sim.check() is None
    # lying on the ground: the trunk touches it
    sim.reset([0.0, 0.0, 0.10], _quat_about("y", math.radians(90)), q)  # trunk: 0.11 thick
    reason = sim.check()
    assert reason is not None and "touches the ground" in reason, reason
    # the upper body below half its start height
    sim.reset_standing()
    sim.data.qpos[2] = 0.45 * sim.start_height
    reason = sim.check()
    assert reason is not None and "below half its start height" in reason, reason


def test_non_finite_command_is_divergence() -> None:
    sim = make_sim()
    q = sim.read_sensors().q
    bad = q.copy()
    bad[JOINT_NAMES.index("r_knee")] = np.nan
    sim.apply(CommandRecord(q_des=bad))
    reason = sim.check()
    assert reason == "diverged: non-finite joint command for r_knee"
    assert not np.isnan(sim.data.ctrl).any()
    with pytest.raises(SimulationDiverged, match="r_knee"):
        sim.step()
    sim.reset_standing()
    assert sim.check() is None
    sim.apply(CommandRecord(q_des=np.zeros(5)))
    assert (sim.check() or "").startswith("diverged: joint command of shape")


def test_nan_and_runaway_state_are_divergence(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)  # MuJoCo writes its warnings to ./MUJOCO_LOG.TXT
    sim = make_sim()
    sim.data.qvel[10] = np.nan
    assert (sim.check() or "").startswith("diverged: |qvel|")
    sim.step()  # MuJoCo notices the bad velocity, warns and resets its state
    reason = sim.check()
    assert reason is not None and reason.startswith("diverged: MuJoCo warning mjWARN_BAD"), reason
    sim.reset_standing()
    assert sim.check() is None
    sim.data.qvel[6] = 5e3
    assert (sim.check() or "").startswith("diverged: |qvel| = 5e+03")
    sim.reset_standing()
    sim.data.qpos[0] = np.inf
    assert (sim.check() or "").startswith("diverged: |qpos|")


def test_truth_is_consistent() -> None:
    sim = make_sim()
    _, _, q = standing_pose(P, knee=0.3)
    hold(sim, q, 0.3)
    t = sim.truth()
    assert t.t == pytest.approx(0.3)
    assert t.com[2] < t.base_pos[2]  # the legs pull the CoM below the pelvis joint
    assert abs(t.com[0]) < 0.05 and abs(t.com[1]) < 1e-6
    assert t.foot_left[1] == pytest.approx(P.hip_spacing / 2, abs=1e-3)
    assert t.foot_right[1] == pytest.approx(-P.hip_spacing / 2, abs=1e-3)
    np.testing.assert_allclose(t.foot_left_rpy, 0.0, atol=0.01)
    # mat_to_rpy: R = Rz(yaw) Ry(pitch) Rx(roll)
    mat = np.zeros(9)
    quat = np.zeros(4)
    rz, ry, rx = _quat_about("z", 0.3), _quat_about("y", -0.2), _quat_about("x", 0.1)
    tmp = np.zeros(4)
    mujoco.mju_mulQuat(tmp, rz, ry)
    mujoco.mju_mulQuat(quat, tmp, rx)
    mujoco.mju_quat2Mat(mat, quat)
    np.testing.assert_allclose(mat_to_rpy(mat), [0.1, -0.2, 0.3], atol=1e-12)


def test_quiet_config_is_deterministic() -> None:
    a, b = make_sim(QUIET, seed=1), make_sim(QUIET, seed=2)
    _, _, q = standing_pose(P, knee=0.3)
    ra, rb = hold(a, q, 0.05), hold(b, q, 0.05)
    np.testing.assert_array_equal(ra.ft_left.force, rb.ft_left.force)
