"""Helpers the phases share: the pattern-to-command mapping and the swing contact test."""

from __future__ import annotations

from typing import Any

from eventwalk.phases.base import Command, PhaseContext


def command_from_sample(sample: Any, phase: str) -> Command:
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


def swing_contact_after_liftoff(ctx: PhaseContext, sample: Any, liftoff_ignore: float) -> bool:
    """Whether the swing foot is in contact past the lift-off share of the planned SSP."""
    swing = ctx.extra.get("swing")
    if swing is None or not ctx.contact[swing]:
        return False
    t0, t1 = ctx.extra["ssp_window"]
    return bool(ctx.t >= t0 + liftoff_ignore * (t1 - t0))
