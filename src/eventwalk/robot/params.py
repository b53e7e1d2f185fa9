"""The Lola-like humanoid as one typed parameter set (method.md §7).

Conventions, used by the model builder, the inverse kinematics and the controller alike:

* World frame: x forward, y left, z up. The robot starts facing +x.
* Every body frame is aligned with the world frame in the zero pose (straight legs, arms
  hanging, feet flat). A joint's angle is a right-handed rotation about its axis (``x``,
  ``y`` or ``z`` of that frame).
* Kinematic tree: ``upper_body`` (free joint, IMU) -> ``pelvis`` (pelvis_yaw z, pelvis_roll x)
  -> per leg ``hip_yaw`` (z) -> ``hip_roll`` (x) -> ``hip_pitch`` (y) at the hip point,
  ``knee`` (y) one thigh length below, ``ankle_pitch`` (y) -> ``ankle_roll`` (x) one shank
  length below the knee, the sole ``ankle_height`` below the ankle, ``toe`` (y) at the front
  of the heel segment. Arms: ``shoulder_pitch`` (y), ``shoulder_roll`` (x), ``elbow`` (y).
  Head: ``head_pan`` (z), ``head_tilt`` (y).
* Signs: knee flexion is positive, hip flexion (thigh forward) negative, ankle dorsiflexion
  (toes up) negative, as in Lola's joint table. The table gives the right side; the left
  side mirrors roll and yaw joints (``[-max, -min]``) and keeps pitch joints.
* Joint names are ``l_``/``r_`` + joint for the limbs, plain for pelvis and head.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field
from typing import Annotated

from eventwalk.checks import Range, joined, validate_fields, within

LEG_JOINTS = ("hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll", "toe")
ARM_JOINTS = ("shoulder_pitch", "shoulder_roll", "elbow")
PELVIS_JOINTS = ("pelvis_yaw", "pelvis_roll")
HEAD_JOINTS = ("head_pan", "head_tilt")

JOINT_AXIS = {
    "pelvis_yaw": "z",
    "pelvis_roll": "x",
    "hip_yaw": "z",
    "hip_roll": "x",
    "hip_pitch": "y",
    "knee": "y",
    "ankle_pitch": "y",
    "ankle_roll": "x",
    "toe": "y",
    "shoulder_pitch": "y",
    "shoulder_roll": "x",
    "elbow": "y",
    "head_pan": "z",
    "head_tilt": "y",
}

# Hardware joint ranges of Lola, right side, degrees (method.md §7).
LOLA_RANGES_DEG: dict[str, tuple[float, float]] = {
    "pelvis_yaw": (-19.4, 19.4),
    "pelvis_roll": (-15.1, 14.7),
    "hip_yaw": (-26.1, 24.7),
    "hip_roll": (-34.5, 40.4),
    "hip_pitch": (-92.0, 44.9),
    "knee": (-4.5, 120.0),
    "ankle_roll": (-23.5, 23.9),
    "ankle_pitch": (-49.0, 43.8),
    "toe": (-49.5, 14.3),
    "shoulder_pitch": (-170.0, 60.0),
    "shoulder_roll": (-120.0, 1.5),
    "elbow": (-120.0, 5.0),
    "head_pan": (-113.0, 113.0),
    "head_tilt": (-51.0, 11.0),
}


def joint_names() -> tuple[str, ...]:
    """The 24 actuated joints in the order of every joint vector of eventwalk.

    Order: pelvis (2), left leg (7), right leg (7), left arm (3), right arm (3), head (2).
    """
    names: list[str] = list(PELVIS_JOINTS)
    for side in ("l", "r"):
        names += [f"{side}_{j}" for j in LEG_JOINTS]
    for side in ("l", "r"):
        names += [f"{side}_{j}" for j in ARM_JOINTS]
    names += list(HEAD_JOINTS)
    return tuple(names)


JOINT_NAMES = joint_names()
N_JOINTS = len(JOINT_NAMES)


def base_joint(name: str) -> str:
    """``l_knee`` -> ``knee``."""
    return name[2:] if name[:2] in ("l_", "r_") else name


def hardware_range_deg(name: str) -> tuple[float, float]:
    """Lola's hardware range of a joint, mirrored for the left side."""
    lo, hi = LOLA_RANGES_DEG[base_joint(name)]
    if name.startswith("l_") and JOINT_AXIS[base_joint(name)] in ("x", "z"):
        return (-hi, -lo)
    return (lo, hi)


