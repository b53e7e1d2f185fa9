"""Eq. F1: the F/T normal force without the foot's own inertial force."""

import math

import mujoco
import numpy as np
import pytest

from eventwalk.control.foot_inertia import FootInertia, foot_mass_centre
from eventwalk.robot.model import compile_model
from eventwalk.robot.params import JOINT_NAMES, RobotParams
from eventwalk.robot.sensors import sensor_slices
from eventwalk.types import GRAVITY, LEFT, RIGHT

DT = 0.001


@pytest.fixture(scope="module")
def model() -> mujoco.MjModel:
    return compile_model(RobotParams())


def test_the_mass_under_the_sensor_is_foot_and_toe(model: mujoco.MjModel) -> None:
    p = RobotParams()
    for side in (LEFT, RIGHT):
        m, c = foot_mass_centre(model, side)
        assert m == pytest.approx(p.mass_foot + p.mass_toe)
        assert c[2] < 0.0 and abs(c[1]) < 1e-12  # below the ankle, on the sole's midline


def test_feet_at_rest_need_no_correction(model: mujoco.MjModel) -> None:
    fi = FootInertia(RobotParams(), model, DT)
    q = np.zeros(24)
    out = [fi.update(q, np.array([0.0, 0.0, GRAVITY])) for _ in range(5)]
    assert out[0] == (0.0, 0.0) and out[1] == (0.0, 0.0)  # three cycles are needed
    assert np.allclose(out[2:], 0.0, atol=1e-9)


def _swing(model: mujoco.MjModel, t: float) -> tuple[np.ndarray, float, np.ndarray]:
    """A right leg swung hard (hip, knee and ankle pitch at 4 Hz) under a base held level in
    the air: MuJoCo's own inverse dynamics gives the F/T reading (the record's sign) and the
    IMU's specific force."""
    d = mujoco.MjData(model)
    names = ("r_hip_pitch", "r_knee", "r_ankle_pitch")
    amp, w = (0.1, 0.15, 0.08), 2 * math.pi * 4.0
    for n, a in zip(names, amp, strict=True):
        j = model.joint(n)
        d.qpos[j.qposadr[0]] = a * math.sin(w * t) + (0.6 if n == "r_knee" else 0.0)
        d.qvel[j.dofadr[0]] = a * w * math.cos(w * t)
        d.qacc[j.dofadr[0]] = -a * w * w * math.sin(w * t)
    d.qpos[2] = 1.5
    mujoco.mj_inverse(model, d)
    sl = sensor_slices(model)
    q = np.array([d.qpos[model.joint(n).qposadr[0]] for n in JOINT_NAMES])
    return q, -float(d.sensordata[sl["r_ft_force"]][2]), np.array(d.sensordata[sl["imu_accel"]])


def test_a_swinging_foot_reads_as_a_foot_at_rest(model: mujoco.MjModel) -> None:
    """The raw reading of a foot swung at 4 Hz strays from the hanging foot's ``-m_b g`` by
    over 50 N; with eq. F1 applied as the controller does (this cycle's reading, the second
    difference of the last three) it stays within a tenth of that (the difference's lag of
    one cycle)."""
    fi = FootInertia(RobotParams(), model, DT)
    m_b = foot_mass_centre(model, RIGHT)[0]
    raw, rest = [], []
    for k in range(260):
        q, fz, s = _swing(model, k * DT)
        _, dr = fi.update(q, s)
        if k >= 2:
            raw.append(fz)
            rest.append(fz + dr)
    stray_raw = np.max(np.abs(np.array(raw) + m_b * GRAVITY))
    stray_rest = np.max(np.abs(np.array(rest) + m_b * GRAVITY))
    assert stray_raw > 50.0
    assert stray_rest < 0.1 * stray_raw
