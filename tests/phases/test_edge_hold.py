"""The edge hold: the DSP after an early touchdown on the front of a sole
(phases/edge_hold.py, eqs. E2-E3)."""

from __future__ import annotations

import pytest
from machine_fixture import make_machine

from eventwalk.config import RunConfig
from eventwalk.phases.base import NO_FEEDBACK
from eventwalk.phases.machine import PhaseMachine
from eventwalk.planning.support_limits import FootSupport

DT = 0.001


def make(paper: bool = False, mode: str = "impact+glide", min_rise: float = 0.0) -> PhaseMachine:
    # the walk here is on flat ground: the early touchdown finds no rise unless min_rise is 0
    return make_machine(mode, paper=paper, hold_min_rise=min_rise,
                        edge_hold=True)


def segment(m: PhaseMachine, kind: str, step: int):
    return next(s for s in m.pattern.timeline.segments if s.kind == kind and s.step == step)


def drive(m: PhaseMachine, t: float, t_end: float, early_step: int | None = None,
          report_at: float | None = None, report=()) -> float:
    """Walk the machine by the clock; the swing foot of ``early_step`` touches at 80 % of its
    SSP (an early contact); ``report`` is fed once, at ``report_at``."""
    while t < t_end:
        seg = m.pattern.timeline.segment_at(t)
        contact = {"l": True, "r": True}
        if seg.kind == "SSP" and seg.swing is not None:
            early = seg.step == early_step and t >= seg.t0 + 0.8 * (seg.ramp_t1 - seg.t0)
            contact[seg.swing] = early
        fb = NO_FEEDBACK
        if report_at is not None and abs(t - report_at) < 0.5 * DT:
            fb = NO_FEEDBACK._replace(edge=report)
        m.update(t, contact, fb)
        t = round(t + DT, 9)
    return t


@pytest.mark.parametrize("paper", [False, True])
def test_a_front_foothold_after_an_early_touchdown_holds_the_dsp(paper: bool) -> None:
    m = make(paper)
    dsp = segment(m, "DSP", 2)
    t_in = round(dsp.t0 + 0.05, 3)
    t = drive(m, 0.0, t_in - 0.5 * DT, early_step=1)
    assert [e.kind for e in m.ctx.events if e.step == 1] == ["early"]
    side = m.pattern.footsteps[1].side  # put down by step 1, taking the load in DSP 2
    x = float(m.pattern.footsteps[1].pos[0])
    dsp = segment(m, "DSP", 2)
    t1, t_d = dsp.t1, dsp.t1 - dsp.t0
    assert t_d == pytest.approx(0.16)  # 0.2 of a 0.8 s step
    ssp_t1 = segment(m, "SSP", 2).t1
    plan_before = m.pattern.plan
    # the sole carries load from 2 cm in front of its ankle forward (an edge under it)
    drive(m, t, t_in + 0.01, report_at=t_in, report=((side, FootSupport(0.02, 0.15)),))
    dsp, ssp = segment(m, "DSP", 2), segment(m, "SSP", 2)
    if paper:  # the paper's controller ignores the report
        assert dsp.t1 == pytest.approx(t1) and m.pattern.plan is plan_before
        assert float(ssp.zmp0[0]) == pytest.approx(x - 0.03)
        return
    # E3: the DSP lasts t_d longer (hold_extend 1.0), its ramps end with it, later
    # segments are delayed as much
    assert dsp.t1 == pytest.approx(t1 + 0.16) and dsp.ramp_t1 == pytest.approx(dsp.t1)
    assert ssp.t1 == pytest.approx(ssp_t1 + 0.16)
    # E2: heel point x - 0.03 -> x + 0.02 + 0.02 (the edge plus hold_margin), the DSP's
    # target too; the toe point x + 0.07 stays; the CoG replanned
    assert float(ssp.zmp0[0]) == pytest.approx(x + 0.04)
    assert float(dsp.zmp1[0]) == pytest.approx(x + 0.04)
    assert float(ssp.zmp1[0]) == pytest.approx(x + 0.07)
    assert m.pattern.plan is not plan_before
    # once per step: a second report in the same DSP changes nothing
    t2 = dsp.t1
    drive(m, t_in + 0.01, t_in + 0.02, report_at=t_in + 0.015,
          report=((side, FootSupport(0.05, 0.15)),))
    assert segment(m, "DSP", 2).t1 == pytest.approx(t2)


def test_a_nominal_touchdown_or_the_other_foot_is_not_held() -> None:
    m = make()
    dsp = segment(m, "DSP", 2)
    t_in = round(dsp.t0 + 0.05, 3)
    t = drive(m, 0.0, t_in - 0.5 * DT)  # no early contact: step 1 touched down on time
    assert [e.kind for e in m.ctx.events if e.step == 1] == ["nominal"]
    side = m.pattern.footsteps[1].side
    t1, plan = dsp.t1, m.pattern.plan
    t = drive(m, t, t_in + 0.005, report_at=t_in, report=((side, FootSupport(0.02, 0.15)),))
    assert segment(m, "DSP", 2).t1 == pytest.approx(t1) and m.pattern.plan is plan
    # after an early touchdown, a report for the rear foot (not taking the load) is ignored
    m = make()
    t = drive(m, 0.0, t_in - 0.5 * DT, early_step=1)
    t1, plan = segment(m, "DSP", 2).t1, m.pattern.plan
    rear = m.pattern.footsteps[1].side.other
    drive(m, t, t_in + 0.005, report_at=t_in, report=((rear, FootSupport(0.02, 0.15)),))
    assert segment(m, "DSP", 2).t1 == pytest.approx(t1) and m.pattern.plan is plan


def test_normal_mode_has_no_edge_hold() -> None:
    assert make(mode="normal").edge is None and make(paper=True).edge is None
    assert make().edge is not None


def test_an_early_touchdown_below_the_minimum_rise_is_not_held() -> None:
    # the swing foot touches at 80 % of its SSP, 15.6 mm above the stance foot's foothold,
    # where the stop trajectory ends (eq. I1 of phases/impact.py; the least-jerk end would
    # be 9.2 mm); held with hold_min_rise 5 mm (the default), not with 2 cm
    assert RunConfig().events.hold_min_rise == 0.005
    for min_rise, held in ((0.005, True), (0.02, False)):
        m = make(min_rise=min_rise)
        dsp = segment(m, "DSP", 2)
        t_in = round(dsp.t0 + 0.05, 3)
        t = drive(m, 0.0, t_in - 0.5 * DT, early_step=1)
        fs = m.pattern.footsteps
        assert float(fs[1].pos[2]) - float(fs[0].pos[2]) == pytest.approx(0.0156, abs=5e-4)
        t1, plan = segment(m, "DSP", 2).t1, m.pattern.plan
        drive(m, t, t_in + 0.005, report_at=t_in, report=((fs[1].side, FootSupport(0.02, 0.15)),))
        assert (segment(m, "DSP", 2).t1 == pytest.approx(t1 + 0.16)) is held
        assert (m.pattern.plan is not plan) is held
