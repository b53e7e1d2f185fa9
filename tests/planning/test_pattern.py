"""The walking pattern generator: CoG plans over a whole walk, replanned once per step."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
import pytest
from scipy.integrate import quad

from eventwalk.config import CollocationConfig, GaitConfig
from eventwalk.planning.footsteps import plan_straight
from eventwalk.planning.pattern import PatternGenerator, PatternSample
from eventwalk.planning.three_mass import ThreeMassParams, zmp_from_masses
from eventwalk.planning.zmp import PiecewiseLinear

LEFT0 = np.array([0.0, 0.095, 0.0])
RIGHT0 = np.array([0.0, -0.095, 0.0])
MASSES = ThreeMassParams(m_body=50.0, m_foot=4.0)
GAIT10 = replace(GaitConfig(), n_steps=10)


def _generator(
    gait: GaitConfig = GAIT10,
    col: CollocationConfig | None = None,
    masses: ThreeMassParams = MASSES,
) -> PatternGenerator:
    fs = plan_straight(gait, LEFT0, RIGHT0)
    return PatternGenerator(
        gait, col or CollocationConfig(), masses, fs, left0=LEFT0, right0=RIGHT0
    )


@dataclass
class Walk:
    t: np.ndarray
    samples: list[PatternSample]
    zmp_ref: np.ndarray
    zmp_model: np.ndarray
    replans: list[float]


def _walk(pg: PatternGenerator, dt: float = 1e-3) -> Walk:
    """Sample a whole walk like the controller: start(), then a replan at every step's DSP
    start from the running plan's state."""
    pg.start()
    tl = pg.timeline
    replans = [tl.step_start(k) for k in range(1, tl.n_steps + 1)]
    ts = np.arange(tl.t_start, tl.t_end + 1e-9, dt)
    out: list[PatternSample] = []
    k = 0
    for t in ts:
        while k < len(replans) and t >= replans[k] - 1e-12:
            s = pg.sample(replans[k])
            pg.replan(replans[k], s.cog_pos[:2], s.cog_vel[:2], s.cog_acc[:2])
            k += 1
        out.append(pg.sample(float(t)))
    prm = pg.masses
    cp = np.array([s.cog_pos for s in out])
    ca = np.array([s.cog_acc for s in out])
    fp = np.stack([[s.foot_pos_left for s in out], [s.foot_pos_right for s in out]])
    fa = np.stack([[s.foot_acc_left for s in out], [s.foot_acc_right for s in out]])
    zp = np.array([s.zmp_height for s in out])
    model = zmp_from_masses(
        prm,
        cp[:, :2],
        ca[:, :2],
        cp[:, 2],
        ca[:, 2],
        fp[:, :, :2],
        fa[:, :, :2],
        fp[:, :, 2] + prm.foot_height,
        fa[:, :, 2],
        zp,
    )
    return Walk(ts, out, np.array([s.zmp for s in out]), model, replans)


@pytest.fixture(scope="module")
def walk10() -> Walk:
    return _walk(_generator())


def test_three_mass_zmp_matches_the_reference_over_a_10_step_walk(walk10: Walk) -> None:
    """Required: the ZMP recomputed from the planned CoG and feet (three masses, heavy feet)
    stays within 2 mm of the reference over a whole walk, replanning once per step."""
    err = np.abs(walk10.zmp_model - walk10.zmp_ref)
    assert err.max() < 2e-3
    assert len(walk10.replans) == GAIT10.n_steps + 2  # steps 1 .. n+1 and the final DSP
    # the reference is a real walk: it moves forward by the walk's length and sideways
    assert walk10.zmp_ref[:, 0].max() - walk10.zmp_ref[:, 0].min() > 3.0
    assert walk10.zmp_ref[:, 1].max() - walk10.zmp_ref[:, 1].min() > 0.1


def test_cog_is_continuous_across_replans(walk10: Walk) -> None:
    cp = np.array([s.cog_pos for s in walk10.samples])
    cv = np.array([s.cog_vel for s in walk10.samples])
    ca = np.array([s.cog_acc for s in walk10.samples])
    dt = walk10.t[1] - walk10.t[0]
    assert np.abs(np.diff(cp, axis=0)).max() < 1.0 * dt  # below 1 m/s
    assert np.abs(np.diff(cv, axis=0)).max() < 5.0 * dt  # no velocity jumps
    assert np.abs(np.diff(ca, axis=0)).max() < 0.1  # acceleration continuous (soft row)
    np.testing.assert_allclose(cp[:, 2], GAIT10.cog_height)
    np.testing.assert_allclose(cv[:, 2], 0.0)


