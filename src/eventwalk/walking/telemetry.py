"""What the walking controller logs each cycle: the :class:`Telemetry` record.

A log of a walk is built from the cycle's :class:`~eventwalk.records.SensorRecord`, its
:class:`~eventwalk.records.CommandRecord` and this record.
"""

from __future__ import annotations

from typing import NamedTuple

from eventwalk.types import PhaseName

Vec3 = tuple[float, float, float]
XY = tuple[float, float]


class Telemetry(NamedTuple):
    """What the controller logs each cycle (world frame, SI units; points are tuples).

    Attributes:
        t, phase, step: the cycle's time, phase and step.
        zmp_ref, zmp: the commanded ZMP and the one measured by the F/T sensors (x, y).
        cog_ref, cog: the three-mass model's CoM of the command and the estimated CoM.
        pitch_deg, roll_deg: the upper body's inclination (IMU).
        contact_left, contact_right: the debounced contact.
        fz_left, fz_right: the feet's measured normal forces [N].
        joint_limit: the IK clipped a joint this cycle.
        cop_left, cop_right: each foot's measured centre of pressure (x, y; NaN unloaded).
        foot_ref_left, foot_ref_right: the commanded ground points under the ankles, the
            stabilizer's vertical offsets included (x, y, z).
        ankle_left, ankle_right: the ankle points by the kinematics from the supporting
            foot (x, y, z).
    """

    t: float
    phase: PhaseName
    step: int
    zmp_ref: XY
    zmp: XY
    cog_ref: Vec3
    cog: Vec3
    pitch_deg: float
    roll_deg: float
    contact_left: bool
    contact_right: bool
    fz_left: float
    fz_right: float
    joint_limit: bool
    cop_left: XY
    cop_right: XY
    foot_ref_left: Vec3
    foot_ref_right: Vec3
    ankle_left: Vec3
    ankle_right: Vec3