@dataclass(frozen=True)
class ServoParams:
    """A stiff position servo with motor dynamics.

    The MuJoCo ``position`` actuator gives ``tau = kp (q_cmd_f - q) - kv qd``, clipped to
    ``+-torque_limit``; ``q_cmd_f`` is the command through a first-order lag of time constant
    ``time_constant`` (the motor/current loop; 0: no lag). ``armature`` is the reflected rotor
    inertia. The closed loop's bandwidth is about ``sqrt(kp / (armature + link inertia)) / 2 pi``.
    """

    kp: Annotated[float, Range(1.0, 1e7, "N m / rad")]
    """Position gain."""
    kv: Annotated[float, Range(0.0, 1e5, "N m s / rad")]
    """Velocity (damping) gain."""
    armature: Annotated[float, Range(0.0, 100.0, "kg m^2")]
    """Reflected rotor inertia."""
    torque_limit: Annotated[float, Range(0.1, 1e4, "N m")]
    """Bound on the servo's torque."""
    time_constant: Annotated[float, Range(0.0, 0.1, "s")] = 0.002
    """Time constant of the motor lag (0: none)."""

    def validate(self, prefix: str = "servo") -> None:
        """Raise :class:`~eventwalk.checks.ConfigError` unless every field is in range."""
        validate_fields(self, prefix)


def _servo(kp: float, kv: float, armature: float, torque_limit: float) -> ServoParams:
    return field(default_factory=lambda: ServoParams(kp, kv, armature, torque_limit))


_M = "m"
_KG = "kg"
_LENGTH = Range(0.2, 0.7, _M)
_MASS = Range(0.05, 100.0, _KG)
_SMALL_MASS = Range(0.01, 20.0, _KG)


