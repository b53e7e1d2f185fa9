"""Eqs. (2)-(5): the event phases' timing and ZMP."""

import numpy as np
import pytest

from eventwalk.planning.event_timing import (
    dsp_zmp,
    glide_zmp,
    shortened_dsp,
    shortened_ssp,
    step_delay,
)


def test_impact_shortens_the_ssp_eq2():
    assert shortened_ssp(0.64, 0.1) == pytest.approx(0.54)
    with pytest.raises(ValueError):
        shortened_ssp(0.64, 0.7)


def test_glide_shortens_the_dsp_eq3():
    assert shortened_dsp(0.16, 0.05, 0.001) == pytest.approx(0.11)
    assert shortened_dsp(0.16, 0.30, 0.001) == pytest.approx(0.001)  # t_min binds


def test_steps_shift_only_when_t_min_binds():
    assert step_delay(0.16, 0.05, 0.001) == pytest.approx(0.0)
    assert step_delay(0.16, 0.30, 0.001) == pytest.approx(0.30 - 0.159)


def test_glide_zmp_continues_then_stops_at_the_boundary_eq4():
    z = glide_zmp(4.0, [0.82, -0.075], velocity_x=0.1, x_boundary=0.87)
    assert z.eval(4.0) == pytest.approx([0.82, -0.075])
    assert z.eval(4.2) == pytest.approx([0.84, -0.075])  # h_g t + c_g
    assert z.eval(4.5) == pytest.approx([0.87, -0.075])  # reaches x_B at 4.5
    assert z.eval(5.5) == pytest.approx([0.87, -0.075])  # and stays
    # a ZMP not moving forward stays where it is
    still = glide_zmp(4.0, [0.82, 0.0], velocity_x=0.0, x_boundary=0.87)
    assert still.eval(5.0) == pytest.approx([0.82, 0.0])


def test_dsp_zmp_reaches_the_new_foot_in_the_shortened_dsp_eq5():
    z = dsp_zmp(4.3, [0.87, -0.075], [1.02, 0.075], 0.05)
    assert z.eval(4.325) == pytest.approx([0.945, 0.0])
    assert z.eval(4.35) == pytest.approx([1.02, 0.075])
    np.testing.assert_allclose(z.deriv(np.array([4.31]))[0], [3.0, 3.0])
    with pytest.raises(ValueError):
        dsp_zmp(4.3, [0, 0], [1, 1], 0.0)
