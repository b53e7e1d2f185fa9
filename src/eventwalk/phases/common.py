"""Helpers the phases share: the pattern-to-command mapping."""

from __future__ import annotations

from eventwalk.phases.base import Command
from eventwalk.planning.pattern import PatternSample
from eventwalk.types import LEFT, RIGHT, PhaseName, Side

_SWING: dict[str, Side] = {LEFT: RIGHT, RIGHT: LEFT}
"""The swing foot of a single support (none in double support, ``"both"``)."""


def command_from_sample(
    sample: PatternSample, phase: PhaseName, force_left: bool | None = None,
    force_right: bool | None = None,
) -> Command:
    """Command the ideal pattern as it is (the clock-timed DSP and SSP).

    ``force_left``/``force_right`` override the force control flags (default: the feet of
    the sample's support).
    """
    support = sample.support
    return Command(
        phase,
        sample.step,
        sample.zmp,
        sample.cog_pos,
        sample.cog_vel,
        sample.cog_acc,
        sample.foot_pos_left,
        sample.foot_pos_right,
        sample.load_left,
        support in ("both", LEFT) if force_left is None else force_left,
        support in ("both", RIGHT) if force_right is None else force_right,
        _SWING.get(support),
    )
