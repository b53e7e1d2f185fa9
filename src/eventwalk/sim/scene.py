"""The simulation's scene: the robot of :mod:`eventwalk.robot.model` on the ground plane
``z = 0``, lit, with the terrain's static boxes.

The world geoms (``ground``, ``terrain_{i}``) have class ``world``: ``contype=0
conaffinity=1``, so only robot-versus-world contacts exist, and contact priority 1, so a
contact takes the world geom's friction (the terrain box's own) and the contact softness
``solref = (contact_timeconst, contact_dampratio)``, ``solimp = SOLIMP`` of the robot's
parameters. The constraint islands are off (one robot on static ground is one island). The
textures, the light and the off-screen buffer size are for the renderer.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from collections.abc import Sequence

import mujoco

from eventwalk.robot.model import DEFAULT_PHYSICS_DT, SOLIMP, check_joint_order, robot_mjcf
from eventwalk.robot.params import RobotParams
from eventwalk.sim.terrain_types import Box

__all__ = ["build_scene", "compile_scene"]


def _f(*vals: float) -> str:
    return " ".join(f"{v:.9g}" for v in vals)


def _insert_after(parent: ET.Element, tag: str, new: ET.Element) -> None:
    """Insert ``new`` right after ``parent``'s first child ``tag``."""
    index = next(i for i, child in enumerate(parent) if child.tag == tag)
    parent.insert(index + 1, new)


def build_scene(
    params: RobotParams, terrain_boxes: Sequence[Box] = (), physics_dt: float = DEFAULT_PHYSICS_DT
) -> str:
    """The MJCF XML of the robot standing on the ground plane, plus the terrain boxes."""
    p = params
    root = robot_mjcf(p, physics_dt)
    option = root.find("option")
    assert option is not None
    # one robot on static ground is one constraint island: finding islands costs time
    # (about 1.5 us of a 28 us step) and changes no number
    ET.SubElement(option, "flag", island="disable")
    vis = ET.Element("visual")
    ET.SubElement(vis, "global", offwidth="1920", offheight="1080")
    ET.SubElement(vis, "quality", shadowsize="2048")
    _insert_after(root, "size", vis)
    default = root.find("default")
    assert default is not None
    world_cls = ET.SubElement(default, "default", {"class": "world"})
    ET.SubElement(
        world_cls, "geom", contype="0", conaffinity="1", priority="1",
        solref=_f(p.contact_timeconst, p.contact_dampratio), solimp=_f(*SOLIMP),
    )  # fmt: skip
    asset = ET.Element("asset")
    ET.SubElement(
        asset, "texture", name="grid", type="2d", builtin="checker", width="512",
        height="512", rgb1="0.55 0.6 0.65", rgb2="0.45 0.5 0.55",
    )  # fmt: skip
    ET.SubElement(
        asset, "material", name="grid", texture="grid", texrepeat="2 2", texuniform="true",
        reflectance="0.0",
    )  # fmt: skip
    ET.SubElement(
        asset, "texture", name="sky", type="skybox", builtin="gradient",
        rgb1="0.7 0.8 0.95", rgb2="0.2 0.25 0.35", width="256", height="256",
    )  # fmt: skip
    ET.SubElement(asset, "material", name="terrain", rgba="0.75 0.6 0.45 1")
    _insert_after(root, "default", asset)
    world = root.find("worldbody")
    assert world is not None
    scene = [
        ET.Element(
            "light", name="sun", pos="2 -2 5", dir="-0.3 0.3 -1", directional="true",
            castshadow="true", diffuse="0.7 0.7 0.7",
        ),
        ET.Element(
            "geom", {
                "name": "ground", "class": "world", "type": "plane", "size": "0 0 0.5",
                "material": "grid", "friction": _f(p.friction, 0.005, 0.0001),
            },
        ),
    ]  # fmt: skip
    for i, box in enumerate(terrain_boxes):
        scene.append(
            ET.Element(
                "geom", {
                    "name": f"terrain_{i}", "class": "world", "type": "box",
                    "pos": _f(*box.center), "size": _f(*box.half_size), "material": "terrain",
                    "friction": _f(box.friction, 0.005, 0.0001),
                    # a turned box (Box.yaw_deg) about the vertical through its centre
                    **({"euler": _f(0.0, 0.0, math.radians(box.yaw_deg))} if box.yaw_deg else {}),
                },
            )
        )  # fmt: skip
    for i, element in enumerate(scene):
        world.insert(i, element)
    ET.indent(root)
    return ET.tostring(root, encoding="unicode")


def compile_scene(
    params: RobotParams, terrain_boxes: Sequence[Box] = (), physics_dt: float = DEFAULT_PHYSICS_DT
) -> mujoco.MjModel:
    """Compile :func:`build_scene`'s XML (the joint order checked against ``JOINT_NAMES``)."""
    return check_joint_order(
        mujoco.MjModel.from_xml_string(build_scene(params, terrain_boxes, physics_dt))
    )
