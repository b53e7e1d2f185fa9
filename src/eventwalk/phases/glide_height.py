"""The glide phase with the body lowered into it: mode ``impact+glide+height`` (issue 10).

Everything of :class:`~eventwalk.phases.glide.Glide` (eqs. 3-10), and the upper body's height
planned down as the swing foot seeks the ground, so that the swing leg is never stretched
while the stance leg has room. Each cycle, from the legs' vertical margins of the previous
command (computed by the controller from the kinematics, :func:`~eventwalk.planning.
leg_reach.margins`: the swing leg's slack ``s`` below its commanded foot, the stance leg's
room ``r`` above its lowest pose), the height offset's target is::

    dz* = max( min(dz*_prev, dz - max(s_keep - s, 0)),  dz - max(r - r_keep, 0) )     (G1)

(``dz`` the offset now; it only goes down in a glide; ``s_keep`` =
``HeightConfig.swing_slack``, ``r_keep`` = ``HeightConfig.stance_margin``). When it moves, the
:class:`~eventwalk.planning.height_plan.HeightPlan` is replanned from its running state to
``dz*`` (H1, acceleration-limited). The pattern generator evaluates eq. (1) with
``z_b = z_s + h + dz`` everywhere, so this phase's integration of the CoG, the ZMP and the
replans at contact are those of the lowered pendulum; eqs. (7)-(9) take its actual height
``h + dz`` (:meth:`pendulum_height`).

On contact (:meth:`settle_height`), before the CoG is replanned, the offset is planned back to
zero, rest-to-rest, by the end of the next step's SSP (``HeightConfig.return_steps`` = 1; each
further step adds a step time): the support height's own blend to the new ground level runs
over that same step, so the body goes from where it touched down to the nominal height
above the new ground on one planned ramp.

The swing foot's descent (:class:`~eventwalk.control.swing_descent.SwingDescent`) has no fixed
body share in this mode: the body's lowering is this plan.
"""

from __future__ import annotations

from eventwalk.config import HeightConfig
from eventwalk.phases.base import Command, PhaseContext
from eventwalk.phases.glide import Glide
from eventwalk.planning.height_plan import HeightPlan, ramp_duration
from eventwalk.planning.pattern import PatternSample


class HeightGlide(Glide):
    """The glide phase lowering the upper body (module doc)."""

    estimated_com = False  # eq. (8) from the command, as measured for issue 10

    def __init__(self, height: HeightConfig) -> None:
        super().__init__()
        self.height = height
        self.target = 0.0
        """The height offset the lowering goes to (G1) [m]."""

    @staticmethod
    def _plan(ctx: PhaseContext) -> HeightPlan:
        plan = ctx.pattern.height_plan
        if plan is None:
            raise RuntimeError("impact+glide+height needs a pattern with a height plan")
        return plan

    def enter(self, ctx: PhaseContext, sample: PatternSample) -> None:
        super().enter(ctx, sample)
        self.target = self._plan(ctx).target

    def command(self, ctx: PhaseContext, sample: PatternSample) -> Command:
        margins = ctx.feedback.margins
        if margins is not None:
            hc = self.height
            plan = self._plan(ctx)
            dz, dzd, _ = plan.evaluate(ctx.t)
            want = min(self.target, dz - max(hc.swing_slack - margins.swing_slack, 0.0))
            lowest = dz - max(margins.stance_room - hc.stance_margin, 0.0)
            target = max(want, lowest)
            if target != self.target:
                self.target = target
                duration = ramp_duration(target - dz, hc.max_acc, hc.min_time, dzd)
                plan.ramp(ctx.t, target, duration)
                sample = ctx.pattern.sample(ctx.t)
        return super().command(ctx, sample)

    def pendulum_height(self, ctx: PhaseContext) -> float | None:
        """The CoG's height above the ground the foot seeks: the lowered body over the
        swing foot's descent so far, ``h + dz(t) + d(t)``."""
        st = self.state
        depth = 0.0 if st is None else -ctx.feedback.swing_offset[st.swing]
        return ctx.cfg.gait.cog_height + self._plan(ctx).evaluate(ctx.t)[0] + depth

    def min_dsp(self, ctx: PhaseContext) -> float:
        """Eq. (3)'s ``t_min``, at least ``HeightConfig.settle_dsp``: after a deep drop the
        body, low and far ahead of the foot still up on the step, takes the load on the new
        foot before that one lifts."""
        return max(ctx.cfg.events.t_min, self.height.settle_dsp)

    def settle_height(self, ctx: PhaseContext, step: int) -> None:
        plan = self._plan(ctx)
        if plan.target == 0.0 and plan.evaluate(ctx.t) == (0.0, 0.0, 0.0):
            return  # never lowered: the pattern stays the glide phase's
        tl = ctx.pattern.timeline
        nxt = min(step + 1, len(ctx.pattern.footsteps) - 1)
        end = tl.step_end(nxt) + (self.height.return_steps - 1) * ctx.cfg.gait.step_time
        found = ctx.pattern.footsteps[step].pos
        plan.return_to(ctx.t, float(found[2]), max(end - ctx.t, self.height.min_time))
        self.target = 0.0
