"""The MuJoCo model of the Lola-like humanoid, generated from :class:`RobotParams`.

:func:`build_mjcf` writes the MJCF XML (with :mod:`xml.etree`) of the robot from the
parameter set; :func:`compile_model` compiles it (the controller's own kinematic model). The
ground, the light and the terrain boxes are the simulation's scene (:mod:`eventwalk.sim.scene`).
The conventions are those of :mod:`eventwalk.robot.params`: x forward, y left, z up, every
body frame aligned with the world in the zero pose, joint angles right-handed about the body
axes.

The parts: the bodies (:mod:`eventwalk.robot.bodies`: kinematic tree, inertias, geoms,
contacts), the servos (:mod:`eventwalk.robot.servos`) and the sensors
(:mod:`eventwalk.robot.sensors`). Joints come in the order of
:data:`~eventwalk.robot.params.JOINT_NAMES` (qpos ``7 + i``, qvel ``6 + i``, actuator ``i``).
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from typing import Any

import mujoco
import numpy as np

from eventwalk.robot.bodies import add_upper_body, nums
from eventwalk.robot.params import (
    JOINT_AXIS,
    JOINT_NAMES,
    RobotParams,
    base_joint,
    hardware_range_deg,
)
from eventwalk.robot.sensors import add_sensors, sensor_slices
from eventwalk.robot.servos import add_actuators, servo_bandwidths
from eventwalk.types import GRAVITY, SIDES

SOLIMP = (0.5, 0.95, 0.001, 0.5, 2.0)
"""``solimp`` of all contacts: impedance 0.5 -> 0.95 over the first millimetre of penetration
(a progressively stiffening pad; a standing robot sinks about 0.2 mm)."""
DEFAULT_PHYSICS_DT = 0.0005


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
        timestep=nums(physics_dt),
        integrator="implicitfast",
        cone="elliptic",
        gravity=nums(0.0, 0.0, -GRAVITY),
    )
    ET.SubElement(root, "size", memory="8M")
    default = ET.SubElement(root, "default")
    ET.SubElement(
        default,
        "geom",
        contype="1",
        conaffinity="0",
        condim="3",
        friction=nums(p.friction, 0.005, 0.0001),
        solref=nums(p.contact_timeconst, p.contact_dampratio),
        solimp=nums(*SOLIMP),
    )
    sole = ET.SubElement(default, "default", {"class": "sole"})
    ET.SubElement(sole, "geom", rgba="0.15 0.15 0.15 1")
    world = ET.SubElement(root, "worldbody")
    add_upper_body(world, p)
    add_actuators(root, p)
    add_sensors(root)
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
