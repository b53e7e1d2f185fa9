"""Helpers the phases share: the pattern-to-command mapping."""

from __future__ import annotations

from eventwalk.phases.base import Command, new_command
from eventwalk.planning.pattern import PatternSample


def command_from_sample(
    sample: PatternSample, phase: str, force_left: bool | None = None,
    force_right: bool | None = None,
) -> Command:
    """Command the ideal pattern as it is (the clock-timed DSP and SSP).

    ``force_left``/``force_right`` override the force control flags (default: the feet of
    the sample's support).
    """
    support = sample.support
    return new_command(
        phase,
        sample.step,
        sample.zmp,
        sample.cog_pos,
        sample.cog_vel,
        sample.cog_acc,
        sample.foot_pos_left,
        sample.foot_pos_right,
        sample.load_left,
        support in ("both", "l") if force_left is None else force_left,
        support in ("both", "r") if force_right is None else force_right,
        None if support == "both" else ("r" if support == "l" else "l"),
    )