def test_the_walk_starts_and_ends_at_rest(walk10: Walk) -> None:
    first, last = walk10.samples[0], walk10.samples[-1]
    np.testing.assert_allclose(first.cog_vel, 0.0, atol=1e-12)
    np.testing.assert_allclose(first.zmp, [0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(first.cog_pos[:2], [0.0, 0.0], atol=1e-12)
    assert np.abs(last.cog_vel).max() < 1e-3
    np.testing.assert_allclose(last.cog_pos[:2], last.zmp, atol=1e-3)
    assert first.support == last.support == "both"
    assert first.load_left == last.load_left == 0.5


def test_start_uses_an_anticipatory_counter_motion() -> None:
    pg = _generator()
    pg.start()
    seg = pg.timeline.segments[0]
    assert seg.zmp_override is not None
    start, counter, end = seg.zmp_override.values
    np.testing.assert_allclose(start, seg.zmp0)
    np.testing.assert_allclose(end, seg.zmp1)
    # the ZMP first moves away from the first stance foot (left, +y), then onto it
    assert counter[1] < 0.0 < end[1]
    assert abs(counter[1]) < 0.05  # inside the support of both feet


def test_samples_follow_the_timeline(walk10: Walk) -> None:
    pg = _generator()
    pg.start()
    tl = pg.timeline
    for seg in tl.segments:
        s = pg.sample(0.5 * (seg.t0 + seg.t1))
        assert (s.phase, s.step, s.support) == (seg.kind, seg.step, seg.support)
        assert (s.segment_t0, s.segment_t1) == (seg.t0, seg.t1)
        if seg.kind == "SSP":
            swing, stance = s.foot(seg.swing or ""), s.foot(seg.stance)
            assert swing[0][2] > 0.03  # lifted
            np.testing.assert_allclose(stance[1], 0.0)
            assert stance[0][2] == 0.0
    with pytest.raises(ValueError):
        pg.sample(1.0).foot("x")


def test_sample_arrays_cannot_corrupt_the_plan() -> None:
    pg = _generator()
    pg.start()
    s = pg.sample(1.2)
    for arr in (s.zmp, s.cog_pos, s.foot_pos_left, s.foot_vel_right, s.foot_pos_right):
        try:
            arr += 1.0
        except ValueError:
            pass  # read-only shared array
    again = pg.sample(1.2)
    fresh = _generator()
    fresh.start()
    ref = fresh.sample(1.2)
    for a, b in (
        (again.zmp, ref.zmp),
        (again.cog_pos, ref.cog_pos),
        (again.foot_pos_left, ref.foot_pos_left),
        (again.foot_pos_right, ref.foot_pos_right),
    ):
        np.testing.assert_array_equal(a, b)


def test_no_plan_yet() -> None:
    with pytest.raises(RuntimeError):
        _generator().sample(0.0)


def test_horizon_is_three_steps_then_the_end_of_the_walk() -> None:
    pg = _generator()
    tl = pg.timeline
    t5 = tl.step_start(5)
    end, at_end = pg.horizon_end(t5)
    assert not at_end
    assert end == pytest.approx(tl.step_end(7))
    assert end - t5 == pytest.approx(3 * GAIT10.step_time)
    end, at_end = pg.horizon_end(tl.step_start(GAIT10.n_steps))
    assert at_end and end == tl.t_end
    pg.start()
    s = pg.sample(t5)
    plan = pg.replan(t5, s.cog_pos[:2], s.cog_vel[:2], s.cog_acc[:2])
    assert plan.t0 == t5 and plan.t1 == pytest.approx(tl.step_end(7))
    # hard initial conditions
    np.testing.assert_allclose(plan.eval(t5), s.cog_pos[:2], atol=1e-12)
    np.testing.assert_allclose(plan.eval(t5, 1), s.cog_vel[:2], atol=1e-10)


def test_terminal_target_is_the_previewed_divergent_component() -> None:
    pg = _generator()
    t_end = pg.timeline.step_end(4)
    P = pg.collocation.terminal_preview
    terms = pg.three_mass_terms(np.array([t_end]))
    omega = math.sqrt(terms.b[0] / -terms.a[0])

    def x_eq(s: float, k: int) -> float:
        tt = pg.three_mass_terms(np.array([t_end + s]))
        return float(tt.r[0, k] / tt.b[0])

    target = pg.terminal_target(t_end)
    for k in range(2):
        val, _ = quad(
            lambda s, k=k: omega * math.exp(-omega * s) * x_eq(s, k),
            0.0,
            P,
            limit=200,
            points=[0.16, 0.8, 0.96],
        )
        val += math.exp(-omega * P) * x_eq(P, k)
        assert target[k] == pytest.approx(val, abs=2e-4)
    # without preview it is the equilibrium point at the horizon's end
    pg0 = _generator(col=replace(CollocationConfig(), terminal_preview=0.0))
    x_end = pg0.three_mass_terms(np.array([t_end]))
    np.testing.assert_allclose(pg0.terminal_target(t_end), x_end.r[0] / x_end.b[0])


def test_plain_capture_condition_is_met_and_preview_makes_plans_agree() -> None:
    """With ``terminal_preview = 0`` the plan ends with its divergent component on the
    equilibrium point (the plain capture condition); consecutive plans then disagree, which
    costs millimetres of ZMP at every replan. The preview removes that."""
    gait = replace(GaitConfig(), n_steps=4)
    col0 = replace(CollocationConfig(), terminal_preview=0.0)
    pg = _generator(gait, col0)
    pg.start()
    t2 = pg.timeline.step_start(2)
    s = pg.sample(t2)
    plan = pg.replan(t2, s.cog_pos[:2], s.cog_vel[:2])
    T = plan.t1
    terms = pg.three_mass_terms(np.array([T]))
    omega = math.sqrt(terms.b[0] / -terms.a[0])
    xi = plan.eval(T) + plan.eval(T, 1) / omega
    np.testing.assert_allclose(xi, terms.r[0] / terms.b[0], atol=1e-3)
    w0 = _walk(pg, 2e-3)
    err0 = np.abs(w0.zmp_model - w0.zmp_ref).max()
    pg1 = _generator(gait)
    w1 = _walk(pg1, 2e-3)
    err1 = np.abs(w1.zmp_model - w1.zmp_ref).max()
    assert err1 < 1e-3 < err0


def test_walk_with_a_lower_foothold_varies_the_height() -> None:
    """A step 3 cm down (set_foothold): the upper body's height follows the support over a
    step, time-varying z_b in the three-mass ODE, and the ZMP still matches."""
    gait = replace(GaitConfig(), n_steps=6)
    pg = _generator(gait)
    p = pg.footsteps[3].pos.copy()
    p[2] = -0.03
    pg.set_foothold(3, p)
    w = _walk(pg, 2e-3)
    z = np.array([s.cog_pos[2] for s in w.samples])
    zdd = np.array([s.cog_acc[2] for s in w.samples])
    assert z[0] == pytest.approx(gait.cog_height)
    assert z[-1] == pytest.approx(gait.cog_height - 0.03)
    assert np.abs(zdd).max() > 0.01
    assert np.abs(w.zmp_model - w.zmp_ref).max() < 2e-3
    assert w.samples[-1].foot_pos_left[2] == pytest.approx(-0.03)


def test_massless_feet_reduce_to_the_pendulum() -> None:
    pg = _generator(replace(GaitConfig(), n_steps=3), masses=ThreeMassParams(60.0, 0.0))
    w = _walk(pg, 2e-3)
    cp = np.array([s.cog_pos for s in w.samples])
    ca = np.array([s.cog_acc for s in w.samples])
    lipm = cp[:, :2] - GAIT10.cog_height / 9.81 * ca[:, :2]
    np.testing.assert_allclose(lipm, w.zmp_ref, atol=2e-3)


def _model_zmp(prm: ThreeMassParams, s: PatternSample) -> np.ndarray:
    feet = (s.foot_pos_left, s.foot_pos_right)
    acc = (s.foot_acc_left, s.foot_acc_right)
    return zmp_from_masses(
        prm,
        s.cog_pos[:2],
        s.cog_acc[:2],
        s.cog_pos[2],
        s.cog_acc[2],
        np.stack([f[:2] for f in feet]),
        np.stack([a[:2] for a in acc]),
        np.array([f[2] for f in feet]) + prm.foot_height,
        np.array([a[2] for a in acc]),
        s.zmp_height,
    )


def test_replanning_every_cycle_stays_consistent() -> None:
    """Replans at arbitrary times (the glide phase replans every cycle): the knots are
    shifted to keep the reference's kinks on them, so the plan stays on the reference."""
    pg = _generator(replace(GaitConfig(), n_steps=5))
    pg.start()
    tl = pg.timeline
    s = pg.sample(tl.step_start(1))
    pg.replan(tl.step_start(1), s.cog_pos[:2], s.cog_vel[:2], s.cog_acc[:2])
    t2 = tl.step_start(2)
    worst = 0.0
    shifted = 0
    prev = pg.sample(t2)
    for t in np.arange(t2 + 3e-4, t2 + 0.5, 2e-3):
        s = pg.sample(float(t))
        plan = pg.replan(float(t), s.cog_pos[:2], s.cog_vel[:2], s.cog_acc[:2])
        shifted += plan.t0 < t - 1e-9
        new = pg.sample(float(t))
        np.testing.assert_allclose(new.cog_pos, s.cog_pos, atol=1e-12)
        np.testing.assert_allclose(new.cog_vel, s.cog_vel, atol=1e-10)
        worst = max(worst, float(np.abs(_model_zmp(pg.masses, new) - new.zmp).max()))
        assert np.abs(new.cog_pos - prev.cog_pos).max() < 1e-2
        prev = new
    assert shifted > 100
    assert worst < 1e-3


def test_event_edits_reach_the_plan() -> None:
    """Early contact: stop the swing and take the reached foothold; late contact: stretch the
    SSP and hold the ZMP (override). The next replan follows the edited references."""
    pg = _generator(replace(GaitConfig(), n_steps=5))
    pg.start()
    tl = pg.timeline
    ssp = [seg for seg in tl.segments if seg.kind == "SSP" and seg.step == 2][0]
    t_c = ssp.t0 + 0.8 * ssp.duration
    s = pg.sample(t_c)
    traj = pg.stop_swing(t_c, 0.04)
    reached = traj.end_state()[0]
    pg.set_foothold(2, reached)
    after = pg.sample(t_c + 0.1)
    np.testing.assert_allclose(after.foot(ssp.swing or "")[0], reached)
    np.testing.assert_allclose(after.foot(ssp.swing or "")[1], 0.0, atol=1e-12)
    assert tl.footsteps[3].pos[2] == pytest.approx(reached[2])
    # late contact of step 3: the SSP is stretched by 0.1 s with the ZMP held at the toe
    ssp3 = [seg for seg in tl.segments if seg.kind == "SSP" and seg.step == 3][0]
    t_end = ssp3.t1
    pg.shift_after(t_end - 1e-3, 0.1)
    assert ssp3.t1 == pytest.approx(t_end + 0.1)
    # eq. (4)-like: the ZMP keeps moving forward 1 cm beyond the toe point, then holds
    glide = PiecewiseLinear(
        [ssp3.t0, t_end, t_end + 0.05, ssp3.t1],
        [ssp3.zmp0, ssp3.zmp1, ssp3.zmp1 + [0.01, 0.0], ssp3.zmp1 + [0.01, 0.0]],
    )
    pg.override_zmp(t_end, glide)
    s = pg.sample(tl.step_start(3))
    pg.replan(tl.step_start(3), s.cog_pos[:2], s.cog_vel[:2], s.cog_acc[:2])
    np.testing.assert_allclose(pg.sample(ssp3.t1 - 0.01).zmp, ssp3.zmp1 + [0.01, 0.0])
    # the state at the replan came from the unedited plan (the foot landed short), so the
    # new one must deviate from the edited reference at first; the least-squares plan puts
    # the deviation early and lets it decay (about exp(-omega t))
    err = [
        float(np.abs(_model_zmp(pg.masses, smp) - smp.zmp).max())
        for smp in (pg.sample(float(t)) for t in np.linspace(tl.step_start(3), ssp3.t1, 60))
    ]
    assert max(err) > 1e-2
    assert max(err[45:-1]) < 0.2 * max(err)
