"""Helpers the phases share: the pattern-to-command mapping."""

from __future__ import annotations

from eventwalk.phases.base import Command
from eventwalk.planning.pattern import PatternSample


def command_from_sample(sample: PatternSample, phase: str) -> Command:
    """Command the ideal pattern as it is (the clock-timed DSP and SSP)."""
    support = sample.support
    return Command(
        phase=phase,
        step=sample.step,
        zmp=sample.zmp,
        cog_pos=sample.cog_pos,
        cog_vel=sample.cog_vel,
        cog_acc=sample.cog_acc,
        foot_left=sample.foot_pos_left,
        foot_right=sample.foot_pos_right,
        load_left=sample.load_left,
        force_left=support in ("both", "l"),
        force_right=support in ("both", "r"),
        swing=None if support == "both" else ("r" if support == "l" else "l"),
    )
