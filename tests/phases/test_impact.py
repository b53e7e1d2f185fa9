"""The impact phase (phases/impact.py): eq. (2)'s stop, and the re-glide of a foot that lost
its contact by the planned DSP (``events.reglide``)."""

from __future__ import annotations

import pytest
from machine_fixture import compress, make_machine

from eventwalk.phases.base import PhaseFeedback
from eventwalk.phases.machine import PhaseMachine
from eventwalk.types import SIDES, PhaseName, Side

DT = 0.001
STEP = 2


def walk(
    m: PhaseMachine, touch: float, hold: float, again: float, descent: float = 0.0
) -> tuple[list[PhaseName], float]:
    """Walk through step ``STEP``: its swing foot touches ``touch`` s before the planned end
    of the SSP for ``hold`` s, then is in the air until ``again`` s after that end, the
    force control's offset reading ``-descent``. Returns the phase of every cycle from the
    SSP's start until 0.1 s after the new contact, and the foothold's height at the end
    of the impact phase (where the stop trajectory ends)."""
    feedback = PhaseFeedback({}, {s: -descent for s in SIDES})
    seg = next(s for s in m.pattern.timeline.segments if s.kind == "SSP" and s.step == STEP)
    t_on, t_again = seg.t1 - touch, seg.t1 + again
    phases = []
    stop_z = float("nan")
    t = 0.0
    while t < t_again + 0.1:
        now = m.pattern.timeline.segment_at(t)
        contact = {Side.LEFT: True, Side.RIGHT: True}
        if t >= seg.t0 and t < t_again:
            contact[seg.swing] = t_on <= t < t_on + hold
        elif now.kind == "SSP" and now.swing is not None and now.step != STEP:
            contact[now.swing] = False
        cmd = m.update(t, contact, feedback)
        if t >= seg.t0:
            phases.append(cmd.phase)
        if cmd.phase == PhaseName.IMPACT:
            stop_z = float(m.pattern.footsteps[STEP].pos[2])
        t = round(t + DT, 9)
    return phases, stop_z


def test_a_foot_without_contact_at_the_planned_dsp_glides_down() -> None:
    m = make_machine("impact+glide", reglide=True)
    t_d = m.cfg.gait.t_dsp
    # touches 0.08 s early (inside stub_rest: an early contact) for 10 ms, off 70 ms
    # (>= 20 ms) at the planned DSP; touches again 0.06 s after it, 3 cm lower
    phases, stop_z = walk(m, 0.08, 0.01, 0.06, 0.03)
    assert compress(phases)[:4] == [PhaseName.SSP, PhaseName.IMPACT, PhaseName.GLIDE, PhaseName.DSP]
    # the impact phase is the rest of the SSP (80 ms), the glide lasts until the contact
    assert phases.count(PhaseName.IMPACT) * DT == pytest.approx(0.08, abs=2 * DT)
    assert phases.count(PhaseName.GLIDE) * DT == pytest.approx(0.06, abs=2 * DT)
    # the touchdown stays the early one; the foothold is where the glide found the ground
    ev = {e.step: e for e in m.ctx.events}
    assert ev[STEP].kind == "early"
    assert stop_z > 0.001  # stopped above the planned ground (1.5 mm, late in the swing)
    assert m.pattern.footsteps[STEP].pos[2] == pytest.approx(stop_z - 0.03, abs=1e-9)
    # the DSP after it is shortened by the glide's duration, eq. (3): t_d - t_g
    dsp = next(s for s in m.pattern.timeline.segments if s.kind == "DSP" and s.step == STEP + 1)
    assert dsp.duration == pytest.approx(t_d - 0.06, abs=2 * DT)


@pytest.mark.parametrize(
    ("mode", "reglide", "touch", "hold"),
    [
        ("impact+glide", False, 0.08, 0.01),  # the switch off: the paper's DSP on time
        ("impact+glide", True, 0.08, 0.2),  # the contact held: a foothold
        ("impact+glide", True, 0.025, 0.01),  # off only 15 ms (< 20) at the planned DSP
        ("impact", True, 0.08, 0.01),  # no glide phase in impact mode
    ],
)
def test_otherwise_the_dsp_follows_the_impact_phase(
    mode: str, reglide: bool, touch: float, hold: float
) -> None:
    m = make_machine(mode, reglide=reglide)
    phases, _ = walk(m, touch, hold, 0.06)
    assert compress(phases)[:3] == [PhaseName.SSP, PhaseName.IMPACT, PhaseName.DSP]
    assert PhaseName.GLIDE not in phases


@pytest.mark.parametrize(
    ("touch", "stop_at_contact", "at_contact"),
    [
        (0.08, False, False),  # the paper's least-jerk end
        (0.08, True, True),  # an early touchdown: eq. (I1)
        (0.02, True, False),  # a nominal one (within nominal_window, 40 ms): as the paper
    ],
)
def test_the_stop_ends_where_the_foot_touched_after_an_early_touchdown(
    touch: float, stop_at_contact: bool, at_contact: bool
) -> None:
    m = make_machine("impact", stop_at_contact=stop_at_contact)
    seg = next(s for s in m.pattern.timeline.segments if s.kind == "SSP" and s.step == STEP)
    t_on = seg.t1 - touch
    t = 0.0
    while t < t_on:  # the cycle the contact is first seen on (walk's time grid)
        t = round(t + DT, 9)
    p, v, a = seg.swing_at(t)  # the commanded swing state then (no override yet)
    if touch > m.cfg.events.nominal_window:
        assert v[2] < -0.05  # still descending: the two ends differ by > 1 mm
    phases, stop_z = walk(m, touch, 0.2, 0.06)
    assert PhaseName.IMPACT in phases
    T = min(m.cfg.events.stop_time, seg.t1 - t)  # the stop lasts at most the rest of the SSP
    least_jerk = p[2] + v[2] * T / 2 + a[2] * T * T / 12
    assert stop_z == pytest.approx(p[2] if at_contact else least_jerk, abs=1e-9)
    # along the ground the least-jerk end all the same
    end = m.pattern.footsteps[STEP].pos
    assert end[0] == pytest.approx(p[0] + v[0] * T / 2 + a[0] * T * T / 12, abs=1e-9)


def test_stop_at_contact_is_off_with_the_paper() -> None:
    m = make_machine("impact", paper=True, stop_at_contact=True)
    assert m.cfg.events.stop_at_contact is False
