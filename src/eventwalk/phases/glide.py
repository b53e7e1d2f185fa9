"""The glide phase: the response to late contact (paper Fig. 5, eqs. 3-10; method.md §5).

The planned SSP ends with the swing foot not yet on the ground. The glide phase extends the
step until contact is sensed (its duration ``t_g``), keeping the robot from tilting over and
seeking a firm contact:

* **ZMP** (eq. 4): it keeps the SSP's motion until ``x_B``, the stance foot's front edge less
  ``EventConfig.safety_margin``, and stops there; ``y_p`` stays.
* **Swing foot, vertical**: held, and lowered by the force control (the load distribution
  shifts towards it as in a DSP, so its desired normal force grows; it descends at most at
  ``glide_lower_speed``) until it touches.
* **CoG**: eq. (1) integrated further with that ZMP and the held swing foot; it accelerates
  forwards while the stance foot stays on the ground.
* **Swing foot, horizontal** (eqs. 7-9): the foothold moves so that the linear inverted
  pendulum keeps the orbital energy it had at the end of the SSP about the planned foothold
  (:mod:`~eventwalk.planning.orbital_energy`), in x and, equally, in y. The rule moves the
  foot with the CoG, at the CoG's speed, from the first cycle; ``EventConfig.
  glide_blend_time`` > 0 blends it in from the planned foothold instead, so the foot, at
  rest at the end of its swing, gets no velocity step (off by default). Beyond the paper,
  ``EventConfig.glide_deadband`` weights it by the foot's descent so far
  (:mod:`~eventwalk.planning.deadband`, eqs. D1-D2): a centimetre of height error moves
  no foothold. And beyond the paper (``EventConfig.glide_estimated_com``, on by default)
  the CoG position it takes is the estimated one::

      x_cog = x_cmd + (c_est - c_cmd)                                           (8a)

  (``PhaseFeedback.com_error``; the velocity and acceleration stay the command's): a robot
  that lags its plan when the glide starts (its body pitched back after a step up) gets the
  foot under its CoM, not under the plan's CoG, which runs away from it.

On contact: the foot's position (with the force control's lowering) becomes the foothold
and every later foothold is planned at its height; the DSP is shortened (eq. 3, the later
steps shift when ``t_min`` binds) with the ZMP moving to the new foot in ``t*_d`` (eq. 5);
the CoG is replanned from the glide's state; and if ``t_g`` exceeded
``replan_glide_time``, footstep ``n+1`` is replanned by eq. (10).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from eventwalk.phases.base import Command, Phase, PhaseContext
from eventwalk.planning.deadband import deadband_weight
from eventwalk.planning.event_timing import dsp_zmp, glide_zmp, shortened_dsp
from eventwalk.planning.orbital_energy import (
    GlideReference,
    blend_weight,
    glide_foothold,
    replan_next_foothold,
)
from eventwalk.planning.pattern import PatternSample
from eventwalk.types import LEFT, FloatArray, PhaseName, Side


@dataclass
class GlideState:
    """What the glide phase keeps from its start to the contact."""

    step: int
    swing: Side
    stance: Side
    t_end: float
    """The planned end of the SSP (start of the glide)."""
    cog_pos: FloatArray
    cog_vel: FloatArray
    cog_acc: FloatArray
    refs: tuple[GlideReference, GlideReference]
    """Eq. (7)'s stored reference, x and y."""
    foot_planned: FloatArray
    foot: FloatArray
    zmp: FloatArray
    glide_s: float = 0.0
    """The glide's duration so far [s]."""


LEAD = 2
"""The extended SSP is kept this many control cycles ahead of the clock."""


