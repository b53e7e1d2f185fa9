"""State estimation from one :class:`~eventwalk.records.SensorRecord` per control cycle.

Pure functions for the measured ZMP / centres of pressure, and :class:`StateEstimator`, which
turns encoders, IMU and foot F/T sensors into the world poses of the base and the feet, the
measured ZMP and normal forces, the whole-body centre of mass and the upper-body
inclination. It never reads the simulator: the kinematics is :func:`eventwalk.control.ik.
forward_feet` (closed form) and the CoM comes from the controller's *own* copy of the MuJoCo
model (``compile_model(params)``, ``mj_kinematics`` on a private ``MjData``, about 3 us).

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
from dataclasses import dataclass
from typing import Literal, NamedTuple

import mujoco
import numpy as np
from numpy.typing import ArrayLike, NDArray

from eventwalk.control.ik import feet_scalar
from eventwalk.control.kinematics import Rows9, quat_to_rows
from eventwalk.records import SensorRecord, Wrench
from eventwalk.robot.params import N_JOINTS, RobotParams

FloatArray = NDArray[np.float64]
Stance = Literal["l", "r", "both"]

__all__ = [
    "GRAVITY",
    "MIN_FOOT_FORCE",
    "Estimate",
    "EstimateParts",
    "StateEstimator",
    "compensate_foot_mass",
    "foot_cop",
    "zmp_from_wrenches",
]

MIN_FOOT_FORCE = 10.0
"""A foot with less normal force [N] has no CoP and adds nothing to the ZMP."""
GRAVITY = 9.81

_NAN2 = (math.nan, math.nan)


Vec3 = tuple[float, float, float]
_W = tuple[float, float, float, float, float]
"""A wrench in the world frame as ``(f_x, f_y, f_z, tau_x, tau_y)`` (tau_z is not needed)."""


_F64 = np.dtype(np.float64)


def _floats(a: ArrayLike) -> list[float]:
    """``a`` as a list of Python floats (fast path for a float64 array)."""
    if type(a) is np.ndarray and a.dtype is _F64:
        out: list[float] = a.tolist()
        return out
    return list(np.asarray(a, dtype=float).tolist())


def _world(rot: ArrayLike, wrench: Wrench) -> _W:
    """The sensor-frame wrench rotated into the world."""
    (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = np.asarray(rot, dtype=float).tolist()
    return _rotate((r00, r01, r02, r10, r11, r12, r20, r21, r22), wrench)


def _rotate(r: tuple[float, ...], wrench: Wrench) -> _W:
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = r
    fx, fy, fz = _floats(wrench.force)
    tx, ty, tz = _floats(wrench.torque)
    return (
        r00 * fx + r01 * fy + r02 * fz,
        r10 * fx + r11 * fy + r12 * fz,
        r20 * fx + r21 * fy + r22 * fz,
        r00 * tx + r01 * ty + r02 * tz,
        r10 * tx + r11 * ty + r12 * tz,
    )


def _cop_w(ps: Vec3, w: _W, ground_z: float) -> tuple[float, float]:
    """CoP on ``z = ground_z`` of a world wrench at ``ps``; needs ``f_z != 0``."""
    fx, fy, fz, tx, ty = w
    d = ps[2] - ground_z
    return ps[0] + (-ty - fx * d) / fz, ps[1] + (tx - fy * d) / fz


def _vec3(p: ArrayLike) -> Vec3:
    if type(p) is tuple and len(p) == 3:
        x, y, z = p
        if type(x) is float and type(y) is float and type(z) is float:
            return (x, y, z)
    x, y, z = _floats(p)
    return (x, y, z)


def _zmp(
    ps_l: Vec3,
    w_l: _W,
    ps_r: Vec3,
    w_r: _W,
    ground_z: float,
    min_force: float,
) -> tuple[tuple[float, float], tuple[float, float], tuple[float, float], float]:
    """``(zmp, cop_l, cop_r, fz_total)`` with the force guard."""
    fl, fr = w_l[2], w_r[2]
    cop_l = _cop_w(ps_l, w_l, ground_z) if fl >= min_force else _NAN2
    cop_r = _cop_w(ps_r, w_r, ground_z) if fr >= min_force else _NAN2
    sx = sy = fz = 0.0
    if fl >= min_force:
        sx, sy, fz = fl * cop_l[0], fl * cop_l[1], fl
    if fr >= min_force:
        sx, sy, fz = sx + fr * cop_r[0], sy + fr * cop_r[1], fz + fr
    zmp = (sx / fz, sy / fz) if fz >= min_force else _NAN2
    return zmp, cop_l, cop_r, fz


def foot_cop(
    p_sensor: ArrayLike,
    rot: ArrayLike,
    wrench: Wrench,
    ground_z: float,
    min_force: float = MIN_FOOT_FORCE,
) -> tuple[FloatArray, float]:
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
    w = _world(rot, wrench)
    if w[2] < min_force:
        return np.array(_NAN2), w[2]
    return np.array(_cop_w(_vec3(p_sensor), w, ground_z)), w[2]


def zmp_from_wrenches(
    p_sensor_l: ArrayLike,
    rot_l: ArrayLike,
    wrench_l: Wrench,
    p_sensor_r: ArrayLike,
    rot_r: ArrayLike,
    wrench_r: Wrench,
    ground_z: float,
    min_force: float = MIN_FOOT_FORCE,
) -> tuple[FloatArray, float]:
    """Measured ZMP: the ``f_z``-weighted mean of the feet's CoPs on ``z = ground_z``.

    A foot with ``f_z < min_force`` contributes nothing. Returns ``(zmp_xy, fz_total)``,
    ``fz_total`` the sum of the contributing feet's normal forces; ``zmp_xy`` is NaN when
    ``fz_total < min_force``.
    """
    zmp, _, _, fz = _zmp(
        _vec3(p_sensor_l),
        _world(rot_l, wrench_l),
        _vec3(p_sensor_r),
        _world(rot_r, wrench_r),
        ground_z,
        min_force,
    )
    return np.array(zmp), fz


def compensate_foot_mass(
    wrench: Wrench,
    p_sensor: ArrayLike,
    rot: ArrayLike,
    mass: float,
    com: ArrayLike,
    gravity: float = GRAVITY,
) -> Wrench:
    """The ground's wrench on the foot, from a reading that includes the foot's weight.

    The part below the sensor (``mass`` at world point ``com``) hangs in the reading
    (:class:`~eventwalk.records.Wrench`); in static balance of that part the ground wrench
    about the sensor point is ``f + m g e_z`` and ``tau - (com - p_s) x (-m g e_z)``. Returned
    in the sensor frame, same convention as the input. The foot's acceleration is neglected.
    """
    rot_a = np.asarray(rot, dtype=float)
    w = mass * gravity
    r = np.asarray(com, dtype=float) - np.asarray(p_sensor, dtype=float)
    # (com - p_s) x (0, 0, -w) = (-r_y w, r_x w, 0)
    dtau_world = np.array((-r[1] * w, r[0] * w, 0.0))
    ez_s = rot_a[2]  # world z in the sensor frame (R^T e_z)
    force = np.asarray(wrench.force, dtype=float) + w * ez_s
    torque = np.asarray(wrench.torque, dtype=float) - rot_a.T @ dtau_world
    return Wrench(force=force, torque=torque)


@dataclass(frozen=True, slots=True)
class Estimate:
    """One cycle's estimated state, all in the world frame.

    Attributes:
        t: the sensor record's time [s].
        base_pos, base_rot, base_quat: ``upper_body`` origin (pelvis joint point) and
            orientation (3x3, and ``(w, x, y, z)`` as given by the IMU).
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
    base_pos: FloatArray
    base_rot: FloatArray
    base_quat: FloatArray
    ankle_left: FloatArray
    ankle_right: FloatArray
    foot_rot_left: FloatArray
    foot_rot_right: FloatArray
    ft_left: FloatArray
    ft_right: FloatArray
    zmp: FloatArray
    cop_left: FloatArray
    cop_right: FloatArray
    fz_left: float
    fz_right: float
    fz_total: float
    ground_z: float
    com: FloatArray
    roll_deg: float
    pitch_deg: float
    stance: str


