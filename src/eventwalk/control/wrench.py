"""The measured wrenches of the feet: the F/T readings in the world, the foot's weight removed,
each foot's centre of pressure and the measured ZMP.

The foot's own weight hangs in each F/T reading; in static balance of the bodies below the
sensor (mass ``m`` at ``c``) the ground's wrench about the sensor point ``p_s`` is, in the
world frame, ``f + m g e_z`` and ``tau - (c - p_s) x (-m g e_z)``: ``tau_x + (c_y - p_y) m g``,
``tau_y - (c_x - p_x) m g`` (:func:`compensate_foot_weight`).

Wrench convention (:class:`~eventwalk.records.Wrench`): force and torque in the sensor frame
(aligned with the foot), acting ON the robot above the sensor (``+m g`` along z when standing),
torque about the sensor point. For a wrench ``(f, tau)`` at ``p_s`` (world) the centre of
pressure on the plane ``z = z0`` is the point where the moment's horizontal part vanishes:
``tau + (p_s - p) x f = 0`` in x and y, i.e. with ``d = p_s,z - z0``::

    p_x = p_s,x + (-tau_y - f_x d) / f_z
    p_y = p_s,y + ( tau_x - f_y d) / f_z

The scalar maths (the wrenches, CoPs and ZMP) is compiled by numba
(:func:`~eventwalk.jit.jit`): ``_measure`` is one of the state estimator's two
compiled calls per cycle (:mod:`~eventwalk.control.estimation`); the public functions below
call the same compiled kernels.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from eventwalk.control.kinematics import Rows9, Vec3, as_f64, as_rows9, as_vec3
from eventwalk.jit import jit
from eventwalk.records import Wrench
from eventwalk.types import FloatArray

__all__ = [
    "MIN_FOOT_FORCE",
    "WorldWrench",
    "compensate_foot_weight",
    "foot_cop",
    "world_wrench",
    "zmp_from_wrenches",
]

MIN_FOOT_FORCE = 10.0
"""A foot with less normal force [N] has no CoP and adds nothing to the ZMP."""

_NAN2 = (math.nan, math.nan)

XY = tuple[float, float]


class WorldWrench(NamedTuple):
    """A wrench in the world frame, about the sensor point (``tau_z`` is not needed)."""

    fx: float
    fy: float
    fz: float
    tx: float
    ty: float


@jit
def _world_wrench(r: Rows9, f: FloatArray, t: FloatArray) -> WorldWrench:
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = r
    fx, fy, fz = f[0], f[1], f[2]
    tx, ty, tz = t[0], t[1], t[2]
    return WorldWrench(
        r00 * fx + r01 * fy + r02 * fz,
        r10 * fx + r11 * fy + r12 * fz,
        r20 * fx + r21 * fy + r22 * fz,
        r00 * tx + r01 * ty + r02 * tz,
        r10 * tx + r11 * ty + r12 * tz,
    )


def world_wrench(rot: ArrayLike, wrench: Wrench) -> WorldWrench:
    """The sensor-frame reading rotated into the world (``rot``: the sensor frame's)."""
    return _world_wrench(as_rows9(rot), as_f64(wrench.force), as_f64(wrench.torque))


@jit
def _compensate(w: WorldWrench, p_sensor: Vec3, com: XY, weight: float) -> WorldWrench:
    rx, ry = com[0] - p_sensor[0], com[1] - p_sensor[1]
    return WorldWrench(w.fx, w.fy, w.fz + weight, w.tx + ry * weight, w.ty - rx * weight)


def compensate_foot_weight(
    w: WorldWrench, p_sensor: XY | Vec3, com: XY, weight: float
) -> WorldWrench:
    """The ground's wrench on the foot from a reading that includes the weight ``weight``
    [N] of the bodies below the sensor, their CoM at ``com`` (module docstring; the foot's
    acceleration is neglected)."""
    w = WorldWrench(*(float(v) for v in w))
    return _compensate(w, (float(p_sensor[0]), float(p_sensor[1]), 0.0),
                       (float(com[0]), float(com[1])), float(weight))  # fmt: skip


@jit
def _cop(ps: Vec3, w: WorldWrench, ground_z: float) -> XY:
    """CoP on ``z = ground_z`` of a world wrench at ``ps``; needs ``f_z != 0``."""
    d = ps[2] - ground_z
    return ps[0] + (-w.ty - w.fx * d) / w.fz, ps[1] + (w.tx - w.fy * d) / w.fz


def foot_cop(
    p_sensor: ArrayLike, rot: ArrayLike, wrench: Wrench, ground_z: float,
    min_force: float = MIN_FOOT_FORCE,
) -> tuple[XY, float]:
    """Centre of pressure of one foot on the plane ``z = ground_z``.

    Args:
        p_sensor: world position of the F/T sensor point.
        rot: world orientation of the sensor frame (the foot's).
        wrench: the reading, sensor frame, acting on the robot (see the module docstring).
        ground_z: height of the plane [m].
        min_force: below this world normal force [N] the CoP is undefined.

    Returns:
        ``(cop_xy, f_z)``: the CoP (NaN when ``f_z < min_force``) and the world normal force.
    """
    w = world_wrench(rot, wrench)
    if w.fz < min_force:
        return _NAN2, w.fz
    return _cop(as_vec3(p_sensor), w, float(ground_z)), w.fz


@jit
def _zmp(
    ps_l: Vec3, w_l: WorldWrench, ps_r: Vec3, w_r: WorldWrench, ground_z: float,
    min_force: float,
) -> tuple[XY, XY, XY, float]:
    """``(zmp, cop_l, cop_r, fz_total)`` with the force guard."""
    nan2 = (math.nan, math.nan)
    fl, fr = w_l.fz, w_r.fz
    cop_l = _cop(ps_l, w_l, ground_z) if fl >= min_force else nan2
    cop_r = _cop(ps_r, w_r, ground_z) if fr >= min_force else nan2
    sx = sy = fz = 0.0
    if fl >= min_force:
        sx, sy, fz = fl * cop_l[0], fl * cop_l[1], fl
    if fr >= min_force:
        sx, sy, fz = sx + fr * cop_r[0], sy + fr * cop_r[1], fz + fr
    zmp = (sx / fz, sy / fz) if fz >= min_force else nan2
    return zmp, cop_l, cop_r, fz


def zmp_from_wrenches(
    p_sensor_l: ArrayLike, rot_l: ArrayLike, wrench_l: Wrench,
    p_sensor_r: ArrayLike, rot_r: ArrayLike, wrench_r: Wrench,
    ground_z: float, min_force: float = MIN_FOOT_FORCE,
) -> tuple[XY, float]:
    """Measured ZMP: the ``f_z``-weighted mean of the feet's CoPs on ``z = ground_z``.

    A foot with ``f_z < min_force`` contributes nothing. Returns ``(zmp_xy, fz_total)``,
    ``fz_total`` the sum of the contributing feet's normal forces; ``zmp_xy`` is NaN when
    ``fz_total < min_force``.
    """
    zmp, _, _, fz = _zmp(
        as_vec3(p_sensor_l), world_wrench(rot_l, wrench_l),
        as_vec3(p_sensor_r), world_wrench(rot_r, wrench_r), float(ground_z), float(min_force),
    )
    return zmp, fz


@jit
def _subtree_xy(xipos: FloatArray, rows: np.ndarray, masses: FloatArray, mass: float) -> XY:
    """The CoM (x, y) of the bodies ``rows`` of ``xipos``."""
    cx = cy = 0.0
    for k in range(len(rows)):
        cx += masses[k] * xipos[rows[k], 0]
        cy += masses[k] * xipos[rows[k], 1]
    return cx / mass, cy / mass


@jit
def _measure(
    rl: Rows9, f_l: FloatArray, t_l: FloatArray, ft_l: Vec3,
    rr: Rows9, f_r: FloatArray, t_r: FloatArray, ft_r: Vec3,
    xipos: FloatArray, rows: np.ndarray, masses: FloatArray, mass: FloatArray,
    weight: FloatArray | None, ground_z: float, min_force: float,
) -> tuple[float, float, XY, XY, XY, float]:
    """``(fz_l, fz_r, zmp, cop_l, cop_r, fz_total)`` of the F/T readings, the weight of the
    bodies below each sensor removed unless ``weight`` is None."""
    w_l = _world_wrench(rl, f_l, t_l)
    w_r = _world_wrench(rr, f_r, t_r)
    if weight is not None:
        w_l = _compensate(w_l, ft_l, _subtree_xy(xipos, rows[0], masses[0], mass[0]), weight[0])
        w_r = _compensate(w_r, ft_r, _subtree_xy(xipos, rows[1], masses[1], mass[1]), weight[1])
    zmp, cop_l, cop_r, fz = _zmp(ft_l, w_l, ft_r, w_r, ground_z, min_force)
    return w_l.fz, w_r.fz, zmp, cop_l, cop_r, fz
