"""Toe-off: a trailing swing foot lifts its heel about the toe joint (the leg IK's stage).

A foot lifted far behind the body would need more ankle dorsiflexion than the joint has.
Before that, the foot pitches toes-down by ``theta`` about the toe joint's axis on the sole,
the toe segment staying level where the plan has it (toe joint ``-theta``), so the ankle's
angle stays ``TOE_OFF_MARGIN`` inside its range; as the foot swings forward ``theta``
returns to zero. Continuous in ``theta``. Rotating the foot about the toe axis point
``(toe_x, 0, -h)`` (foot frame) moves the ankle by

    shift = (toe_x (1 - cos theta) + h sin theta, 0, toe_x sin theta + h (cos theta - 1)).

The ankle's deficit adds to ``theta`` each iteration (the leg changes little between
solves).
"""

from __future__ import annotations

import math

import numpy as np

from eventwalk.control import ik
from eventwalk.control.kinematics import Rows9, rpy_to_matrix
from eventwalk.robot.params import JOINT_NAMES, RobotParams
from eventwalk.types import LEFT, SIDES, Side

TOE_OFF_MARGIN = math.radians(3.0)
"""Toe-off keeps a trailing swing foot's ankle pitch this far inside its software range."""
TOE_OFF_MAX = math.radians(40.0)
"""Largest toe-off pitch (inside the toe joint's software range)."""
TOE_OFF_ITERATIONS = 4
_ANKLE_PITCH = {s: JOINT_NAMES.index(f"{s}_ankle_pitch") for s in SIDES}
_EYE = np.eye(3)

Vec3 = tuple[float, float, float]


class ToeOff:
    """The toe-off of the leg IK for one robot."""

    def __init__(self, params: RobotParams) -> None:
        self.params = params
        self.ankle_min = params.software_range("r_ankle_pitch")[0] + TOE_OFF_MARGIN
        """The swing ankle's smallest pitch without toe-off [rad]."""

    def needed(self, res: ik.IKResult, swing: Side) -> bool:
        """The swing foot's ankle would come closer to its limit than the margin."""
        return not float(res.q[_ANKLE_PITCH[swing]]) >= self.ankle_min

    def solve(
        self, res: ik.IKResult, swing: Side, body: Vec3, ankle_left: Vec3, rot_left: Rows9,
        ankle_right: Vec3, rot_right: Rows9,
    ) -> ik.IKResult:
        """The leg IK of the same targets with the swing foot pitched about its toe."""
        p = self.params
        i = _ANKLE_PITCH[swing]
        lo = self.ankle_min
        body_a = np.array(body)
        al, ar = np.array(ankle_left), np.array(ankle_right)
        rl, rr = np.array(rot_left).reshape(3, 3), np.array(rot_right).reshape(3, 3)
        toe_x = p.sole_length - p.heel_back - p.toe_length
        h = p.ankle_height
        theta = 0.0
        for _ in range(TOE_OFF_ITERATIONS):
            theta = min(theta + lo - float(res.q[i]), TOE_OFF_MAX)
            c, s_ = math.cos(theta), math.sin(theta)
            shift = np.array([toe_x * (1.0 - c) + h * s_, 0.0, toe_x * s_ + h * (c - 1.0)])
            pitch = rpy_to_matrix(0.0, theta, 0.0)
            if swing is LEFT:
                res = ik.solve(p, body_a, _EYE, al + shift, rl @ pitch, ar, rr, toe_left=-theta)
            else:
                res = ik.solve(p, body_a, _EYE, al, rl, ar + shift, rr @ pitch, toe_right=-theta)
            if float(res.q[i]) >= lo - 1e-9 or theta >= TOE_OFF_MAX:
                break
        return res
