"""The hybrid position/force control laws (method.md §6)."""

import math

import pytest

from eventwalk.config import ControlConfig
from eventwalk.control.stabilizer import (
    XY,
    FootOffsets,
    FootTask,
    Inclination,
    Stabilizer,
    clip_cop,
    desired_foot_moment,
    inclination_moment,
    measured_foot_moment,
)
from eventwalk.types import Side

L, R = Side.LEFT, Side.RIGHT
NAN2 = (math.nan, math.nan)
LEVEL = Inclination(0.0, 0.0, 0.0, 0.0)


def update(
    st: Stabilizer,
    *,
    feet: dict[Side, XY],
    meas: dict[Side, tuple[float, XY]],
    cop_ref: dict[Side, XY],
    load_left: float,
    contact: dict[Side, bool],
    force: dict[Side, bool],
) -> FootOffsets:
    """One cycle with level inclination; ``meas``: each foot's (fz, cop)."""
    shares = {L: load_left, R: 1.0 - load_left}
    tasks = [
        FootTask(force[s], contact[s], shares[s], feet[s], cop_ref[s], meas[s][0], meas[s][1])
        for s in (L, R)
    ]
    return st.update(LEVEL, tasks[0], tasks[1])


def test_inclination_moment_opposes_the_tilt():
    cfg = ControlConfig(incl_kp=100.0, incl_kd=10.0)
    dT = inclination_moment(Inclination(0.01, 0.02, 0.1, -0.1), cfg)
    assert dT == pytest.approx([-100 * 0.01 - 10 * 0.1, -100 * 0.02 + 10 * 0.1])


def test_desired_moment_puts_the_cop_on_the_zmp_reference():
    # a foot carrying all the load with the ZMP 3 cm ahead and 1 cm left of its centre:
    # the ground moment about the foot point is that of the load at the ZMP
    t = desired_foot_moment(1.0, (0.0, 0.0), (0.33, 0.11), (0.3, 0.1), 600.0)
    assert t == pytest.approx([0.01 * 600.0, -0.03 * 600.0])
    # and the measured moment of a CoP there is the same
    m = measured_foot_moment(600.0, (0.33, 0.11), (0.3, 0.1))
    assert m == pytest.approx(t)


def test_measured_moment_of_an_unloaded_foot_is_zero():
    assert measured_foot_moment(0.0, NAN2, (0.0, 0.0)) == (0.0, 0.0)
    assert measured_foot_moment(100.0, NAN2, (0.0, 0.0)) == (0.0, 0.0)


def _step(st: Stabilizer, cop_x: float, fz: float = 600.0, n: int = 1, both: bool = False):
    out = None
    for _ in range(n):
        out = update(
            st, feet={L: (0.0, 0.1), R: (0.0, -0.1)},
            meas={L: (fz, (cop_x, 0.1)), R: (0.0 if not both else fz, (cop_x, -0.1))},
            cop_ref={L: (0.0, 0.1), R: (0.0, -0.1)}, load_left=1.0,
            contact={L: True, R: both}, force={L: True, R: both},
        )  # fmt: skip
    assert out is not None
    return out


def test_heel_loaded_foot_turns_toes_down():
    # CoP 2 cm behind the desired one: the compliant foot yields heel-up (positive pitch),
    # which moves the CoP forward
    st = Stabilizer(ControlConfig(), total_mass=600.0 / 9.81, dt=0.001)
    off = _step(st, cop_x=-0.02, n=10)
    assert off.left.pitch > 0.0
    assert (off.right.roll, off.right.pitch) == pytest.approx([0.0, 0.0])


def test_admittance_returns_to_zero_without_error():
    st = Stabilizer(ControlConfig(torque_tau=0.05), total_mass=600.0 / 9.81, dt=0.001)
    _step(st, cop_x=-0.02, n=50)
    before = st.rot[L][1]
    off = _step(st, cop_x=0.0, n=200)
    assert 0.0 < off.left.pitch < 0.05 * before


def test_force_difference_lowers_the_underloaded_foot():
    # load share 1 on the left, but both feet carry 600 N: the left foot must go down
    st = Stabilizer(ControlConfig(), total_mass=1200.0 / 9.81, dt=0.001)
    off = _step(st, cop_x=0.0, n=20, both=True)
    assert off.left.dz < 0.0 < off.right.dz
    assert off.left.dz == pytest.approx(-off.right.dz)


