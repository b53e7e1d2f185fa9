"""Sensor records: signs and units of the F/T sensors, sole switches and IMU; noise."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import QUIET, P, contact_cop, hold, make_sim, ramp

from eventwalk.config import SimConfig
from eventwalk.robot.model import standing_pose
from eventwalk.robot.params import JOINT_NAMES
from eventwalk.sim.simulator import Simulator

G = 9.81
M_BELOW = P.mass_foot + P.mass_toe  # under each F/T sensor


def _q(**angles: float) -> np.ndarray:
    _, _, q = standing_pose(P, knee=0.3)
    for k, v in angles.items():
        q[JOINT_NAMES.index(k)] += v
    return q


def test_ft_force_is_weight_above_sensors_pushing_up() -> None:
    sim = make_sim()
    r = hold(sim, _q(), 0.5)
    fz = r.ft_left.force[2] + r.ft_right.force[2]
    assert fz == pytest.approx((P.total_mass - 2 * M_BELOW) * G, rel=2e-3)
    assert r.ft_left.force[2] == pytest.approx(fz / 2, rel=0.02)
    for w in (r.ft_left, r.ft_right):
        assert abs(w.force[0]) < 5.0 and abs(w.force[1]) < 5.0
        assert abs(w.torque[2]) < 0.5


def _ground_cop_from_ft(
    sim: Simulator, side: str, force: np.ndarray, torque: np.ndarray
) -> np.ndarray:
    """CoP in the world from the F/T reading in records.py's convention (foot flat)."""
    m, d = sim.model, sim.data
    foot = m.body(f"{side}_foot").id
    site = d.site_xpos[m.site(f"{side}_ft").id]
    # the reading is ground reaction + weight of the foot below the sensor (foot at rest):
    # remove the weight to get the ground reaction about the sensor point
    mass = float(m.body_subtreemass[foot])
    r_c = d.subtree_com[foot] - site
    f_g = force + [0.0, 0.0, mass * G]
    t_g = torque - np.cross(r_c, [0.0, 0.0, -mass * G])
    h = P.ft_sensor_height
    x = -(t_g[1] + h * f_g[0]) / f_g[2]
    y = (t_g[0] - h * f_g[1]) / f_g[2]
    return site + [x, y, -h]


@pytest.mark.parametrize(
    ("lean", "angles"),
    [
        ("forward", {"l_ankle_pitch": -0.05, "r_ankle_pitch": -0.05}),
        ("backward", {"l_ankle_pitch": 0.03, "r_ankle_pitch": 0.03}),
        (
            "left",
            {"l_hip_roll": -0.06, "r_hip_roll": -0.06, "l_ankle_roll": 0.06, "r_ankle_roll": 0.06},
        ),
    ],
)
def test_ft_torque_gives_the_contact_centre_of_pressure(
    lean: str, angles: dict[str, float]
) -> None:
    sim = make_sim()
    hold(sim, _q(), 0.5)
    ramp(sim, _q(), _q(**angles), 1.0)
    r = hold(sim, _q(**angles), 1.5)
    for side, w in (("l", r.ft_left), ("r", r.ft_right)):
        cop_true, fn = contact_cop(sim, side)
        assert fn > 100.0
        cop = _ground_cop_from_ft(sim, side, w.force, w.torque)
        np.testing.assert_allclose(cop[:2], cop_true[:2], atol=2e-3)
        ankle = sim.data.xpos[sim.model.body(f"{side}_foot").id]
        dx, dy = cop_true[0] - ankle[0], cop_true[1] - ankle[1]
        if lean == "forward":
            assert dx > 0.03 and w.torque[1] < -5.0  # load ahead of the sensor: torque_y < 0
        elif lean == "backward":
            assert dx < -0.01 and w.torque[1] > 2.0
        else:
            assert dy > 0.01 and w.torque[0] > 2.0  # load left of the sensor: torque_x > 0
    if lean == "left":
        assert r.ft_left.force[2] > r.ft_right.force[2] + 100.0


def test_sole_switches_on_contact_zero_in_air() -> None:
    sim = make_sim()
    r = hold(sim, _q(), 0.3)
    for s in (r.sole_left, r.sole_right):
        assert s.shape == (2,)
        assert s[0] > 50.0 and s[1] > 5.0
    total = r.sole_left.sum() + r.sole_right.sum()
    assert total == pytest.approx(P.total_mass * G, rel=0.01)  # all the weight, in newtons
    toe_share = [s[1] / s.sum() for s in (r.sole_left, r.sole_right)]
    # lean forward, the CoP past the toe joint: the load moves towards the toes
    lean = _q(l_ankle_pitch=-0.12, r_ankle_pitch=-0.12)
    ramp(sim, _q(), lean, 1.0)
    r = hold(sim, lean, 1.0)
    for before, s in zip(toe_share, (r.sole_left, r.sole_right), strict=True):
        assert s[1] / s.sum() > before + 0.1
    # in the air
    pos, quat, q = standing_pose(P, knee=0.3)
    sim.reset(pos + [0, 0, 0.3], quat, q)
    sim.step()
    r = sim.read_sensors()
    np.testing.assert_array_equal(np.concatenate([r.sole_left, r.sole_right]), 0.0)
    assert np.linalg.norm(r.ft_left.force) < 1.0  # free fall: nothing to carry


