"""What every walking phase shares: its inputs, its output and the base class.

A phase turns the ideal pattern at time ``t`` (a ``PatternSample`` of the pattern
generator) into the trajectories the controller actually commands this cycle, and decides
when the walk moves on to the next phase. The four phases of the paper are

* :mod:`~eventwalk.phases.dsp` and :mod:`~eventwalk.phases.ssp`, timed by the clock
  (paper Fig. 3);
* :mod:`~eventwalk.phases.impact`, entered on early contact (Fig. 4, eq. 2);
* :mod:`~eventwalk.phases.glide`, entered on late contact (Fig. 5, eqs. 3-10).

Phases are pluggable: a late-contact strategy other than the glide phase (a soft-touchdown
descent, capture-point step adjustment) is another :class:`Phase` registered in the
machine's table.

Planning math lives in :mod:`eventwalk.planning`; a phase only decides what to plan when.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from typing import Any, ClassVar

from eventwalk.config import RunConfig
from eventwalk.planning.pattern import PatternGenerator, PatternSample
from eventwalk.records import FloatArray


@dataclass(frozen=True, slots=True)
class Command:
    """The task-space trajectories commanded this cycle (world frame).

    ``foot_*`` are ground points under the ankles; ``load_left`` the load distribution's share
    of the left foot; ``force_*`` whether each foot is under force control (stance or double
    support, or a gliding swing foot lowered by the force control).
    """

    phase: str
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
    swing: str | None = None
    lower_swing: bool = False
    """The swing foot is lowered by the force control until it touches (glide phase)."""


assert Command.__slots__ == (
    "phase", "step", "zmp", "cog_pos", "cog_vel", "cog_acc", "foot_left", "foot_right",
    "load_left", "force_left", "force_right", "swing", "lower_swing",
)  # fmt: skip
_new = object.__new__
(
    _set_phase, _set_step, _set_zmp, _set_cog_pos, _set_cog_vel, _set_cog_acc,
    _set_foot_left, _set_foot_right, _set_load_left, _set_force_left, _set_force_right,
    _set_swing, _set_lower_swing,
) = (getattr(Command, f).__set__ for f in Command.__slots__)  # fmt: skip


def new_command(
    phase: str,
    step: int,
    zmp: FloatArray,
    cog_pos: FloatArray,
    cog_vel: FloatArray,
    cog_acc: FloatArray,
    foot_left: FloatArray,
    foot_right: FloatArray,
    load_left: float,
    force_left: bool,
    force_right: bool,
    swing: str | None = None,
    lower_swing: bool = False,
) -> Command:
    """``Command(...)`` (positional), built field by field: the same record, several times
    faster than the frozen dataclass's ``__init__`` (1 kHz)."""
    c = _new(Command)
    _set_phase(c, phase)
    _set_step(c, step)
    _set_zmp(c, zmp)
    _set_cog_pos(c, cog_pos)
    _set_cog_vel(c, cog_vel)
    _set_cog_acc(c, cog_acc)
    _set_foot_left(c, foot_left)
    _set_foot_right(c, foot_right)
    _set_load_left(c, load_left)
    _set_force_left(c, force_left)
    _set_force_right(c, force_right)
    _set_swing(c, swing)
    _set_lower_swing(c, lower_swing)
    return c


@dataclass(slots=True)
class StepEvent:
    """How one step's touchdown went: ``kind`` is ``nominal``, ``early`` or ``late``."""

    step: int
    kind: str
    t_s: float
    glide_s: float = 0.0

    def to_dict(self) -> dict[str, Any]:
        return {"step": self.step, "kind": self.kind, "t_s": self.t_s, "glide_s": self.glide_s}


@dataclass(slots=True)
class StepInfo:
    """The step whose SSP runs (or ran last).

    Attributes:
        step: its index.
        swing, stance: the swinging and the standing foot (``"l"``/``"r"``).
        t0, t1: the SSP's planned window (``t1`` the planned touchdown).
        touched: its touchdown has been recorded.
    """

    step: int
    swing: str
    stance: str
    t0: float
    t1: float
    touched: bool = False


@dataclass(slots=True)
class PhaseContext:
    """The machine's state shared by the phases (mutable bookkeeping).

    Attributes:
        cfg: the run configuration.
        pattern: the pattern generator the phases read and edit (timeline, replanning).
        t: time of this cycle [s].
        contact: debounced contact of each foot (``"l"``, ``"r"``).
        events: the touchdown record, one entry per step.
        current: the step whose SSP runs or ran last (``None`` before the first SSP).
        last: the command of the previous cycle (continuity of the commanded trajectories).
        swing_offset: the stabilizer's vertical offset of each foot in the previous cycle
            (the force control's lowering of a gliding foot), from the controller.
        reset_offset: feet whose stabilizer offset the controller is to fold into the plan
            (reset to zero) this cycle, because a phase moved the plan to where the foot is.
        replanned_step: the step the CoG was last replanned for.
        feet_measured: each foot's ground point estimated from the encoders and the IMU
            (anchored at the supporting foot) in the previous cycle, from the controller.
        glide_s: the running glide's duration (0 outside the glide phase).
    """

    cfg: RunConfig
    pattern: PatternGenerator
    t: float = 0.0
    contact: dict[str, bool] = field(default_factory=lambda: {"l": True, "r": True})
    events: list[StepEvent] = field(default_factory=list)
    current: StepInfo | None = None
    last: Command | None = None
    swing_offset: dict[str, float] = field(default_factory=lambda: {"l": 0.0, "r": 0.0})
    reset_offset: set[str] = field(default_factory=set)
    replanned_step: int = 0
    glide_s: float = 0.0
    feet_measured: dict[str, tuple[float, float, float]] = field(default_factory=dict)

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
    """A walking phase: it commands the trajectories and names the next phase."""

    name: ClassVar[str]

    def enter(self, ctx: PhaseContext, sample: PatternSample) -> None:  # noqa: B027
        """Called once on entering the phase (may edit the pattern)."""

    @abstractmethod
    def command(self, ctx: PhaseContext, sample: PatternSample) -> Command:
        """The trajectories commanded this cycle, from the ideal pattern ``sample``."""

    @abstractmethod
    def next_phase(self, ctx: PhaseContext, sample: PatternSample) -> str | None:
        """The phase to switch to in this cycle, or ``None`` to stay."""
