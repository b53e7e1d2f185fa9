"""The edge hold: a foot that stepped up onto an edge with its front part only is loaded only
where it is supported, and the rear foot waits for the CoG (a strategy of the machine; beyond
the paper, ``EventConfig.edge_hold``).

A step up whose edge lies under the sole of the landing foot (a toe or mid-foot on the step,
the heel over the lower ground) is sensed as an early contact (the impact phase, eq. 2). The
paper's DSP then moves the ZMP to the new foot's heel point and lifts the rear foot at the
planned time; but the new foot can press only in front of the edge. Its CoP stays there, the
CoG is behind it when the rear foot lifts, and the robot tips backwards about the edge.

In a walking DSP that follows an early touchdown, the controller watches the foot that takes
the load (:mod:`eventwalk.control.foot_support` with the ``hold_*`` thresholds): its CoP
error along the sole ``e = c_meas,x - c_ref,x`` (``c_ref`` the DSP's target on that foot,
its heel point)::

    e > e_min  for T_min,  F_z >= lambda_min m g                            (E1)

(``hold_cop_error``, ``hold_time``, ``hold_load``) means that the sole is supported only
from ``c_meas`` forward. Once per step, the machine then

* keeps every ZMP point planned on that placement of the foot (the DSP's target, the SSP's
  heel and toe points) in the supported part, ``m`` (``hold_margin``) inside it::

      x_zmp* = min(max(x_zmp, c_meas,x + m), p_x + l_front - m)            (E2)

  (:meth:`~eventwalk.planning.timeline.Timeline.limit_support`);
* extends the running DSP by ``k t_d`` (``hold_extend``, ``t_d`` its planned duration),
  its ZMP and load ramps stretched to the new end, and every later segment delayed::

      t_1* = t_1 + k t_d                                                    (E3)

  so the CoG, replanned from the state commanded last (continuity), has the time to reach
  the supported part while both feet are on the ground.

Only an early touchdown that found the ground at least ``hold_min_rise`` above the stance
foot's foothold is held (a step up; on rough tiles a rise of a few millimetres held DSPs
that needed none: seed 0, 40 rough courses, 13 successes instead of 16 without this test).
A late or nominal touchdown is left alone (on a drop the CoP of a foot that pitches forward
after the glide runs ahead of its reference too, which the paper's glide handles), and so is
a CoP behind its reference.
"""

from __future__ import annotations

from eventwalk.phases.base import PhaseContext
from eventwalk.planning.support_limits import SupportLimit
from eventwalk.types import PhaseName, Touchdown


class EdgeHold:
    """Applies the feedback's edge reports to the pattern (module doc)."""

    def __init__(self, margin: float, extend: float, min_rise: float = 0.0) -> None:
        self.margin = margin
        self.extend = extend
        self.min_rise = min_rise
        self.step = -1
        """The DSP (step) held last: at most one hold per step."""

    def apply(self, ctx: PhaseContext, phase: PhaseName) -> bool:
        """Eqs. (E2, E3) for a report in a DSP after an early touchdown; ``True`` if the
        pattern changed."""
        reports = ctx.feedback.edge
        if not reports or phase != PhaseName.DSP or ctx.last is None:
            return False
        tl = ctx.pattern.timeline
        seg = tl.segment_at(ctx.t)
        if seg.kind != "DSP" or seg.step == self.step or not 1 <= seg.step < tl.n_steps:
            return False
        placed = seg.step - 1
        if ctx.touchdown(placed) != Touchdown.EARLY:
            return False
        fs = ctx.pattern.footsteps
        below = float(fs[placed - 1].pos[2]) if placed >= 1 else tl.base_height
        if float(fs[placed].pos[2]) - below < self.min_rise:
            return False
        for side, support in reports:
            if side != seg.stance:
                continue
            self.step = seg.step
            limit = SupportLimit.with_margin(-1, support.lo, support.hi, self.margin)
            tl.limit_support(side, ctx.t, limit)
            tl.shift_after(ctx.t, self.extend * (seg.t1 - seg.t0))
            tl.end_ramps_with_segment(ctx.t)
            ctx.replan_from_last()
            return True
        return False