@dataclass(frozen=True)
class RobotParams:
    """Dimensions [m], masses [kg], joint ranges and servo gains of the Lola-like robot."""

    # --- kinematics (the IK uses exactly these) ---
    hip_spacing: Annotated[float, Range(0.1, 0.4, _M)] = 0.19
    """Lateral distance between the two hip joint centres."""
    pelvis_to_hip: Annotated[float, Range(0.0, 0.3, _M)] = 0.10
    """Hip joint centres below the pelvis joint (the ``pelvis`` body origin)."""
    thigh_length: Annotated[float, _LENGTH] = 0.44
    """Hip to knee."""
    shank_length: Annotated[float, _LENGTH] = 0.44
    """Knee to ankle."""
    ankle_height: Annotated[float, Range(0.05, 0.2, _M)] = 0.09
    """Ankle joint axes above the sole's bottom (includes the F/T sensor)."""
    sole_length: Annotated[float, Range(0.1, 0.4, _M)] = 0.22
    """Length of the sole, heel segment and toe together."""
    sole_width: Annotated[float, Range(0.05, 0.3, _M)] = 0.15
    """Width of the sole."""
    sole_thickness: Annotated[float, Range(0.005, 0.05, _M)] = 0.02
    """Thickness of the sole boxes."""
    heel_back: Annotated[float, Range(0.0, 0.3, _M)] = 0.07
    """Ankle axis to the back edge of the sole (forward of the heel)."""
    toe_length: Annotated[float, Range(0.01, 0.15, _M)] = 0.06
    """Length of the toe segment at the front of the sole."""
    ft_sensor_height: Annotated[float, Range(0.0, 0.2, _M)] = 0.05
    """F/T sensor site above the sole's bottom, below the ankle."""
    shoulder_height: Annotated[float, Range(0.1, 0.8, _M)] = 0.45
    """Shoulder joints above the pelvis joint."""
    shoulder_spacing: Annotated[float, Range(0.2, 0.8, _M)] = 0.42
    """Lateral distance between the shoulder joints."""
    upper_arm_length: Annotated[float, Range(0.1, 0.5, _M)] = 0.28
    """Shoulder to elbow."""
    forearm_length: Annotated[float, Range(0.1, 0.5, _M)] = 0.28
    """Elbow to hand."""
    neck_height: Annotated[float, Range(0.1, 1.0, _M)] = 0.52
    """Head joints above the pelvis joint."""
    imu_height: Annotated[float, Range(0.0, 1.0, _M)] = 0.30
    """IMU site above the pelvis joint, in the upper body."""

    # --- masses ---
    mass_upper_body: Annotated[float, Range(0.5, 200.0, _KG)] = 22.0
    """Trunk without arms and head."""
    upper_body_com_height: Annotated[float, Range(-0.2, 0.8, _M)] = 0.22
    """Trunk centre of mass above the pelvis joint."""
    mass_pelvis: Annotated[float, _MASS] = 6.0
    """Pelvis (below the pelvis joints)."""
    mass_hip_yaw: Annotated[float, _SMALL_MASS] = 1.0
    """Hip yaw link, per leg."""
    mass_hip_roll: Annotated[float, _SMALL_MASS] = 2.0
    """Hip roll link, per leg."""
    mass_thigh: Annotated[float, _MASS] = 5.0
    """Thigh, per leg."""
    mass_shank: Annotated[float, _MASS] = 2.5
    """Shank, per leg."""
    mass_ankle: Annotated[float, _SMALL_MASS] = 0.2
    """Ankle link between the pitch and the roll joint, per leg."""
    mass_foot: Annotated[float, _MASS] = 1.7
    """Foot with the heel segment of the sole, per leg."""
    mass_toe: Annotated[float, _SMALL_MASS] = 0.3
    """Toe segment, per leg."""
    mass_upper_arm: Annotated[float, _SMALL_MASS] = 1.5
    """Upper arm, per arm."""
    mass_forearm: Annotated[float, _SMALL_MASS] = 1.0
    """Forearm with hand, per arm."""
    mass_head: Annotated[float, _SMALL_MASS] = 2.0
    """Head."""

    # --- contact ---
    friction: Annotated[float, Range(0.05, 3.0)] = 1.0
    """Sliding friction coefficient of the soles."""
    contact_timeconst: Annotated[float, Range(0.001, 0.1, "s")] = 0.02
    """MuJoCo ``solref`` time constant of the sole contacts [s] (compliant rubber soles)."""
    contact_dampratio: Annotated[float, Range(0.1, 5.0)] = 1.0
    """MuJoCo ``solref`` damping ratio of the sole contacts."""

    # --- joint servos (leg, pelvis, arm, head classes) ---
    servo_hip: ServoParams = _servo(kp=9.0e4, kv=1500.0, armature=1.0, torque_limit=350.0)
    """Hip yaw, roll and pitch."""
    servo_knee: ServoParams = _servo(kp=9.0e4, kv=1500.0, armature=1.0, torque_limit=400.0)
    """Knees."""
    servo_ankle: ServoParams = _servo(kp=6.0e4, kv=1000.0, armature=0.5, torque_limit=250.0)
    """Ankle pitch and roll."""
    servo_toe: ServoParams = _servo(kp=2.0e3, kv=20.0, armature=0.05, torque_limit=60.0)
    """Toe joints."""
    servo_pelvis: ServoParams = _servo(kp=6.0e4, kv=1000.0, armature=0.5, torque_limit=250.0)
    """Pelvis yaw and roll."""
    servo_arm: ServoParams = _servo(kp=2.0e3, kv=40.0, armature=0.1, torque_limit=80.0)
    """Shoulders and elbows."""
    servo_head: ServoParams = _servo(kp=5.0e2, kv=10.0, armature=0.02, torque_limit=20.0)
    """Head pan and tilt."""
    software_margin_deg: Annotated[float, Range(0.0, 20.0, "deg")] = 5.0
    """Software joint limits are the hardware ranges less this on each side."""

    @property
    def total_mass(self) -> float:
        leg = (
            self.mass_hip_yaw
            + self.mass_hip_roll
            + self.mass_thigh
            + self.mass_shank
            + self.mass_ankle
            + self.mass_foot
            + self.mass_toe
        )
        arm = self.mass_upper_arm + self.mass_forearm
        return self.mass_upper_body + self.mass_pelvis + 2 * leg + 2 * arm + self.mass_head

    @property
    def leg_length(self) -> float:
        """Hip joint centre to the sole with straight legs."""
        return self.thigh_length + self.shank_length + self.ankle_height

    def servo(self, name: str) -> ServoParams:
        """The servo parameters of a joint by its name (``l_knee``, ``head_pan``...)."""
        j = base_joint(name)
        if j in ("hip_yaw", "hip_roll", "hip_pitch"):
            return self.servo_hip
        if j == "knee":
            return self.servo_knee
        if j in ("ankle_pitch", "ankle_roll"):
            return self.servo_ankle
        if j == "toe":
            return self.servo_toe
        if j in PELVIS_JOINTS:
            return self.servo_pelvis
        if j in ARM_JOINTS:
            return self.servo_arm
        return self.servo_head

    def hardware_range(self, name: str) -> tuple[float, float]:
        """Hardware range of a joint [rad]."""
        lo, hi = hardware_range_deg(name)
        return (math.radians(lo), math.radians(hi))

    def software_range(self, name: str) -> tuple[float, float]:
        """Software range of a joint [rad]: the hardware range less the margin."""
        lo, hi = hardware_range_deg(name)
        m = self.software_margin_deg
        return (math.radians(lo + m), math.radians(hi - m))

    def validate(self, prefix: str = "robot") -> None:
        """Raise :class:`~eventwalk.checks.ConfigError` unless every field is in range and
        the fields fit together (:meth:`cross_check`)."""
        validate_fields(self, prefix)

    def cross_check(self, prefix: str) -> None:
        """The checks that involve several fields (after each passed its own range)."""
        n = functools.partial(joined, prefix)  # the dotted field name
        heel_min = 0.05
        within(n("toe_length"), self.toe_length, 0.01, self.sole_length - heel_min, _M,
               f"a heel segment of at least {heel_min:g} m in the sole_length")
        within(n("heel_back"), self.heel_back, 0.0, self.sole_length - self.toe_length, _M,
               "the ankle above the heel segment: sole_length - toe_length")
        housing = 0.025 + 0.005
        within(n("sole_thickness"), self.sole_thickness, 0.005, self.ankle_height - housing, _M,
               f"the sole and a {housing:g} m ankle housing below the ankle_height")
        within(n("ft_sensor_height"), self.ft_sensor_height, self.sole_thickness,
               self.ankle_height, _M, "between the sole_thickness and the ankle_height")
        within(n("imu_height"), self.imu_height, 0.0, self.neck_height, _M,
               "in the trunk, below the neck_height")
        narrowest, width = min(((j, hi - lo) for j, (lo, hi) in LOLA_RANGES_DEG.items()),
                               key=lambda jw: jw[1])
        within(n("software_margin_deg"), self.software_margin_deg, 0.0, (width - 1.0) / 2,
               "deg", f"a software range of at least 1 deg; {narrowest} spans {width:.1f} deg")
