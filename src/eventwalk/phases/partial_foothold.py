"""Partial footholds: the ZMP kept where the foot is supported (a strategy of the machine).

Beyond the paper (``EventConfig.partial_foothold``, on in the event-based modes ``impact``
and ``impact+glide``; docs/robustness.md). When the controller reports that only part of a
standing foot's sole carries load (:mod:`eventwalk.control.foot_support`, eqs. S1-S2), the
ZMP planned on that foot for as long as it stands there is clamped into that part, less
``EventConfig.partial_margin`` (:mod:`eventwalk.planning.support_limits`, eq. S3), and the
CoG is replanned from the state commanded last (continuity), so the CoG plan follows a ZMP
the foot can produce. The glide phase's own ZMP (eq. 4) is left alone: a report during a
glide takes effect at the glide's end, when the DSP's ZMP is planned.
"""

from __future__ import annotations

from eventwalk.phases.base import PhaseContext
from eventwalk.planning.support_limits import SupportLimit
from eventwalk.types import PhaseName


class PartialFoothold:
    """Applies the feedback's partial-foothold reports to the pattern."""

    def __init__(self, margin: float) -> None:
        self.margin = margin

    def apply(self, ctx: PhaseContext, phase: PhaseName) -> bool:
        """Clamp the ZMP of every reported foot and replan; ``True`` if anything changed."""
        reports = ctx.feedback.support
        if not reports or ctx.last is None:
            return False
        tl = ctx.pattern.timeline
        for side, support in reports:
            limit = SupportLimit.with_margin(-1, support.lo, support.hi, self.margin)
            tl.limit_support(side, ctx.t, limit)
        if phase != PhaseName.GLIDE:
            ctx.replan_from_last()
        return True
