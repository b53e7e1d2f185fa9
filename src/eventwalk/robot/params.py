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

import math
from dataclasses import dataclass, field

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
    ``time_constant`` (the motor/current loop). ``armature`` is the reflected rotor inertia.
    The closed loop's bandwidth is about ``sqrt(kp / (armature + link inertia)) / 2 pi``.
    """

    kp: float
    kv: float
    armature: float
    torque_limit: float
    time_constant: float = 0.002


@dataclass(frozen=True)
class RobotParams:
    """Dimensions [m], masses [kg], joint ranges and servo gains of the Lola-like robot."""

    # --- kinematics (the IK uses exactly these) ---
    hip_spacing: float = 0.19
    """Lateral distance between the two hip joint centres."""
    pelvis_to_hip: float = 0.10
    """Hip joint centres below the pelvis joint (the ``pelvis`` body origin)."""
    thigh_length: float = 0.44
    shank_length: float = 0.44
    ankle_height: float = 0.09
    """Ankle joint axes above the sole's bottom (includes the F/T sensor)."""
    sole_length: float = 0.22
    sole_width: float = 0.15
    sole_thickness: float = 0.02
    heel_back: float = 0.07
    """Ankle axis to the back edge of the sole (forward of the heel)."""
    toe_length: float = 0.06
    """Length of the toe segment at the front of the sole."""
    ft_sensor_height: float = 0.05
    """F/T sensor site above the sole's bottom, below the ankle."""
    shoulder_height: float = 0.45
    """Shoulder joints above the pelvis joint."""
    shoulder_spacing: float = 0.42
    upper_arm_length: float = 0.28
    forearm_length: float = 0.28
    neck_height: float = 0.52
    """Head joints above the pelvis joint."""
    imu_height: float = 0.30
    """IMU site above the pelvis joint, in the upper body."""

    # --- masses ---
    mass_upper_body: float = 22.0
    """Trunk without arms and head."""
    upper_body_com_height: float = 0.22
    """Trunk centre of mass above the pelvis joint."""
    mass_pelvis: float = 6.0
    mass_hip_yaw: float = 1.0
    mass_hip_roll: float = 2.0
    mass_thigh: float = 5.0
    mass_shank: float = 2.5
    mass_ankle: float = 0.2
    mass_foot: float = 1.7
    mass_toe: float = 0.3
    mass_upper_arm: float = 1.5
    mass_forearm: float = 1.0
    mass_head: float = 2.0

    # --- contact ---
    friction: float = 1.0
    contact_timeconst: float = 0.02
    """MuJoCo ``solref`` time constant of the sole contacts [s] (compliant rubber soles)."""
    contact_dampratio: float = 1.0

    # --- joint servos (leg, pelvis, arm, head classes) ---
    servo_hip: ServoParams = field(
        default_factory=lambda: ServoParams(kp=9.0e4, kv=1500.0, armature=1.0, torque_limit=350.0)
    )
    servo_knee: ServoParams = field(
        default_factory=lambda: ServoParams(kp=9.0e4, kv=1500.0, armature=1.0, torque_limit=400.0)
    )
    servo_ankle: ServoParams = field(
        default_factory=lambda: ServoParams(kp=6.0e4, kv=1000.0, armature=0.5, torque_limit=250.0)
    )
    servo_toe: ServoParams = field(
        default_factory=lambda: ServoParams(kp=2.0e3, kv=20.0, armature=0.05, torque_limit=60.0)
    )
    servo_pelvis: ServoParams = field(
        default_factory=lambda: ServoParams(kp=6.0e4, kv=1000.0, armature=0.5, torque_limit=250.0)
    )
    servo_arm: ServoParams = field(
        default_factory=lambda: ServoParams(kp=2.0e3, kv=40.0, armature=0.1, torque_limit=80.0)
    )
    servo_head: ServoParams = field(
        default_factory=lambda: ServoParams(kp=5.0e2, kv=10.0, armature=0.02, torque_limit=20.0)
    )
    software_margin_deg: float = 5.0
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

    def validate(self) -> None:
        from eventwalk.config import check_range

        for name in ("thigh_length", "shank_length"):
            check_range(f"robot.{name}", getattr(self, name), 0.2, 0.7)
        check_range("robot.hip_spacing", self.hip_spacing, 0.1, 0.4)
        check_range("robot.ankle_height", self.ankle_height, 0.03, 0.2)
        check_range("robot.sole_length", self.sole_length, 0.1, 0.4)
        check_range("robot.sole_width", self.sole_width, 0.05, 0.3)
        check_range("robot.heel_back", self.heel_back, 0.0, self.sole_length - self.toe_length)
        check_range("robot.toe_length", self.toe_length, 0.0, 0.15)
        check_range("robot.friction", self.friction, 0.05, 3.0)
        check_range("robot.contact_timeconst", self.contact_timeconst, 0.001, 0.1)
        check_range("robot.contact_dampratio", self.contact_dampratio, 0.1, 5.0)
        check_range("robot.software_margin_deg", self.software_margin_deg, 0.0, 20.0)
        for attr in (
            "mass_upper_body",
            "mass_pelvis",
            "mass_thigh",
            "mass_shank",
            "mass_foot",
        ):
            check_range(f"robot.{attr}", getattr(self, attr), 0.05, 100.0)
