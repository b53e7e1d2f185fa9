"""The hybrid position/force control laws (method.md §6)."""

import numpy as np
import pytest

from eventwalk.config import ControlConfig
from eventwalk.control.stabilizer import (
    FootMeasurement,
    Stabilizer,
    desired_foot_moment,
    inclination_moment,
    measured_foot_moment,
)


def test_inclination_moment_opposes_the_tilt():
    cfg = ControlConfig(incl_kp=100.0, incl_kd=10.0)
    dT = inclination_moment(roll=0.01, pitch=0.02, roll_rate=0.1, pitch_rate=-0.1, cfg=cfg)
    assert dT == pytest.approx([-100 * 0.01 - 10 * 0.1, -100 * 0.02 + 10 * 0.1])


def test_desired_moment_puts_the_cop_on_the_zmp_reference():
    # a foot carrying all the load with the ZMP 3 cm ahead and 1 cm left of its centre:
    # the ground moment about the foot point is that of the load at the ZMP
    t = desired_foot_moment(1.0, np.zeros(2), np.array([0.33, 0.11]), np.array([0.3, 0.1]), 600.0)
    assert t == pytest.approx([0.01 * 600.0, -0.03 * 600.0])
    # and the measured moment of a CoP there is the same
    m = measured_foot_moment(FootMeasurement(600.0, np.array([0.33, 0.11])), np.array([0.3, 0.1]))
    assert m == pytest.approx(t)


def test_measured_moment_of_an_unloaded_foot_is_zero():
    m = measured_foot_moment(FootMeasurement(0.0, np.array([np.nan, np.nan])), np.zeros(2))
    assert m == pytest.approx([0.0, 0.0])


def _step(st: Stabilizer, cop_x: float, fz: float = 600.0, n: int = 1, both: bool = False):
    feet = {"l": np.array([0.0, 0.1]), "r": np.array([0.0, -0.1])}
    meas = {
        "l": FootMeasurement(fz, np.array([cop_x, 0.1])),
        "r": FootMeasurement(0.0 if not both else fz, np.array([cop_x, -0.1])),
    }
    out = None
    for _ in range(n):
        out = st.update(
            roll=0.0, pitch=0.0, roll_rate=0.0, pitch_rate=0.0,
            cop_ref={"l": np.array([0.0, 0.1]), "r": np.array([0.0, -0.1])}, load_left=1.0,
            contact={"l": True, "r": both}, force_controlled={"l": True, "r": both},
            feet_xy=feet, meas=meas,
        )
    return out


def test_heel_loaded_foot_turns_toes_down():
    # CoP 2 cm behind the desired one: the compliant foot yields heel-up (positive pitch),
    # which moves the CoP forward
    st = Stabilizer(ControlConfig(), total_mass=600.0 / 9.81, dt=0.001)
    off = _step(st, cop_x=-0.02, n=10)
    assert off.rot_left[1] > 0.0
    assert off.rot_right == pytest.approx([0.0, 0.0])


def test_admittance_returns_to_zero_without_error():
    st = Stabilizer(ControlConfig(torque_tau=0.05), total_mass=600.0 / 9.81, dt=0.001)
    _step(st, cop_x=-0.02, n=50)
    before = st.rot["l"][1]
    off = _step(st, cop_x=0.0, n=200)
    assert 0.0 < off.rot_left[1] < 0.05 * before


def test_force_difference_lowers_the_underloaded_foot():
    # load share 1 on the left, but both feet carry 600 N: the left foot must go down
    st = Stabilizer(ControlConfig(), total_mass=1200.0 / 9.81, dt=0.001)
    off = _step(st, cop_x=0.0, n=20, both=True)
    assert off.dz_left < 0.0 < off.dz_right
    assert off.dz_left == pytest.approx(-off.dz_right)
