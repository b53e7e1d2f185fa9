"""The walking state machine: which phase runs, switched by the clock and by contact events.

Every control cycle :meth:`PhaseMachine.update` takes the debounced contact state and the
ideal pattern at ``t``, lets the active phase decide whether to switch, and returns the
commanded trajectories. The three control modes of the paper (Table 1) differ only in
which transitions exist:

========== ======================== ===========================
mode       early contact in the SSP no contact at the SSP's end
========== ======================== ===========================
normal     ignored (clock)          ignored (clock)
impact     -> impact phase (eq. 2)  ignored (clock)
impact+g.  -> impact phase (eq. 2)  -> glide phase (eqs. 3-10)
========== ======================== ===========================

The machine also keeps each step's touchdown record (``nominal``/``early``/``late``, the
contact time and the glide duration).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from eventwalk.config import EventConfig
from eventwalk.phases.base import Command, Phase, PhaseContext, StepEvent
from eventwalk.phases.dsp import DSP
from eventwalk.phases.ssp import SSP


class PhaseMachine:
    """Runs the phases of one walk.

    Args:
        events: contact and event-phase parameters.
        impact: enable the impact phase (early contact).
        glide: enable the glide phase (late contact).
        extra_phases: further phases by name (``impact``, ``glide`` or other strategies).
        window: ``t -> (t0, t1)`` of the pattern's segment running at ``t`` (the planned
            SSP window of a step); default the sample's own ``ssp_t0``/``ssp_t1``.
    """

    def __init__(
        self,
        events: EventConfig,
        impact: bool,
        glide: bool,
        extra_phases: dict[str, Phase] | None = None,
        window: Callable[[float], tuple[float, float]] | None = None,
    ) -> None:
        self.cfg = events
        self.phases: dict[str, Phase] = {
            "DSP": DSP(),
            "SSP": SSP(impact, glide, events.liftoff_ignore),
        }
        self.phases.update(extra_phases or {})
        self.window = window
        self.ctx = PhaseContext()
        self.current: Phase = self.phases["DSP"]
        self._last_step = -10**9
        self._touched = True

    @property
    def name(self) -> str:
        return self.current.name

    def update(self, t: float, contact: dict[str, bool], sample: Any) -> Command:
        """One cycle: contact bookkeeping, transition, command."""
        ctx = self.ctx
        ctx.t = t
        ctx.contact = contact
        if sample.phase == "SSP" and sample.step != self._last_step:
            self._begin_step(sample)
        self._record_touchdown(sample)
        nxt = self.current.next_phase(ctx, sample)
        while nxt is not None and nxt != self.current.name:
            self.current = self.phases[nxt]
            self.current.enter(ctx, sample)
            nxt = self.current.next_phase(ctx, sample)
        return self.current.command(ctx, sample)

    def _begin_step(self, sample: Any) -> None:
        """A new SSP begins: remember its swing foot and planned window."""
        self._last_step = sample.step
        support = sample.support
        ctx = self.ctx
        ctx.extra["swing"] = "r" if support == "l" else "l"
        if self.window is not None:
            ctx.extra["ssp_window"] = self.window(sample.t)
        else:
            ctx.extra["ssp_window"] = (sample.ssp_t0, sample.ssp_t1)
        ctx.extra["step"] = sample.step
        self._touched = False

    def _record_touchdown(self, sample: Any) -> None:
        """Record the swing foot's touchdown once per step, and classify it."""
        ctx = self.ctx
        swing = ctx.extra.get("swing")
        if self._touched or swing is None:
            return
        t0, t1 = ctx.extra["ssp_window"]
        if ctx.t < t0 + self.cfg.liftoff_ignore * (t1 - t0) or not ctx.contact[swing]:
            return
        self._touched = True
        glide_s = float(ctx.extra.pop("glide_s", 0.0))
        if ctx.t < t1 - self.cfg.nominal_window:
            kind = "early"
        elif ctx.t > t1 + self.cfg.nominal_window:
            kind = "late"
        else:
            kind = "nominal"
        ctx.events.append(StepEvent(step=ctx.extra["step"], kind=kind, t_s=ctx.t, glide_s=glide_s))
