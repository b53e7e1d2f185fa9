"""The robot's MJCF bodies: links, inertias, joints, geoms and sites, generated from
:class:`~eventwalk.robot.params.RobotParams` (assembled with the servos and sensors by
:func:`eventwalk.robot.model.robot_mjcf`).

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

Contacts. Only robot-versus-world contacts exist (robot geoms ``contype=1 conaffinity=0``,
world geoms ``contype=0 conaffinity=1``): no self-collision. Every robot geom (but the
visual-only ankle cylinders) can touch the ground and the terrain, so that falls are seen;
the two sole boxes per foot (``{s}_sole_heel`` on the foot, ``{s}_sole_toe`` on the toe, see
:func:`sole_geom_names`) are the only ones that should. The world geoms have contact
priority 1, so a contact takes the world geom's friction (the terrain box's own) and the
contact softness ``solref = (contact_timeconst, contact_dampratio)``, ``solimp = SOLIMP``
(a standing robot sinks about 0.2 mm); elliptic friction cones, condim 3, box soles give
four contact points each on a plane.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from collections.abc import Sequence

from eventwalk.robot.params import JOINT_AXIS, RobotParams, base_joint
from eventwalk.types import SIDES, Side

ROOT_JOINT = "root"
TOUCH_SITE_MARGIN = 0.004
"""Half-thickness of the touch-sensor site boxes around the sole bottom [m]."""

_AXIS_VEC = {"x": "1 0 0", "y": "0 1 0", "z": "0 0 1"}


def nums(*vals: float) -> str:
    """Numbers as an MJCF attribute value (9 significant digits, space separated)."""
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
    ET.SubElement(body, "inertial", pos=nums(*pos), mass=nums(mass), diaginertia=nums(*inertia))


def _joint(body: ET.Element, name: str, params: RobotParams) -> None:
    lo, hi = params.hardware_range(name)
    ET.SubElement(
        body,
        "joint",
        name=name,
        type="hinge",
        axis=_AXIS_VEC[JOINT_AXIS[base_joint(name)]],
        range=nums(lo, hi),
        limited="true",
        armature=nums(params.servo(name).armature),
        actuatorfrcrange=nums(-params.servo(name).torque_limit, params.servo(name).torque_limit),
        actuatorfrclimited="true",
    )


def _geom(body: ET.Element, name: str, **attrs: str) -> ET.Element:
    return ET.SubElement(body, "geom", {"name": name, **attrs})


def _link(
    parent: ET.Element,
    name: str,
    pos: Sequence[float] | None,
    mass: float,
    com: Sequence[float],
    inertia: Sequence[float],
    joints: Sequence[str],
    params: RobotParams,
) -> ET.Element:
    """A body ``name`` at ``pos`` in ``parent`` (``None``: at its origin) with its mass, CoM
    and principal inertia, moved by ``joints`` (hinges about the body origin)."""
    attrs = {"name": name} if pos is None else {"name": name, "pos": nums(*pos)}
    b = ET.SubElement(parent, "body", attrs)
    _inertial(b, mass, com, inertia)
    for joint in joints:
        _joint(b, joint, params)
    return b


def _capsule_link(
    parent: ET.Element,
    name: str,
    pos: Sequence[float] | None,
    joints: Sequence[str],
    params: RobotParams,
    *,
    mass: float,
    length: float,
    com_z: float,
    inertia_radius: float,
    radius: float,
    ends: tuple[float, float],
) -> ET.Element:
    """A limb hanging from its joints at the body origin: the inertia of a solid cylinder
    (``inertia_radius``, ``length``) with its CoM ``com_z`` below, the geom ``{name}_geom`` a
    capsule of ``radius`` along z from ``ends[0]`` to ``ends[1]``. Returns the body."""
    b = _link(parent, name, pos, mass, (0, 0, com_z), _cyl_inertia(mass, inertia_radius, length),
              joints, params)
    _geom(b, name + "_geom", type="capsule", size=nums(radius),
          fromto=nums(0, 0, ends[0], 0, 0, ends[1]), rgba="0.8 0.8 0.85 1")
    return b


def sole_geom_names(side: Side) -> tuple[str, str]:
    """The two sole geoms of a foot: ``({s}_sole_heel, {s}_sole_toe)``."""
    return (f"{side}_sole_heel", f"{side}_sole_toe")


def standing_height(params: RobotParams) -> float:
    """Pelvis joint (upper_body origin) above the soles with straight legs [m]."""
    return params.pelvis_to_hip + params.leg_length


# -- the tree -----------------------------------------------------------------------------


def _leg(parent: ET.Element, side: Side, params: RobotParams) -> None:
    p = params
    sgn = side.sign
    n = f"{side}_"
    hip_y = sgn * p.hip_spacing / 2.0

    b = _link(parent, n + "hip_yaw_link", (0, hip_y, -p.pelvis_to_hip), p.mass_hip_yaw,
              (0, 0, 0.04), _box_inertia(p.mass_hip_yaw, 0.08, 0.08, 0.08), (n + "hip_yaw",), p)
    _geom(
        b,
        n + "hip_yaw_geom",
        type="cylinder",
        size=nums(0.04, 0.03),
        pos=nums(0, 0, 0.045),
        rgba="0.35 0.35 0.4 1",
    )

    b = _link(b, n + "hip_roll_link", None, p.mass_hip_roll, (0, 0, 0),
              _box_inertia(p.mass_hip_roll, 0.1, 0.1, 0.1), (n + "hip_roll",), p)
    _geom(b, n + "hip_roll_geom", type="box", size=nums(0.05, 0.045, 0.05), rgba="0.35 0.35 0.4 1")

    lt = p.thigh_length
    b = _capsule_link(b, n + "thigh", None, (n + "hip_pitch",), p, mass=p.mass_thigh,
                      length=lt, com_z=-0.4 * lt, inertia_radius=0.06, radius=0.055,
                      ends=(-0.06, -lt + 0.06))
    ls = p.shank_length
    b = _capsule_link(b, n + "shank", (0, 0, -lt), (n + "knee",), p, mass=p.mass_shank,
                      length=ls, com_z=-0.4 * ls, inertia_radius=0.045, radius=0.045,
                      ends=(-0.04, -ls + 0.07))

    b = _link(b, n + "ankle_link", (0, 0, -ls), p.mass_ankle, (0, 0, 0),
              _box_inertia(p.mass_ankle, 0.05, 0.05, 0.05), (n + "ankle_pitch",), p)
    # inside the foot's housing: visual only
    _geom(
        b,
        n + "ankle_geom",
        type="cylinder",
        size=nums(0.025, 0.035),
        euler=nums(math.pi / 2, 0, 0),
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
    heel_cx = 0.5 * (x_back + x_toe)
    foot = _link(b, n + "foot", None, p.mass_foot, (heel_cx, 0, -0.6 * ha),
                 _box_inertia(p.mass_foot, heel_len, w, 0.8 * ha), (n + "ankle_roll",), p)
    sole_heel, sole_toe = sole_geom_names(side)
    _geom(
        foot,
        sole_heel,
        type="box",
        size=nums(heel_len / 2, w / 2, t / 2),
        pos=nums(heel_cx, 0, -ha + t / 2),
        **{"class": "sole"},
    )
    housing_h = ha - t - 0.025
    _geom(
        foot,
        n + "foot_housing",
        type="box",
        size=nums(0.045, 0.045, housing_h / 2),
        pos=nums(0, 0, -ha + t + housing_h / 2),
        rgba="0.35 0.35 0.4 1",
    )
    ET.SubElement(
        foot,
        "site",
        name=n + "ft",
        pos=nums(0, 0, -(ha - p.ft_sensor_height)),
        size=nums(0.01),
        rgba="1 0.5 0 1",
    )
    mz = TOUCH_SITE_MARGIN
    ET.SubElement(
        foot,
        "site",
        name=n + "heel_touch",
        type="box",
        pos=nums(heel_cx, 0, -ha),
        size=nums(heel_len / 2 + 0.002, w / 2 + 0.002, mz),
        rgba="0 1 0 0.3",
        group="4",
    )

    tl = p.toe_length
    toe = _link(foot, n + "toe", (x_toe, 0, -ha), p.mass_toe, (tl / 2, 0, t / 2),
                _box_inertia(p.mass_toe, tl, w, t), (n + "toe",), p)
    _geom(
        toe,
        sole_toe,
        type="box",
        size=nums(tl / 2, w / 2, t / 2),
        pos=nums(tl / 2, 0, t / 2),
        **{"class": "sole"},
    )
    ET.SubElement(
        toe,
        "site",
        name=n + "toe_touch",
        type="box",
        pos=nums(tl / 2, 0, 0),
        size=nums(tl / 2 + 0.002, w / 2 + 0.002, mz),
        rgba="0 1 0 0.3",
        group="4",
    )


def _arm(parent: ET.Element, side: Side, params: RobotParams) -> None:
    p = params
    sgn = side.sign
    n = f"{side}_"
    la, lf = p.upper_arm_length, p.forearm_length
    b = _capsule_link(parent, n + "upper_arm", (0, sgn * p.shoulder_spacing / 2, p.shoulder_height),
                      (n + "shoulder_pitch", n + "shoulder_roll"), p, mass=p.mass_upper_arm,
                      length=la, com_z=-la / 2, inertia_radius=0.04, radius=0.04,
                      ends=(-0.02, -la + 0.03))
    _capsule_link(b, n + "forearm", (0, 0, -la), (n + "elbow",), p, mass=p.mass_forearm,
                  length=lf, com_z=-lf / 2, inertia_radius=0.035, radius=0.035,
                  ends=(-0.02, -lf + 0.035))


def _head(parent: ET.Element, params: RobotParams) -> None:
    p = params
    r = 0.10
    b = _link(parent, "head", (0, 0, p.neck_height), p.mass_head, (0, 0, 0.11),
              (0.4 * p.mass_head * r * r,) * 3, ("head_pan", "head_tilt"), p)
    _geom(b, "head_geom", type="sphere", size=nums(r), pos=nums(0, 0, 0.11), rgba="0.8 0.8 0.85 1")


def add_upper_body(world: ET.Element, params: RobotParams) -> None:
    """The whole kinematic tree under ``world``: the upper body (free joint, IMU site), the
    pelvis with both legs, the arms and the head."""
    p = params
    ub = ET.SubElement(world, "body", name="upper_body", pos=nums(0, 0, standing_height(p)))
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
        size=nums(0.11, 0.17, (top - bottom) / 2),
        pos=nums(0, 0, (top + bottom) / 2),
        rgba="0.8 0.8 0.85 1",
    )
    _geom(
        ub,
        "neck_geom",
        type="capsule",
        size=nums(0.03),
        fromto=nums(0, 0, top, 0, 0, p.neck_height),
        rgba="0.35 0.35 0.4 1",
    )
    ET.SubElement(
        ub, "site", name="imu", pos=nums(0, 0, p.imu_height), size=nums(0.015), rgba="0 0 1 1"
    )

    pelvis = _link(ub, "pelvis", None, p.mass_pelvis, (0, 0, -0.05),
                   _box_inertia(p.mass_pelvis, 0.16, 0.28, 0.12), ("pelvis_yaw", "pelvis_roll"), p)
    _geom(
        pelvis,
        "pelvis_geom",
        type="box",
        size=nums(0.08, 0.14, 0.035),
        pos=nums(0, 0, -0.035),
        rgba="0.35 0.35 0.4 1",
    )
    for side in SIDES:
        _leg(pelvis, side, p)
    for side in SIDES:
        _arm(ub, side, p)
    _head(ub, p)
