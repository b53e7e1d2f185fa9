"""The stabilizer (method.md §6): the inclination control and the DCM feedback's moment;
the load split and the admittance laws have their own tests (test_foot_moment.py,
test_foot_admittance.py)."""

import pytest
from stabilizer_fixture import LEVEL, NAN2, OPEN, SOLE

from eventwalk.config import ControlConfig
from eventwalk.control.stabilizer import FootTask, Inclination, Stabilizer, inclination_moment


def test_inclination_moment_opposes_the_tilt():
    cfg = ControlConfig(incl_kp=100.0, incl_kd=10.0)
    dT = inclination_moment(Inclination(0.01, 0.02, 0.1, -0.1), cfg)
    assert dT == pytest.approx([-100 * 0.01 - 10 * 0.1, -100 * 0.02 + 10 * 0.1])


def test_zmp_shift_moves_the_desired_cop():
    # eq. (X3): a ZMP shift of 2 cm forward asks for the CoP 2 cm ahead: a foot whose CoP
    # is on its old reference now presses too much on its heel and turns toes down
    st = Stabilizer(ControlConfig(), total_mass=600.0 / 9.81, dt=0.001)
    task = FootTask(True, True, 1.0, (0.0, 0.1), (0.0, 0.1), 600.0, (0.0, 0.1), SOLE)
    idle = FootTask(False, False, 0.0, (0.0, -0.1), (0.0, -0.1), 0.0, NAN2, OPEN)
    off = st.update(LEVEL, task, idle, (0.02, 0.0))
    assert off.left.pitch > 0.0 and off.left.roll == pytest.approx(0.0)
    # the same as a CoP 2 cm behind the reference without the shift
    ref = Stabilizer(ControlConfig(), total_mass=600.0 / 9.81, dt=0.001)
    behind = task._replace(cop=(-0.02, 0.1))
    assert ref.update(LEVEL, behind, idle).left.pitch == pytest.approx(off.left.pitch)
    # sideways: a shift to the left rolls the foot the way a CoP right of it would
    st2 = Stabilizer(ControlConfig(), total_mass=600.0 / 9.81, dt=0.001)
    side = st2.update(LEVEL, task, idle, (0.0, 0.02))
    ref2 = Stabilizer(ControlConfig(), total_mass=600.0 / 9.81, dt=0.001)
    right = ref2.update(LEVEL, task._replace(cop=(0.0, 0.08)), idle)
    assert side.left.roll == pytest.approx(right.left.roll) and side.left.roll != 0.0
