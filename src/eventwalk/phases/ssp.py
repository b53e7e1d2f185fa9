"""Single support (SSP): the swing foot follows its quintic trajectory (paper Fig. 3).

The phase ends by the clock at the planned end of the SSP. With the impact phase enabled,
a contact of the swing foot sensed after the lift-off share of the SSP ends it early
(early contact, eq. 2); with the glide phase enabled, reaching the planned end with no
contact starts the glide phase (late contact, eq. 3). In ``normal`` mode neither happens.
Beyond the paper (``EventConfig.stub_relift``), a contact far from the foothold is a stub,
and the foot is lifted over it instead (:mod:`~eventwalk.phases.stub`).
"""

from __future__ import annotations

from eventwalk.phases.base import Command, Phase, PhaseContext
from eventwalk.phases.common import command_from_sample
from eventwalk.phases.stub import StubRelift
from eventwalk.planning.pattern import PatternSample
from eventwalk.types import PhaseName


class SSP(Phase):
    name = PhaseName.SSP

    def __init__(self, impact: bool, glide: bool, stub: StubRelift | None = None) -> None:
        self.impact = impact
        self.glide = glide
        self.stub = stub

    def command(self, ctx: PhaseContext, sample: PatternSample) -> Command:
        return command_from_sample(sample, PhaseName.SSP)

    def next_phase(self, ctx: PhaseContext, sample: PatternSample) -> PhaseName | None:
        if sample.phase == PhaseName.SSP:
            if not self.impact or not ctx.swing_touching():
                return None
            stub = self.stub
            if stub is not None and (stub.ignoring(ctx) or stub.try_relift(ctx, sample)):
                return None
            return PhaseName.IMPACT
        # the planned SSP is over
        cur = ctx.current
        if self.glide and cur is not None and not ctx.contact[cur.swing]:
            return PhaseName.GLIDE
        return PhaseName.DSP
