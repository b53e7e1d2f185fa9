"""The MuJoCo model of the Lola-like humanoid, generated from :class:`RobotParams`.

:func:`build_mjcf` writes the MJCF XML (with :mod:`xml.etree`) of the robot from the
parameter set; :func:`compile_model` compiles it (the controller's own kinematic model). The
ground, the light and the terrain boxes are the simulation's scene (:mod:`eventwalk.sim.scene`).
The conventions are those of :mod:`eventwalk.robot.params`: x forward, y left, z up, every
body frame aligned with the world in the zero pose, joint angles right-handed about the body
axes.

Kinematic tree (body: joints)::

    upper_body: root (free)           origin = pelvis joint point, IMU site ``imu``
      pelvis: pelvis_yaw (z), pelvis_roll (x)
        {s}_hip_yaw_link: {s}_hip_yaw (z)      at (0, +-hip_spacing/2, -pelvis_to_hip)
          {s}_hip_roll_link: {s}_hip_roll (x)
            {s}_thigh: {s}_hip_pitch (y)
              {s}_shank: {s}_knee (y)          thigh_length below the hip
                {s}_ankle_link: {s}_ankle_pitch (y)   shank_length below the knee
                  {s}_foot: {s}_ankle_roll (x)        origin AT the ankle point
                    {s}_toe: {s}_toe (y)              front toe_length of the sole, on its bottom
      {s}_upper_arm: {s}_shoulder_pitch (y), {s}_shoulder_roll (x)
        {s}_forearm: {s}_elbow (y)
      head: head_pan (z), head_tilt (y)

Joints come in the order of :data:`~eventwalk.robot.params.JOINT_NAMES` (qpos ``7 + i``,
qvel ``6 + i``, actuator ``i``). Joint ranges are the hardware ranges (limited).

Actuators. One ``position`` actuator per joint, named like the joint:
``tau = kp (a - q) - kv qd`` clipped to ``+-torque_limit``, where the activation ``a``
follows the command through a first-order lag (``timeconst`` = ``ServoParams.time_constant``,
MuJoCo's ``filterexact`` dynamics; checked to work with 4.0.1). The joint carries the
rotor ``armature``. Servo bandwidth with Lola's default servo parameters, per joint
``sqrt(kp / I) / 2 pi`` with ``I`` the joint's own inertia plus armature at the zero pose (the
rest of the robot held still) and damping ratio ``kv / (2 sqrt(kp I))``: hip yaw 27 Hz
(0.85), hip roll/pitch 13.5 Hz (0.42; they swing the whole leg), knee 21 Hz (0.67), ankle
and toe 31-32 Hz (1.0), pelvis yaw 25 Hz, pelvis roll 7 Hz (0.23; it swings both legs),
arms 12-20 Hz, head 16-21 Hz; all behind the 2 ms motor lag (a corner at 80 Hz). Standing,
the ankle servos carry the whole body: its sway on them is a lightly damped 2-5 Hz mode.
:func:`servo_bandwidths` computes them for any parameter set.

Contacts. Only robot-versus-world contacts exist (robot geoms ``contype=1 conaffinity=0``,
world geoms ``contype=0 conaffinity=1``): no self-collision. Every robot geom (but the
visual-only ankle cylinders) can touch the ground and the terrain, so that falls are seen;
the two sole boxes per foot (``{s}_sole_heel`` on the foot, ``{s}_sole_toe`` on the toe, see
:func:`sole_geom_names`) are the only ones that should. The world geoms have contact
priority 1, so a contact takes the world geom's friction (the terrain box's own) and the
contact softness ``solref = (contact_timeconst, contact_dampratio)``, ``solimp = SOLIMP``
(a standing robot sinks about 0.2 mm); elliptic friction cones, condim 3, box soles give
four contact points each on a plane.

Sensors. ``jointpos``/``jointvel`` per joint (``q_{joint}``, ``qd_{joint}``); per foot a
``force`` and ``torque`` sensor on site ``{s}_ft`` (in the foot body, ``ft_sensor_height``
above the sole bottom) named ``{s}_ft_force``/``{s}_ft_torque``; ``touch`` sensors
``{s}_heel_touch`` (site on the foot, covering the heel segment's bottom) and
``{s}_toe_touch`` (site on the toe); ``imu_quat`` (framequat), ``imu_gyro``, ``imu_accel``
on site ``imu``. :func:`sensor_slices` maps names to slices of ``sensordata``. The raw MuJoCo
readings are converted to the conventions of :mod:`eventwalk.records` by
:class:`eventwalk.sim.simulator.Simulator`.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from typing import Any

import mujoco
import numpy as np

from eventwalk.robot.params import (
    JOINT_AXIS,
    JOINT_NAMES,
    RobotParams,
    base_joint,
    hardware_range_deg,
)
from eventwalk.types import GRAVITY, SIDES, Side

SOLIMP = (0.5, 0.95, 0.001, 0.5, 2.0)
"""``solimp`` of all contacts: impedance 0.5 -> 0.95 over the first millimetre of penetration
(a progressively stiffening pad; a standing robot sinks about 0.2 mm)."""
DEFAULT_PHYSICS_DT = 0.0005
ROOT_JOINT = "root"
TOUCH_SITE_MARGIN = 0.004
"""Half-thickness of the touch-sensor site boxes around the sole bottom [m]."""

_AXIS_VEC = {"x": "1 0 0", "y": "0 1 0", "z": "0 0 1"}


# -- small helpers ------------------------------------------------------------------------


def _f(*vals: float) -> str:
    return " ".join(f"{v:.9g}" for v in vals)


def _box_inertia(m: float, sx: float, sy: float, sz: float) -> tuple[float, float, float]:
    """Principal inertia of a solid box with full side lengths ``sx, sy, sz``."""
    return (
        m * (sy * sy + sz * sz) / 12.0,
        m * (sx * sx + sz * sz) / 12.0,
        m * (sx * sx + sy * sy) / 12.0,
    )


def _cyl_inertia(m: float, r: float, length: float) -> tuple[float, float, float]:
    """Principal inertia of a solid cylinder along z."""
    i_t = m * (3.0 * r * r + length * length) / 12.0
    return (i_t, i_t, 0.5 * m * r * r)


def _inertial(
    body: ET.Element, mass: float, pos: Sequence[float], inertia: Sequence[float]
) -> None:
    ET.SubElement(body, "inertial", pos=_f(*pos), mass=_f(mass), diaginertia=_f(*inertia))


def _joint(body: ET.Element, name: str, params: RobotParams) -> None:
    lo, hi = params.hardware_range(name)
    ET.SubElement(
        body,
        "joint",
        name=name,
        type="hinge",
        axis=_AXIS_VEC[JOINT_AXIS[base_joint(name)]],
        range=_f(lo, hi),
        limited="true",
        armature=_f(params.servo(name).armature),
        actuatorfrcrange=_f(-params.servo(name).torque_limit, params.servo(name).torque_limit),
        actuatorfrclimited="true",
    )


def _geom(body: ET.Element, name: str, **attrs: str) -> ET.Element:
    return ET.SubElement(body, "geom", {"name": name, **attrs})


def sole_geom_names(side: Side) -> tuple[str, str]:
    """The two sole geoms of a foot: ``({s}_sole_heel, {s}_sole_toe)``."""
    return (f"{side}_sole_heel", f"{side}_sole_toe")


def standing_height(params: RobotParams) -> float:
    """Pelvis joint (upper_body origin) above the soles with straight legs [m]."""
    return params.pelvis_to_hip + params.leg_length


# -- the model ----------------------------------------------------------------------------


def _leg(parent: ET.Element, side: Side, params: RobotParams) -> None:
    p = params
    sgn = side.sign
    n = f"{side}_"
    hip_y = sgn * p.hip_spacing / 2.0

    b = ET.SubElement(parent, "body", name=n + "hip_yaw_link", pos=_f(0, hip_y, -p.pelvis_to_hip))
    _inertial(b, p.mass_hip_yaw, (0, 0, 0.04), _box_inertia(p.mass_hip_yaw, 0.08, 0.08, 0.08))
    _joint(b, n + "hip_yaw", p)
    _geom(
        b,
        n + "hip_yaw_geom",
        type="cylinder",
        size=_f(0.04, 0.03),
        pos=_f(0, 0, 0.045),
        rgba="0.35 0.35 0.4 1",
    )

    b = ET.SubElement(b, "body", name=n + "hip_roll_link")
    _inertial(b, p.mass_hip_roll, (0, 0, 0), _box_inertia(p.mass_hip_roll, 0.1, 0.1, 0.1))
    _joint(b, n + "hip_roll", p)
    _geom(b, n + "hip_roll_geom", type="box", size=_f(0.05, 0.045, 0.05), rgba="0.35 0.35 0.4 1")

    lt = p.thigh_length
    b = ET.SubElement(b, "body", name=n + "thigh")
    _inertial(b, p.mass_thigh, (0, 0, -0.4 * lt), _cyl_inertia(p.mass_thigh, 0.06, lt))
    _joint(b, n + "hip_pitch", p)
    _geom(
        b,
        n + "thigh_geom",
        type="capsule",
        size=_f(0.055),
        fromto=_f(0, 0, -0.06, 0, 0, -lt + 0.06),
        rgba="0.8 0.8 0.85 1",
    )

    ls = p.shank_length
    b = ET.SubElement(b, "body", name=n + "shank", pos=_f(0, 0, -lt))
    _inertial(b, p.mass_shank, (0, 0, -0.4 * ls), _cyl_inertia(p.mass_shank, 0.045, ls))
    _joint(b, n + "knee", p)
    _geom(
        b,
        n + "shank_geom",
        type="capsule",
        size=_f(0.045),
        fromto=_f(0, 0, -0.04, 0, 0, -ls + 0.07),
        rgba="0.8 0.8 0.85 1",
    )

    b = ET.SubElement(b, "body", name=n + "ankle_link", pos=_f(0, 0, -ls))
    _inertial(b, p.mass_ankle, (0, 0, 0), _box_inertia(p.mass_ankle, 0.05, 0.05, 0.05))
    _joint(b, n + "ankle_pitch", p)
    # inside the foot's housing: visual only
    _geom(
        b,
        n + "ankle_geom",
        type="cylinder",
        size=_f(0.025, 0.035),
        euler=_f(math.pi / 2, 0, 0),
        contype="0",
        conaffinity="0",
        rgba="0.35 0.35 0.4 1",
    )

    # the foot: origin at the ankle point, sole bottom ankle_height below
    ha = p.ankle_height
    x_back = -p.heel_back
    x_toe = p.sole_length - p.heel_back - p.toe_length  # heel/toe boundary
    heel_len = x_toe - x_back
    w = p.sole_width
    t = p.sole_thickness
    foot = ET.SubElement(b, "body", name=n + "foot")
    heel_cx = 0.5 * (x_back + x_toe)
    _inertial(
        foot, p.mass_foot, (heel_cx, 0, -0.6 * ha), _box_inertia(p.mass_foot, heel_len, w, 0.8 * ha)
    )
    _joint(foot, n + "ankle_roll", p)
    sole_heel, sole_toe = sole_geom_names(side)
    _geom(
        foot,
        sole_heel,
        type="box",
        size=_f(heel_len / 2, w / 2, t / 2),
        pos=_f(heel_cx, 0, -ha + t / 2),
        **{"class": "sole"},
    )
    housing_h = ha - t - 0.025
    _geom(
        foot,
        n + "foot_housing",
        type="box",
        size=_f(0.045, 0.045, housing_h / 2),
        pos=_f(0, 0, -ha + t + housing_h / 2),
        rgba="0.35 0.35 0.4 1",
    )
    ET.SubElement(
        foot,
        "site",
        name=n + "ft",
        pos=_f(0, 0, -(ha - p.ft_sensor_height)),
        size=_f(0.01),
        rgba="1 0.5 0 1",
    )
    mz = TOUCH_SITE_MARGIN
    ET.SubElement(
        foot,
        "site",
        name=n + "heel_touch",
        type="box",
        pos=_f(heel_cx, 0, -ha),
        size=_f(heel_len / 2 + 0.002, w / 2 + 0.002, mz),
        rgba="0 1 0 0.3",
        group="4",
    )

    tl = p.toe_length
    toe = ET.SubElement(foot, "body", name=n + "toe", pos=_f(x_toe, 0, -ha))
    _inertial(toe, p.mass_toe, (tl / 2, 0, t / 2), _box_inertia(p.mass_toe, tl, w, t))
    _joint(toe, n + "toe", p)
    _geom(
        toe,
        sole_toe,
        type="box",
        size=_f(tl / 2, w / 2, t / 2),
        pos=_f(tl / 2, 0, t / 2),
        **{"class": "sole"},
    )
    ET.SubElement(
        toe,
        "site",
        name=n + "toe_touch",
        type="box",
        pos=_f(tl / 2, 0, 0),
        size=_f(tl / 2 + 0.002, w / 2 + 0.002, mz),
        rgba="0 1 0 0.3",
        group="4",
    )


def _arm(parent: ET.Element, side: Side, params: RobotParams) -> None:
    p = params
    sgn = side.sign
    n = f"{side}_"
    la, lf = p.upper_arm_length, p.forearm_length
    b = ET.SubElement(
        parent,
        "body",
        name=n + "upper_arm",
        pos=_f(0, sgn * p.shoulder_spacing / 2, p.shoulder_height),
    )
    _inertial(b, p.mass_upper_arm, (0, 0, -la / 2), _cyl_inertia(p.mass_upper_arm, 0.04, la))
    _joint(b, n + "shoulder_pitch", p)
    _joint(b, n + "shoulder_roll", p)
    _geom(
        b,
        n + "upper_arm_geom",
        type="capsule",
        size=_f(0.04),
        fromto=_f(0, 0, -0.02, 0, 0, -la + 0.03),
        rgba="0.8 0.8 0.85 1",
    )
    b = ET.SubElement(b, "body", name=n + "forearm", pos=_f(0, 0, -la))
    _inertial(b, p.mass_forearm, (0, 0, -lf / 2), _cyl_inertia(p.mass_forearm, 0.035, lf))
    _joint(b, n + "elbow", p)
    _geom(
        b,
        n + "forearm_geom",
        type="capsule",
        size=_f(0.035),
        fromto=_f(0, 0, -0.02, 0, 0, -lf + 0.035),
        rgba="0.8 0.8 0.85 1",
    )


def _head(parent: ET.Element, params: RobotParams) -> None:
    p = params
    r = 0.10
    b = ET.SubElement(parent, "body", name="head", pos=_f(0, 0, p.neck_height))
    _inertial(b, p.mass_head, (0, 0, 0.11), (0.4 * p.mass_head * r * r,) * 3)
    _joint(b, "head_pan", p)
    _joint(b, "head_tilt", p)
    _geom(b, "head_geom", type="sphere", size=_f(r), pos=_f(0, 0, 0.11), rgba="0.8 0.8 0.85 1")


def _upper_body(world: ET.Element, params: RobotParams) -> None:
    p = params
    ub = ET.SubElement(world, "body", name="upper_body", pos=_f(0, 0, standing_height(p)))
    trunk = (0.24, 0.34, 0.44)
    _inertial(
        ub,
        p.mass_upper_body,
        (0, 0, p.upper_body_com_height),
        _box_inertia(p.mass_upper_body, *trunk),
    )
    ET.SubElement(ub, "freejoint", name=ROOT_JOINT)
    top = min(p.shoulder_height + 0.03, p.neck_height - 0.01)
    bottom = 0.04
    _geom(
        ub,
        "trunk_geom",
        type="box",
        size=_f(0.11, 0.17, (top - bottom) / 2),
        pos=_f(0, 0, (top + bottom) / 2),
        rgba="0.8 0.8 0.85 1",
    )
    _geom(
        ub,
        "neck_geom",
        type="capsule",
        size=_f(0.03),
        fromto=_f(0, 0, top, 0, 0, p.neck_height),
        rgba="0.35 0.35 0.4 1",
    )
    ET.SubElement(
        ub, "site", name="imu", pos=_f(0, 0, p.imu_height), size=_f(0.015), rgba="0 0 1 1"
    )

    pelvis = ET.SubElement(ub, "body", name="pelvis")
    _inertial(pelvis, p.mass_pelvis, (0, 0, -0.05), _box_inertia(p.mass_pelvis, 0.16, 0.28, 0.12))
    _joint(pelvis, "pelvis_yaw", p)
    _joint(pelvis, "pelvis_roll", p)
    _geom(
        pelvis,
        "pelvis_geom",
        type="box",
        size=_f(0.08, 0.14, 0.035),
        pos=_f(0, 0, -0.035),
        rgba="0.35 0.35 0.4 1",
    )
    for side in SIDES:
        _leg(pelvis, side, p)
    for side in SIDES:
        _arm(ub, side, p)
    _head(ub, p)


def _actuators(root: ET.Element, params: RobotParams) -> None:
    """Per joint a position servo with velocity feedforward (a PD on the tracking error).

    Actuator ``i`` (named like the joint) is the position loop ``kp (a - q)``, ``a`` the
    command through the motor lag; actuator ``N_JOINTS + i`` (``{joint}_damp``) the velocity
    loop ``kv (qd_cmd - qd)``. Together ``tau = kp (a - q) + kv (qd_cmd - qd)``, limited to
    ``+-torque_limit`` by the joint's ``actuatorfrcrange``.
    """
    act = ET.SubElement(root, "actuator")
    for name in JOINT_NAMES:
        s = params.servo(name)
        lo, hi = params.hardware_range(name)
        attrs = {
            "name": name,
            "joint": name,
            "kp": _f(s.kp),
            "ctrlrange": _f(lo, hi),
            "ctrllimited": "true",
            "forcerange": _f(-s.torque_limit, s.torque_limit),
            "forcelimited": "true",
        }
        if s.time_constant > 0.0:
            attrs["timeconst"] = _f(s.time_constant)
        ET.SubElement(act, "position", attrs)
    for name in JOINT_NAMES:
        s = params.servo(name)
        ET.SubElement(
            act,
            "general",
            {
                "name": f"{name}_damp",
                "joint": name,
                "gaintype": "fixed",
                "gainprm": _f(s.kv),
                "biastype": "affine",
                "biasprm": _f(0.0, 0.0, -s.kv),
                "ctrllimited": "false",
                "forcerange": _f(-s.torque_limit, s.torque_limit),
                "forcelimited": "true",
            },
        )


def _sensors(root: ET.Element) -> None:
    sen = ET.SubElement(root, "sensor")
    for name in JOINT_NAMES:
        ET.SubElement(sen, "jointpos", name=f"q_{name}", joint=name)
    for name in JOINT_NAMES:
        ET.SubElement(sen, "jointvel", name=f"qd_{name}", joint=name)
    for side in SIDES:
        ET.SubElement(sen, "force", name=f"{side}_ft_force", site=f"{side}_ft")
        ET.SubElement(sen, "torque", name=f"{side}_ft_torque", site=f"{side}_ft")
    for side in SIDES:
        ET.SubElement(sen, "touch", name=f"{side}_heel_touch", site=f"{side}_heel_touch")
        ET.SubElement(sen, "touch", name=f"{side}_toe_touch", site=f"{side}_toe_touch")
    ET.SubElement(sen, "framequat", name="imu_quat", objtype="site", objname="imu")
    ET.SubElement(sen, "gyro", name="imu_gyro", site="imu")
    ET.SubElement(sen, "accelerometer", name="imu_accel", site="imu")


def robot_mjcf(params: RobotParams, physics_dt: float = DEFAULT_PHYSICS_DT) -> ET.Element:
    """The MJCF tree of the robot alone (no ground, light or terrain: the simulation's scene,
    :mod:`eventwalk.sim.scene`, adds those), standing straight at the world origin.

    Args:
        params: the robot's parameter set.
        physics_dt: the physics time step (``SimConfig.physics_dt``) [s].
    """
    p = params
    root = ET.Element("mujoco", model="lola")
    ET.SubElement(root, "compiler", angle="radian", autolimits="true")
    ET.SubElement(
        root,
        "option",
        timestep=_f(physics_dt),
        integrator="implicitfast",
        cone="elliptic",
        gravity=_f(0.0, 0.0, -GRAVITY),
    )
    ET.SubElement(root, "size", memory="8M")
    default = ET.SubElement(root, "default")
    ET.SubElement(
        default,
        "geom",
        contype="1",
        conaffinity="0",
        condim="3",
        friction=_f(p.friction, 0.005, 0.0001),
        solref=_f(p.contact_timeconst, p.contact_dampratio),
        solimp=_f(*SOLIMP),
    )
    sole = ET.SubElement(default, "default", {"class": "sole"})
    ET.SubElement(sole, "geom", rgba="0.15 0.15 0.15 1")
    world = ET.SubElement(root, "worldbody")
    _upper_body(world, p)
    _actuators(root, p)
    _sensors(root)
    return root


def build_mjcf(params: RobotParams, physics_dt: float = DEFAULT_PHYSICS_DT) -> str:
    """The MJCF XML of the robot alone (:func:`robot_mjcf`)."""
    root = robot_mjcf(params, physics_dt)
    ET.indent(root)
    return ET.tostring(root, encoding="unicode")


def check_joint_order(model: mujoco.MjModel) -> mujoco.MjModel:
    """``model`` after checking its joint and actuator order against ``JOINT_NAMES``."""
    names = tuple(model.joint(i).name for i in range(1, model.njnt))
    if names != JOINT_NAMES or model.nu != 2 * len(JOINT_NAMES):
        raise RuntimeError(f"model joint order {names} differs from JOINT_NAMES")
    return model


def compile_model(params: RobotParams, physics_dt: float = DEFAULT_PHYSICS_DT) -> mujoco.MjModel:
    """Compile the robot alone (:func:`build_mjcf`): the controller's kinematic model."""
    return check_joint_order(mujoco.MjModel.from_xml_string(build_mjcf(params, physics_dt)))


