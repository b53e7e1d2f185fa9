"""The capture step moves the running step's foothold (phases/capture_step.py, C1-C4)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from machine_fixture import make_machine

from eventwalk.phases.base import NO_FEEDBACK, PhaseContext, StepEvent
from eventwalk.phases.capture_step import armed_by_touchdown, capture_target
from eventwalk.phases.machine import PhaseMachine
from eventwalk.types import GRAVITY, Side, Touchdown

DT = 0.001


def test_capture_target_by_hand() -> None:
    omega = math.sqrt(GRAVITY / 1.04)  # 3.0713 1/s
    # 5 cm of DCM error with 0.2 s of the SSP left: 0.05 e^{0.61426} = 0.05 * 1.84828
    assert capture_target(0.05, 0.2, omega, 0.02) == pytest.approx(0.092414, abs=1e-6)
    assert capture_target(-0.05, 0.0, omega, 0.02) == pytest.approx(-0.05)
    assert capture_target(0.019, 0.3, omega, 0.02) == 0.0  # within the deadband


def make(mode: str = "impact+glide", paper: bool = False, **events: float) -> PhaseMachine:
    return make_machine(mode, paper=paper, **events)


def walk(
    m: PhaseMachine, step: int, com_error, zmp_error, touchdown: Touchdown | None = None
) -> list[np.ndarray]:
    """Drive the machine to the end of SSP ``step``; in that SSP feed the scripted errors
    (functions of the time into the SSP), and (``touchdown``) record its stance foot's
    touchdown as that kind. Returns the footholds after it."""
    seg = next(s for s in m.pattern.timeline.segments if s.kind == "SSP" and s.step == step)
    t = 0.0
    while t < seg.t1 - 2 * DT:
        now = m.pattern.timeline.segment_at(t)
        if now is seg and touchdown is not None:
            for e in m.ctx.events:
                e.kind = touchdown if e.step == step - 1 else e.kind
        contact = {Side.LEFT: True, Side.RIGHT: True}
        if now.kind == "SSP" and now.swing is not None:
            contact[now.swing] = False
        fb = NO_FEEDBACK._replace(com_error=(0.0, 0.0), zmp_error=(0.0, 0.0))
        if now is seg:
            fb = fb._replace(com_error=com_error(t - seg.t0), zmp_error=zmp_error(t - seg.t0))
        m.update(t, contact, fb)
        t = round(t + DT, 9)
    return [f.pos.copy() for f in m.pattern.footsteps]


def falling_forward(tau: float) -> tuple[float, float]:
    """The CoM runs ahead of the command at 0.3 m/s from 0.1 s into the SSP."""
    return (0.3 * max(tau - 0.1, 0.0), 0.0)


def zmp_stuck(tau: float) -> tuple[float, float]:
    return (-0.06, 0.0)  # the measured ZMP 6 cm behind its reference: a heel on an edge


def test_a_foot_that_cannot_carry_the_zmp_moves_the_next_footholds_forward() -> None:
    base = [f.pos.copy() for f in make().pattern.footsteps]
    after = walk(make(), 2, falling_forward, zmp_stuck)
    shift = after[2] - base[2]
    assert 0.05 < shift[0] <= 0.15 + 1e-12  # forward, at most capture_max_x
    assert shift[1] == pytest.approx(0.0) and shift[2] == pytest.approx(0.0)
    for j in (3, 4):  # the later footholds move with it; the earlier ones stay
        np.testing.assert_allclose(after[j] - base[j], shift, atol=1e-12)
    for j in (0, 1):
        np.testing.assert_allclose(after[j], base[j], atol=1e-12)


@pytest.mark.parametrize("case", ["zmp follows", "paper", "normal mode", "switch off"])
def test_no_shift_along_the_walk_while_the_ankle_has_authority_or_the_switch_is_off(
    case: str,
) -> None:
    zmp = (lambda tau: (0.0, 0.0)) if case == "zmp follows" else zmp_stuck
    kw = {"paper": case == "paper", "mode": "normal" if case == "normal mode" else
          "impact+glide"}
    m = make(**kw, **({"capture_step": False} if case == "switch off" else {}))
    base = [f.pos.copy() for f in m.pattern.footsteps]
    after = walk(m, 2, falling_forward, zmp)
    for a, b in zip(after, base, strict=True):
        np.testing.assert_allclose(a, b, atol=1e-15)


def test_the_shift_is_rate_limited() -> None:
    base = make().pattern.footsteps[2].pos.copy()
    m = make(capture_speed=0.05)
    seg = next(s for s in m.pattern.timeline.segments if s.kind == "SSP" and s.step == 2)
    after = walk(m, 2, falling_forward, zmp_stuck)
    ev = m.cfg.events
    window = ev.capture_until * (seg.t1 - seg.t0) - ev.capture_settle - ev.capture_filter
    assert 0.0 < after[2][0] - base[0] <= 0.05 * window + 1e-9


def test_sideways_the_swing_foot_keeps_its_distance_from_the_stance_foot() -> None:
    m = make()
    seg = next(s for s in m.pattern.timeline.segments if s.kind == "SSP" and s.step == 2)
    stance_y = float((seg.left if seg.stance is Side.LEFT else seg.right)[1])
    inward = 1.0 if seg.swing is Side.RIGHT else -1.0  # from the swing foot to the stance foot
    base = m.pattern.footsteps[2].pos.copy()
    # the CoM drifts towards the stance foot's side fast: the capture would cross the feet
    after = walk(m, 2, lambda tau: (0.0, inward * 0.5 * max(tau - 0.1, 0.0)),
                 lambda tau: (0.0, -0.06))
    assert (after[2][1] - base[1]) * inward > 0.0  # it moved inwards ...
    gap = abs(after[2][1] - stance_y)
    assert gap == pytest.approx(m.cfg.events.capture_min_width, abs=1e-9)  # ... to the limit


def drifting_outwards(m: PhaseMachine, step: int):
    """The CoM drifts away from the SSP's stance foot, sideways, at 0.3 m/s from 0.1 s in."""
    seg = next(s for s in m.pattern.timeline.segments if s.kind == "SSP" and s.step == step)
    outward = 1.0 if seg.swing is Side.LEFT else -1.0  # towards the swing foot's side
    return outward, lambda tau: (0.0, outward * 0.3 * max(tau - 0.1, 0.0))


