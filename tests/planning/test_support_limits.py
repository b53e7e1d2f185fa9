"""The stance ZMP clamped into the supported part of a sole (eq. S3)."""

from __future__ import annotations

import numpy as np
import pytest

from eventwalk.planning.support_limits import SupportLimit, clamp_zmp


def test_margin_shrinks_the_interval_and_a_too_narrow_one_becomes_its_middle() -> None:
    assert SupportLimit.with_margin(3, 0.05, 0.15, 0.015) == pytest.approx((3, 0.065, 0.135))
    # [-0.07, -0.06] less 1.5 cm on each side crosses: both ends at the middle -0.065
    assert SupportLimit.with_margin(0, -0.07, -0.06, 0.015) == pytest.approx((0, -0.065, -0.065))


def test_clamp_moves_x_only_and_leaves_points_inside_alone() -> None:
    lim = SupportLimit(2, 0.065, 0.135)
    # the heel point 0.48 of a foot at 0.50: below 0.565 -> 0.565; y kept
    assert clamp_zmp(np.array([0.48, -0.075]), 0.50, lim) == pytest.approx([0.565, -0.075])
    assert clamp_zmp(np.array([0.60, 0.01]), 0.50, lim) == pytest.approx([0.60, 0.01])
    assert clamp_zmp(np.array([0.70, 0.0]), 0.50, lim) == pytest.approx([0.635, 0.0])