def test_imu_at_rest_and_tilted() -> None:
    sim = make_sim()
    r = hold(sim, _q(), 1.0)
    np.testing.assert_allclose(r.imu_quat, [1, 0, 0, 0], atol=2e-3)
    np.testing.assert_allclose(r.imu_accel, [0, 0, G], atol=0.1)  # specific force: +g up
    np.testing.assert_allclose(r.imu_gyro, 0.0, atol=0.02)
    # pitched forward by 0.2 rad in the air, turning about the IMU's y axis
    pos, _, q = standing_pose(P, knee=0.3)
    a = 0.2
    sim.reset(pos + [0, 0, 1.0], [math.cos(a / 2), 0, math.sin(a / 2), 0], q)
    sim.data.qvel[3:6] = [0.0, 0.5, 0.0]  # free joint angular velocity, body frame
    sim.data.qvel[7:] = 0.0
    import mujoco

    mujoco.mj_forward(sim.model, sim.data)
    r = sim.read_sensors()
    np.testing.assert_allclose(r.imu_quat, [math.cos(a / 2), 0, math.sin(a / 2), 0], atol=1e-9)
    np.testing.assert_allclose(r.imu_gyro, [0.0, 0.5, 0.0], atol=1e-6)
    np.testing.assert_allclose(r.imu_accel, 0.0, atol=0.3)  # free fall (plus small centripetal)


def test_encoders_follow_joint_order() -> None:
    sim = make_sim()
    pos, quat, q = standing_pose(P, knee=0.3)
    q[JOINT_NAMES.index("head_pan")] = 0.25
    q[JOINT_NAMES.index("r_elbow")] = -0.4
    sim.reset(pos, quat, q)
    r = sim.read_sensors()
    np.testing.assert_allclose(r.q, q)
    np.testing.assert_array_equal(r.qd, 0.0)
    assert r.t == 0.0


def test_records_do_not_alias_the_simulation() -> None:
    sim = make_sim()
    r1 = sim.read_sensors()
    q1 = r1.q.copy()
    r1.q[:] = 99.0
    hold(sim, _q(), 0.01)
    r2 = sim.read_sensors()
    assert not np.shares_memory(r1.q, r2.q)
    assert np.all(r2.q < 10.0) and np.all(q1 < 10.0)


def _reads(seed: int, n: int, sim_cfg: SimConfig) -> list[np.ndarray]:
    sim = make_sim(sim_cfg, seed=seed)
    out = []
    for _ in range(n):
        sim.step()
        r = sim.read_sensors()
        out.append(np.concatenate([r.imu_quat, r.ft_left.force, r.ft_right.torque]))
    return out


def test_noise_is_seeded_and_scaled() -> None:
    cfg = SimConfig(imu_noise_deg=0.5, ft_noise=2.0, ft_torque_noise=0.1)
    a = _reads(1, 600, cfg)
    b = _reads(1, 600, cfg)
    c = _reads(2, 600, cfg)
    clean = _reads(1, 600, QUIET)  # same physics, no noise
    np.testing.assert_array_equal(np.array(a), np.array(b))
    assert not np.array_equal(np.array(a), np.array(c))
    diff = np.array(a) - np.array(clean)
    assert np.std(diff[:, 4:7]) == pytest.approx(2.0, rel=0.1)
    assert np.std(diff[:, 7:10]) == pytest.approx(0.1, rel=0.1)
    # orientation error angle per axis ~ imu_noise_deg (quaternion vector part ~ angle / 2)
    assert np.degrees(2 * np.std(diff[:, 1:4])) == pytest.approx(0.5, rel=0.15)
    np.testing.assert_allclose(np.linalg.norm(np.array(a)[:, :4], axis=1), 1.0, atol=1e-12)


def test_reset_restarts_the_noise() -> None:
    cfg = SimConfig(imu_noise_deg=0.5, ft_noise=2.0)
    sim = make_sim(cfg, seed=3)
    first = [sim.read_sensors().ft_left.force.copy() for _ in range(3)]
    sim.reset_standing()
    again = [sim.read_sensors().ft_left.force.copy() for _ in range(3)]
    np.testing.assert_array_equal(np.array(first), np.array(again))
