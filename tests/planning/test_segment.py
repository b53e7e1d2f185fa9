"""The phase segments and their layout from the footsteps (planning/segment.py)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from eventwalk.config import GaitConfig
from eventwalk.planning.footsteps import plan_straight
from eventwalk.planning.segment import Segment, assign_geometry, segment_times
from eventwalk.planning.support_limits import SupportLimit
from eventwalk.types import LEFT, RIGHT, Side

GAIT = replace(GaitConfig(), n_steps=2)
LEFT0 = np.array([0.0, 0.095, 0.0])
RIGHT0 = np.array([0.0, -0.095, 0.0])


def _laid_out(
    gait: GaitConfig = GAIT, limits: dict[Side, SupportLimit] | None = None
) -> tuple[list[Segment], list]:
    steps = plan_straight(gait, LEFT0, RIGHT0)
    segs = segment_times(gait, len(steps), 1.0)
    assign_geometry(segs, gait, steps, LEFT0, RIGHT0, 0.0, limits or {})
    return segs, steps


def test_segment_times_follow_the_gait_table() -> None:
    n = 4
    segs = segment_times(GAIT, n, 1.0)
    assert [s.kind for s in segs] == ["DSP", "SSP"] * n + ["DSP", "DSP"]
    assert segs[0].t0 == 1.0 and segs[0].duration == pytest.approx(GAIT.start_time)
    assert [s.step for s in segs] == [k for k in range(n) for _ in (0, 1)] + [n, n]
    for a, b in zip(segs[:-1], segs[1:], strict=True):
        assert a.t1 == b.t0
    # each step's height blend runs from its DSP's start to the end of its SSP
    for k in range(n):
        assert segs[2 * k].blend_t1 == segs[2 * k + 1].t1
    assert segs[2 * n].blend_t1 == segs[-1].t1
    no_stand = segment_times(replace(GAIT, stand_time=0.0), n, 0.0)
    assert len(no_stand) == 2 * n + 1


def test_geometry_swing_stance_zmp_and_load() -> None:
    segs, steps = _laid_out()
    for s in segs:
        if s.kind == "SSP":
            assert s.swing is steps[s.step].side and s.stance is s.swing.other
            assert s.previous == s.stance and s.swing_traj is not None
            # heel point -> toe point of the stance foot, the whole load on it
            stance = s.left if s.stance is LEFT else s.right
            assert s.zmp0[0] == pytest.approx(stance[0] + GAIT.zmp_heel_offset)
            assert s.zmp1[0] == pytest.approx(stance[0] + GAIT.zmp_toe_offset)
            assert s.load0 == s.load1 == (1.0 if s.stance is LEFT else 0.0)
        else:
            assert s.swing is None and s.swing_traj is None
        np.testing.assert_array_equal(s.dzmp, s.zmp1 - s.zmp0)
    for a, b in zip(segs[:-1], segs[1:], strict=True):
        np.testing.assert_allclose(a.zmp1, b.zmp0, atol=1e-15)  # continuous
    assert segs[1].swing is RIGHT  # the right foot swings first
    assert segs[-1].stance == "both" and segs[-1].load1 == 0.5


def test_a_support_limit_clamps_only_its_placement() -> None:
    free, steps = _laid_out()
    # the left foot's first placement (step 1): keep its ZMP behind its ankle
    limit = SupportLimit(placement=1, lo=-0.2, hi=0.0)
    segs, _ = _laid_out(limits={LEFT: limit})
    changed = [i for i, (a, b) in enumerate(zip(free, segs, strict=True))
               if not np.array_equal(a.zmp1, b.zmp1)]
    assert changed, "the limit moved no ZMP"
    for i in changed:  # the segments standing on that placement of the left foot
        s = segs[i]
        assert s.stance is LEFT and s.step in (2, 3)
        assert s.zmp1[0] <= float(steps[1].pos[0]) + 1e-12