def test_reference_cop_is_kept_inside_the_sole():
    cfg = ControlConfig(cop_back=0.05, cop_front=0.08, cop_side=0.055)
    foot = (1.0, -0.095)
    # inside: unchanged
    assert clip_cop((1.03, -0.08), foot, cfg) == pytest.approx([1.03, -0.08])
    # the first DSP's ramp starts between the feet: 9.5 cm inside the right foot
    assert clip_cop((1.0, 0.0), foot, cfg) == pytest.approx([1.0, -0.04])
    assert clip_cop((0.9, -0.2), foot, cfg) == pytest.approx([0.95, -0.15])
    assert clip_cop((1.2, -0.095), foot, cfg) == pytest.approx([1.08, -0.095])


def test_unreachable_reference_cop_does_not_wind_up_the_roll():
    # the right foot is asked for a CoP 9.5 cm inside it (beyond its sole) while its CoP
    # is 5 cm inside: the clipped reference (5.5 cm) leaves an error of 0.5 cm, not 4.5 cm
    def roll_after(cfg: ControlConfig) -> float:
        st = Stabilizer(cfg, total_mass=600.0 / 9.81, dt=0.001)
        for _ in range(100):
            update(
                st, feet={L: (0.0, 0.095), R: (0.0, -0.095)},
                meas={L: (300.0, (0.0, 0.095)), R: (300.0, (0.0, -0.095 + 0.05))},
                cop_ref={L: (0.0, 0.095), R: (0.0, 0.0)}, load_left=0.5,
                contact={L: True, R: True}, force={L: True, R: True},
            )  # fmt: skip
        return st.rot[R][0]

    clipped = roll_after(ControlConfig())
    unclipped = roll_after(ControlConfig(cop_side=0.2))
    assert clipped < 0.0  # still pushes the CoP inwards, towards the reference
    assert abs(clipped) < 0.25 * abs(unclipped)


def test_roll_and_pitch_gains_are_separate():
    # CoP 2 cm behind and 1 cm outside the reference
    st = Stabilizer(
        ControlConfig(torque_gain=0.006, torque_gain_roll=0.0), total_mass=600.0 / 9.81,
        dt=0.001,
    )
    update(
        st, feet={L: (0.0, 0.1), R: (0.0, -0.1)},
        meas={L: (600.0, (-0.02, 0.11)), R: (0.0, NAN2)},
        cop_ref={L: (0.0, 0.1), R: (0.0, -0.1)}, load_left=1.0,
        contact={L: True, R: False}, force={L: True, R: False},
    )  # fmt: skip
    assert st.rot[L][0] == 0.0
    assert st.rot[L][1] > 0.0


def test_touchdown_lowers_a_foot_that_takes_load_without_ground():
    # DSP, the load moving to the left foot, which has not found the ground (0 N)
    feet = {L: (0.3, 0.1), R: (0.0, -0.1)}

    def dz_left(cfg: ControlConfig) -> float:
        st = Stabilizer(cfg, total_mass=600.0 / 9.81, dt=0.001)
        off = None
        for k in range(10):
            off = update(
                st, feet=feet, meas={L: (0.0, NAN2), R: (600.0, (0.0, -0.1))},
                cop_ref=feet, load_left=0.01 * k,
                contact={L: False, R: True}, force={L: True, R: True},
            )  # fmt: skip
        assert off is not None
        return off.left.dz

    slow = dz_left(ControlConfig(touchdown_speed=0.0))
    fast = dz_left(ControlConfig(touchdown_speed=0.1))
    assert fast < slow < 0.0
    # about 9 cycles at 0.1 m/s on top (the first cycle has no rising share yet)
    assert slow - fast == pytest.approx(0.5 * 9 * 0.1e-3, rel=0.05)


@pytest.mark.parametrize("swing_yield", [True, False])
def test_early_touching_swing_foot_yields_only_with_the_impact_modes(swing_yield: bool):
    # SSP on the left; the position-controlled right swing foot touches with 200 N
    feet = {L: (0.0, 0.1), R: (0.3, -0.1)}
    st = Stabilizer(ControlConfig(), 600.0 / 9.81, 0.001, swing_yield=swing_yield)
    off = None
    for _ in range(10):
        off = update(
            st, feet=feet, meas={L: (400.0, (0.0, 0.1)), R: (200.0, (0.3, -0.1))},
            cop_ref=feet, load_left=1.0,
            contact={L: True, R: True}, force={L: True, R: False},
        )  # fmt: skip
    assert off is not None
    if swing_yield:  # lifted by K_S F dt per cycle (less the small release)
        assert off.right.dz == pytest.approx(10 * 3e-3 * 200.0 * 1e-3, rel=0.05)
    else:  # purely position controlled (the paper's normal mode)
        assert off.right.dz == 0.0
