"""State estimation from one :class:`~eventwalk.records.SensorRecord` per control cycle.

:class:`StateEstimator` turns encoders, IMU and foot F/T sensors into the world poses of the
base and the feet, the measured ZMP and normal forces (:mod:`~eventwalk.control.wrench`),
the whole-body centre of mass and the upper-body inclination. It never reads the simulator:
the kinematics is :func:`eventwalk.control.leg_fk.forward_feet` (closed form) and the CoM
comes from the controller's *own* copy of the MuJoCo model (``compile_model(params)``,
``mj_kinematics`` on a private ``MjData``, about 3 us). The scalar maths of a cycle (the
anchored kinematics here, the wrenches, CoPs and ZMP in :mod:`~eventwalk.control.wrench`) is
compiled by numba (:func:`~eventwalk.jit.jit`): two compiled calls and one
``mj_kinematics`` per :meth:`StateEstimator.update`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Literal, NamedTuple

import mujoco
import numpy as np
from numpy.typing import ArrayLike

from eventwalk.control.kinematics import (
    Rows9,
    Vec3,
    as_f64,
    as_floats,
    as_vec3,
    quat_to_rows,
)
from eventwalk.control.leg_fk import _feet
from eventwalk.control.leg_geometry import _geom, _q_array
from eventwalk.control.wrench import MIN_FOOT_FORCE, XY, _measure
from eventwalk.jit import jit
from eventwalk.records import SensorRecord
from eventwalk.robot.params import N_JOINTS, RobotParams
from eventwalk.types import GRAVITY, LEFT, RIGHT, SIDES, FloatArray, Side

Stance = Side | Literal["both"]
"""The feet taken as fixed: a :class:`~eventwalk.types.Side` or ``"both"``."""

__all__ = ["Estimate", "StateEstimator"]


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


class _Below(NamedTuple):
    """The bodies below each F/T sensor (the foot's subtree: foot and toe), left row first:
    their ``xipos`` rows, masses, the total mass and weight per foot."""

    rows: np.ndarray
    masses: FloatArray
    mass: FloatArray
    weight: FloatArray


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
        ids = [
            [b for b in range(model.nbody) if _in_subtree(model, b, model.body(f"{s}_foot").id)]
            for s in SIDES
        ]
        if len(ids[0]) != len(ids[1]):
            raise ValueError("the feet's subtrees differ in their number of bodies")
        masses = self._mass[ids]
        mass = masses.sum(axis=1)
        self._below = _Below(np.array(ids), masses, mass, mass * gravity)
        self._ik_consts = _geom(params).consts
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
        qw, qx, qy, qz = as_floats(sensors.imu_quat)
        n = math.sqrt(qw * qw + qx * qx + qy * qy + qz * qz)
        if not n > 1e-9:
            raise ValueError(f"invalid IMU quaternion {sensors.imu_quat!r}")
        quat = (qw / n, qx / n, qy / n, qz / n)
        q = _q_array(sensors.q)
        if stance == LEFT:
            code, anchor_l = 0, as_vec3(stance_anchor[LEFT])
            anchor_r = anchor_l
        elif stance == RIGHT:
            code, anchor_r = 1, as_vec3(stance_anchor[RIGHT])
            anchor_l = anchor_r
        elif stance == "both":
            anchor_l, anchor_r = as_vec3(stance_anchor[LEFT]), as_vec3(stance_anchor[RIGHT])
            code = 2
        else:
            raise ValueError(f"stance must be 'l', 'r' or 'both', got {stance!r}")
        rot, base, z, ankle_l, rl, ft_l, ankle_r, rr, ft_r = _anchored(
            self._ik_consts, q, quat, code, anchor_l, anchor_r, self._ft_drop
        )
        gz = z - self.params.ankle_height if ground_z is None else float(ground_z)
        com = self.com(q, base, quat)
        b = self._below
        ftl, ftr = sensors.ft_left, sensors.ft_right
        fz_l, fz_r, zmp, cop_l, cop_r, fz = _measure(
            rl, as_f64(ftl.force), as_f64(ftl.torque), ft_l,
            rr, as_f64(ftr.force), as_f64(ftr.torque), ft_r,
            self._xipos, b.rows, b.masses, b.mass, b.weight if self.compensate else None,
            gz, self.min_force,
        )  # fmt: skip
        r20, r21, r22 = rot[6], rot[7], rot[8]
        return Estimate(
            float(sensors.t), base, rot, quat, ankle_l, ankle_r, rl, rr, ft_l, ft_r,
            zmp, cop_l, cop_r, fz_l, fz_r, fz, gz, com,
            math.degrees(math.atan2(r21, r22)),
            math.degrees(math.atan2(-r20, math.hypot(r21, r22))),
            str(stance),
        )  # fmt: skip


@jit
def _anchored(
    c: FloatArray, q: FloatArray, quat: tuple[float, float, float, float], stance: int,
    anchor_l: Vec3, anchor_r: Vec3, ft_drop: float,
) -> tuple[Rows9, Vec3, float, Vec3, Rows9, Vec3, Vec3, Rows9, Vec3]:
    """The base placed so that the stance feet (0 left, 1 right, 2 both: their mean) sit at
    their anchors: ``(R_base, base, anchor height, ankle_l, R_l, F/T point l, ankle_r, R_r,
    F/T point r)``."""
    rot = quat_to_rows(quat[0], quat[1], quat[2], quat[3])
    al, rl, ar, rr = _feet(c, q, (0.0, 0.0, 0.0), rot)  # the base at the origin
    if stance == 0:
        x, y, z = anchor_l
        base = (x - al[0], y - al[1], z - al[2])
    elif stance == 1:
        x, y, z = anchor_r
        base = (x - ar[0], y - ar[1], z - ar[2])
    else:
        x, y, zl = anchor_l
        x2, y2, zr = anchor_r
        base = (
            0.5 * (x - al[0] + x2 - ar[0]),
            0.5 * (y - al[1] + y2 - ar[1]),
            0.5 * (zl - al[2] + zr - ar[2]),
        )
        z = 0.5 * (zl + zr)
    bx, by, bz = base
    ankle_l = (bx + al[0], by + al[1], bz + al[2])
    ankle_r = (bx + ar[0], by + ar[1], bz + ar[2])
    h = ft_drop
    ft_l = (ankle_l[0] - h * rl[2], ankle_l[1] - h * rl[5], ankle_l[2] - h * rl[8])
    ft_r = (ankle_r[0] - h * rr[2], ankle_r[1] - h * rr[5], ankle_r[2] - h * rr[8])
    return rot, base, z, ankle_l, rl, ft_l, ankle_r, rr, ft_r


def _in_subtree(model: mujoco.MjModel, body: int, root: int) -> bool:
    while body > 0:
        if body == root:
            return True
        body = int(model.body_parentid[body])
    return body == root
