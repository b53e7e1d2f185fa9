"""The typed records through which the controller talks to a robot or a simulator.

The controller sees only :class:`SensorRecord` (what Lola's sensors give) and answers with
:class:`CommandRecord` (joint position commands). Nothing else crosses the boundary, so the
same controller can drive MuJoCo, a log replay or a real robot.

Joint vectors follow :data:`eventwalk.robot.params.JOINT_NAMES`. The records are immutable
named tuples (built by their constructors; cheap enough for the 1 kHz loop).
"""

from __future__ import annotations

from typing import NamedTuple

from eventwalk.types import FloatArray

__all__ = ["CommandRecord", "FloatArray", "SensorRecord", "Wrench"]


class Wrench(NamedTuple):
    """A 6-axis F/T reading in the sensor's own frame (aligned with the foot).

    ``force`` is the force the foot (and through it the ground) exerts on the leg above the
    sensor: about ``+m g`` along the sensor's z when the robot stands on that foot.
    ``torque`` is the matching moment about the sensor's origin. The foot's own mass below
    the sensor is inside the reading, as on the real robot.
    """

    force: FloatArray
    torque: FloatArray


class SensorRecord(NamedTuple):
    """One control cycle's sensor readings.

    Attributes:
        t: time since the start of the run [s].
        q: joint encoder angles [rad], order of ``JOINT_NAMES``.
        qd: joint velocities [rad/s] (encoder derivative).
        imu_quat: upper-body orientation in the world frame, quaternion ``(w, x, y, z)``.
        imu_gyro: upper-body angular velocity in the IMU frame [rad/s].
        imu_accel: specific force in the IMU frame [m/s^2] (``+g`` up at rest).
        ft_left, ft_right: the foot F/T sensors.
        sole_left, sole_right: sole contact switches, normal force per area
            ``(heel, toe)`` [N]; the controller thresholds them.
    """

    t: float
    q: FloatArray
    qd: FloatArray
    imu_quat: FloatArray
    imu_gyro: FloatArray
    imu_accel: FloatArray
    ft_left: Wrench
    ft_right: Wrench
    sole_left: FloatArray
    sole_right: FloatArray


class CommandRecord(NamedTuple):
    """Joint commands for the servos, order of ``JOINT_NAMES``.

    ``q_des`` are the position commands [rad]; ``qd_des`` the velocity feedforward of the
    servos' damping loop [rad/s] (``None``: zero, a pure position servo with damping).
    """

    q_des: FloatArray
    qd_des: FloatArray | None = None
