"""What every walking phase shares: its inputs, its output and the base class.

A phase turns the ideal pattern at time ``t`` (a ``PatternSample`` of the pattern
generator) into the trajectories the controller actually commands this cycle, and decides
when the walk moves on to the next phase. The four phases of the paper are

* :mod:`~eventwalk.phases.dsp` and :mod:`~eventwalk.phases.ssp`, timed by the clock
  (paper Fig. 3);
* :mod:`~eventwalk.phases.impact`, entered on early contact (Fig. 4, eq. 2);
* :mod:`~eventwalk.phases.glide`, entered on late contact (Fig. 5, eqs. 3-10).

The context flows one way: the machine fills it (the clock, the contact, the controller's
:class:`PhaseFeedback` of the previous cycle) and the phases read it and edit the pattern;
what a phase hands back to the controller travels in its :class:`Command` (``folded``).

Phases are pluggable: a late-contact strategy other than the glide phase (a soft-touchdown
descent, capture-point step adjustment) is another :class:`Phase` registered in the
machine's table.

Planning math lives in :mod:`eventwalk.planning`; a phase only decides what to plan when.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from typing import Any, ClassVar, NamedTuple

from eventwalk.config import RunConfig
from eventwalk.planning.leg_reach import LegMargins
from eventwalk.planning.pattern import PatternGenerator, PatternSample
from eventwalk.planning.support_limits import FootSupport
from eventwalk.types import LEFT, SIDES, FloatArray, PhaseName, Side, Touchdown

Vec3 = tuple[float, float, float]


class Command(NamedTuple):
    """The task-space trajectories commanded this cycle (world frame).

    ``foot_*`` are ground points under the ankles; ``load_left`` the load distribution's share
    of the left foot; ``force_*`` whether each foot is under force control (stance or double
    support, or a gliding swing foot lowered by the force control).
    """

    phase: PhaseName
    step: int
    zmp: FloatArray
    cog_pos: FloatArray
    cog_vel: FloatArray
    cog_acc: FloatArray
    foot_left: FloatArray
    foot_right: FloatArray
    load_left: float
    force_left: bool
    force_right: bool
    swing: Side | None = None
    lower_swing: bool = False
    """The swing foot is lowered by the force control until it touches (glide phase)."""
    folded: tuple[Side, ...] = ()
    """Feet whose force-control offset a phase folded into the plan this cycle (the plan
    moved to where the foot is): the controller resets their offsets."""

    def foot(self, side: Side) -> FloatArray:
        """The commanded ground point of foot ``side``."""
        return self.foot_left if side is LEFT else self.foot_right

    def force_controlled(self, side: Side) -> bool:
        return self.force_left if side is LEFT else self.force_right


@dataclass(slots=True)
class StepEvent:
    """How one step's touchdown went."""

    step: int
    kind: Touchdown
    t_s: float
    glide_s: float = 0.0

    def to_dict(self) -> dict[str, Any]:
        return {"step": self.step, "kind": str(self.kind), "t_s": self.t_s,
                "glide_s": self.glide_s}


@dataclass(slots=True)
class StepInfo:
    """The step whose SSP runs (or ran last).

    Attributes:
        step: its index.
        swing, stance: the swinging and the standing foot.
        t0, t1: the SSP's planned window (``t1`` the planned touchdown).
        touched: its touchdown has been recorded.
    """

    step: int
    swing: Side
    stance: Side
    t0: float
    t1: float
    touched: bool = False


class PhaseFeedback(NamedTuple):
    """What the controller measured in the previous cycle, for the phases.

    Attributes:
        feet_measured: each foot's ground point estimated from the encoders and the IMU
            (anchored at the supporting foot): a touchdown's height is where the foot
            actually stopped.
        swing_offset: each foot's latest vertical offset by the force control's lowering
            (the glide's descent) [m].
        support: the partial footholds found this cycle (foot, supported part of its sole;
            :mod:`eventwalk.control.foot_support`), usually none.
        margins: the legs' vertical margins of the glide's command (swing reach, stance
            room; ``impact+glide+height`` only, else ``None``).
        com_error: the estimated whole-body CoM less the command's (x, y) [m] (``None``
            before the first cycle; the capture step's input).
        zmp_error: the measured ZMP less the commanded one (x, y) [m] (``None``: no ZMP).
        edge: the feet taking the load in a DSP found resting on their front part only
            (the supported part of the sole; :mod:`eventwalk.phases.edge_hold`), usually none.
    """

    feet_measured: dict[Side, Vec3]
    swing_offset: dict[Side, float]
    support: tuple[tuple[Side, FootSupport], ...] = ()
    margins: LegMargins | None = None
    com_error: tuple[float, float] | None = None
    zmp_error: tuple[float, float] | None = None
    edge: tuple[tuple[Side, FootSupport], ...] = ()


