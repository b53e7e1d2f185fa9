"""The glide's height deadband (eq. D1)."""

from __future__ import annotations

import pytest

from eventwalk.planning.deadband import deadband_weight


def test_no_response_within_the_deadband_full_rule_beyond_the_ramp() -> None:
    # h_0 = 1 cm, h_r = 1 cm
    assert deadband_weight(0.0, 0.01, 0.01) == 0.0
    assert deadband_weight(0.009, 0.01, 0.01) == 0.0
    assert deadband_weight(0.02, 0.01, 0.01) == 1.0
    assert deadband_weight(0.08, 0.01, 0.01) == 1.0
    # half-way: u = 0.5 -> 3/4 - 1/4 = 0.5; a quarter: u = 0.25 -> 0.1875 - 0.03125
    assert deadband_weight(0.015, 0.01, 0.01) == pytest.approx(0.5)
    assert deadband_weight(0.0125, 0.01, 0.01) == pytest.approx(0.15625)


def test_zero_ramp_is_a_step() -> None:
    assert deadband_weight(0.0099, 0.01, 0.0) == 0.0
    assert deadband_weight(0.01, 0.01, 0.0) == 1.0
