"""Partial footholds from the CoP error (eqs. S1-S2 of control/foot_support.py)."""

from __future__ import annotations

import pytest

from eventwalk.config import EventConfig
from eventwalk.control.foot_support import FootSupport, FootSupportEstimator
from eventwalk.robot.params import RobotParams
from eventwalk.types import Side

# the defaults: e_min 2.5 cm, 40 ms at 1 kHz = 40 cycles, 0.6 of 600 N = 360 N;
# the sole: heel_back 0.07 m, sole_length 0.22 m -> [-0.07, 0.15] about the ankle
EV = EventConfig()
ROBOT = RobotParams()


def _estimator() -> FootSupportEstimator:
    return FootSupportEstimator(EV, ROBOT, weight=600.0, dt=0.001)


def test_a_toe_on_a_step_reports_the_front_of_the_sole_after_40_cycles() -> None:
    est = _estimator()
    # foot at x = 0.50, reference CoP 0.48 (its heel point), measured 0.55: e = +7 cm
    outs = [est.update(Side.RIGHT, True, 450.0, 0.55, 0.48, 0.50) for _ in range(40)]
    assert outs[:39] == [None] * 39
    assert outs[39] == pytest.approx(FootSupport(0.05, 0.15))
    # once per contact
    assert est.update(Side.RIGHT, True, 450.0, 0.55, 0.48, 0.50) is None


def test_a_heel_on_an_edge_reports_the_rear_and_rearms_after_liftoff() -> None:
    est = _estimator()
    # foot at 1.045, measured CoP 0.996 behind its reference 1.035: e = -3.9 cm
    for _ in range(39):
        assert est.update(Side.LEFT, True, 600.0, 0.996, 1.035, 1.045) is None
    assert est.update(Side.LEFT, True, 600.0, 0.996, 1.035, 1.045) == pytest.approx(
        FootSupport(-0.07, -0.049)
    )
    est.update(Side.LEFT, False, 0.0, float("nan"), 1.035, 1.045)  # lifted: re-armed
    outs = [est.update(Side.LEFT, True, 600.0, 0.996, 1.035, 1.045) for _ in range(40)]
    assert outs[-1] is not None


def test_small_errors_light_loads_and_interruptions_report_nothing() -> None:
    est = _estimator()
    # 2 cm error (below 2.5 cm), 300 N (below 360 N), NaN CoP: never
    for _ in range(100):
        assert est.update(Side.LEFT, True, 600.0, 0.52, 0.50, 0.50) is None
        assert est.update(Side.RIGHT, True, 300.0, 0.60, 0.50, 0.50) is None
    # a 30-cycle error, one good cycle, 30 more: the count restarts
    for _ in range(30):
        assert est.update(Side.LEFT, True, 600.0, 0.56, 0.50, 0.50) is None
    assert est.update(Side.LEFT, True, 600.0, 0.50, 0.50, 0.50) is None
    for _ in range(30):
        assert est.update(Side.LEFT, True, 600.0, 0.56, 0.50, 0.50) is None


def test_the_edge_holds_thresholds_report_sooner_and_lighter() -> None:
    # events.edge_hold's DSP test: e_min 3 cm, 20 ms = 20 cycles, 0.2 of 600 N = 120 N
    est = FootSupportEstimator(EV, ROBOT, weight=600.0, dt=0.001, edge=True)
    assert (est.e_min, est.n_min, est.f_min) == pytest.approx((0.03, 20, 120.0))
    # foot at 0.558, reference its heel point 0.528, CoP at the edge 0.578: e = +5 cm
    outs = [est.update(Side.RIGHT, True, 150.0, 0.578, 0.528, 0.558) for _ in range(20)]
    assert outs[:19] == [None] * 19
    assert outs[19] == pytest.approx(FootSupport(0.02, 0.15))
    # 100 N is below 120 N: nothing
    est = FootSupportEstimator(EV, ROBOT, weight=600.0, dt=0.001, edge=True)
    assert all(est.update(Side.LEFT, True, 100.0, 0.578, 0.528, 0.558) is None
               for _ in range(50))
