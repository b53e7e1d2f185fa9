"""The machine keeps the ZMP on a partial foothold (phases/partial_foothold.py, eq. S3)."""

from __future__ import annotations

import pytest
from machine_fixture import make_machine

from eventwalk.phases.base import NO_FEEDBACK
from eventwalk.phases.machine import PhaseMachine
from eventwalk.planning.support_limits import FootSupport

DT = 0.001


def make(mode: str, n_steps: int, paper: bool) -> PhaseMachine:
    # the switch is experimental (off by default): on here (paper_config turns it off again)
    return make_machine(mode, paper=paper, n_steps=n_steps, partial_foothold=True)


def ssp_window(m: PhaseMachine, step: int) -> tuple[float, float]:
    seg = next(s for s in m.pattern.timeline.segments if s.kind == "SSP" and s.step == step)
    return seg.t0, seg.t1


def _drive(m, t: float, t_end: float, feedback_at: float | None = None, report=()) -> float:
    while t < t_end:
        seg = m.pattern.timeline.segment_at(t)
        contact = {"l": True, "r": True}
        if seg.kind == "SSP" and seg.swing is not None:
            contact[seg.swing] = False
        fb = NO_FEEDBACK
        if feedback_at is not None and abs(t - feedback_at) < 0.5 * DT:
            fb = NO_FEEDBACK._replace(support=report)
        m.update(t, contact, fb)
        t = round(t + DT, 9)
    return t


@pytest.mark.parametrize("paper", [False, True])
def test_a_toe_on_a_step_moves_the_stance_zmp_forward_and_replans(paper: bool) -> None:
    m = make("impact+glide", n_steps=4, paper=paper)
    t0, t1 = ssp_window(m, 2)
    stance = m.pattern.footsteps[1].side  # put down at step 1, standing in SSP 2
    x = float(m.pattern.footsteps[1].pos[0])
    seg = next(s for s in m.pattern.timeline.segments if s.kind == "SSP" and s.step == 2)
    heel_before = float(seg.zmp0[0])
    assert heel_before == pytest.approx(x - 0.03)
    mid = round(0.5 * (t0 + t1), 3)
    t = _drive(m, 0.0, mid - 0.5 * DT)
    plan_before = m.pattern.plan
    # the sole is supported on [0.05, 0.15] about the ankle (the front of a foot on a step)
    _drive(m, t, mid + 0.01, mid, ((stance, FootSupport(0.05, 0.15)),))
    seg = next(s for s in m.pattern.timeline.segments if s.kind == "SSP" and s.step == 2)
    if paper:  # the paper's controller ignores the report
        assert float(seg.zmp0[0]) == pytest.approx(heel_before)
        assert m.pattern.plan is plan_before
    else:  # heel point x - 0.03 -> x + 0.05 + 0.015; toe point x + 0.07 stays; replanned
        assert float(seg.zmp0[0]) == pytest.approx(x + 0.065)
        assert float(seg.zmp1[0]) == pytest.approx(x + 0.07)
        assert m.pattern.plan is not plan_before
