"""The loop's first-order filters (filters.py)."""

from __future__ import annotations

import math

import pytest

from eventwalk.filters import filter_gain, filtered_rate


def test_the_gain_is_dt_over_tau_at_most_one() -> None:
    assert filter_gain(0.001, 0.05) == pytest.approx(0.02)
    assert filter_gain(0.1, 0.05) == 1.0  # a time constant below the step: no filtering


def test_the_rate_of_a_ramp_converges_to_its_slope_with_the_time_constant() -> None:
    dt, tau, slope = 0.001, 0.05, 0.3
    a = filter_gain(dt, tau)
    rate, last = 0.0, 0.0
    for k in range(1, 51):  # one time constant
        x = slope * k * dt
        rate, last = filtered_rate(rate, x, last, a, dt), x
    assert rate == pytest.approx(slope * (1.0 - (1.0 - a) ** 50))
    assert rate == pytest.approx(slope * (1.0 - math.exp(-1.0)), rel=0.02)


def test_with_gain_one_it_is_the_difference_quotient() -> None:
    assert filtered_rate(5.0, 0.3, 0.1, 1.0, 0.01) == pytest.approx(20.0)