@pytest.mark.parametrize("sideways", [True, False])
def test_sideways_the_dcm_error_alone_moves_the_foothold(sideways: bool) -> None:
    """Eq. (C4y): the ZMP follows its reference (no C4), yet the foothold moves sideways."""
    m = make(capture_sideways=sideways)
    base = m.pattern.footsteps[2].pos.copy()
    outward, com = drifting_outwards(m, 2)
    after = walk(m, 2, com, lambda tau: (0.0, 0.0))
    dy = (after[2][1] - base[1]) * outward
    if sideways:
        assert 0.02 < dy <= m.cfg.events.capture_max_y + 1e-12
        assert after[2][0] == pytest.approx(base[0])  # along the walk C4 still gates it
    else:
        assert dy == pytest.approx(0.0, abs=1e-15)


def test_a_drift_within_the_deadband_moves_nothing_sideways() -> None:
    m = make()
    base = [f.pos.copy() for f in m.pattern.footsteps]
    outward, _ = drifting_outwards(m, 2)
    after = walk(m, 2, lambda tau: (0.0, outward * 0.01), lambda tau: (0.0, 0.0))
    for a, b in zip(after, base, strict=True):
        np.testing.assert_allclose(a, b, atol=1e-15)


@pytest.mark.parametrize(("kind", "after_early", "after_late", "armed"), [
    ("nominal", False, False, True), ("early", False, False, False),
    ("late", False, False, False), ("nominal", True, False, True), ("early", True, False, True),
    ("late", True, False, False), ("late", False, True, True), ("early", False, True, False),
])
def test_which_touchdowns_arm_the_capture_step(
    kind: str, after_early: bool, after_late: bool, armed: bool
) -> None:
    """Eq. (C5): nominal, early with ``capture_after_early``, late with
    ``capture_after_late``."""
    m = make()
    ctx = PhaseContext(cfg=m.cfg, pattern=m.pattern)
    ctx.events.append(StepEvent(step=3, kind=Touchdown(kind), t_s=1.0))
    assert armed_by_touchdown(ctx, 3, after_early, after_late) is armed
    assert armed_by_touchdown(ctx, 2, after_early, after_late) is False  # another step's