class EstimateParts(NamedTuple):
    """An :class:`Estimate`'s quantities as computed (poses as float tuples, rotations
    row-major 9-tuples; ZMP, CoPs and CoM already arrays): the controller's per-cycle
    result, from which :meth:`record` builds the record only when it is asked for."""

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
    zmp: FloatArray
    cop_left: FloatArray
    cop_right: FloatArray
    fz_left: float
    fz_right: float
    fz_total: float
    ground_z: float
    com: FloatArray
    roll_deg: float
    pitch_deg: float
    stance: str

    def record(self) -> Estimate:
        """The :class:`Estimate` (sharing the ZMP, CoP and CoM arrays)."""
        est = _new(Estimate)
        _set_t(est, self.t)
        _set_base_pos(est, np.array(self.base_pos))
        _set_base_rot(est, np.array(self.base_rot).reshape(3, 3))
        _set_base_quat(est, np.array(self.base_quat))
        _set_ankle_left(est, np.array(self.ankle_left))
        _set_ankle_right(est, np.array(self.ankle_right))
        _set_foot_rot_left(est, np.array(self.foot_rot_left).reshape(3, 3))
        _set_foot_rot_right(est, np.array(self.foot_rot_right).reshape(3, 3))
        _set_ft_left(est, np.array(self.ft_left))
        _set_ft_right(est, np.array(self.ft_right))
        _set_zmp(est, self.zmp)
        _set_cop_left(est, self.cop_left)
        _set_cop_right(est, self.cop_right)
        _set_fz_left(est, self.fz_left)
        _set_fz_right(est, self.fz_right)
        _set_fz_total(est, self.fz_total)
        _set_ground_z(est, self.ground_z)
        _set_com(est, self.com)
        _set_roll_deg(est, self.roll_deg)
        _set_pitch_deg(est, self.pitch_deg)
        _set_stance(est, self.stance)
        return est


