"""The stub response: a swing foot that touches something on its way is lifted over it, not
put down there (a strategy of the SSP; beyond the paper, ``EventConfig.stub_relift``).

The paper ends the SSP at any contact of the swing foot after lift-off (the impact phase,
eq. 2): the foothold becomes where the foot stopped. On rough ground or at a step up the
contact may come mid-swing, the toe against a raised tile or a step's edge: the step would
end half as long as planned, with the CoG running on over it. A contact counts as a stub when
the foot is still far from its foothold,

    |p_xy - f_xy| > stub_distance                                              (R0)

(``p`` the swing foot's commanded ground point, ``f`` its planned foothold), at least
``stub_rest`` before the SSP's planned end. The swing is then re-planned from its state
(:func:`~eventwalk.planning.swing_retarget.relift_swing`): up to ``stub_lift`` above the
height where it touched by half of the rest of the SSP, then down to the planned foothold at
the planned time (R1). Contacts are ignored for ``stub_ignore`` while the foot lifts off
what it touched; a contact near the foothold is an early contact as in the paper (the impact
phase), and at most ``stub_max`` re-lifts are made per step.
"""

from __future__ import annotations

import math

from eventwalk.config import EventConfig
from eventwalk.phases.base import PhaseContext
from eventwalk.planning.pattern import PatternSample


class StubRelift:
    """Decides whether a swing contact is a stub and re-lifts the foot (module doc)."""

    def __init__(self, ev: EventConfig) -> None:
        self.ev = ev
        self.step = -1
        self.count = 0
        self.until = -math.inf
        """Contacts of the swing foot are ignored until then [s]."""

    def ignoring(self, ctx: PhaseContext) -> bool:
        """The swing foot is lifting off what it stubbed: its contact is not a touchdown."""
        cur = ctx.current
        return cur is not None and cur.step == self.step and ctx.t < self.until

    def try_relift(self, ctx: PhaseContext, sample: PatternSample) -> bool:
        """Eqs. (R0, R1): re-lift the swing foot if this contact is a stub."""
        cur = ctx.current
        ev = self.ev
        if cur is None:
            return False
        if cur.step != self.step:
            self.step, self.count, self.until = cur.step, 0, -math.inf
        if self.count >= ev.stub_max or cur.t1 - ctx.t < ev.stub_rest:
            return False
        p = sample.foot(cur.swing)[0]
        f = ctx.pattern.footsteps[cur.step].pos
        if math.hypot(float(p[0] - f[0]), float(p[1] - f[1])) <= ev.stub_distance:
            return False
        ctx.pattern.timeline.relift_swing(ctx.t, ev.stub_lift)
        self.count += 1
        self.until = ctx.t + ev.stub_ignore
        return True
