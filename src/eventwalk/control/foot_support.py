"""Which part of a sole carries the load: partial footholds from the F/T centre of pressure.

Beyond the paper (``EventConfig.partial_foothold``; method notes in docs/robustness.md).
A foot that lands with part of its sole over an edge (a heel on a platform's edge, a toe on
a step) can only press on the part that is supported. The admittance of the stabilizer
then cannot bring the measured centre of pressure to its reference: the CoP stays at the
edge, on the supported side, however the foot is tilted. The stage watches, per loaded
foot, the CoP error along the sole (foot frame ``x``, the walking direction)::

    e(t) = c_meas,x(t) - c_ref,x(t)                                        (S1)

and declares the foot *partially supported* when ``|e| > e_min`` for ``T_min`` in a row
while the foot carries at least ``lambda_min`` of the weight (``F_z >= lambda_min m g``) and
is in contact. The supported part of the sole, relative to the foot's ground point ``p_x``,
is then the side of the measured CoP away from the reference::

    e > 0 (rear unsupported):  [c_meas,x - p_x,  l_front]                   (S2)
    e < 0 (front unsupported): [-l_back,  c_meas,x - p_x]

with ``l_back`` (``heel_back``) and ``l_front = sole_length - heel_back`` the sole's ends.
One report per contact: a foot is re-armed when it leaves the ground. The report travels to
the phases (:mod:`eventwalk.phases.partial_foothold`), which keep the ZMP in that part.
"""

from __future__ import annotations

from eventwalk.config import EventConfig
from eventwalk.planning.support_limits import FootSupport
from eventwalk.robot.params import RobotParams
from eventwalk.types import SIDES, Side

__all__ = ["FootSupport", "FootSupportEstimator"]


class _Watch:
    """One foot's persistence counter and whether it has reported in this contact."""

    __slots__ = ("cycles", "reported")

    def __init__(self) -> None:
        self.cycles = 0
        self.reported = False


class FootSupportEstimator:
    """Detects partial footholds from the CoP error (eqs. S1, S2).

    Args:
        events: the thresholds (``partial_cop_error``, ``partial_time``, ``partial_load``;
            with ``edge``: ``hold_cop_error``, ``hold_time``, ``hold_load``).
        robot: the sole's dimensions.
        weight: the robot's weight ``m g`` [N].
        dt: the control cycle [s].
        edge: the thresholds of the DSP's edge test (``events.edge_hold``).
    """

    def __init__(
        self, events: EventConfig, robot: RobotParams, weight: float, dt: float,
        *, edge: bool = False,
    ) -> None:
        if edge:  # the DSP's test of events.edge_hold (phases/edge_hold.py, eq. E1)
            e_min, t_min, load = events.hold_cop_error, events.hold_time, events.hold_load
        else:
            e_min, t_min, load = events.partial_cop_error, events.partial_time, events.partial_load
        self.e_min = e_min
        self.n_min = max(int(round(t_min / dt)), 1)
        self.f_min = load * weight
        self.back = -robot.heel_back
        self.front = robot.sole_length - robot.heel_back
        self._watch = {s: _Watch() for s in SIDES}

    def update(
        self,
        side: Side,
        in_contact: bool,
        fz: float,
        cop_x: float,
        ref_x: float,
        foot_x: float,
    ) -> FootSupport | None:
        """One cycle of foot ``side``; returns its supported part once per contact.

        Args:
            in_contact: the foot's debounced contact.
            fz: its measured normal force [N].
            cop_x: its measured CoP along x (world) [m] (NaN when unloaded).
            ref_x: its reference CoP along x [m].
            foot_x: its ground point's x [m].
        """
        w = self._watch[side]
        if not in_contact:
            w.cycles, w.reported = 0, False
            return None
        if w.reported or fz < self.f_min or cop_x != cop_x:  # NaN: unloaded
            w.cycles = 0
            return None
        e = cop_x - ref_x
        if abs(e) <= self.e_min:
            w.cycles = 0
            return None
        w.cycles += 1
        if w.cycles < self.n_min:
            return None
        w.reported = True
        edge = min(max(cop_x - foot_x, self.back), self.front)
        return FootSupport(edge, self.front) if e > 0.0 else FootSupport(self.back, edge)
