"""Measured wrenches, CoPs and ZMP: hand-computed loads, the foot's weight removed."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.typing import ArrayLike

from eventwalk.control.kinematics import rot_y, rpy_to_matrix
from eventwalk.control.wrench import (
    WorldWrench,
    compensate_foot_weight,
    foot_cop,
    world_wrench,
    zmp_from_wrenches,
)
from eventwalk.records import Wrench

I3 = np.eye(3)


def W(f: ArrayLike, t: ArrayLike) -> Wrench:
    return Wrench(force=np.array(f, dtype=float), torque=np.array(t, dtype=float))


# --- zmp_from_wrenches / foot_cop -----------------------------------------------------
# Hand-computed loads: a ground force F at the point c, read by a sensor at p_s:
# torque about p_s = (c - p_s) x F.


def test_vertical_load_on_one_flat_foot() -> None:
    # p_s = (0.10, 0.20, 0.05), c = (0.13, 0.19, 0): r = (0.03, -0.01, -0.05), F = 500 N up
    # tau = (r_y F, -r_x F, 0) = (-5, -15, 0)
    ps, w = (0.10, 0.20, 0.05), W((0, 0, 500), (-5, -15, 0))
    cop, fz = foot_cop(ps, I3, w, 0.0)
    np.testing.assert_allclose(cop, (0.13, 0.19), atol=1e-12)
    assert fz == pytest.approx(500.0)
    zmp, fz = zmp_from_wrenches(ps, I3, w, (0, -0.2, 0.05), I3, W((0, 0, 0), (0, 0, 0)), 0.0)
    np.testing.assert_allclose(zmp, (0.13, 0.19), atol=1e-12)
    assert fz == pytest.approx(500.0)


def test_load_with_shear_force() -> None:
    # same points, F = (50, -20, 500): tau = r x F = (-6, -17.5, -0.1)
    cop, _ = foot_cop((0.10, 0.20, 0.05), I3, W((50, -20, 500), (-6, -17.5, -0.1)), 0.0)
    np.testing.assert_allclose(cop, (0.13, 0.19), atol=1e-12)
    # the same wrench seen on a plane 1 cm higher: the CoP moves along the force line
    cop, _ = foot_cop((0.10, 0.20, 0.05), I3, W((50, -20, 500), (-6, -17.5, -0.1)), 0.01)
    np.testing.assert_allclose(cop, (0.13 + 0.01 * 50 / 500, 0.19 - 0.01 * 20 / 500), atol=1e-12)


def test_tilted_foot() -> None:
    # foot pitched 10 deg, sensor at (0, -0.1, 0.04), 400 N up at c = (0.05, -0.1, 0):
    # r = (0.05, 0, -0.04), tau_world = (0, -20, 0); the sensor reads R^T F and R^T tau
    a = math.radians(10.0)
    rot = rot_y(a)
    w = W((-400 * math.sin(a), 0.0, 400 * math.cos(a)), (0.0, -20.0, 0.0))
    cop, fz = foot_cop((0.0, -0.1, 0.04), rot, w, 0.0)
    np.testing.assert_allclose(cop, (0.05, -0.1), atol=1e-12)
    assert fz == pytest.approx(400.0)


def test_two_feet_weighted_by_their_normal_forces() -> None:
    left = ((0.10, 0.20, 0.05), I3, W((0, 0, 300), (-0.01 * 300, -0.03 * 300, 0)))  # (0.13, 0.19)
    right = ((0.0, -0.1, 0.04), I3, W((0, 0, 100), (0.0, -0.02 * 100, 0)))  # (0.02, -0.1)
    zmp, fz = zmp_from_wrenches(*left, *right, 0.0)
    np.testing.assert_allclose(zmp, (0.75 * 0.13 + 0.25 * 0.02, 0.75 * 0.19 - 0.25 * 0.1))
    assert fz == pytest.approx(400.0)
    # an unloaded foot (below 10 N) adds nothing, even with a wild torque
    light = ((0.0, -0.1, 0.04), I3, W((0, 0, 5), (3.0, 3.0, 0)))
    zmp, fz = zmp_from_wrenches(*left, *light, 0.0)
    np.testing.assert_allclose(zmp, (0.13, 0.19), atol=1e-12)
    assert fz == pytest.approx(300.0)
    cop, fz = foot_cop(*light, 0.0)
    assert np.isnan(cop).all() and fz == pytest.approx(5.0)
    # nothing carries: NaN
    zmp, fz = zmp_from_wrenches(*light, *light, 0.0)
    assert np.isnan(zmp).all() and fz == 0.0
    # a pulling (swing) foot is ignored
    pull = ((0.0, -0.1, 0.04), I3, W((0, 0, -20), (0.5, 0.5, 0)))
    zmp, fz = zmp_from_wrenches(*left, *pull, 0.0)
    np.testing.assert_allclose(zmp, (0.13, 0.19), atol=1e-12)


def test_foot_mass_compensation() -> None:
    rot = rpy_to_matrix(0.1, -0.2, 0.3)
    ps, com, m, g = np.array([0.1, 0.2, 0.05]), np.array([0.12, 0.19, 0.03]), 2.0, 9.81
    weight = np.array([0, 0, -m * g])
    hang = W(rot.T @ weight, rot.T @ np.cross(com - ps, weight))  # a hanging foot's reading
    out = compensate_foot_weight(world_wrench(rot, hang), tuple(ps[:2]), tuple(com[:2]), m * g)
    np.testing.assert_allclose(out, 0.0, atol=1e-12)
    # standing: the reading is the ground wrench less the foot's weight
    grf_f, c = np.array([10.0, -5.0, 400.0]), np.array([0.14, 0.18, 0.0])
    grf_t = np.cross(c - ps, grf_f)
    reading = W(rot.T @ (grf_f + weight), rot.T @ (grf_t + np.cross(com - ps, weight)))
    out = compensate_foot_weight(world_wrench(rot, reading), tuple(ps[:2]), tuple(com[:2]), m * g)
    np.testing.assert_allclose(out, WorldWrench(*grf_f, *grf_t[:2]), atol=1e-12)
    # the compensated world wrench's CoP is the ground force's point
    d = ps[2]
    cop = (ps[0] + (-out.ty - out.fx * d) / out.fz, ps[1] + (out.tx - out.fy * d) / out.fz)
    np.testing.assert_allclose(cop, c[:2], atol=1e-12)
