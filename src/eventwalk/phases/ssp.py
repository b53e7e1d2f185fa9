"""Single support (SSP): the swing foot follows its quintic trajectory (paper Fig. 3).

The phase ends by the clock at the planned end of the SSP. With the impact phase enabled,
a contact of the swing foot sensed after the lift-off share of the SSP ends it early
(early contact, eq. 2); with the glide phase enabled, reaching the planned end with no
contact starts the glide phase (late contact, eq. 3). In ``normal`` mode neither happens,
but the touchdown is still recorded to tell how the step went.
"""

from __future__ import annotations

from typing import Any

from eventwalk.phases.base import Command, Phase, PhaseContext
from eventwalk.phases.common import command_from_sample, swing_contact_after_liftoff


class SSP(Phase):
    name = "SSP"

    def __init__(self, impact: bool, glide: bool, liftoff_ignore: float) -> None:
        self.impact = impact
        self.glide = glide
        self.liftoff_ignore = liftoff_ignore

    def command(self, ctx: PhaseContext, sample: Any) -> Command:
        return command_from_sample(sample, "SSP")

    def next_phase(self, ctx: PhaseContext, sample: Any) -> str | None:
        if sample.phase == "SSP":
            if self.impact and swing_contact_after_liftoff(ctx, sample, self.liftoff_ignore):
                return "impact"
            return None
        # the planned SSP is over
        swing = ctx.extra.get("swing")
        if self.glide and swing is not None and not ctx.contact[swing]:
            return "glide"
        return "DSP"
