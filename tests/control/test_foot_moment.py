"""The load split's foot moments (method.md §6, control/foot_moment.py)."""

import pytest
from stabilizer_fixture import NAN2

from eventwalk.config import ControlConfig
from eventwalk.control.foot_moment import clip_cop, desired_foot_moment, measured_foot_moment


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


def test_reference_cop_is_kept_inside_the_sole():
    cfg = ControlConfig(cop_back=0.05, cop_front=0.08, cop_side=0.055)
    foot = (1.0, -0.095)
    # inside: unchanged
    assert clip_cop((1.03, -0.08), foot, cfg) == pytest.approx([1.03, -0.08])
    # the first DSP's ramp starts between the feet: 9.5 cm inside the right foot
    assert clip_cop((1.0, 0.0), foot, cfg) == pytest.approx([1.0, -0.04])
    assert clip_cop((0.9, -0.2), foot, cfg) == pytest.approx([0.95, -0.15])
    assert clip_cop((1.2, -0.095), foot, cfg) == pytest.approx([1.08, -0.095])
