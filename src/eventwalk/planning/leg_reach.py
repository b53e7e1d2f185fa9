"""How far a leg reaches up and down: the sagittal geometry of a two-link leg (issue 10).

A leg is the thigh ``l_1`` from the hip to the knee and the shank ``l_2`` from the knee to
the ankle. With the knee flexed by ``theta`` the hip-ankle distance is (law of cosines)::

    L(theta) = sqrt(l_1^2 + l_2^2 + 2 l_1 l_2 cos(theta))                         (R1)

In the sagittal plane, with the upper body upright and the foot flat (the controller's
pose: the body is commanded level, the foot follows the ground), an ankle at ``(dx, -dz)``
from the hip (``dz > 0`` below it, ``dx`` ahead) fixes the three pitch joints. With
``beta_L = atan2(-dx, dz)`` the pitch of the hip-ankle line and ``gamma`` the angle at the
hip between thigh and that line, ``cos(gamma) = (l_1^2 + L^2 - l_2^2) / (2 l_1 L)``::

    hip_pitch = beta_L - gamma,   knee = theta,   ankle_pitch = -(hip_pitch + theta)   (R2)

(joint signs of :mod:`eventwalk.robot.params`: a thigh swung forward has a negative hip
pitch; a flat foot needs the three pitches to sum to zero). The knee of a leg carrying the
weight ``W`` of the robot over the hip holds the static moment::

    tau_knee = W |x_knee - x_hip| = W l_1 |sin(hip_pitch)|                         (R3)

:class:`LegReach` tabulates, for a horizontal hip-ankle offset ``dx``, the *highest* hip
above the ankle (the leg stretched to ``knee_lo + margin``: the swing leg's reach) and the
*lowest* one at which R2's joints stay inside their software ranges and R3 inside the knee
servo's torque limit (the stance leg's reach). :func:`drop_limit` combines them into the
deepest unexpected drop the legs' geometry allows at a gait (the physical limit of
``impact+glide+height``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from eventwalk.robot.params import RobotParams
from eventwalk.types import GRAVITY, FloatArray

Vec3 = tuple[float, float, float]
BoolArray = NDArray[np.bool_]
REACH_MARGIN = math.radians(6.0)
"""A swing leg is stretched no further than this short of its knee's software limit (the
glide's force control stops lowering a swing foot there, in every mode)."""
_DX_GRID = np.linspace(-0.5, 0.5, 201)
"""Horizontal hip-ankle offsets of the table [m] (5 mm apart)."""
_DZ_STEP = 0.0005
"""Resolution of the lowest hip height [m]."""


def hip_ankle_distance(robot: RobotParams, knee: float) -> float:
    """``L(theta)``, eq. (R1) [m]."""
    l1, l2 = robot.thigh_length, robot.shank_length
    return math.sqrt(l1 * l1 + l2 * l2 + 2.0 * l1 * l2 * math.cos(knee))


def sagittal_joints(
    robot: RobotParams, dx: ArrayLike, dz: ArrayLike
) -> tuple[FloatArray, FloatArray, FloatArray, BoolArray]:
    """``(hip_pitch, knee, ankle_pitch, reachable)`` of eq. (R2) for ankles ``dx`` ahead of
    and ``dz`` below the hip (arrays broadcast; ``reachable`` False where ``L > l_1 + l_2``)."""
    l1, l2 = robot.thigh_length, robot.shank_length
    dxa, dza = np.asarray(dx, dtype=np.float64), np.asarray(dz, dtype=np.float64)
    dist = np.hypot(dxa, dza)
    c_knee = (dist * dist - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)
    reachable = (c_knee >= -1.0) & (c_knee <= 1.0)
    knee = np.arccos(np.clip(c_knee, -1.0, 1.0))
    c_gamma = (l1 * l1 + dist * dist - l2 * l2) / (2.0 * l1 * np.maximum(dist, 1e-9))
    hip = np.arctan2(-dxa, dza) - np.arccos(np.clip(c_gamma, -1.0, 1.0))
    return hip, knee, -(hip + knee), reachable


def _feasible(
    robot: RobotParams, dx: ArrayLike, dz: ArrayLike, heel_lift: float = 0.0
) -> BoolArray:
    """Where R2's joints are inside their software ranges (the ankle's ``heel_lift`` wider
    in dorsiflexion: a heel lifted about the toe joint takes that much of it) and R3 inside
    the knee's torque limit (the whole robot's weight over the hip)."""
    hip, knee, ankle, ok = sagittal_joints(robot, dx, dz)
    for name, q in (("l_hip_pitch", hip), ("l_knee", knee), ("l_ankle_pitch", ankle)):
        lo, hi = robot.software_range(name)
        if name == "l_ankle_pitch":
            lo -= heel_lift
        ok &= (q >= lo) & (q <= hi)
    torque = robot.total_mass * GRAVITY * robot.thigh_length * np.abs(np.sin(hip))
    ok &= torque <= robot.servo_knee.torque_limit
    return ok


