"""The impact phase: the response to early contact (paper Fig. 4, eq. 2; method.md §5).

Contact sensed during the SSP ends it early, ``t*_s = t_s - t_i``; the impact phase lasts
the rest of the planned SSP, ``t_i``. On entry

* the swing foot is stopped at once with a *stop trajectory*: a quintic from its current
  position, velocity and acceleration to rest (:func:`~eventwalk.planning.swing_foot.
  stop_trajectory`), over ``EventConfig.stop_time`` or the rest of the SSP if shorter;
* the foothold actually reached (the stop trajectory's end) replaces the planned one, and
  every later foothold is planned at its height (the robot walks on at the level found).

During the phase the robot is in double support: both feet are force controlled, the load
distribution is the planned one (the ZMP is still on the stance foot, so the touching foot
is asked for no load and yields), and the ZMP and the CoG stay as planned. The planned DSP
follows at the planned time.
"""

from __future__ import annotations

from eventwalk.phases.base import Command, Phase, PhaseContext
from eventwalk.phases.common import command_from_sample
from eventwalk.planning.event_timing import shortened_ssp
from eventwalk.planning.pattern import PatternSample
from eventwalk.types import PhaseName


class Impact(Phase):
    name = PhaseName.IMPACT

    def enter(self, ctx: PhaseContext, sample: PatternSample) -> None:
        cur = ctx.current
        if cur is None:
            return
        t_i = max(cur.t1 - ctx.t, 0.0)
        shortened_ssp(cur.t1 - cur.t0, t_i)  # eq. (2): checks t_i lies within the SSP
        duration = max(min(ctx.cfg.events.stop_time, t_i), ctx.cfg.sim.control_dt)
        traj = ctx.pattern.stop_swing(ctx.t, duration)
        end, _, _ = traj.end_state()
        ctx.pattern.set_foothold(cur.step, end)

    def command(self, ctx: PhaseContext, sample: PatternSample) -> Command:
        return command_from_sample(sample, PhaseName.IMPACT, force_left=True, force_right=True)

    def next_phase(self, ctx: PhaseContext, sample: PatternSample) -> PhaseName | None:
        return PhaseName.DSP if sample.phase == PhaseName.DSP else None
