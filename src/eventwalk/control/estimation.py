"""State estimation from one :class:`~eventwalk.records.SensorRecord` per control cycle.

Pure functions for the measured ZMP / centres of pressure, and :class:`StateEstimator`, which
turns encoders, IMU and foot F/T sensors into the world poses of the base and the feet, the
measured ZMP and normal forces, the whole-body centre of mass and the upper-body
inclination. It never reads the simulator: the kinematics is :func:`eventwalk.control.ik.
forward_feet` (closed form) and the CoM comes from the controller's *own* copy of the MuJoCo
model (``compile_model(params)``, ``mj_kinematics`` on a private ``MjData``, about 3 us).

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
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Literal, NamedTuple

import mujoco
import numpy as np
from numpy.typing import ArrayLike

from eventwalk.control.ik import forward_feet
from eventwalk.control.kinematics import Rows9, quat_to_rows
from eventwalk.records import SensorRecord, Wrench
from eventwalk.robot.params import N_JOINTS, RobotParams
from eventwalk.types import GRAVITY, LEFT, RIGHT, SIDES, Side

Stance = Side | Literal["both"]
"""The feet taken as fixed: a :class:`~eventwalk.types.Side` or ``"both"``."""

__all__ = [
    "MIN_FOOT_FORCE",
    "Estimate",
    "StateEstimator",
    "WorldWrench",
    "compensate_foot_weight",
    "foot_cop",
    "world_wrench",
    "zmp_from_wrenches",
]

MIN_FOOT_FORCE = 10.0
"""A foot with less normal force [N] has no CoP and adds nothing to the ZMP."""

_NAN2 = (math.nan, math.nan)
_F64 = np.dtype(np.float64)

Vec3 = tuple[float, float, float]
XY = tuple[float, float]


class WorldWrench(NamedTuple):
    """A wrench in the world frame, about the sensor point (``tau_z`` is not needed)."""

    fx: float
    fy: float
    fz: float
    tx: float
    ty: float


def _floats(a: ArrayLike) -> list[float]:
    """``a`` as a list of Python floats (no copy through ``asarray`` for a float64 array)."""
    if type(a) is np.ndarray and a.dtype is _F64:
        out: list[float] = a.tolist()
        return out
    return list(np.asarray(a, dtype=float).tolist())


def _rows(rot: ArrayLike) -> Rows9:
    """A rotation as a row-major 9-tuple (a 9-tuple passes through)."""
    if type(rot) is tuple and len(rot) == 9:
        return rot
    r = np.asarray(rot, dtype=float).reshape(9).tolist()
    return (r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8])


def _vec3(p: ArrayLike) -> Vec3:
    if type(p) is tuple and len(p) == 3:
        return p
    x, y, z = _floats(p)
    return (x, y, z)


def world_wrench(rot: ArrayLike, wrench: Wrench) -> WorldWrench:
    """The sensor-frame reading rotated into the world (``rot``: the sensor frame's)."""
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = _rows(rot)
    fx, fy, fz = _floats(wrench.force)
    tx, ty, tz = _floats(wrench.torque)
    return WorldWrench(
        r00 * fx + r01 * fy + r02 * fz,
        r10 * fx + r11 * fy + r12 * fz,
        r20 * fx + r21 * fy + r22 * fz,
        r00 * tx + r01 * ty + r02 * tz,
        r10 * tx + r11 * ty + r12 * tz,
    )


def compensate_foot_weight(
    w: WorldWrench, p_sensor: XY | Vec3, com: XY, weight: float
) -> WorldWrench:
    """The ground's wrench on the foot from a reading that includes the weight ``weight``
    [N] of the bodies below the sensor, their CoM at ``com`` (module docstring; the foot's
    acceleration is neglected)."""
    rx, ry = com[0] - p_sensor[0], com[1] - p_sensor[1]
    return WorldWrench(w.fx, w.fy, w.fz + weight, w.tx + ry * weight, w.ty - rx * weight)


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
    return _cop(_vec3(p_sensor), w, ground_z), w.fz


def _zmp(
    ps_l: Vec3, w_l: WorldWrench, ps_r: Vec3, w_r: WorldWrench, ground_z: float,
    min_force: float,
) -> tuple[XY, XY, XY, float]:
    """``(zmp, cop_l, cop_r, fz_total)`` with the force guard."""
    fl, fr = w_l.fz, w_r.fz
    cop_l = _cop(ps_l, w_l, ground_z) if fl >= min_force else _NAN2
    cop_r = _cop(ps_r, w_r, ground_z) if fr >= min_force else _NAN2
    sx = sy = fz = 0.0
    if fl >= min_force:
        sx, sy, fz = fl * cop_l[0], fl * cop_l[1], fl
    if fr >= min_force:
        sx, sy, fz = sx + fr * cop_r[0], sy + fr * cop_r[1], fz + fr
    zmp = (sx / fz, sy / fz) if fz >= min_force else _NAN2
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
        _vec3(p_sensor_l), world_wrench(rot_l, wrench_l),
        _vec3(p_sensor_r), world_wrench(rot_r, wrench_r), ground_z, min_force,
    )
    return zmp, fz