class LegReach:
    """The vertical reach of a leg over its horizontal hip-ankle offset (module doc).

    Attributes:
        highest: (n,) the hip's largest height above the ankle, the leg stretched to
            ``knee_lo + REACH_MARGIN`` [m].
        lowest: (n,) the hip's smallest height above the ankle with R2's joints in range and
            R3 within the knee servo's limit [m] (``nan`` where no pose is feasible).
    """

    def __init__(self, robot: RobotParams, heel_lift: float = 0.0) -> None:
        self.robot = robot
        knee_lo = max(robot.software_range("l_knee")[0], 0.0)
        l_max = hip_ankle_distance(robot, knee_lo + REACH_MARGIN)
        dx = _DX_GRID
        self.dx: FloatArray = dx
        self.highest: FloatArray = np.sqrt(np.maximum(l_max * l_max - dx * dx, 0.0))
        # the lowest feasible hip height per offset, on a 0.5 mm grid below the highest
        dz = np.arange(0.05, float(self.highest.max()) + _DZ_STEP, _DZ_STEP)
        ok = _feasible(robot, dx[:, None], dz[None, :], heel_lift)
        ok &= dz[None, :] <= self.highest[:, None]
        first = np.argmax(ok, axis=1)
        lowest = np.where(ok.any(axis=1), dz[first], np.nan)
        self.lowest: FloatArray = lowest

    def swing_slack(self, dx: float, dz: float) -> float:
        """How much further down [m] an ankle at ``dz`` below the hip (``dx`` ahead) reaches."""
        return float(np.interp(dx, self.dx, self.highest)) - dz

    def stance_room(self, dx: float, dz: float) -> float:
        """How much further down [m] the hip can go over an ankle ``dz`` below it."""
        low = float(np.interp(dx, self.dx, self.lowest))
        return dz - low if math.isfinite(low) else 0.0


@dataclass(frozen=True)
class DropLimit:
    """The deepest drop the legs allow at a gait (:func:`drop_limit`) [m].

    Attributes:
        depth: ``swing_reach + stance_room``, the physical limit.
        swing_reach: the landing leg's extension below its nominal height (stretched).
        stance_room: how far the hip can sink on the standing leg.
        hip_height: the nominal hip height above the ankles it starts from.
    """

    depth: float
    swing_reach: float
    stance_room: float
    hip_height: float


def drop_limit(
    robot: RobotParams, step_length: float, hip_height: float, heel_lift: float = 0.0
) -> DropLimit:
    """The physical limit of a blind step down (module doc).

    At the end of the SSP of the default gait the hip is midway between the feet: the
    stance ankle ``step_length / 2`` behind it, the swing ankle as far ahead, both
    ``hip_height`` below it. The landing foot can go down by the swing leg's slack (R1 at
    ``knee_lo + REACH_MARGIN``) plus the hip's room on the stance leg (R2, R3)::

        D = [sqrt(L_max^2 - (s/2)^2) - h] + [h - z_min(-s/2)]

    ``heel_lift`` [rad]: the stance heel may lift that far about the toe joint (0: the
    stance foot flat, the geometry's own limit).
    """
    reach = LegReach(robot, heel_lift)
    half = 0.5 * step_length
    swing = reach.swing_slack(half, hip_height)
    stance = reach.stance_room(-half, hip_height)
    return DropLimit(swing + stance, swing, stance, hip_height)


class LegMargins(NamedTuple):
    """The legs' vertical margins of one cycle's command (:meth:`LegReach.margins`) [m].

    Attributes:
        swing_slack: how much further down the swing ankle reaches (< 0: beyond reach).
        stance_room: how much further down the hip can go on the stance leg.
    """

    swing_slack: float
    stance_room: float


def margins(
    reach: LegReach, hip_swing: Vec3, ankle_swing: Vec3, hip_stance: Vec3, ankle_stance: Vec3
) -> LegMargins:
    """The margins of a command's hip and ankle points (world frame, body upright): the
    swing leg's reach over its horizontal hip-ankle distance (both axes), the stance leg's
    room over its sagittal offset (R1-R3)."""
    dx = ankle_swing[0] - hip_swing[0]
    dy = ankle_swing[1] - hip_swing[1]
    slack = reach.swing_slack(math.copysign(math.hypot(dx, dy), dx), hip_swing[2] - ankle_swing[2])
    room = reach.stance_room(ankle_stance[0] - hip_stance[0], hip_stance[2] - ankle_stance[2])
    return LegMargins(slack, room)
