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
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from typing import Any, ClassVar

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
class PhaseContext:
    """The machine's state shared by the phases (mutable bookkeeping).

    Attributes:
        t: time of this cycle [s].
        contact: debounced contact of each foot (``"l"``, ``"r"``).
        events: the touchdown record, one entry per step.
        touchdown: the world ground point where each foot last touched down.
        extra: phase-private scratch values keyed by phase name.
    """

    t: float = 0.0
    contact: dict[str, bool] = field(default_factory=lambda: {"l": True, "r": True})
    events: list[StepEvent] = field(default_factory=list)
    touchdown: dict[str, FloatArray] = field(default_factory=dict)
    extra: dict[str, Any] = field(default_factory=dict)


class Phase(ABC):
    """A walking phase: it commands the trajectories and names the next phase."""

    name: ClassVar[str]

    def enter(self, ctx: PhaseContext, sample: Any) -> None:  # noqa: B027 - optional hook
        """Called once on entering the phase."""

    @abstractmethod
    def command(self, ctx: PhaseContext, sample: Any) -> Command:
        """The trajectories commanded this cycle, from the ideal pattern ``sample``."""

    @abstractmethod
    def next_phase(self, ctx: PhaseContext, sample: Any) -> str | None:
        """The phase to switch to after this cycle, or ``None`` to stay."""
