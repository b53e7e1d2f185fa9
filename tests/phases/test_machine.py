"""Phase sequences of the state machine for synthetic contact streams (no simulator)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from machine_fixture import compress

from eventwalk.config import GaitConfig, RunConfig
from eventwalk.paper import paper_config
from eventwalk.phases.machine import PhaseMachine
from eventwalk.planning.footsteps import plan_straight
from eventwalk.planning.pattern import PatternGenerator
from eventwalk.planning.three_mass import ThreeMassParams

DT = 0.001


def make(mode: str, n_steps: int = 3, paper: bool = True, **events: bool) -> PhaseMachine:
    """A machine with the paper's controller (``paper=False``: the defaults, with the
    ``events`` switches given turned on)."""
    cfg = RunConfig(mode=mode, gait=dataclasses.replace(GaitConfig(), n_steps=n_steps))
    if paper:
        cfg = paper_config(cfg)
    if events:
        cfg = cfg.replace(events=dataclasses.replace(cfg.events, **events))
    left0, right0 = np.array([0.0, 0.095, 0.0]), np.array([0.0, -0.095, 0.0])
    steps = plan_straight(cfg.gait, left0, right0)
    masses = ThreeMassParams(m_body=51.0, m_foot=4.6, foot_height=0.26)
    pattern = PatternGenerator(cfg.gait, cfg.collocation, masses, steps, left0=left0, right0=right0)
    pattern.start()
    return PhaseMachine(cfg, pattern)


def ssp_window(m: PhaseMachine, step: int) -> tuple[float, float]:
    seg = next(s for s in m.pattern.timeline.segments if s.kind == "SSP" and s.step == step)
    return seg.t0, seg.t1


def run(m: PhaseMachine, step: int, touchdown: float | None, t_end: float, bounce: float = -1.0):
    """Drive the machine; the swing foot of ``step`` touches at ``touchdown`` (absolute).

    From the start of that step's planned SSP until ``touchdown`` its swing foot is in the
    air; other steps' swing feet are in the air during their (running) SSP only, touching
    exactly at its end. ``bounce``: a one-cycle contact blip of that swing foot. Returns the
    phase name per cycle.
    """
    t0, _ = ssp_window(m, step)
    swing_of_step = m.pattern.footsteps[step].side
    phases = []
    t = 0.0
    while t < t_end:
        contact = {"l": True, "r": True}
        seg = m.pattern.timeline.segment_at(t)
        if seg.kind == "SSP" and seg.step != step and seg.swing is not None:
            contact[seg.swing] = False
        if t >= t0 and (touchdown is None or t < touchdown):
            contact[swing_of_step] = abs(t - bounce) < 0.5 * DT
        m.update(t, contact)
        phases.append(m.name)
        t = round(t + DT, 9)
    return phases


@pytest.mark.parametrize("mode", ["normal", "impact", "impact+glide"])
def test_on_time_contact_is_the_nominal_sequence(mode: str) -> None:
    m = make(mode)
    t0, t1 = ssp_window(m, 1)
    phases = run(m, 1, t1, t1 + 0.5)
    assert compress(phases) == ["DSP", "SSP", "DSP", "SSP", "DSP", "SSP"]
    ev = {e.step: e for e in m.ctx.events}
    assert ev[1].kind == "nominal" and ev[1].glide_s == 0.0


def test_early_contact_starts_the_impact_phase_for_the_rest_of_the_ssp() -> None:
    m = make("impact")
    t0, t1 = ssp_window(m, 1)
    t_c = t0 + 0.7 * (t1 - t0)
    phases = run(m, 1, t_c, t1 + 0.05)
    seq = compress(phases)
    assert seq[-3:] == ["SSP", "impact", "DSP"]
    n_impact = phases.count("impact")
    assert n_impact * DT == pytest.approx(t1 - t_c, abs=2 * DT)  # t_i = rest of the SSP
    ev = {e.step: e for e in m.ctx.events}
    assert ev[1].kind == "early" and ev[1].t_s == pytest.approx(t_c, abs=DT)
    # the foothold reached replaced the planned one (the stop trajectory's end)
    assert m.pattern.footsteps[1].pos[0] != pytest.approx(0.45, abs=1e-6)


def test_normal_mode_ignores_early_contact() -> None:
    m = make("normal")
    t0, t1 = ssp_window(m, 1)
    phases = run(m, 1, t0 + 0.7 * (t1 - t0), t1 + 0.05)
    assert "impact" not in phases
    assert {e.step: e for e in m.ctx.events}[1].kind == "early"


def test_late_contact_glides_and_shortens_the_dsp() -> None:
    m = make("impact+glide")
    t0, t1 = ssp_window(m, 1)
    t_d = m.cfg.gait.t_dsp
    late = 0.1
    phases = run(m, 1, t1 + late, t1 + late + 0.3)
    assert compress(phases)[-4:] == ["SSP", "glide", "DSP", "SSP"]
    assert phases.count("glide") * DT == pytest.approx(late, abs=2 * DT)
    ev = {e.step: e for e in m.ctx.events}
    assert ev[1].kind == "late" and ev[1].glide_s == pytest.approx(late, abs=2 * DT)
    # eq. (3): the DSP after the glide lasts t_d - t_g
    dsp = next(s for s in m.pattern.timeline.segments if s.kind == "DSP" and s.step == 2)
    assert dsp.t0 == pytest.approx(t1 + late, abs=2 * DT)
    assert dsp.duration == pytest.approx(t_d - late, abs=2 * DT)
    # the next step keeps its planned start: t_min did not bind
    nxt = next(s for s in m.pattern.timeline.segments if s.kind == "SSP" and s.step == 2)
    assert nxt.t0 == pytest.approx(t1 + t_d, abs=2 * DT)


def test_a_glide_that_found_the_ground_within_the_deadband_keeps_the_full_dsp() -> None:
    # eq. (D3): the scripted feedback reports no descent (0 < h_0 = 1 cm): w = 0, so the DSP
    # after a 0.1 s glide keeps t_d and the next step starts 0.1 s later than planned
    m = make("impact+glide", paper=False, glide_deadband=True)
    t0, t1 = ssp_window(m, 1)
    t_d = m.cfg.gait.t_dsp
    late = 0.1
    run(m, 1, t1 + late, t1 + late + 0.05)
    dsp = next(s for s in m.pattern.timeline.segments if s.kind == "DSP" and s.step == 2)
    assert dsp.duration == pytest.approx(t_d, abs=2 * DT)
    nxt = next(s for s in m.pattern.timeline.segments if s.kind == "SSP" and s.step == 2)
    assert nxt.t0 == pytest.approx(t1 + late + t_d, abs=2 * DT)


def test_very_late_contact_shifts_the_next_step_and_replans_its_foothold() -> None:
    m = make("impact+glide")
    t0, t1 = ssp_window(m, 1)
    planned_next = m.pattern.footsteps[2].pos.copy()
    late = 0.3  # > t_d and > the 0.2 s replanning threshold
    run(m, 1, t1 + late, t1 + late + 0.05)
    dsp = next(s for s in m.pattern.timeline.segments if s.kind == "DSP" and s.step == 2)
    assert dsp.duration == pytest.approx(m.cfg.events.t_min, abs=1.5 * DT)
    nxt = next(s for s in m.pattern.timeline.segments if s.kind == "SSP" and s.step == 2)
    assert nxt.t0 == pytest.approx(t1 + late + m.cfg.events.t_min, abs=2 * DT)  # shifted
    assert m.pattern.footsteps[2].pos[0] != pytest.approx(planned_next[0], abs=1e-4)  # eq. 10


def test_impact_mode_does_not_glide() -> None:
    m = make("impact")
    t0, t1 = ssp_window(m, 1)
    phases = run(m, 1, t1 + 0.1, t1 + 0.2)
    assert "glide" not in phases
    assert {e.step: e for e in m.ctx.events}[1].kind == "late"


def test_a_contact_blip_during_lift_off_is_ignored() -> None:
    m = make("impact+glide")
    t0, t1 = ssp_window(m, 1)
    phases = run(m, 1, t1, t1 + 0.05, bounce=t0 + 0.05)  # inside the lift-off share
    assert "impact" not in phases
    assert {e.step: e for e in m.ctx.events}[1].kind == "nominal"


def _glide_foothold_x(com_error: tuple[float, float] | None, **events: bool) -> float:
    """The swing foothold x the glide commands 0.1 s into a glide of step 1, with the
    controller's ``com_error`` fed back every cycle."""
    from eventwalk.phases.base import NO_FEEDBACK

    m = make("impact+glide", paper=False, **events)
    t0, t1 = ssp_window(m, 1)
    swing = m.pattern.footsteps[1].side
    fb = NO_FEEDBACK._replace(com_error=com_error)
    t, cmd = 0.0, None
    while t < t1 + 0.1:  # the swing foot of step 1 never touches: a glide from t1
        contact = {"l": True, "r": True}
        seg = m.pattern.timeline.segment_at(t)
        if seg.kind == "SSP" and seg.step != 1 and seg.swing is not None:
            contact[seg.swing] = False
        if t >= t0:
            contact[swing] = False
        cmd = m.update(t, contact, fb)
        t = round(t + DT, 9)
    assert cmd is not None and cmd.phase == "glide"
    return float(cmd.foot(swing)[0])


def test_the_glide_foothold_follows_the_estimated_com() -> None:
    # eq. (8a): the glide's eq. (8) takes the CoG as estimated, the command plus the
    # controller's com_error; eq. (8) is affine in the CoG position with slope 1 (x_foot -
    # x_cog is set by the orbital energy), so a CoM 5 cm behind the command moves the
    # foothold 5 cm back; with the switch off (the paper's rule) the error is ignored
    on = _glide_foothold_x((-0.05, 0.0), glide_estimated_com=True)
    nominal = _glide_foothold_x(None, glide_estimated_com=True)
    off = _glide_foothold_x((-0.05, 0.0), glide_estimated_com=False)
    assert off == nominal
    assert on - nominal == pytest.approx(-0.05, abs=1e-9)
