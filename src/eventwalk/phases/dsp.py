"""Double support (DSP): both feet on the ground, the ZMP and the load move linearly from
the old stance foot to the new one (paper Fig. 3, method.md §4). Timed by the clock; the
glide phase may have shortened it (eq. 3) by shifting the pattern's timeline.
"""

from __future__ import annotations

from typing import Any

from eventwalk.phases.base import Command, Phase, PhaseContext
from eventwalk.phases.common import command_from_sample


class DSP(Phase):
    name = "DSP"

    def command(self, ctx: PhaseContext, sample: Any) -> Command:
        return command_from_sample(sample, "DSP")

    def next_phase(self, ctx: PhaseContext, sample: Any) -> str | None:
        return "SSP" if sample.phase == "SSP" else None
