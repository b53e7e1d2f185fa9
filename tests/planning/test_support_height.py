"""The support height: the smoothstep blends by hand, floats and arrays alike."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from eventwalk.config import GaitConfig
from eventwalk.planning.footsteps import plan_straight
from eventwalk.planning.segment import Segment
from eventwalk.planning.support_height import blend_height, height_blends
from eventwalk.planning.timeline import Timeline


def test_one_blend_by_hand() -> None:
    base, blends = 0.1, [(1.0, 3.0, 0.2)]
    assert blend_height(base, blends, 0.5) == (0.1, 0.0, 0.0)  # before: the base
    z, zd, zdd = blend_height(base, blends, 2.0)  # s = 1/2: q = 1/2, q' = 15/8, q'' = 0
    assert z == pytest.approx(0.2) and zd == pytest.approx(0.2 / 2.0 * 15.0 / 8.0)
    assert zdd == pytest.approx(0.0, abs=1e-15)
    z, zd, zdd = blend_height(base, blends, 1.5)  # s = 1/4
    assert z == pytest.approx(0.1 + 0.2 * (10 / 64 - 15 / 256 + 6 / 1024))
    assert zdd == pytest.approx(0.2 / 4.0 * 60.0 * 0.25 * 0.75 * 0.5)
    assert blend_height(base, blends, 4.0) == pytest.approx((0.3, 0.0, 0.0))  # after: rests


def test_blends_add_and_arrays_match_floats() -> None:
    blends = [(0.0, 1.0, -0.05), (0.5, 2.0, 0.08)]
    t = np.linspace(-0.5, 2.5, 301)
    z, zd, zdd = blend_height(0.02, blends, t)
    assert z.shape == zd.shape == zdd.shape == t.shape
    for i in (0, 37, 150, 222, 300):
        assert blend_height(0.02, blends, float(t[i])) == pytest.approx((z[i], zd[i], zdd[i]))
    assert z[0] == 0.02 and z[-1] == pytest.approx(0.05)
    np.testing.assert_allclose(np.gradient(z, t)[2:-2], zd[2:-2], atol=2e-4)


def test_height_blends_of_the_segments() -> None:
    gait = replace(GaitConfig(), n_steps=3)
    left0, right0 = np.array([0.0, 0.095, 0.0]), np.array([0.0, -0.095, 0.0])
    tl = Timeline(gait, plan_straight(gait, left0, right0), left0, right0)
    assert height_blends(tl.segments) == []  # flat: no blend
    tl.set_foothold(2, tl.footsteps[2].pos + np.array([0.0, 0.0, 0.04]))
    dsp = [s for s in tl.segments if s.kind == "DSP" and s.step == 3][0]
    assert height_blends(tl.segments) == [(dsp.t0, dsp.blend_t1, pytest.approx(0.04))]
    # a DSP without a duration or without a height change, or an SSP, blends nothing
    segs = [
        Segment("DSP", 1.0, 1.0, 0, 1.0, blend_t1=1.0, height_from=0.0, height_to=0.1),
        Segment("DSP", 1.0, 2.0, 0, 2.0, blend_t1=3.0, height_from=0.1, height_to=0.1),
        Segment("SSP", 2.0, 3.0, 0, 3.0, blend_t1=4.0, height_from=0.0, height_to=0.1),
    ]
    assert height_blends(segs) == []
    segs[0].t1 = segs[0].ramp_t1 = segs[0].blend_t1 = 1.5
    assert height_blends(segs) == [(1.0, 1.5, 0.1)]
