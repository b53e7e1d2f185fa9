"""Toe-off: a trailing swing foot lifts its heel about the toe joint (the leg IK's stage).

A foot lifted far behind the body would need more ankle dorsiflexion than the joint has.
Before that, the foot pitches toes-down by ``theta`` about the toe joint's axis on the sole,
the toe segment staying level where the plan has it (toe joint ``-theta``), so the ankle's
angle stays ``TOE_OFF_MARGIN`` inside its range; as the foot swings forward ``theta``
returns to zero. Continuous in ``theta``. Rotating the foot about the toe axis point
``(toe_x, 0, -h)`` (foot frame) moves the ankle by

    shift = (toe_x (1 - cos theta) + h sin theta, 0, toe_x sin theta + h (cos theta - 1)).

The ankle's deficit adds to ``theta`` each iteration (the leg changes little between
solves, so ``d q_ankle / d theta`` is close to 1), and where the IK clipped the ankle, so
that its deficit is only a lower bound, the step at least doubles (eqs. S1-S2 of
:mod:`~eventwalk.control.limit_search`).

Beyond the paper (``events.heel_lift``, the event-based modes): the same rotation when a
leg would stretch past its reach (:meth:`ToeOff.reach_pitch`). With the hip at ``h_p`` and
the ankle target ``a``, the leg reaches at most ``L_max = L(knee_lo + REACH_KNEE_MARGIN)``
(law of cosines, ``L(theta_k) = sqrt(l_1^2 + l_2^2 + 2 l_1 l_2 cos theta_k)``); the foot is
pitched about its toe by the smallest ``theta`` with::

    |h_p - (a + shift(theta))| = L_max                                             (H1)

(a few Newton steps from ``theta = 0``; ``shift`` raises the ankle by about
``toe_x theta``), so a trailing foot far behind a body over a higher foot, or a stance foot
in a glide whose CoG runs over its toe, stands on its toe instead of locking its knee.
"""

from __future__ import annotations

import math

import numpy as np

from eventwalk.control import ik
from eventwalk.control.kinematics import Rows9, rpy_to_matrix
from eventwalk.control.limit_search import smallest_enough
from eventwalk.planning.leg_reach import hip_ankle_distance
from eventwalk.robot.params import JOINT_NAMES, RobotParams
from eventwalk.types import LEFT, SIDES, Side

TOE_OFF_MARGIN = math.radians(3.0)
"""Toe-off keeps a trailing swing foot's ankle pitch this far inside its software range."""
TOE_OFF_MAX = math.radians(40.0)
"""Largest toe-off pitch (inside the toe joint's software range)."""
TOE_OFF_ITERATIONS = 4
ACCEPT = math.radians(0.1)
"""A toe-off that leaves the ankle at most this far inside the margin is taken as it is."""
REACH_KNEE_MARGIN = math.radians(2.0)
"""Eq. (H1) keeps a leg's knee this far inside its software range (beyond the paper)."""
REACH_ITERATIONS = 4
"""Newton steps of eq. (H1)."""
_ANKLE_PITCH = {s: JOINT_NAMES.index(f"{s}_ankle_pitch") for s in SIDES}
_KNEE = {s: JOINT_NAMES.index(f"{s}_knee") for s in SIDES}
_EYE = np.eye(3)

Vec3 = tuple[float, float, float]


class ToeOff:
    """The toe-off of the leg IK for one robot."""

    def __init__(self, params: RobotParams, iterations: int = TOE_OFF_ITERATIONS) -> None:
        self.params = params
        self.iterations = iterations
        """Solves at most (the ankle's deficit shrinks by about half per solve)."""
        self.ankle_min = params.software_range("r_ankle_pitch")[0] + TOE_OFF_MARGIN
        """The swing ankle's smallest pitch without toe-off [rad]."""
        self.ankle_clip = params.software_range("r_ankle_pitch")[0]
        """The IK clips the ankle here [rad]."""
        self.knee_min = max(params.software_range("r_knee")[0], 0.0) + REACH_KNEE_MARGIN
        """The knee's smallest flexion eq. (H1) keeps [rad]."""
        self.reach = hip_ankle_distance(params, self.knee_min)
        """``L_max`` of eq. (H1) [m]."""

    def needed(self, res: ik.IKResult, swing: Side) -> bool:
        """The swing foot's ankle would come closer to its limit than the margin."""
        return not float(res.q[_ANKLE_PITCH[swing]]) >= self.ankle_min

    def needs_reach(self, res: ik.IKResult, side: Side) -> bool:
        """The leg's knee would straighten further than eq. (H1) allows."""
        return not float(res.q[_KNEE[side]]) >= self.knee_min

    def _shift(self, theta: float) -> tuple[float, float]:
        """The ankle's ``(x, z)`` shift by a toe-off of ``theta`` (module docstring)."""
        p = self.params
        toe_x = p.sole_length - p.heel_back - p.toe_length
        h = p.ankle_height
        c, s_ = math.cos(theta), math.sin(theta)
        return toe_x * (1.0 - c) + h * s_, toe_x * s_ + h * (c - 1.0)

    def reach_pitch(self, side: Side, body: Vec3, ankle: Vec3) -> float:
        """Eq. (H1): the toe-off that brings ``ankle`` within the leg's reach of its hip (the
        upper body level, the pelvis joints at zero), 0 if it is within reach."""
        p = self.params
        hy = 0.5 * p.hip_spacing * side.sign
        dx0 = body[0] - ankle[0]
        dy = body[1] + hy - ankle[1]
        dz0 = body[2] - p.pelvis_to_hip - ankle[2]

        def excess(theta: float) -> float:
            sx, sz = self._shift(theta)
            return math.sqrt((dx0 - sx) ** 2 + dy * dy + (dz0 - sz) ** 2) - self.reach

        theta = 0.0
        f = excess(theta)
        if f <= 0.0:
            return 0.0
        for _ in range(REACH_ITERATIONS):
            df = (excess(theta + 1e-4) - f) / 1e-4
            if df >= 0.0:
                break
            theta = min(theta - f / df, TOE_OFF_MAX)
            f = excess(theta)
            if abs(f) < 1e-5 or theta >= TOE_OFF_MAX:
                break
        return theta

    def solve(
        self, res: ik.IKResult, swing: Side, body: Vec3, ankle_left: Vec3, rot_left: Rows9,
        ankle_right: Vec3, rot_right: Rows9, theta0: float = 0.0,
    ) -> ik.IKResult:
        """The leg IK of the same targets with the swing foot pitched about its toe (at least
        by ``theta0``, then by as much more as its ankle needs)."""
        p = self.params
        i = _ANKLE_PITCH[swing]
        lo = self.ankle_min
        body_a = np.array(body)
        al, ar = np.array(ankle_left), np.array(ankle_right)
        rl, rr = np.array(rot_left).reshape(3, 3), np.array(rot_right).reshape(3, 3)
        theta = min(theta0, TOE_OFF_MAX)

        def pitched(theta: float) -> ik.IKResult:
            sx, sz = self._shift(theta)
            shift = np.array([sx, 0.0, sz])
            pitch = rpy_to_matrix(0.0, theta, 0.0)
            if swing is LEFT:
                return ik.solve(p, body_a, _EYE, al + shift, rl @ pitch, ar, rr, toe_left=-theta)
            return ik.solve(p, body_a, _EYE, al, rl, ar + shift, rr @ pitch, toe_right=-theta)

        if theta > 0.0:
            res = pitched(theta)
        return smallest_enough(
            pitched, i, res, theta, lo, self.ankle_clip, TOE_OFF_MAX, self.iterations,
            accept=ACCEPT,
        )[1]