class Glide(Phase):
    name = PhaseName.GLIDE
    extends_step = True
    estimated_com = True
    """Whether eq. (8a) may act (``EventConfig.glide_estimated_com``); the height mode's
    glide keeps the paper's eq. (8) (its figures are issue 10's)."""

    def __init__(self) -> None:
        self.state: GlideState | None = None

    # ---------------------------------------------------------------- entry
    def enter(self, ctx: PhaseContext, sample: PatternSample) -> None:
        cur, last = ctx.current, ctx.last
        if cur is None or last is None:
            raise RuntimeError("the glide phase needs a running step and a previous command")
        cfg = ctx.cfg
        pattern = ctx.pattern
        tl = pattern.timeline
        dt = cfg.sim.control_dt
        t_end = cur.t1
        # extend the SSP (the later segments move with it) so it runs at t and beyond
        pattern.shift_after(t_end, max(ctx.t - t_end, 0.0) + LEAD * dt)
        seg = tl.segment_at(ctx.t)
        # eq. (4): the ZMP keeps the SSP's velocity until the stance foot's front edge
        t_ssp = max(seg.ramp_t1 - seg.t0, dt)
        h_g = float(seg.dzmp[0]) / t_ssp
        stance_pos = seg.left if cur.stance is LEFT else seg.right
        p = cfg.robot
        x_b = float(stance_pos[0]) + (p.sole_length - p.heel_back) - cfg.events.safety_margin
        zmp_end = np.asarray(seg.zmp0 + seg.dzmp, dtype=np.float64)
        pattern.override_zmp(ctx.t, glide_zmp(t_end, zmp_end, h_g, x_b))
        # eq. (7), right side: the energy at the end of the SSP about the planned foothold
        z = cfg.gait.cog_height
        foot_planned = np.array(pattern.footsteps[cur.step].pos, dtype=np.float64)
        refs = tuple(
            GlideReference.at_end_of_ssp(
                float(last.cog_pos[i]), float(last.cog_vel[i]), float(foot_planned[i]), z
            )
            for i in (0, 1)
        )
        self.state = GlideState(
            step=cur.step,
            swing=cur.swing,
            stance=cur.stance,
            t_end=t_end,
            cog_pos=np.array(last.cog_pos, dtype=np.float64),
            cog_vel=np.array(last.cog_vel, dtype=np.float64),
            cog_acc=np.array(last.cog_acc, dtype=np.float64),
            refs=(refs[0], refs[1]),
            foot_planned=foot_planned,
            foot=foot_planned.copy(),
            zmp=zmp_end,
        )

    # ---------------------------------------------------------------- every cycle
    def command(self, ctx: PhaseContext, sample: PatternSample) -> Command:
        st = self.state
        assert st is not None
        cfg = ctx.cfg
        dt = cfg.sim.control_dt
        pattern = ctx.pattern
        t = ctx.t
        # keep the SSP running ahead of the clock (the step is extended until contact)
        seg = pattern.timeline.segment_at(t)
        if seg.kind == "SSP" and seg.t1 < t + LEAD * dt:
            pattern.shift_after(t, t + LEAD * dt - seg.t1)
        st.glide_s = t - st.t_end
        # eq. (1) integrated further: a xdd + b x = r, with the glide ZMP and held feet
        terms = pattern.three_mass_terms(np.array([t]))
        a, b = float(terms.a[0]), float(terms.b[0])
        acc = (terms.r[0] - b * st.cog_pos[:2]) / a
        st.cog_acc[:2] = acc
        st.cog_vel[:2] += acc * dt
        st.cog_pos[:2] += st.cog_vel[:2] * dt
        st.cog_pos[2] = sample.cog_pos[2]
        st.zmp = np.asarray(terms.refs.zmp[0], dtype=np.float64)
        # eqs. (7)-(9): the swing foothold that keeps the orbital energy (x; y as well when
        # EventConfig.glide_lateral)
        # the descent so far (the feedback's offset is this glide's once it has run a cycle)
        descent = -ctx.feedback.swing_offset[st.swing] if st.glide_s > dt else 0.0
        # beyond the paper, eq. (8a): the CoG of eq. (8) as estimated, x_cmd + (c_est - c_cmd)
        use = cfg.events.glide_estimated_com and self.estimated_com
        err = ctx.feedback.com_error if use else None
        for i in (0, 1) if cfg.events.glide_lateral else (0,):
            out = glide_foothold(
                st.refs[i],
                float(st.foot_planned[i]),
                float(st.cog_pos[i]) + (err[i] if err is not None else 0.0),
                float(st.cog_vel[i]),
                float(st.cog_acc[i]),
                cfg.events.energy_k,
                z=self.pendulum_height(ctx),
            )
            if out is not None:
                # blended in from the planned foothold (no velocity step at the start)
                dev = out[0] - float(st.foot_planned[i])
                w, _ = blend_weight(st.glide_s, cfg.events.glide_blend_time)
                if cfg.events.glide_deadband:  # beyond the paper: eqs. (D1, D2)
                    w *= deadband_weight(descent, cfg.events.deadband_height,
                                         cfg.events.deadband_ramp)
                st.foot[i] = float(st.foot_planned[i]) + w * dev
        st.foot[2] = float(sample.foot(st.swing)[0][2])  # held vertically
        # the load shifts towards the swing foot as in a DSP: the force control lowers it
        share_swing = min(st.glide_s / max(cfg.gait.t_dsp, dt), 1.0)
        load_left = share_swing if st.swing is LEFT else 1.0 - share_swing
        stance_foot = sample.foot(st.stance)[0]
        left, right = (st.foot, stance_foot) if st.swing is LEFT else (stance_foot, st.foot)
        return Command(
            phase=PhaseName.GLIDE,
            step=st.step,
            zmp=st.zmp.copy(),
            cog_pos=st.cog_pos.copy(),
            cog_vel=st.cog_vel.copy(),
            cog_acc=st.cog_acc.copy(),
            foot_left=left.copy(),
            foot_right=right.copy(),
            load_left=load_left,
            force_left=True,
            force_right=True,
            swing=st.swing,
            lower_swing=True,
        )

    @staticmethod
    def _deadband(ctx: PhaseContext) -> float:
        """Eq. (D1)'s weight at contact, from the descent the force control made."""
        st_side = ctx.current.swing if ctx.current is not None else None
        if st_side is None:
            return 1.0
        ev = ctx.cfg.events
        return deadband_weight(
            -ctx.feedback.swing_offset[st_side], ev.deadband_height, ev.deadband_ramp
        )

    # ---------------------------------------------------------------- hooks
    def pendulum_height(self, ctx: PhaseContext) -> float | None:
        """The pendulum height of eqs. (7)-(9) now (``None``: the one stored at the glide's
        start; a variant lowering the body returns the actual one)."""
        return None

    def min_dsp(self, ctx: PhaseContext) -> float:
        """``t_min`` of eq. (3): the shortest DSP after the glide."""
        return ctx.cfg.events.t_min

    def settle_height(self, ctx: PhaseContext, step: int) -> None:
        """On contact, before the CoG is replanned: plan the body's height from here (a
        variant lowering the body plans its return; the glide phase: nothing)."""

    # ---------------------------------------------------------------- contact
    def next_phase(self, ctx: PhaseContext, sample: PatternSample) -> PhaseName | None:
        st = self.state
        if st is None or not ctx.contact[st.swing]:
            return None
        return PhaseName.DSP

    def exit(self, ctx: PhaseContext, sample: PatternSample) -> tuple[Side, ...]:
        """Contact: the foothold found, the shortened DSP (eqs. 3, 5), replanning (eq. 10).

        Returns the swing foot: its force-control lowering is now in the plan.
        """
        st = self.state
        assert st is not None and ctx.last is not None
        cfg = ctx.cfg
        pattern = ctx.pattern
        tl = pattern.timeline
        t = ctx.t
        dt = cfg.sim.control_dt
        t_g = t - st.t_end
        # end the extended SSP now
        seg = tl.segment_at(t)
        if seg.kind == "SSP" and seg.t1 > t:
            pattern.shift_after(t, t - seg.t1)
        # the foothold actually found: where the commanded foot is in x, y; in z where the
        # foot stopped by the kinematics (the command, lowered by the force control, is a
        # little below by the time contact is confirmed); later footholds at its height
        found = np.array(ctx.last.foot(st.swing), dtype=np.float64)
        found[2] += ctx.feedback.swing_offset[st.swing]
        measured = ctx.feedback.feet_measured.get(st.swing)
        if measured is not None:
            found[2] = max(found[2], measured[2])
        pattern.set_foothold(st.step, found)
        # eq. (3): the shortened DSP; eq. (5): its ZMP from where it is to the new foot
        t_d = cfg.gait.t_dsp
        t_star = shortened_dsp(t_d, t_g, self.min_dsp(ctx))
        if cfg.events.glide_deadband:  # beyond the paper, eq. (D3): a small drop, a full DSP
            t_star = t_d - self._deadband(ctx) * (t_d - t_star)
        probe = t + 0.5 * dt
        dsp = tl.segment_at(probe)
        if dsp.kind == "DSP" and t_d - t_star > 0.0:
            pattern.shift_after(probe, -(t_d - t_star))
        dsp = tl.end_ramps_with_segment(probe)
        pattern.override_zmp(probe, dsp_zmp(t, st.zmp, dsp.zmp1, max(dsp.t1 - t, dt)))
        # the CoG from the glide's state over the new horizon
        self.settle_height(ctx, st.step)
        ctx.replanned_step = dsp.step
        ctx.replan_from_last()
        # eq. (10): after a long glide, footstep n+1 too
        nxt = st.step + 1
        replan = t_g > cfg.events.replan_glide_time and nxt < len(pattern.footsteps)
        if replan and (not cfg.events.glide_deadband or self._deadband(ctx) > 0.0):
            t_next = tl.step_end(nxt)
            plan = pattern.plan
            if plan is not None:
                n1_pos, n1_vel, _ = plan.state(t_next)
                new = np.array(pattern.footsteps[nxt].pos, dtype=np.float64)
                x_new = replan_next_foothold(
                    st.refs[0], float(new[0]), float(n1_pos[0]), float(n1_vel[0]),
                    cfg.events.energy_k,
                )
                if x_new is not None:
                    new[0] = x_new
                    pattern.set_foothold(nxt, new)
                    ctx.replan_from_last()
        self.state = None
        return (st.swing,)
