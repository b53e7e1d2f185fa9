"""The swing foot's height feedback from the encoders."""

import numpy as np
import pytest

from eventwalk.config import ConfigError, ControlConfig
from eventwalk.control.swing_height import SwingHeightFeedback
from eventwalk.types import Side

DT = 0.001


def _planned() -> tuple[np.ndarray, np.ndarray]:
    return np.array([0.4, 0.1, 0.0]), np.array([0.0, -0.1, 0.0])


def test_a_swing_foot_too_high_is_lowered_by_the_integrated_error():
    cfg = ControlConfig(swing_height_gain=20.0, swing_height_clearance=0.001)
    fb = SwingHeightFeedback(cfg, DT)
    left, right = _planned()
    # the encoders put the left (swing) foot 3 mm above the stance foot's level
    measured = (left + [0.0, 0.0, 0.003], right)
    for _ in range(10):
        dz_l, dz_r = fb.update(Side.LEFT, measured, (left, right))
    # e = 3 mm - 0 - 1 mm clearance = 2 mm, du = -K e dt per cycle
    assert dz_l == pytest.approx(-10 * 20.0 * 0.002 * DT)
    assert dz_r == 0.0


def test_no_correction_when_the_foot_is_at_its_planned_height_plus_clearance():
    cfg = ControlConfig(swing_height_clearance=0.001)
    fb = SwingHeightFeedback(cfg, DT)
    left, right = _planned()
    # the stance foot sunk 0.6 mm into the ground: heights count relative to it
    measured = (left + [0.0, 0.0, 0.0004], right + [0.0, 0.0, -0.0006])
    for _ in range(50):
        dz = fb.update(Side.LEFT, measured, (left, right))
    assert dz == pytest.approx((0.0, 0.0), abs=1e-12)


def test_the_correction_is_released_after_the_ssp():
    cfg = ControlConfig(swing_height_release=0.02)
    fb = SwingHeightFeedback(cfg, DT)
    left, right = _planned()
    measured = (left + [0.0, 0.0, 0.005], right)
    for _ in range(100):
        fb.update(Side.LEFT, measured, (left, right))
    held = fb.dz[Side.LEFT]
    assert held < 0.0
    for _ in range(100):  # DSP: 100 ms = 5 time constants
        fb.update(None, measured, (left, right))
    assert held * 0.01 < fb.dz[Side.LEFT] < 0.0  # decays geometrically towards zero
    assert fb.dz[Side.LEFT] == pytest.approx(held * (1 - DT / 0.02) ** 100)


def test_gain_zero_switches_it_off():
    fb = SwingHeightFeedback(ControlConfig(swing_height_gain=0.0), DT)
    left, right = _planned()
    assert fb.update(Side.LEFT, (left + 0.01, right), (left, right)) == (0.0, 0.0)


def test_config_ranges():
    with pytest.raises(ConfigError, match="swing_height_release"):
        ControlConfig(swing_height_release=0.0).validate()


def test_a_blocked_swing_foot_does_not_wind_up():
    cfg = ControlConfig(swing_height_gain=20.0, swing_height_max=0.004)
    fb = SwingHeightFeedback(cfg, DT)
    left, right = _planned()
    # the encoders say the foot is 5 cm too high (a tilted robot, its foot on the ground)
    measured = (left + [0.0, 0.0, 0.05], right)
    for _ in range(20):
        fb.update(Side.LEFT, measured, (left, right), touching=True)
    assert fb.dz[Side.LEFT] == 0.0  # held while touching
    for _ in range(1000):
        fb.update(Side.LEFT, measured, (left, right))
    assert fb.dz[Side.LEFT] == pytest.approx(-0.004)  # bounded
