"""The upper body's height plan (H1, H2) and the three-mass pattern that takes it."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from eventwalk.config import CollocationConfig, GaitConfig
from eventwalk.planning.footsteps import plan_straight
from eventwalk.planning.height_plan import QUINTIC_PEAK, HeightPlan, ramp_duration
from eventwalk.planning.pattern import PatternGenerator
from eventwalk.planning.three_mass import ThreeMassParams, zmp_from_masses

LEFT0 = np.array([0.0, 0.095, 0.0])
RIGHT0 = np.array([0.0, -0.095, 0.0])
MASSES = ThreeMassParams(m_body=50.0, m_foot=4.0, foot_height=0.09)


def _flat(t: object) -> tuple[object, object, object]:
    z = np.zeros(np.shape(t)) if not isinstance(t, float) else 0.0
    return z, z, z


def _numeric(plan: HeightPlan, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    z, zd, zdd = plan.evaluate(t)
    return z, np.gradient(z, t), np.gradient(np.gradient(z, t), t)


def test_a_ramp_ends_at_rest_on_its_target_within_the_acceleration_limit() -> None:
    plan = HeightPlan(_flat)
    T = ramp_duration(-0.06, 3.0, 0.05)
    assert T == pytest.approx(np.sqrt(QUINTIC_PEAK * 0.06 / 3.0))
    plan.ramp(1.0, -0.06, T)
    t = np.linspace(0.9, 1.0 + T + 0.1, 4001)
    z, zd, zdd = plan.evaluate(t)
    assert z[0] == 0.0 and z[-1] == pytest.approx(-0.06)
    assert plan.target == pytest.approx(-0.06)
    assert np.abs(zdd).max() <= 3.0 * (1 + 1e-6)
    assert np.abs(zdd).max() > 2.9  # the limit is used, not an arbitrary slow ramp
    # the derivatives are those of the value
    _, nzd, _ = _numeric(plan, t)
    assert np.abs(nzd - zd)[5:-5].max() < 1e-3


def test_a_replan_in_motion_is_continuous_in_value_speed_and_acceleration() -> None:
    plan = HeightPlan(_flat)
    plan.ramp(0.0, -0.05, 0.3)
    before = plan.evaluate(0.1)
    plan.ramp(0.1, -0.09, 0.3)
    after = plan.evaluate(0.1)
    assert after == pytest.approx(before, abs=1e-12)
    assert before[1] < -0.1  # it was moving
    assert plan.evaluate(0.4) == pytest.approx((-0.09, 0.0, 0.0), abs=1e-12)


def test_the_return_is_one_ramp_of_the_body_to_the_new_ground() -> None:
    """H2: with the support height blending from 0 to -0.1 over [0.2, 1.0], the body (support
    plus offset) goes from where it was to the new ground level as one quintic."""

    def support(t: object) -> tuple[object, object, object]:
        s = np.clip((np.asarray(t, dtype=np.float64) - 0.2) / 0.8, 0.0, 1.0)
        q = 10 * s**3 - 15 * s**4 + 6 * s**5
        dq = (30 * s**2 - 60 * s**3 + 30 * s**4) / 0.8
        ddq = (60 * s - 180 * s**2 + 120 * s**3) / 0.64
        out = (-0.1 * q, -0.1 * dq, -0.1 * ddq)
        return tuple(float(v) for v in out) if isinstance(t, float) else out

    plan = HeightPlan(support)
    plan.ramp(0.0, -0.04, 0.2)  # lowered by 4 cm by the touchdown at 0.2
    state = plan.evaluate(0.2)
    plan.return_to(0.2, -0.1, 0.8)
    after = plan.evaluate(0.2)
    assert after[:2] == pytest.approx(state[:2], abs=1e-12)  # continuous at the switch
    assert after[2] == pytest.approx(float(support(0.2)[2]) * -1.0, abs=1e-9)  # body at 0 acc
    t = np.linspace(0.2, 1.2, 2001)
    dz = plan.evaluate(t)[0]
    body = np.asarray(support(t)[0]) + dz
    assert body[0] == pytest.approx(-0.04)
    assert body[-1] == pytest.approx(-0.1) and dz[-1] == pytest.approx(0.0, abs=1e-12)
    assert np.all(np.diff(body) <= 1e-12)  # monotone down: no bump


def _lowering_walk(height_in_pattern: bool) -> float:
    """Largest |ZMP of the three masses - reference| over a walk whose body is lowered by
    8 cm in one step's SSP and returned over the next (the plan replanned at every step
    start and while lowering, as the controller does)."""
    gait = replace(GaitConfig(), n_steps=6)
    fs = plan_straight(gait, LEFT0, RIGHT0)
    pg = PatternGenerator(
        gait, CollocationConfig(), MASSES, fs, left0=LEFT0, right0=RIGHT0
    )
    plan = HeightPlan(pg.timeline.support_height)
    pg.height_plan = plan
    tl = pg.timeline
    t_low = tl.step_start(3) + gait.t_dsp  # the SSP of step 3
    plan.ramp(t_low, -0.08, 0.4)
    plan.return_to(t_low + 0.5, 0.0, tl.step_end(4) - t_low - 0.5)
    if height_in_pattern:
        pg.start()
    else:  # the CoG planned for the constant height, the body lowered anyway
        pg.height_plan = None
        pg.start()
    replans = sorted([tl.step_start(k) for k in range(1, tl.n_steps + 1)] + [t_low + 0.1])
    ts = np.arange(tl.t_start, tl.t_end, 2e-3)
    rows = []
    k = 0
    for t in ts:
        while k < len(replans) and t >= replans[k] - 1e-12:
            s = pg.sample(replans[k])
            pg.replan(replans[k], s.cog_pos[:2], s.cog_vel[:2], s.cog_acc[:2])
            k += 1
        s = pg.sample(float(t))
        dz, _, dzdd = plan.evaluate(float(t))
        if pg.height_plan is None:
            rows.append((s, s.cog_pos[2] + dz, s.cog_acc[2] + dzdd))
        else:
            rows.append((s, s.cog_pos[2], s.cog_acc[2]))
    smp = [r[0] for r in rows]
    fp = np.stack([[s.foot_pos_left for s in smp], [s.foot_pos_right for s in smp]])
    fa = np.stack([[s.foot_acc_left for s in smp], [s.foot_acc_right for s in smp]])
    model = zmp_from_masses(
        MASSES,
        np.array([s.cog_pos[:2] for s in smp]),
        np.array([s.cog_acc[:2] for s in smp]),
        np.array([r[1] for r in rows]),
        np.array([r[2] for r in rows]),
        fp[:, :, :2],
        fa[:, :, :2],
        fp[:, :, 2] + MASSES.foot_height,
        fa[:, :, 2],
        np.array([s.zmp_height for s in smp]),
    )
    ref = np.array([s.zmp for s in smp])
    window = (ts > t_low - 0.1) & (ts < tl.step_end(4))
    return float(np.abs(model - ref)[window].max())


def test_the_zmp_of_the_planned_masses_is_the_reference_during_a_lowering() -> None:
    """Required (issue 10): the ZMP recomputed from the planned masses -- the body at its
    time-varying height -- matches the reference to < 1 mm while the body is lowered 8 cm
    and returned; a CoG planned for the constant height misses it by far more."""
    assert _lowering_walk(height_in_pattern=True) < 1e-3
    assert _lowering_walk(height_in_pattern=False) > 5e-3
