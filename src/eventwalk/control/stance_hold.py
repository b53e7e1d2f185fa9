"""The stance hold: a stance ankle that the plan would flex past its range holds the body
back (a stage of the leg IK; beyond the paper, ``events.stance_hold``).

In single support the IK puts the upper body where the pattern has it. When the CoG lags its
plan, the robot rocked back onto the stance heel (a step up or a stair whose edge it met
toe-first, a glide whose foothold the CoG's energy did not reach), the plan runs ahead of
the stance foot, and the stance ankle would flex further than its software range allows.
The IK then clips the ankle: the leg's other joints are those of the unclipped solution, so
the foot turns against the shank by the deficit and, flat on the ground, tilts the body
back by as much; and on the robot a joint at its software limit ends the walk. Measured
before this stage (``eventwalk bench --courses 40``, seeds 0 and 1): 5 of the 7
``impact+glide`` joint-limit failures were a stance ankle at its limit in the SSP, the CoG
9-17 cm behind its plan and the body pitched back 6-11 deg (docs/robustness.md section 11).

Instead, the body's target moves back along the walk (``-x``) by the smallest ``s >= 0`` that
keeps the stance ankle's pitch ``q_a`` inside its range:

    q_a(b - s e_x) = q_min + epsilon                                              (H2)

solved by eqs. (S1-S2) of :mod:`~eventwalk.control.limit_search` (``d q_a / d s`` is about
``1 / l``, ``l`` the thigh and shank: moving the hip back by ``s`` turns the shank by about
``s / l``), at most ``HOLD_MAX`` (15 cm). ``s`` is zero while the ankle is in range and
grows from zero as its need crosses the limit, so a walk whose stance ankles stay in range
is unchanged, and the body's target has no jump where the hold starts or ends. The CoM
correction of the body position (eq. 1, the controller's CoM match) keeps its value while
the body is held, so it does not wind up against the hold. Only the dorsiflexion limit
(the body ahead of the foot) is held: the other (the body far behind a stance foot) has not
been met.
"""

from __future__ import annotations

import math
from collections.abc import Callable

from eventwalk.control import ik
from eventwalk.control.limit_search import at_clip, smallest_enough
from eventwalk.robot.params import JOINT_NAMES, RobotParams
from eventwalk.types import SIDES, Side

HOLD_EPSILON = 1e-4
"""Eq. (H2) holds the ankle this far inside its software range [rad]."""
HOLD_ACCEPT = math.radians(0.1)
"""A hold that leaves the ankle at most this much further inside is taken as it is [rad]."""
HOLD_MAX = 0.15
"""Largest hold [m]."""
HOLD_FIRST = 0.01
"""The first step of the search from a clipped ankle [m] (eq. S2's ``min_step``)."""
HOLD_ITERATIONS = 6
_ANKLE_PITCH = {s: JOINT_NAMES.index(f"{s}_ankle_pitch") for s in SIDES}


class StanceHold:
    """Eq. (H2) for one robot."""

    def __init__(self, params: RobotParams) -> None:
        self.clip = params.software_range("r_ankle_pitch")[0]
        """The IK clips the ankle's dorsiflexion here [rad]."""
        self.slope = 1.0 / (params.thigh_length + params.shank_length)
        """About ``d q_a / d s`` [rad/m]."""

    def clipped(self, res: ik.IKResult, stance: Side) -> bool:
        """The IK clipped the ``stance`` ankle's dorsiflexion."""
        return at_clip(float(res.q[_ANKLE_PITCH[stance]]), self.clip)

    def solve(
        self, solve_back: Callable[[float], ik.IKResult], res: ik.IKResult, stance: Side
    ) -> tuple[float, ik.IKResult]:
        """``(s, solve_back(s))`` of eq. (H2); ``res`` is ``solve_back(0)`` (``(0, res)`` if
        its ``stance`` ankle is not clipped)."""
        if not self.clipped(res, stance):
            return 0.0, res
        return smallest_enough(
            solve_back, _ANKLE_PITCH[stance], res, 0.0, self.clip + HOLD_EPSILON, self.clip,
            HOLD_MAX, HOLD_ITERATIONS, slope=self.slope, accept=HOLD_ACCEPT,
            min_step=HOLD_FIRST, plain=0,
        )
