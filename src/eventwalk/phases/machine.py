"""The walking state machine: which phase runs, switched by the clock and by contact events.

Every control cycle :meth:`PhaseMachine.update` takes the debounced contact state, lets the
active phase decide whether to switch (a phase may edit the pattern on entry or on contact),
and returns the trajectories commanded this cycle. The three control modes of the paper
(Table 1) differ only in which transitions exist:

============== ============================ ==============================
mode           contact during the SSP       no contact at the SSP's end
============== ============================ ==============================
normal         ignored (clock)              ignored (clock)
impact         -> impact phase (eq. 2)      ignored (clock)
impact+glide   -> impact phase (eq. 2)      -> glide phase (eqs. 3-10)
============== ============================ ==============================

Beyond the paper, in ``impact+glide`` an impact phase whose swing foot has lost its contact
by the planned DSP goes on as the glide phase (``EventConfig.reglide``, eq. RG1 of
:mod:`~eventwalk.phases.impact`).
``impact+glide+height`` (beyond the paper, issue 10) has the transitions of ``impact+glide``;
its glide phase lowers the body too (:mod:`~eventwalk.phases.glide_height`).

The machine also keeps each step's touchdown record (``nominal``/``early``/``late``, the
contact time and the glide duration).
"""

from __future__ import annotations

from eventwalk.config import RunConfig
from eventwalk.phases.base import (
    NO_FEEDBACK,
    Command,
    Phase,
    PhaseContext,
    PhaseFeedback,
    StepEvent,
    StepInfo,
)
from eventwalk.phases.capture_step import CaptureStep
from eventwalk.phases.dsp import DSP
from eventwalk.phases.edge_hold import EdgeHold
from eventwalk.phases.glide import Glide
from eventwalk.phases.glide_height import HeightGlide
from eventwalk.phases.impact import Impact
from eventwalk.phases.partial_foothold import PartialFoothold
from eventwalk.phases.ssp import SSP
from eventwalk.phases.stub import StubRelift
from eventwalk.planning.pattern import PatternGenerator, PatternSample
from eventwalk.types import PhaseName, Side, Touchdown

MAX_SWITCHES = 4
"""Phase switches allowed within one cycle (guards against a transition loop)."""


class PhaseMachine:
    """Runs the phases of one walk.

    Args:
        cfg: the run configuration; ``cfg.mode`` selects the transitions.
        pattern: the pattern generator the phases read and edit.
        extra_phases: further phases by name, replacing or adding to the defaults (e.g.
            another late-contact strategy registered as ``"glide"``).
    """

    def __init__(
        self,
        cfg: RunConfig,
        pattern: PatternGenerator,
        extra_phases: dict[PhaseName, Phase] | None = None,
    ) -> None:
        self.cfg = cfg
        self.pattern = pattern
        self.phases: dict[PhaseName, Phase] = {
            PhaseName.DSP: DSP(),
            PhaseName.SSP: SSP(cfg.impact_enabled, cfg.glide_enabled,
                               StubRelift(cfg.events) if cfg.events.stub_relift else None),
            PhaseName.IMPACT: Impact(cfg.glide_enabled and cfg.events.reglide,
                                     cfg.events.reglide_off, cfg.events.stop_at_contact),
            PhaseName.GLIDE: HeightGlide(cfg.height) if cfg.height_enabled else Glide(),
        }
        self.phases.update(extra_phases or {})
        ev = cfg.events
        self.partial: PartialFoothold | None = (
            PartialFoothold(ev.partial_margin)
            if ev.partial_foothold and cfg.impact_enabled else None
        )
        """Beyond the paper: the ZMP kept on a partial foothold (event-based modes)."""
        self.capture: CaptureStep | None = (
            CaptureStep(ev, cfg.gait.cog_height, cfg.sim.control_dt)
            if ev.capture_step and cfg.impact_enabled else None
        )
        """Beyond the paper: footholds moved with the measured DCM (event-based modes)."""
        self.edge: EdgeHold | None = (
            EdgeHold(ev.hold_margin, ev.hold_extend, ev.hold_min_rise)
            if ev.edge_hold and cfg.impact_enabled else None
        )
        """Beyond the paper: the DSP held for a foot on its front part (event-based modes)."""
        self.ctx = PhaseContext(cfg=cfg, pattern=pattern)
        self.current: Phase = self.phases[PhaseName.DSP]
        self.pending: list[StepInfo] = []
        """Steps whose SSP is over but whose swing foot has not touched down yet (clock-
        timed modes walk on before the contact comes)."""

    @property
    def name(self) -> PhaseName:
        return self.current.name

    def update(
        self, t: float, contact: dict[Side, bool], feedback: PhaseFeedback = NO_FEEDBACK
    ) -> Command:
        """One cycle: contact bookkeeping, transitions (each left phase's exit hook, then
        the next one's entry), the command.

        Args:
            t: the cycle's time [s].
            contact: the debounced contact of each foot.
            feedback: the controller's measurements of the previous cycle.
        """
        ctx = self.ctx
        ctx.t = t
        ctx.contact = contact
        ctx.feedback = feedback
        sample = self.pattern.sample(t)
        if sample.phase == PhaseName.SSP and (
            ctx.current is None or ctx.current.step != sample.step
        ):
            self._begin_step(sample)
        self._record_touchdown()
        folded: tuple[Side, ...] = ()
        for _ in range(MAX_SWITCHES):
            nxt = self.current.next_phase(ctx, sample)
            if nxt is None or nxt == self.current.name:
                break
            folded += self.current.exit(ctx, sample)
            self.current = self.phases[nxt]
            self.current.enter(ctx, sample)
            sample = self.pattern.sample(t)
        if self.partial is not None and self.partial.apply(ctx, self.current.name):
            sample = self.pattern.sample(t)
        if self.capture is not None and self.capture.apply(ctx, self.current.name):
            sample = self.pattern.sample(t)
        if self.edge is not None and self.edge.apply(ctx, self.current.name):
            sample = self.pattern.sample(t)
        cmd = self.current.command(ctx, sample)
        if folded:
            cmd = cmd._replace(folded=folded)
        ctx.last = cmd
        return cmd

    def _begin_step(self, sample: PatternSample) -> None:
        """A new SSP begins: remember its feet and planned window."""
        stance = Side(sample.support)
        prev = self.ctx.current
        if prev is not None and not prev.touched:
            self.pending.append(prev)
        self.ctx.current = StepInfo(
            step=sample.step,
            swing=stance.other,
            stance=stance,
            t0=sample.segment_t0,
            t1=sample.segment_t1,
        )

    def _record_touchdown(self) -> None:
        """Record each step's swing-foot touchdown once, and classify it."""
        ctx = self.ctx
        for info in list(self.pending):
            if ctx.contact[info.swing]:
                self.pending.remove(info)
                self._record(info, 0.0)
        cur = ctx.current
        if cur is None or cur.touched or not ctx.swing_touching():
            return
        glide_s = max(ctx.t - cur.t1, 0.0) if self.current.extends_step else 0.0
        self._record(cur, glide_s)

    def _record(self, info: StepInfo, glide_s: float) -> None:
        ctx = self.ctx
        info.touched = True
        window = self.cfg.events.nominal_window
        if ctx.t < info.t1 - window:
            kind = Touchdown.EARLY
        elif ctx.t > info.t1 + window:
            kind = Touchdown.LATE
        else:
            kind = Touchdown.NOMINAL
        event = StepEvent(step=info.step, kind=kind, t_s=ctx.t, glide_s=glide_s)
        ctx.events.append(event)
        ctx.events.sort(key=lambda e: e.step)
