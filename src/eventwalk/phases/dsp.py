"""Double support (DSP): both feet on the ground, the ZMP and the load move linearly from
the old stance foot to the new one (paper Fig. 3, method.md §4). Timed by the clock; after
a glide phase it is the shortened DSP of eq. (3).

Entering a DSP starts a step: the CoG is replanned over the horizon once per step (Lola),
from the state commanded in the cycle before, so the commanded trajectory stays continuous
whatever the previous phase did (SSP, impact or glide).
"""

from __future__ import annotations

from eventwalk.phases.base import Command, Phase, PhaseContext
from eventwalk.phases.common import command_from_sample
from eventwalk.planning.pattern import PatternSample
from eventwalk.types import PhaseName


class DSP(Phase):
    name = PhaseName.DSP

    def enter(self, ctx: PhaseContext, sample: PatternSample) -> None:
        if sample.step != ctx.replanned_step:
            ctx.replanned_step = sample.step
            ctx.replan_from_last()

    def command(self, ctx: PhaseContext, sample: PatternSample) -> Command:
        return command_from_sample(sample, PhaseName.DSP)

    def next_phase(self, ctx: PhaseContext, sample: PatternSample) -> PhaseName | None:
        return PhaseName.SSP if sample.phase == PhaseName.SSP else None
