"""The hybrid position/force control laws (method.md §6)."""

import numpy as np
import pytest

from eventwalk.config import ControlConfig
from eventwalk.control.stabilizer import (
    FootMeasurement,
    Stabilizer,
    clip_cop,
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


def test_reference_cop_is_kept_inside_the_sole():
    cfg = ControlConfig(cop_back=0.05, cop_front=0.08, cop_side=0.055)
    foot = np.array([1.0, -0.095])
    # inside: unchanged
    assert clip_cop(np.array([1.03, -0.08]), foot, cfg) == pytest.approx([1.03, -0.08])
    # the first DSP's ramp starts between the feet: 9.5 cm inside the right foot
    assert clip_cop(np.array([1.0, 0.0]), foot, cfg) == pytest.approx([1.0, -0.04])
    assert clip_cop(np.array([0.9, -0.2]), foot, cfg) == pytest.approx([0.95, -0.15])
    assert clip_cop(np.array([1.2, -0.095]), foot, cfg) == pytest.approx([1.08, -0.095])


def test_unreachable_reference_cop_does_not_wind_up_the_roll():
    # the right foot is asked for a CoP 9.5 cm inside it (beyond its sole) while its CoP
    # is 5 cm inside: the clipped reference (5.5 cm) leaves an error of 0.5 cm, not 4.5 cm
    feet = {"l": np.array([0.0, 0.095]), "r": np.array([0.0, -0.095])}
    meas = {
        "l": FootMeasurement(300.0, np.array([0.0, 0.095])),
        "r": FootMeasurement(300.0, np.array([0.0, -0.095 + 0.05])),
    }

    def roll_after(cfg: ControlConfig) -> float:
        st = Stabilizer(cfg, total_mass=600.0 / 9.81, dt=0.001)
        for _ in range(100):
            st.update(
                roll=0.0, pitch=0.0, roll_rate=0.0, pitch_rate=0.0,
                cop_ref={"l": np.array([0.0, 0.095]), "r": np.array([0.0, 0.0])},
                load_left=0.5, contact={"l": True, "r": True},
                force_controlled={"l": True, "r": True}, feet_xy=feet, meas=meas,
            )
        return float(st.rot["r"][0])

    clipped = roll_after(ControlConfig())
    unclipped = roll_after(ControlConfig(cop_side=0.2))
    assert clipped < 0.0  # still pushes the CoP inwards, towards the reference
    assert abs(clipped) < 0.25 * abs(unclipped)


def test_roll_and_pitch_gains_are_separate():
    feet = {"l": np.array([0.0, 0.1]), "r": np.array([0.0, -0.1])}
    # CoP 2 cm behind and 1 cm outside the reference
    meas = {
        "l": FootMeasurement(600.0, np.array([-0.02, 0.11])),
        "r": FootMeasurement(0.0, np.array([np.nan, np.nan])),
    }
    st = Stabilizer(
        ControlConfig(torque_gain=0.006, torque_gain_roll=0.0), total_mass=600.0 / 9.81,
        dt=0.001,
    )
    st.update(
        roll=0.0, pitch=0.0, roll_rate=0.0, pitch_rate=0.0,
        cop_ref={"l": np.array([0.0, 0.1]), "r": np.array([0.0, -0.1])}, load_left=1.0,
        contact={"l": True, "r": False}, force_controlled={"l": True, "r": False},
        feet_xy=feet, meas=meas,
    )
    assert st.rot["l"][0] == 0.0
    assert st.rot["l"][1] > 0.0


def test_touchdown_lowers_a_foot_that_takes_load_without_ground():
    # DSP, the load moving to the left foot, which has not found the ground (0 N)
    feet = {"l": np.array([0.3, 0.1]), "r": np.array([0.0, -0.1])}
    meas = {
        "l": FootMeasurement(0.0, np.array([np.nan, np.nan])),
        "r": FootMeasurement(600.0, np.array([0.0, -0.1])),
    }

    def dz_left(cfg: ControlConfig) -> float:
        st = Stabilizer(cfg, total_mass=600.0 / 9.81, dt=0.001)
        off = None
        for k in range(10):
            off = st.update(
                roll=0.0, pitch=0.0, roll_rate=0.0, pitch_rate=0.0,
                cop_ref={"l": feet["l"], "r": feet["r"]}, load_left=0.01 * k,
                contact={"l": False, "r": True}, force_controlled={"l": True, "r": True},
                feet_xy=feet, meas=meas,
            )
        assert off is not None
        return off.dz_left

    slow = dz_left(ControlConfig(touchdown_speed=0.0))
    fast = dz_left(ControlConfig(touchdown_speed=0.1))
    assert fast < slow < 0.0
    # about 9 cycles at 0.1 m/s on top (the first cycle has no rising share yet)
    assert slow - fast == pytest.approx(0.5 * 9 * 0.1e-3, rel=0.05)


@pytest.mark.parametrize("swing_yield", [True, False])
def test_early_touching_swing_foot_yields_only_with_the_impact_modes(swing_yield: bool):
    # SSP on the left; the position-controlled right swing foot touches with 200 N
    feet = {"l": np.array([0.0, 0.1]), "r": np.array([0.3, -0.1])}
    meas = {
        "l": FootMeasurement(400.0, np.array([0.0, 0.1])),
        "r": FootMeasurement(200.0, np.array([0.3, -0.1])),
    }
    st = Stabilizer(ControlConfig(), 600.0 / 9.81, 0.001, swing_yield=swing_yield)
    off = None
    for _ in range(10):
        off = st.update(
            roll=0.0, pitch=0.0, roll_rate=0.0, pitch_rate=0.0,
            cop_ref={"l": feet["l"], "r": feet["r"]}, load_left=1.0,
            contact={"l": True, "r": True}, force_controlled={"l": True, "r": False},
            feet_xy=feet, meas=meas,
        )
    assert off is not None
    if swing_yield:  # lifted by K_S F dt per cycle (less the small release)
        assert off.dz_right == pytest.approx(10 * 3e-3 * 200.0 * 1e-3, rel=0.05)
    else:  # purely position controlled (the paper's normal mode)
        assert off.dz_right == 0.0
