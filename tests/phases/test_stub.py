"""The stub response lifts a swing foot over what it touched (phases/stub.py, R0-R1)."""

from __future__ import annotations

import numpy as np
import pytest
from machine_fixture import make_machine

from eventwalk.phases.base import NO_FEEDBACK
from eventwalk.phases.machine import PhaseMachine
from eventwalk.planning.swing_foot import swing_trajectory
from eventwalk.planning.swing_retarget import relift_swing
from eventwalk.types import PhaseName, Side

DT = 0.001


def test_relift_swing_by_hand() -> None:
    swing = swing_trajectory([0.0, 0.1, 0.0], [0.3, 0.1, 0.0], 0.6, 0.05)
    p0, v0, a0 = swing.eval(0.2)
    new = relift_swing(swing, 0.2, 0.4, [0.3, 0.1, 0.0], 0.04)
    for a, b in zip((p0, v0, a0), new.eval(0.0), strict=True):
        np.testing.assert_allclose(b, a, atol=1e-12)  # continuous where it stubbed
    # at half the rest it is at rest 4 cm above where it touched, at the end at the foothold
    p, v, _ = new.eval(0.2)
    assert p[2] == pytest.approx(float(p0[2]) + 0.04) and v[2] == pytest.approx(0.0, abs=1e-12)
    np.testing.assert_allclose(new.end_state()[0], [0.3, 0.1, 0.0], atol=1e-12)


def make(paper: bool = False, **events: float) -> PhaseMachine:
    return make_machine("impact+glide", paper=paper, **events)


def touch_at(m: PhaseMachine, step: int, share: float, hold: float = 0.01) -> list[PhaseName]:
    """Walk into SSP ``step``; the swing foot touches for ``hold`` s at ``share`` of it."""
    seg = next(s for s in m.pattern.timeline.segments if s.kind == "SSP" and s.step == step)
    t_touch = seg.t0 + share * (seg.t1 - seg.t0)
    phases = []
    t = 0.0
    while t < seg.t1 - 2 * DT:
        now = m.pattern.timeline.segment_at(t)
        contact = {Side.LEFT: True, Side.RIGHT: True}
        if now.kind == "SSP" and now.swing is not None:
            contact[now.swing] = now is seg and t_touch <= t < t_touch + hold
        cmd = m.update(t, contact, NO_FEEDBACK)
        if now is seg:
            phases.append(cmd.phase)
        t = round(t + DT, 9)
    return phases


def test_a_mid_swing_contact_is_a_stub_and_the_step_goes_on() -> None:
    m = make()
    foothold = m.pattern.footsteps[2].pos.copy()
    phases = touch_at(m, 2, 0.45)
    assert PhaseName.IMPACT not in phases  # not put down where it touched
    np.testing.assert_allclose(m.pattern.footsteps[2].pos, foothold)  # the foothold stands


@pytest.mark.parametrize("case", ["near the foothold", "paper", "switch off"])
def test_otherwise_a_contact_is_an_early_contact(case: str) -> None:
    m = make(paper=case == "paper", **({"stub_relift": False} if case == "switch off" else {}))
    phases = touch_at(m, 2, 0.95 if case == "near the foothold" else 0.45)
    assert PhaseName.IMPACT in phases
