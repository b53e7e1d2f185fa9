"""The walking timeline: segments, references and their editing for the event phases."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from eventwalk.config import GaitConfig
from eventwalk.planning.footsteps import plan_straight
from eventwalk.planning.timeline import Timeline
from eventwalk.planning.zmp import PiecewiseLinear
from eventwalk.robot.params import RobotParams

GAIT = replace(GaitConfig(), n_steps=4)
LEFT0 = np.array([0.0, 0.095, 0.0])
RIGHT0 = np.array([0.0, -0.095, 0.0])


def _timeline(gait: GaitConfig = GAIT) -> Timeline:
    return Timeline(gait, plan_straight(gait, LEFT0, RIGHT0), LEFT0, RIGHT0)


def test_segment_sequence_and_timing() -> None:
    tl = _timeline()
    segs = tl.segments
    n = len(tl.footsteps)
    assert n == GAIT.n_steps + 2
    assert len(segs) == 2 * n + 2
    assert [s.kind for s in segs] == ["DSP", "SSP"] * n + ["DSP", "DSP"]
    assert segs[0].duration == pytest.approx(GAIT.start_time)
    for s in segs[1 : 2 * n]:
        assert s.duration == pytest.approx(GAIT.t_ssp if s.kind == "SSP" else GAIT.t_dsp)
    assert segs[-2].duration == pytest.approx(GAIT.t_dsp)
    assert segs[-1].duration == pytest.approx(GAIT.stand_time)
    for a, b in zip(segs[:-1], segs[1:], strict=True):
        assert a.t1 == b.t0
    assert [s.step for s in segs] == [k for k in range(n) for _ in (0, 1)] + [n, n]
    for s in segs:
        if s.kind == "SSP":
            assert s.swing == tl.footsteps[s.step].side and s.stance != s.swing
            assert s.support == s.stance
        else:
            assert s.support == "both" and s.swing is None
    assert segs[1].swing == "r"  # the right foot swings first
    assert tl.t_end == pytest.approx(
        GAIT.start_time + n * GAIT.step_time - GAIT.t_dsp + GAIT.t_dsp + GAIT.stand_time
    )


def test_zmp_is_continuous_and_inside_the_support() -> None:
    tl = _timeline()
    robot = RobotParams()
    for a, b in zip(tl.segments[:-1], tl.segments[1:], strict=True):
        np.testing.assert_allclose(a.zmp1, b.zmp0, atol=1e-15)
    # standing: between the feet at both ends of the walk
    np.testing.assert_allclose(tl.segments[0].zmp0, [0.0, 0.0])
    last = tl.footsteps[-1].pos
    np.testing.assert_allclose(tl.segments[-1].zmp1, [last[0], 0.0], atol=1e-12)
    ts = np.linspace(tl.t_start, tl.t_end, 3001)
    refs = tl.evaluate(ts)
    for i, t in enumerate(ts):
        seg = tl.segment_at(float(t))
        if seg.kind != "SSP":
            continue
        foot = seg.left if seg.stance == "l" else seg.right
        dx, dy = refs.zmp[i] - foot[:2]
        assert -robot.heel_back < dx < robot.sole_length - robot.heel_back
        assert abs(dy) < robot.sole_width / 2
        assert dy * foot[1] <= 0  # towards the body centre
    np.testing.assert_allclose(refs.zmp, tl.zmp_reference().eval(ts), atol=1e-12)


def test_feet_and_load() -> None:
    tl = _timeline()
    ts = np.linspace(tl.t_start, tl.t_end, 4001)
    refs = tl.evaluate(ts)
    # continuous feet (no jumps between samples 3.2 ms apart beyond swing speed)
    assert np.abs(np.diff(refs.feet_pos, axis=1)).max() < 0.01
    # each footstep is reached at the end of its SSP and kept
    for seg in tl.segments:
        if seg.kind == "SSP":
            f = 0 if seg.swing == "l" else 1
            r = tl.evaluate(np.array([seg.t1 - 1e-9, seg.t1 + 1e-3]))
            np.testing.assert_allclose(r.feet_pos[f, 0], tl.footsteps[seg.step].pos, atol=1e-6)
            np.testing.assert_allclose(r.feet_pos[f, 1], tl.footsteps[seg.step].pos, atol=1e-12)
    assert refs.feet_pos[:, :, 2].max() == pytest.approx(GAIT.swing_height, abs=1e-4)
    assert refs.feet_pos[:, :, 2].min() == pytest.approx(0.0, abs=1e-12)
    np.testing.assert_allclose(refs.load_left[0], 0.5)
    np.testing.assert_allclose(refs.load_left[-1], 0.5)
    assert np.all((refs.load_left >= 0) & (refs.load_left <= 1))
    assert np.abs(np.diff(refs.load_left)).max() < 0.05  # continuous
    for seg in tl.segments:
        if seg.kind == "SSP":
            mid = tl.evaluate(np.array([0.5 * (seg.t0 + seg.t1)]))
            assert mid.load_left[0] == (1.0 if seg.stance == "l" else 0.0)
    np.testing.assert_allclose(refs.support_height, 0.0)


def test_set_foothold_propagates_the_height() -> None:
    tl = _timeline()
    k = 2
    new = tl.footsteps[k].pos + np.array([0.01, 0.0, -0.03])
    tl.set_foothold(k, new)
    np.testing.assert_allclose(tl.footsteps[k].pos, new)
    for fs in tl.footsteps[k + 1 :]:
        assert fs.pos[2] == pytest.approx(-0.03)
    for fs in tl.footsteps[:k]:
        assert fs.pos[2] == 0.0
    ssp = [s for s in tl.segments if s.kind == "SSP" and s.step == k][0]
    assert ssp.swing_traj is not None
    np.testing.assert_allclose(ssp.swing_traj.eval(ssp.t1 - ssp.t0)[0], new, atol=1e-12)
    # the support height blends over the step after, smoothly, to the new height
    dsp = [s for s in tl.segments if s.kind == "DSP" and s.step == k + 1][0]
    t = np.linspace(dsp.t0 - 0.1, dsp.blend_t1 + 0.1, 2001)
    z, zd, zdd = tl.support_height(t)
    assert z[0] == pytest.approx(0.0) and z[-1] == pytest.approx(-0.03)
    assert np.abs(np.diff(z)).max() < 1e-4
    assert np.abs(np.diff(zdd)).max() < 1e-2  # C2
    np.testing.assert_allclose(np.gradient(z, t)[5:-5], zd[5:-5], atol=1e-5)
    assert dsp.blend_t1 == pytest.approx(dsp.t1 + GAIT.t_ssp)
    zs, zds, zdds = tl.support_height(float(t[700]))
    assert (zs, zds, zdds) == pytest.approx((z[700], zd[700], zdd[700]))
    ssp_next = [s for s in tl.segments if s.kind == "SSP" and s.step == k + 1][0]
    assert ssp_next.zp0 == pytest.approx(-0.03)
    with pytest.raises(ValueError):
        tl.set_foothold(99, new)


def test_shift_after_stretches_the_running_segment_continuously() -> None:
    tl = _timeline()
    ssp = tl.segments[3]
    t = ssp.t0 + 0.5 * ssp.duration
    before = tl.evaluate(np.array([t]))
    old = [(s.t0, s.t1) for s in tl.segments]
    tl.shift_after(t, 0.25)
    after = tl.evaluate(np.array([t]))
    np.testing.assert_allclose(after.zmp, before.zmp)
    np.testing.assert_allclose(after.feet_pos, before.feet_pos)
    for i, (s, (t0, t1)) in enumerate(zip(tl.segments, old, strict=True)):
        if i < 3:
            assert (s.t0, s.t1) == (t0, t1)
        elif i == 3:
            assert (s.t0, s.t1) == (t0, t1 + 0.25)
        else:
            assert (s.t0, s.t1) == pytest.approx((t0 + 0.25, t1 + 0.25))
    # after its nominal end the stretched segment holds the ramp's end and the landed foot
    hold = tl.evaluate(np.array([old[3][1] + 0.1]))
    np.testing.assert_allclose(hold.zmp[0], ssp.zmp1)
    f = 0 if ssp.swing == "l" else 1
    np.testing.assert_allclose(hold.feet_pos[f, 0], tl.footsteps[ssp.step].pos, atol=1e-12)
    np.testing.assert_allclose(hold.feet_vel[f, 0], 0.0, atol=1e-12)
    assert tl.segment_at(old[3][1] + 0.1) is ssp
    with pytest.raises(ValueError):
        tl.shift_after(t, -(ssp.t1 - t) - 0.01)  # would end the running segment before t


def test_override_zmp_and_stop_swing() -> None:
    tl = _timeline()
    ssp = tl.segments[5]
    t = ssp.t0 + 0.3
    tm = ssp.t0 + 0.25
    tl.override_zmp(t, PiecewiseLinear([ssp.t0, tm, ssp.t1], [[1.0, 2.0], [2.0, 3.0], [2.0, 3.0]]))
    r = tl.evaluate(np.array([ssp.t0 + 0.125, ssp.t1 - 0.01]))
    np.testing.assert_allclose(r.zmp, [[1.5, 2.5], [2.0, 3.0]])
    assert tm in tl.kinks(ssp.t0 - 1, ssp.t1 + 1)
    with pytest.raises(ValueError):
        tl.override_zmp(t, PiecewiseLinear([0.0, 1.0], [0.0, 1.0]))
    tl.override_zmp(t, None)
    np.testing.assert_allclose(tl.evaluate(np.array([t])).zmp[0], ssp.zmp0 + ssp.ramp(t) * ssp.dzmp)

    p_before, v_before, a_before = ssp.swing_at(t)
    traj = tl.stop_swing(t, 0.05)
    p, v, a = ssp.swing_at(t)
    np.testing.assert_allclose(p, p_before, atol=1e-12)
    np.testing.assert_allclose(v, v_before, atol=1e-12)
    np.testing.assert_allclose(a, a_before, atol=1e-9)
    p_end, v_end, _ = ssp.swing_at(t + 0.2)
    np.testing.assert_allclose(p_end, traj.end_state()[0])
    np.testing.assert_allclose(v_end, 0.0, atol=1e-12)
    f = 0 if ssp.swing == "l" else 1
    r = tl.evaluate(np.array([t - 0.01, t + 0.02, t + 0.2]))
    np.testing.assert_allclose(r.feet_pos[f, 1], ssp.swing_at(t + 0.02)[0])
    np.testing.assert_allclose(r.feet_pos[f, 2], p_end)
    with pytest.raises(ValueError):
        tl.stop_swing(tl.segments[4].t0 + 0.01, 0.05)  # a DSP


def test_kinks_are_the_segment_boundaries() -> None:
    tl = _timeline()
    s = tl.segments
    k = tl.kinks(s[2].t0, s[5].t1)
    np.testing.assert_allclose(k, [s[3].t0, s[4].t0, s[5].t0])


def test_limit_support_clamps_that_placement_only() -> None:
    from eventwalk.planning.support_limits import SupportLimit
    from eventwalk.types import Side

    tl = _timeline()
    fs = tl.footsteps
    k = next(i for i, f in enumerate(fs) if f.side is Side.RIGHT)  # the first right step
    ssp_k = next(s for s in tl.segments if s.kind == "SSP" and s.step == k)
    stand = next(s for s in tl.segments if s.kind == "SSP" and s.step == k + 1)
    later = next(s for s in tl.segments if s.kind == "SSP" and s.step == k + 3)
    x = float(fs[k].pos[0])
    before_later = later.zmp0.copy()
    # the right foot, put down at step k, is supported on [0.05, 0.15] only (a toe on a step)
    tl.limit_support(Side.RIGHT, ssp_k.t1 + 0.01, SupportLimit.with_margin(-1, 0.05, 0.15, 0.015))
    assert tl.support_limits[Side.RIGHT].placement == k
    # the SSP standing on it: heel point x - 0.03 -> x + 0.065, toe point x + 0.07 stays
    assert stand.zmp0[0] == pytest.approx(x + 0.065)
    assert stand.zmp1[0] == pytest.approx(x + 0.07)
    # the DSP before it ends where that SSP starts (continuous ZMP)
    dsp = next(s for s in tl.segments if s.kind == "DSP" and s.t1 == stand.t0)
    assert dsp.zmp1 == pytest.approx(stand.zmp0)
    # the next placement of the right foot plans on the whole sole again
    assert later.zmp0 == pytest.approx(before_later)


def test_shift_footholds_moves_that_step_and_later_ones_and_re_aims_the_swing() -> None:
    tl = _timeline()
    seg = next(s for s in tl.segments if s.kind == "SSP" and s.step == 2)
    t = seg.t0 + 0.4 * (seg.t1 - seg.t0)
    before = [f.pos.copy() for f in tl.footsteps]
    nxt = next(s for s in tl.segments if s.kind == "SSP" and s.step == 3)
    zmp_before = nxt.zmp0.copy()
    refs0 = tl.evaluate(np.array([t]))
    tl.shift_footholds(2, (0.05, -0.02), t)
    for j, (old, new) in enumerate(zip(before, tl.footsteps, strict=True)):
        expect = old + (np.array([0.05, -0.02, 0.0]) if j >= 2 else 0.0)
        np.testing.assert_allclose(new.pos, expect, atol=1e-15)
    refs1 = tl.evaluate(np.array([t]))
    for a, b in ((refs0.feet_pos, refs1.feet_pos), (refs0.feet_vel, refs1.feet_vel),
                 (refs0.feet_acc, refs1.feet_acc)):
        np.testing.assert_allclose(b, a, atol=1e-9)  # no jump of the swing foot at t
    f = 0 if seg.swing == "l" else 1
    end = tl.evaluate(np.array([seg.t1]))
    np.testing.assert_allclose(end.feet_pos[f, 0], tl.footsteps[2].pos, atol=1e-9)
    # the ZMP of the following SSP is planned on the moved foot
    np.testing.assert_allclose(nxt.zmp0, zmp_before + np.array([0.05, -0.02]), atol=1e-12)


def test_shift_footholds_rejects_an_unknown_step() -> None:
    tl = _timeline()
    with pytest.raises(ValueError, match="no step"):
        tl.shift_footholds(len(tl.footsteps), (0.01, 0.0), 0.0)