class Estimate(NamedTuple):
    """One cycle's estimated state, all in the world frame (points 3-tuples, rotations
    row-major 9-tuples, ``(x, y)`` pairs).

    Attributes:
        t: the sensor record's time [s].
        base_pos, base_rot, base_quat: ``upper_body`` origin (pelvis joint point) and
            orientation (and ``(w, x, y, z)`` as given by the IMU, normalised).
        ankle_left, ankle_right: ankle points; foot_rot_left, foot_rot_right: sole rotations.
        ft_left, ft_right: F/T sensor points (the sensor frames have the foot rotations).
        zmp: measured ZMP on ``z = ground_z`` (NaN with less than ``MIN_FOOT_FORCE``).
        cop_left, cop_right: each foot's CoP on the same plane (NaN when unloaded).
        fz_left, fz_right: each foot's world normal force [N] (raw sign: negative pulls).
        fz_total: the normal force of the feet carrying at least ``MIN_FOOT_FORCE``.
        ground_z: the plane of ZMP and CoPs.
        com: whole-body centre of mass.
        roll_deg, pitch_deg: upper-body inclination, Z-Y-X Euler angles of the IMU
            (roll about x, pitch about y) [deg].
        stance: the stance the base was anchored with.
    """

    t: float
    base_pos: Vec3
    base_rot: Rows9
    base_quat: tuple[float, float, float, float]
    ankle_left: Vec3
    ankle_right: Vec3
    foot_rot_left: Rows9
    foot_rot_right: Rows9
    ft_left: Vec3
    ft_right: Vec3
    zmp: XY
    cop_left: XY
    cop_right: XY
    fz_left: float
    fz_right: float
    fz_total: float
    ground_z: float
    com: Vec3
    roll_deg: float
    pitch_deg: float
    stance: str

    def ankle(self, side: Side) -> Vec3:
        return self.ankle_left if side is LEFT else self.ankle_right


class _Subtree(NamedTuple):
    """The bodies below one F/T sensor: rows in ``xipos[rows]``, masses, total weight."""

    rows: tuple[int, ...]
    masses: tuple[float, ...]
    mass: float
    weight: float