# -- queries ------------------------------------------------------------------------------


def sensor_slices(model: mujoco.MjModel) -> dict[str, slice]:
    """Sensor name -> its slice of ``data.sensordata``."""
    out: dict[str, slice] = {}
    for i in range(model.nsensor):
        adr = int(model.sensor_adr[i])
        out[model.sensor(i).name] = slice(adr, adr + int(model.sensor_dim[i]))
    return out


def joint_slice(model: mujoco.MjModel, prefix: str) -> slice:
    """The ``sensordata`` slice of the ``{prefix}_{joint}`` sensors, in JOINT_NAMES order."""
    sl = sensor_slices(model)
    first = sl[f"{prefix}_{JOINT_NAMES[0]}"].start
    for i, name in enumerate(JOINT_NAMES):
        s = sl[f"{prefix}_{name}"]
        if s.start != first + i or s.stop != first + i + 1:
            raise RuntimeError(f"sensors {prefix}_* are not contiguous in JOINT_NAMES order")
    return slice(first, first + len(JOINT_NAMES))


def standing_pose(
    params: RobotParams, knee: float = 0.3, ground: float = 0.0
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A symmetric standing pose: legs bent, ankles under the hips, feet flat at ``ground``.

    Hip pitch ``-a``, knee ``knee``, ankle pitch ``-(knee - a)`` with ``a`` chosen so the ankle is
    straight below the hip (``a = knee / 2`` for equal thigh and shank). Upper body upright.

    Returns:
        ``(base_pos, base_quat, q)``: upper_body position, quaternion ``(w, x, y, z)`` and
        the 24 joint angles.
    """
    lt, ls = params.thigh_length, params.shank_length
    # thigh at angle a forward, shank at (knee - a) backward; horizontal offsets cancel:
    # lt sin a = ls sin(knee - a)  ->  tan a = ls sin k / (lt + ls cos k)
    a = math.atan2(ls * math.sin(knee), lt + ls * math.cos(knee))
    height = params.pelvis_to_hip + lt * math.cos(a) + ls * math.cos(knee - a)
    height += params.ankle_height + ground
    q = np.zeros(len(JOINT_NAMES))
    for side in SIDES:
        q[JOINT_NAMES.index(f"{side}_hip_pitch")] = -a
        q[JOINT_NAMES.index(f"{side}_knee")] = knee
        q[JOINT_NAMES.index(f"{side}_ankle_pitch")] = -(knee - a)
    return np.array([0.0, 0.0, height]), np.array([1.0, 0.0, 0.0, 0.0]), q


def robot_geom_ids(model: mujoco.MjModel) -> np.ndarray:
    """Ids of the geoms on robot bodies (not the world body)."""
    return np.flatnonzero(model.geom_bodyid != 0)


def geom_height_extent(model: mujoco.MjModel, data: mujoco.MjData) -> tuple[float, float]:
    """Lowest and highest world z of the robot's geoms (their bounding boxes) [m]."""
    zmin, zmax = math.inf, -math.inf
    for g in robot_geom_ids(model):
        center = model.geom_aabb[g, :3]
        half = model.geom_aabb[g, 3:]
        rot = data.geom_xmat[g].reshape(3, 3)
        zc = data.geom_xpos[g, 2] + rot[2] @ center
        ext = float(np.abs(rot[2]) @ half)
        zmin = min(zmin, zc - ext)
        zmax = max(zmax, zc + ext)
    return zmin, zmax


def servo_bandwidths(model: mujoco.MjModel) -> dict[str, tuple[float, float]]:
    """Natural frequency ``sqrt(kp / I) / 2 pi`` [Hz] and damping ratio of each joint servo.

    ``I`` is the joint's diagonal of the mass matrix at ``qpos0`` (links plus armature, the
    rest of the robot held fixed); the damping ratio is ``kv / (2 sqrt(kp I))``.
    """
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    m_full = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, data, m_full)
    out: dict[str, tuple[float, float]] = {}
    for i in range(model.nu):
        j = int(model.actuator_trnid[i, 0])
        dof = int(model.jnt_dofadr[j])
        kp = float(model.actuator_gainprm[i, 0])
        kv = -float(model.actuator_biasprm[i, 2])
        inertia = float(m_full[dof, dof])
        hz = math.sqrt(kp / inertia) / (2 * math.pi)
        out[model.actuator(i).name] = (hz, kv / (2 * math.sqrt(kp * inertia)))
    return out