NO_FEEDBACK = PhaseFeedback({}, {s: 0.0 for s in SIDES})


@dataclass(slots=True)
class PhaseContext:
    """The machine's state shared by the phases (filled by the machine, read by the phases).

    Attributes:
        cfg: the run configuration.
        pattern: the pattern generator the phases read and edit (timeline, replanning).
        t: time of this cycle [s].
        contact: debounced contact of each foot.
        feedback: the controller's measurements of the previous cycle.
        events: the touchdown record, one entry per step.
        current: the step whose SSP runs or ran last (``None`` before the first SSP).
        last: the command of the previous cycle (continuity of the commanded trajectories).
        replanned_step: the step the CoG was last replanned for.
    """

    cfg: RunConfig
    pattern: PatternGenerator
    t: float = 0.0
    contact: dict[Side, bool] = field(default_factory=lambda: {s: True for s in SIDES})
    feedback: PhaseFeedback = NO_FEEDBACK
    events: list[StepEvent] = field(default_factory=list)
    current: StepInfo | None = None
    last: Command | None = None
    replanned_step: int = 0

    def touchdown(self, step: int) -> Touchdown | None:
        """How step ``step``'s touchdown came (its record: one per step), ``None`` before it."""
        return next((e.kind for e in self.events if e.step == step), None)

    def swing_touching(self) -> bool:
        """The swing foot of the running step is in contact past the lift-off share."""
        cur = self.current
        if cur is None or not self.contact[cur.swing]:
            return False
        share = self.cfg.events.liftoff_ignore
        return self.t >= cur.t0 + share * (cur.t1 - cur.t0)

    def replan_from_last(self) -> None:
        """Replan the CoG from the state commanded in the previous cycle (continuity).

        That state is one control cycle old: it is carried forward to ``t`` (otherwise the
        new plan starts at ``t`` where the old one was at ``t - dt``, a one-cycle stop of the
        commanded CoG at every step).
        """
        last = self.last
        if last is None:
            return
        dt = self.cfg.sim.control_dt
        p = last.cog_pos[:2] + dt * last.cog_vel[:2] + (0.5 * dt * dt) * last.cog_acc[:2]
        v = last.cog_vel[:2] + dt * last.cog_acc[:2]
        self.pattern.replan(self.t, p, v, last.cog_acc[:2])


class Phase(ABC):
    """A walking phase: it commands the trajectories and names the next phase.

    The machine calls :meth:`enter` once on entering, :meth:`command` every cycle,
    :meth:`next_phase` every cycle before it, and :meth:`exit` once on leaving.
    """

    name: ClassVar[PhaseName]
    extends_step: ClassVar[bool] = False
    """The phase runs past the planned touchdown of the step (its time counts as the
    touchdown record's ``glide_s``)."""

    def enter(self, ctx: PhaseContext, sample: PatternSample) -> None:  # noqa: B027
        """Called once on entering the phase (may edit the pattern)."""

    def exit(self, ctx: PhaseContext, sample: PatternSample) -> tuple[Side, ...]:
        """Called once on leaving the phase (may edit the pattern). Returns the feet whose
        force-control offset it folded into the plan (default: none)."""
        return ()

    @abstractmethod
    def command(self, ctx: PhaseContext, sample: PatternSample) -> Command:
        """The trajectories commanded this cycle, from the ideal pattern ``sample``."""

    @abstractmethod
    def next_phase(self, ctx: PhaseContext, sample: PatternSample) -> PhaseName | None:
        """The phase to switch to in this cycle, or ``None`` to stay."""