def lagging(tau: float) -> tuple[float, float]:
    """The CoM falls behind the command at 0.3 m/s from 0.1 s into the SSP."""
    return (-0.3 * max(tau - 0.1, 0.0), 0.0)


def zmp_ahead(tau: float) -> tuple[float, float]:
    return (0.06, 0.0)  # the measured ZMP 6 cm ahead of its reference


@pytest.mark.parametrize("after_late", [True, False])
def test_after_a_late_touchdown_a_lagging_com_moves_the_foothold_back(after_late: bool) -> None:
    """Eq. (C5) with ``capture_after_late``: after a glide, back along the walk only."""
    base = [f.pos.copy() for f in make().pattern.footsteps]
    after = walk(make(capture_after_late=after_late), 2, lagging, zmp_ahead, Touchdown.LATE)
    shift = after[2] - base[2]
    if after_late:
        assert -0.15 - 1e-12 <= shift[0] < -0.05 and shift[1] == pytest.approx(0.0)
    else:
        np.testing.assert_allclose(shift, 0.0, atol=1e-15)


@pytest.mark.parametrize("drift", ["forward", "sideways"])
def test_after_a_late_touchdown_nothing_else_moves_it(drift: str) -> None:
    m = make()
    base = [f.pos.copy() for f in m.pattern.footsteps]
    if drift == "forward":
        after = walk(m, 2, falling_forward, zmp_stuck, Touchdown.LATE)
    else:
        _, com = drifting_outwards(m, 2)
        after = walk(m, 2, com, lambda tau: (0.0, 0.0), Touchdown.LATE)
    for a, b in zip(after, base, strict=True):
        np.testing.assert_allclose(a, b, atol=1e-15)


@pytest.mark.parametrize("switch", [True, False])
def test_after_an_early_touchdown_a_lagging_com_alone_moves_the_foothold_back(
    switch: bool,
) -> None:
    """Eq. (C4x): the ZMP follows its reference (no C4), the CoM lags: back, not sideways."""
    base = [f.pos.copy() for f in make().pattern.footsteps]
    m = make(capture_lag_after_early=switch)
    after = walk(m, 2, lagging, lambda tau: (0.0, 0.0), Touchdown.EARLY)
    shift = after[2] - base[2]
    if switch:
        assert -0.15 - 1e-12 <= shift[0] < -0.05 and shift[1] == pytest.approx(0.0)
        for j in (3, 4):
            np.testing.assert_allclose(after[j] - base[j], shift, atol=1e-12)
    else:
        np.testing.assert_allclose(shift, 0.0, atol=1e-15)


def test_eq_c4x_moves_the_foothold_as_c4_would_with_the_zmp_pinned() -> None:
    """C4x saturates in the same cycle as C4 with the ZMP pinned ahead: the same footholds,
    bit for bit."""
    alone = walk(make(), 2, lagging, lambda tau: (0.0, 0.0), Touchdown.EARLY)
    pinned = walk(make(capture_lag_after_early=False), 2, lagging, zmp_ahead, Touchdown.EARLY)
    for a, b in zip(alone, pinned, strict=True):
        np.testing.assert_array_equal(a, b)
    assert alone[2][0] != make().pattern.footsteps[2].pos[0]


@pytest.mark.parametrize(("touchdown", "com"), [
    (Touchdown.NOMINAL, "lagging"), (Touchdown.EARLY, "ahead"),
])
def test_eq_c4x_needs_an_early_touchdown_and_a_lagging_com(touchdown: Touchdown, com: str) -> None:
    m = make()
    base = [f.pos.copy() for f in m.pattern.footsteps]
    after = walk(m, 2, lagging if com == "lagging" else falling_forward,
                 lambda tau: (0.0, 0.0), touchdown)
    for a, b in zip(after, base, strict=True):
        np.testing.assert_allclose(a, b, atol=1e-15)