def describe(model: mujoco.MjModel) -> dict[str, Any]:
    """Summary of a compiled model (JSON-serialisable), for ``eventwalk model --out``.

    ``height_m`` is the robot's height standing straight (zero pose, soles to the top of the
    head), ``pelvis_height_m`` the pelvis joint's height then; ``joints`` lists name, axis,
    range (rad and deg), armature, servo gains and bandwidth per joint in JOINT_NAMES order.
    """
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    zmin, zmax = geom_height_extent(model, data)
    bw = servo_bandwidths(model)
    joints: list[dict[str, Any]] = []
    for i, name in enumerate(JOINT_NAMES):
        j = model.joint(name)
        lo, hi = (float(v) for v in j.range)
        act = model.actuator(name)
        joints.append(
            {
                "name": name,
                "index": i,
                "axis": JOINT_AXIS[base_joint(name)],
                "range_rad": [lo, hi],
                "range_deg": list(hardware_range_deg(name)),
                "armature": float(j.armature[0]),
                "kp": float(act.gainprm[0]),
                "kv": float(-act.biasprm[2]),
                "torque_limit": float(act.forcerange[1]),
                "time_constant": float(act.dynprm[0]),
                "servo_hz": bw[name][0],
                "servo_damping_ratio": bw[name][1],
            }
        )
    bodies = {model.body(i).name: float(model.body_mass[i]) for i in range(1, model.nbody)}
    return {
        "total_mass_kg": float(mujoco.mj_getTotalmass(model)),
        "height_m": float(zmax - zmin),
        "pelvis_height_m": float(data.xpos[model.body("upper_body").id, 2] - zmin),
        "timestep": float(model.opt.timestep),
        "integrator": mujoco.mjtIntegrator(model.opt.integrator).name,
        "nq": int(model.nq),
        "nv": int(model.nv),
        "nu": int(model.nu),
        "joints": joints,
        "body_masses": bodies,
        "sensors": {k: [s.start, s.stop] for k, s in sensor_slices(model).items()},
    }
