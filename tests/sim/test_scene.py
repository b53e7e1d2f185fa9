"""The simulation's scene: the robot of robot/model.py on the ground, with terrain boxes."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import mujoco
import numpy as np
import pytest

from eventwalk.robot.model import build_mjcf, compile_model
from eventwalk.robot.params import RobotParams
from eventwalk.sim.scene import build_scene, compile_scene
from eventwalk.sim.terrain_types import Box

P = RobotParams()


def test_terrain_boxes_become_static_world_geoms() -> None:
    boxes = (Box((-1.0, -0.6, 0.0), (0.9, 0.6, 0.05)), Box((1.5, -0.6, 0.0), (1.8, 0.6, 0.03), 0.4))
    m = compile_scene(P, boxes)
    for i, b in enumerate(boxes):
        g = m.geom(f"terrain_{i}")
        assert g.bodyid[0] == 0 and g.type[0] == mujoco.mjtGeom.mjGEOM_BOX
        np.testing.assert_allclose(g.pos, b.center)
        np.testing.assert_allclose(g.size, b.half_size)
        assert g.friction[0] == pytest.approx(b.friction)
        assert g.contype[0] == 0 and g.conaffinity[0] == 1 and g.priority[0] == 1
    ground = m.geom("ground")
    assert ground.type[0] == mujoco.mjtGeom.mjGEOM_PLANE and ground.pos[2] == 0.0
    assert ground.priority[0] == 1
    for g in range(m.ngeom):
        if m.geom_bodyid[g] != 0:
            assert m.geom_conaffinity[g] == 0
            assert m.geom_priority[g] == 0



def test_the_scene_is_the_robot_plus_the_world() -> None:
    robot, scene = compile_model(P), compile_scene(P, (Box((0, 0, 0), (1, 1, 0.1)),))
    assert scene.nbody == robot.nbody and scene.njnt == robot.njnt and scene.nu == robot.nu
    assert scene.ngeom == robot.ngeom + 2  # the ground and one box
    np.testing.assert_array_equal(scene.body_mass, robot.body_mass)
    names = {robot.geom(g).name for g in range(robot.ngeom)}
    assert "ground" not in names
    root = ET.fromstring(build_scene(P, physics_dt=0.001))
    assert [c.tag for c in root] == [
        "compiler", "option", "size", "visual", "default", "asset", "worldbody", "actuator",
        "sensor",
    ]
    assert root.find("./worldbody/light") is not None
    assert ET.fromstring(build_mjcf(P)).find("./worldbody/light") is None


def test_only_world_geoms_collide_with_the_robot() -> None:
    m = compile_scene(P)
    d = mujoco.MjData(m)
    d.qpos[2] = 5.0
    mujoco.mj_forward(m, d)
    assert d.ncon == 0
    assert m.opt.timestep == pytest.approx(0.0005)
