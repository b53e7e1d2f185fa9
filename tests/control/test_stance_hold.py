"""The stance hold (eq. H2): a stance ankle the plan would flex past its range holds the body
back by the smallest shift that keeps it in range, and nothing moves while it is in range."""

from __future__ import annotations

import numpy as np
import pytest

from eventwalk.control import ik
from eventwalk.control.stance_hold import HOLD_ACCEPT, HOLD_EPSILON, HOLD_MAX, StanceHold
from eventwalk.robot.params import JOINT_NAMES, RobotParams
from eventwalk.types import LEFT, RIGHT, Side

P = RobotParams()
I9 = (1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0)
HS = P.hip_spacing / 2
IDX = {n: i for i, n in enumerate(JOINT_NAMES)}
BODY_Z = 0.9  # a low body: the stance knee flexed, the ankle near its dorsiflexion limit


def task(stance: Side, ahead: float) -> tuple[tuple[float, float, float], ...]:
    """Ankle targets: ``stance`` at the origin, the swing foot lifted 0.2 m ahead of the
    body, which is ``ahead`` m ahead of the stance foot."""
    st = (0.0, stance.sign * HS, P.ankle_height)
    sw = (ahead + 0.2, -stance.sign * HS, P.ankle_height + 0.08)
    return (st, sw) if stance is LEFT else (sw, st)


def solver(stance: Side, ahead: float):  # type: ignore[no-untyped-def]
    left, right = task(stance, ahead)

    def back(s: float) -> ik.IKResult:
        return ik.solve(P, (ahead - s, 0.0, BODY_Z), I9, left, I9, right, I9)

    return back


@pytest.mark.parametrize("stance", [LEFT, RIGHT])
@pytest.mark.parametrize("ahead", [0.15, 0.2, 0.25])
def test_a_clipped_stance_ankle_holds_the_body_back_just_enough(
    stance: Side, ahead: float
) -> None:
    hold = StanceHold(P)
    back = solver(stance, ahead)
    res = back(0.0)
    ankle = IDX[f"{stance}_ankle_pitch"]
    assert hold.clipped(res, stance) and res.limited_joints == (f"{stance}_ankle_pitch",)
    s, out = hold.solve(back, res, stance)
    assert 0.0 < s < HOLD_MAX and not out.limited
    assert hold.clip < out.q[ankle] <= hold.clip + HOLD_EPSILON + HOLD_ACCEPT
    assert hold.clipped(back(s - 0.003), stance)  # 3 mm less and it clips again
    # about the geometry: the body held back by how far the plan ran past the limit
    assert s == pytest.approx(ahead - 0.108, abs=0.01)


def test_an_ankle_in_range_moves_nothing() -> None:
    hold = StanceHold(P)
    back = solver(RIGHT, 0.1)
    res = back(0.0)
    assert not res.limited
    s, out = hold.solve(back, res, RIGHT)
    assert s == 0.0 and out is res


def test_the_hold_grows_from_zero_where_the_ankle_reaches_its_limit() -> None:
    hold = StanceHold(P)
    shifts = []
    for ahead in np.arange(0.05, 0.25, 0.002):
        back = solver(RIGHT, float(ahead))
        shifts.append(hold.solve(back, back(0.0), RIGHT)[0])
    assert shifts[0] == 0.0 and shifts[-1] > 0.1
    assert max(np.abs(np.diff(shifts))) < 0.004  # 2 mm of plan, at most 4 mm of hold


def test_beyond_its_bound_the_ankle_stays_clipped() -> None:
    hold = StanceHold(P)
    back = solver(RIGHT, 0.3)
    s, out = hold.solve(back, back(0.0), RIGHT)
    assert s == HOLD_MAX and out.limited
