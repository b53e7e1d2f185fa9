"""The impact phase: the response to early contact (paper Fig. 4, eq. 2; method.md §5).

Contact sensed during the SSP ends it early, ``t*_s = t_s - t_i``; the impact phase lasts
the rest of the planned SSP, ``t_i``. On entry

* the swing foot is stopped at once with a *stop trajectory*: a quintic from its current
  position, velocity and acceleration to rest (:func:`~eventwalk.planning.swing_foot.
  stop_trajectory`), over ``EventConfig.stop_time`` or the rest of the SSP if shorter;
* the foothold actually reached (the stop trajectory's end) replaces the planned one, and
  every later foothold is planned at its height (the robot walks on at the level found).
* beyond the paper (``EventConfig.toe_touch_settle``): when only the toe segment of the sole
  touches (a toe on the edge of a step up, the heel over the lower ground), the stop
  trajectory ends at the planned height instead, ``z_end = z_planned``: the heel comes down
  to the ground it was planned for and the force-controlled ankle lets the foot pitch about
  the edge, so the sole bears on its heel and on the edge, not on the toe alone.

During the phase the robot is in double support: both feet are force controlled, the load
distribution is the planned one (the ZMP is still on the stance foot, so the touching foot
is asked for no load and yields), and the ZMP and the CoG stay as planned. The planned DSP
follows at the planned time.
"""

from __future__ import annotations

import numpy as np

from eventwalk.phases.base import Command, Phase, PhaseContext
from eventwalk.phases.common import command_from_sample
from eventwalk.planning.event_timing import shortened_ssp
from eventwalk.planning.pattern import PatternSample
from eventwalk.types import PhaseName, Side


def toe_only(ctx: PhaseContext, side: Side) -> bool:
    """Only the toe segment of foot ``side``'s sole touches (its switch above
    ``contact_touch``, the heel's not): the foot has met an edge with its toe."""
    soles = ctx.feedback.soles
    if soles is None:
        return False
    heel, toe = soles[side]
    touch = ctx.cfg.events.contact_touch
    return toe > touch and heel <= touch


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
        planned_z = float(ctx.pattern.footsteps[cur.step].pos[2])
        if ctx.cfg.events.toe_touch_settle and toe_only(ctx, cur.swing) and end[2] > planned_z:
            end = np.array((end[0], end[1], planned_z))
            ctx.pattern.stop_swing(ctx.t, duration, end)
        ctx.pattern.set_foothold(cur.step, end)

    def command(self, ctx: PhaseContext, sample: PatternSample) -> Command:
        return command_from_sample(sample, PhaseName.IMPACT, force_left=True, force_right=True)

    def next_phase(self, ctx: PhaseContext, sample: PatternSample) -> PhaseName | None:
        return PhaseName.DSP if sample.phase == PhaseName.DSP else None
