"""The DCM feedback's ZMP shift (eqs. X1-X3, control/dcm_feedback.py)."""

import dataclasses
import math

import pytest

from eventwalk.config import EventConfig
from eventwalk.control.dcm_feedback import DcmFeedback, deadzone
from eventwalk.types import GRAVITY

DT = 0.001
EV = dataclasses.replace(
    EventConfig(), dcm_feedback=True, dcm_gain=2.0, dcm_deadband=0.02, dcm_filter=0.02,
    dcm_bias_tau=1.0, dcm_max_shift=0.05,
)


def run(fb: DcmFeedback, errors: list[tuple[float, float]]) -> tuple[float, float]:
    out = (0.0, 0.0)
    for e in errors:
        out = fb.update(e)
    return out


def test_deadzone():
    assert deadzone(0.05, 0.02) == pytest.approx(0.03)
    assert deadzone(-0.05, 0.02) == pytest.approx(-0.03)
    assert deadzone(0.01, 0.02) == 0.0
    assert deadzone(-0.02, 0.02) == 0.0


def test_no_estimate_no_shift():
    fb = DcmFeedback(EV, 0.9, DT)
    assert fb.update(None) == (0.0, 0.0)
    assert fb.update((0.3, -0.2)) == (0.0, 0.0)  # the first estimate sets the bias


def test_error_within_the_deadband_moves_nothing():
    fb = DcmFeedback(EV, 0.9, DT)
    # a slow drift of 1.5 cm in 3 s: its DCM error (the rate adds 1.5 mm) stays inside
    # the 2 cm deadband
    errs = [(0.015 * i / 3000, -0.015 * i / 3000) for i in range(3001)]
    assert run(fb, errs) == (0.0, 0.0)


def test_a_diverging_com_moves_the_zmp_the_way_it_runs():
    omega = math.sqrt(GRAVITY / 0.9)
    fb = DcmFeedback(EV, 0.9, DT)
    # from rest on its plan, the CoM runs ahead and to the right as a (e^{omega t} - 1):
    # its DCM error is a (2 e^{omega t} - 1), about twice the CoM's
    a = 0.005
    errs = [(a * (math.exp(omega * k * DT) - 1.0), -a * (math.exp(omega * k * DT) - 1.0))
            for k in range(400)]
    dx, dy = run(fb, errs)
    assert dx > 0.0 and dy == pytest.approx(-dx)
    assert errs[-1][0] < 0.02  # the CoM error alone is inside the deadband
    xi = a * (2.0 * math.exp(omega * 399 * DT) - 1.0)
    # K (e_xi - d), less what the rate filter's lag and the slow part take
    assert 0.4 * 2.0 * (xi - 0.02) < dx < 2.0 * (xi - 0.02)


def test_the_shift_is_bounded():
    fb = DcmFeedback(EV, 0.9, DT)
    errs = [(0.002 * k, 0.0) for k in range(200)]  # 2 m/s away: far beyond the bound
    assert run(fb, errs)[0] == pytest.approx(0.05)


def test_a_constant_offset_is_a_bias_not_a_fall():
    fb = DcmFeedback(EV, 0.9, DT)
    fb.update((0.0, 0.0))
    # a 5 cm step of the estimate (a model error found at once) that then stays
    outs = [fb.update((0.05, 0.0))[0] for _ in range(5000)]
    assert outs[-1] == 0.0  # the slow part has absorbed it
    assert max(outs) > 0.0  # it did move the ZMP while it was new