class StateEstimator:
    """Kinematic state estimation anchored at the stance foot.

    Args:
        params: the robot.
        model: the controller's own compiled model (default ``compile_model(params)``), used
            as a kinematics library for the CoM (never the simulator's ``MjData``).
        compensate_foot_mass: remove the weight of the foot and toe below each F/T sensor
            from the readings before the CoP/ZMP and normal forces (static compensation,
            as on the real robot). Off: the raw readings.
        min_force: the foot load threshold of the CoP and ZMP [N].
    """

    def __init__(
        self,
        params: RobotParams,
        model: mujoco.MjModel | None = None,
        compensate_foot_mass: bool = True,
        min_force: float = MIN_FOOT_FORCE,
    ) -> None:
        if model is None:
            from eventwalk.robot.model import compile_model

            model = compile_model(params)
        if model.nq != 7 + N_JOINTS:
            raise ValueError(f"model has nq={model.nq}, expected {7 + N_JOINTS}")
        self.params = params
        self.model = model
        self.data = mujoco.MjData(model)
        self.compensate = compensate_foot_mass
        self.min_force = float(min_force)
        self._mass = model.body_mass.copy()
        self._total_mass = float(self._mass.sum())
        gravity = float(-model.opt.gravity[2]) or GRAVITY
        self._ft_drop = params.ankle_height - params.ft_sensor_height
        # the bodies below each F/T sensor (the foot's subtree: foot and toe), as rows of
        # one slice of ``xipos`` over both feet
        ids = {
            s: [b for b in range(model.nbody) if _in_subtree(model, b, model.body(f"{s}_foot").id)]
            for s in SIDES
        }
        flat = [b for s in SIDES for b in ids[s]]
        lo = min(flat, default=0)
        self._rows_below = slice(lo, max(flat, default=-1) + 1)
        self._below: dict[Side, _Subtree] = {}
        for s in SIDES:
            masses = tuple(float(self._mass[b]) for b in ids[s])
            m = sum(masses)
            self._below[s] = _Subtree(tuple(b - lo for b in ids[s]), masses, m, m * gravity)
        self._qpos = self.data.qpos
        self._xipos = self.data.xipos

    def com(self, q: ArrayLike, base_pos: ArrayLike, base_quat: ArrayLike) -> Vec3:
        """Whole-body CoM for joint angles ``q`` and the ``upper_body`` pose."""
        self._kinematics(q, base_pos, base_quat)
        x, y, z = self._mass.dot(self._xipos).tolist()  # (.dot: the product of @, faster)
        m = self._total_mass
        return (x / m, y / m, z / m)

    def _kinematics(self, q: ArrayLike, base_pos: ArrayLike, base_quat: ArrayLike) -> None:
        qpos = self._qpos
        if type(base_pos) is tuple and type(base_quat) is tuple:
            qpos[0:7] = base_pos + base_quat
        else:
            qpos[0:3] = base_pos
            qpos[3:7] = base_quat
        qpos[7:] = q
        mujoco.mj_kinematics(self.model, self.data)

    def _subtree_com(self, side: Side, xi: list[list[float]]) -> XY:
        """The CoM (x, y) of the bodies below a sensor, ``xi`` the rows ``xipos[_rows_below]``."""
        sub = self._below[side]
        cx = cy = 0.0
        for r, mb in zip(sub.rows, sub.masses, strict=True):
            x, y, _ = xi[r]
            cx += mb * x
            cy += mb * y
        return cx / sub.mass, cy / sub.mass

    def update(
        self,
        sensors: SensorRecord,
        stance: Stance | str,
        stance_anchor: Mapping[Side, ArrayLike],
        ground_z: float | None = None,
    ) -> Estimate:
        """Estimate the state of one cycle.

        Args:
            sensors: the cycle's sensor record.
            stance: ``'l'``, ``'r'`` or ``'both'``: the feet taken as fixed.
            stance_anchor: side -> the known world ankle point of that stance foot (both
                sides when ``stance == 'both'``; the base is then the mean of both anchors).
            ground_z: the plane of the ZMP; default the stance anchors' mean height less
                ``ankle_height`` (the sole bottom of a flat stance foot).
        """
        p = self.params
        qw, qx, qy, qz = _floats(sensors.imu_quat)
        n = math.sqrt(qw * qw + qx * qx + qy * qy + qz * qz)
        if not n > 1e-9:
            raise ValueError(f"invalid IMU quaternion {sensors.imu_quat!r}")
        quat = (qw / n, qx / n, qy / n, qz / n)
        rot = quat_to_rows(*quat)
        q = sensors.q
        if type(q) is not np.ndarray or q.dtype is not _F64:
            q = np.asarray(q, dtype=float)
        if q.shape != (N_JOINTS,):
            raise ValueError(f"sensors.q has shape {q.shape}, expected ({N_JOINTS},)")
        al, rl, ar, rr = forward_feet(p, q, (0.0, 0.0, 0.0), rot)  # base at the origin
        if stance == LEFT:
            x, y, z = _vec3(stance_anchor[LEFT])
            base = (x - al[0], y - al[1], z - al[2])
        elif stance == RIGHT:
            x, y, z = _vec3(stance_anchor[RIGHT])
            base = (x - ar[0], y - ar[1], z - ar[2])
        elif stance == "both":
            x, y, zl = _vec3(stance_anchor[LEFT])
            x2, y2, zr = _vec3(stance_anchor[RIGHT])
            base = (
                0.5 * (x - al[0] + x2 - ar[0]),
                0.5 * (y - al[1] + y2 - ar[1]),
                0.5 * (zl - al[2] + zr - ar[2]),
            )
            z = 0.5 * (zl + zr)
        else:
            raise ValueError(f"stance must be 'l', 'r' or 'both', got {stance!r}")
        gz = z - p.ankle_height if ground_z is None else float(ground_z)
        bx, by, bz = base
        ankle_l = (bx + al[0], by + al[1], bz + al[2])
        ankle_r = (bx + ar[0], by + ar[1], bz + ar[2])
        h = self._ft_drop
        ft_l = (ankle_l[0] - h * rl[2], ankle_l[1] - h * rl[5], ankle_l[2] - h * rl[8])
        ft_r = (ankle_r[0] - h * rr[2], ankle_r[1] - h * rr[5], ankle_r[2] - h * rr[8])
        com = self.com(q, base, quat)
        w_l = world_wrench(rl, sensors.ft_left)
        w_r = world_wrench(rr, sensors.ft_right)
        if self.compensate:
            xi = self._xipos[self._rows_below].tolist()
            w_l = compensate_foot_weight(
                w_l, ft_l, self._subtree_com(LEFT, xi), self._below[LEFT].weight
            )
            w_r = compensate_foot_weight(
                w_r, ft_r, self._subtree_com(RIGHT, xi), self._below[RIGHT].weight
            )
        zmp, cop_l, cop_r, fz = _zmp(ft_l, w_l, ft_r, w_r, gz, self.min_force)
        r20, r21, r22 = rot[6], rot[7], rot[8]
        return Estimate(
            float(sensors.t), base, rot, quat, ankle_l, ankle_r, rl, rr, ft_l, ft_r,
            zmp, cop_l, cop_r, w_l.fz, w_r.fz, fz, gz, com,
            math.degrees(math.atan2(r21, r22)),
            math.degrees(math.atan2(-r20, math.hypot(r21, r22))),
            str(stance),
        )  # fmt: skip


def _in_subtree(model: mujoco.MjModel, body: int, root: int) -> bool:
    while body > 0:
        if body == root:
            return True
        body = int(model.body_parentid[body])
    return body == root