_new = object.__new__
_ESTIMATE_SET = tuple(getattr(Estimate, f).__set__ for f in Estimate.__slots__)
(
    _set_t, _set_base_pos, _set_base_rot, _set_base_quat, _set_ankle_left, _set_ankle_right,
    _set_foot_rot_left, _set_foot_rot_right, _set_ft_left, _set_ft_right, _set_zmp,
    _set_cop_left, _set_cop_right, _set_fz_left, _set_fz_right, _set_fz_total, _set_ground_z,
    _set_com, _set_roll_deg, _set_pitch_deg, _set_stance,
) = _ESTIMATE_SET  # fmt: skip
assert Estimate.__slots__ == (
    "t", "base_pos", "base_rot", "base_quat", "ankle_left", "ankle_right", "foot_rot_left",
    "foot_rot_right", "ft_left", "ft_right", "zmp", "cop_left", "cop_right", "fz_left",
    "fz_right", "fz_total", "ground_z", "com", "roll_deg", "pitch_deg", "stance",
)  # fmt: skip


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
        self.params = params
        self.model = model
        self.data = mujoco.MjData(model)
        self.compensate = compensate_foot_mass
        self.min_force = float(min_force)
        self._mass = model.body_mass.copy()
        self._total_mass = float(self._mass.sum())
        self._gravity = float(-model.opt.gravity[2]) or GRAVITY
        self._ft_drop = params.ankle_height - params.ft_sensor_height
        if model.nq != 7 + N_JOINTS:
            raise ValueError(f"model has nq={model.nq}, expected {7 + N_JOINTS}")
        # the bodies below each F/T sensor: the foot's subtree (foot and toe)
        self._below: dict[str, tuple[tuple[int, ...], tuple[float, ...], float]] = {}
        for side in ("l", "r"):
            foot = model.body(f"{side}_foot").id
            ids = tuple(b for b in range(model.nbody) if _in_subtree(model, b, foot))
            masses = tuple(float(self._mass[b]) for b in ids)
            self._below[side] = (ids, masses, sum(masses))
        # per side: the subtree's rows in ``xipos[rows_below]`` (one slice over both feet),
        # their masses, the subtree's mass and weight (constant)
        all_ids = [b for side in ("l", "r") for b in self._below[side][0]]
        lo = min(all_ids, default=0)
        self._rows_below = slice(lo, max(all_ids, default=-1) + 1)
        self._below_fast: dict[str, tuple[tuple[int, ...], tuple[float, ...], float, float]] = {}
        for side in ("l", "r"):
            ids, masses, m = self._below[side]
            self._below_fast[side] = (tuple(b - lo for b in ids), masses, m, m * self._gravity)
        # views of the private MjData (fixed buffers)
        self._qpos = self.data.qpos
        self._xipos = self.data.xipos

    def com(self, q: ArrayLike, base_pos: ArrayLike, base_quat: ArrayLike) -> FloatArray:
        """Whole-body CoM for joint angles ``q`` and the ``upper_body`` pose."""
        self._kinematics(q, base_pos, base_quat)
        c: FloatArray = self._mass.dot(self._xipos)  # (.dot: the product of @, faster)
        c /= self._total_mass
        return c

    def com_scalar(self, q: ArrayLike, base_pos: ArrayLike, base_quat: ArrayLike) -> Vec3:
        """:meth:`com` as three floats."""
        self._kinematics(q, base_pos, base_quat)
        x, y, z = self._mass.dot(self._xipos).tolist()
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

    @staticmethod
    def _compensated(
        below: tuple[tuple[int, ...], tuple[float, ...], float, float],
        w: _W,
        ps: Vec3,
        xi: list[list[float]],
    ) -> _W:
        """Remove the static weight of a foot subtree (see :func:`compensate_foot_mass`);
        ``below``: its ``_below_fast`` entry, ``xi``: the rows ``xipos[_rows_below]``."""
        rows, masses, m, g = below
        cx = cy = 0.0
        for r, mb in zip(rows, masses, strict=True):
            x, y, _ = xi[r]
            cx += mb * x
            cy += mb * y
        rx, ry = cx / m - ps[0], cy / m - ps[1]
        return (w[0], w[1], w[2] + g, w[3] + ry * g, w[4] - rx * g)

    def update(
        self,
        sensors: SensorRecord,
        stance: Stance | str,
        stance_anchor: Mapping[str, ArrayLike],
        ground_z: float | None = None,
    ) -> Estimate:
        """Estimate the state of one cycle (about 25 us).

        Args:
            sensors: the cycle's sensor record.
            stance: ``'l'``, ``'r'`` or ``'both'``: the feet taken as fixed.
            stance_anchor: side -> the known world ankle point of that stance foot (both
                sides when ``stance == 'both'``; the base is then the mean of both anchors).
            ground_z: the plane of the ZMP; default the stance anchors' mean height less
                ``ankle_height`` (the sole bottom of a flat stance foot).
        """
        return self.update_parts(sensors, stance, stance_anchor, ground_z).record()

    def update_parts(
        self,
        sensors: SensorRecord,
        stance: Stance | str,
        stance_anchor: Mapping[str, ArrayLike],
        ground_z: float | None = None,
    ) -> EstimateParts:
        """:meth:`update` without building the :class:`Estimate` (the 1 kHz loop's path):
        the same quantities, poses as float tuples (:meth:`EstimateParts.record` gives the
        record)."""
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
        ql = q.tolist()
        if len(ql) != N_JOINTS:
            raise ValueError(f"sensors.q has {len(ql)} entries, expected {N_JOINTS}")
        al, rl, ar, rr = feet_scalar(p, ql, (0.0, 0.0, 0.0), rot)  # base at the origin
        if stance == "l":
            x, y, z = _vec3(stance_anchor["l"])
            base = (x - al[0], y - al[1], z - al[2])
        elif stance == "r":
            x, y, z = _vec3(stance_anchor["r"])
            base = (x - ar[0], y - ar[1], z - ar[2])
        elif stance == "both":
            x, y, zl = _vec3(stance_anchor["l"])
            x2, y2, zr = _vec3(stance_anchor["r"])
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

        self._kinematics(q, base, quat)
        xipos = self._xipos
        cx, cy, cz = self._mass.dot(xipos).tolist()  # (.dot: the product of @, faster)
        mt = self._total_mass
        com = np.array((cx / mt, cy / mt, cz / mt))
        w_l = _rotate(rl, sensors.ft_left)
        w_r = _rotate(rr, sensors.ft_right)
        if self.compensate:
            xi = xipos[self._rows_below].tolist()
            fast = self._below_fast
            w_l = self._compensated(fast["l"], w_l, ft_l, xi)
            w_r = self._compensated(fast["r"], w_r, ft_r, xi)
        zmp, cop_l, cop_r, fz = _zmp(ft_l, w_l, ft_r, w_r, gz, self.min_force)
        r20, r21, r22 = rot[6], rot[7], rot[8]
        return EstimateParts(
            float(sensors.t), base, rot, quat, ankle_l, ankle_r, rl, rr, ft_l, ft_r,
            np.array(zmp), np.array(cop_l), np.array(cop_r), w_l[2], w_r[2], fz, gz, com,
            math.degrees(math.atan2(r21, r22)),
            math.degrees(math.atan2(-r20, math.hypot(r21, r22))),
            stance,
        )  # fmt: skip


def _in_subtree(model: mujoco.MjModel, body: int, root: int) -> bool:
    while body > 0:
        if body == root:
            return True
        body = int(model.body_parentid[body])
    return body == root
