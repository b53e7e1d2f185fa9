"""The MuJoCo simulation of the robot behind the controller's records interface.

:class:`Simulator` owns an ``MjModel``/``MjData`` pair built by
:func:`eventwalk.sim.scene.compile_scene` (the robot on the ground and the terrain). The
controller sees only
:meth:`Simulator.read_sensors` (a :class:`~eventwalk.records.SensorRecord`, made from
``data.sensordata`` alone) and talks back through :meth:`Simulator.apply`
(a :class:`~eventwalk.records.CommandRecord`); :meth:`Simulator.truth` is ground truth for
logging and metrics only.

Sensor conventions (verified by ``tests/sim/test_sensors.py``):

* ``ft_left``/``ft_right``: MuJoCo's ``force``/``torque`` sensors on site ``{s}_ft`` report the
  wrench the leg (the foot's parent) exerts on the foot; the record holds its negative, the
  wrench the foot exerts on the leg, in the foot frame, about the sensor point
  (``ft_sensor_height`` above the sole). Standing on a foot: ``force[2] ~ +(m - m_below) g``,
  where ``m_below`` is the foot and toe mass under the sensor. The torque is that of the
  ground reaction about the sensor point (plus the small weight of the foot), so the centre
  of pressure in the foot frame, relative to the point under the sensor on the sole, is
  ``x = -(torque[1] + h force[0]) / force[2]``, ``y = (torque[0] - h force[1]) / force[2]``
  with ``h = ft_sensor_height``: a load forward of the ankle gives ``torque[1] < 0``, a load to
  the left ``torque[0] > 0``.
* ``sole_left``/``sole_right``: ``(heel, toe)`` normal contact force [N] on the heel segment
  (foot body) and the toe segment; exactly 0 in the air.
* ``imu_quat``: upper-body orientation ``(w, x, y, z)`` (world from IMU); ``imu_gyro`` in the
  IMU frame [rad/s]; ``imu_accel``: specific force in the IMU frame, ``+9.81`` along z at rest.
* ``q``/``qd``: encoders in ``JOINT_NAMES`` order.

Timing: MuJoCo computes sensors inside ``mj_step`` before integrating, so after
:meth:`Simulator.step` the readings describe the state one physics step (``physics_dt``,
0.5 ms) before ``t``, a sensing delay like a real robot's. To save time the sensors are
computed only in the last physics step of each control cycle.

Noise (seeded by ``seed``, :func:`numpy.random.default_rng`, restarted by :meth:`reset`): the
IMU orientation is rotated by a random rotation vector of ``imu_noise_deg`` per axis; the F/T
forces get ``ft_noise`` [N], the torques ``ft_torque_noise`` [N m] per axis. Encoders, gyro,
accelerometer and sole switches are noise-free.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple

import mujoco
import numpy as np
from numpy.typing import ArrayLike

from eventwalk.config import SimConfig
from eventwalk.records import CommandRecord, SensorRecord, Wrench
from eventwalk.robot.bodies import sole_geom_names
from eventwalk.robot.model import standing_pose
from eventwalk.robot.params import JOINT_NAMES, N_JOINTS, RobotParams
from eventwalk.robot.sensors import joint_slice, sensor_slices
from eventwalk.sim.scene import compile_scene
from eventwalk.sim.terrain_types import Box, surface_height_at
from eventwalk.types import SIDES, FloatArray

MAX_TILT_DEG = 45.0
"""Upper-body tilt (angle of its z axis from the vertical) beyond which the robot fell."""
MAX_QVEL = 1e3
"""Any generalised velocity beyond this [rad/s or m/s] means the simulation diverged."""
MAX_QPOS = 1e4
"""Any generalised position beyond this means the simulation diverged."""
_DIVERGENCE_WARNINGS = (
    mujoco.mjtWarning.mjWARN_BADQACC,
    mujoco.mjtWarning.mjWARN_BADQPOS,
    mujoco.mjtWarning.mjWARN_BADQVEL,
    mujoco.mjtWarning.mjWARN_BADCTRL,
    mujoco.mjtWarning.mjWARN_CNSTRFULL,
    mujoco.mjtWarning.mjWARN_CONTACTFULL,
)
_NOISE_BLOCK = 512


def _all_finite(a: FloatArray) -> bool:
    """``np.isfinite(a).all()``: a finite dot product means finite entries; otherwise (an
    overflow is possible) the full test."""
    return math.isfinite(a.dot(a)) or bool(np.isfinite(a).all())


class SimulationDiverged(RuntimeError):
    """Raised by :meth:`Simulator.step` when asked to continue a diverged simulation."""


class GroundTruth(NamedTuple):
    """Ground-truth state for logging and metrics (never given to the controller).

    Attributes:
        t: simulated time [s].
        base_pos: upper_body origin (the pelvis joint point), world [m].
        base_rpy: upper-body roll, pitch, yaw [rad] (``R = Rz(yaw) Ry(pitch) Rx(roll)``).
        base_vel: upper_body origin velocity, world [m/s].
        com: whole-body centre of mass, world [m].
        foot_left, foot_right: ankle points (foot body origins), world [m].
        foot_left_rpy, foot_right_rpy: foot orientations, as ``base_rpy`` [rad].
    """

    t: float
    base_pos: FloatArray
    base_rpy: FloatArray
    base_vel: FloatArray
    com: FloatArray
    foot_left: FloatArray
    foot_right: FloatArray
    foot_left_rpy: FloatArray
    foot_right_rpy: FloatArray


def mat_to_rpy(mat: ArrayLike) -> FloatArray:
    """Roll, pitch, yaw of a rotation matrix ``Rz(yaw) Ry(pitch) Rx(roll)`` (9 or 3x3)."""
    r00, _, _, r10, _, _, r20, r21, r22 = (
        np.asarray(mat, dtype=np.float64).reshape(9).tolist()
    )
    pitch = math.asin(max(-1.0, min(1.0, -r20)))
    roll = math.atan2(r21, r22)
    yaw = math.atan2(r10, r00)
    return np.array([roll, pitch, yaw])


class Simulator:
    """The robot in MuJoCo: state reset, sensor records, commands, stepping, failure checks.

    Args:
        params: robot parameter set (:class:`RobotParams`).
        sim: simulation settings (``control_dt``, ``physics_substeps``, noise levels).
        terrain_boxes: static boxes on the ground plane.
        seed: seed of the sensor noise.
    """

    def __init__(
        self,
        params: RobotParams,
        sim: SimConfig,
        terrain_boxes: Sequence[Box] = (),
        seed: int = 0,
    ) -> None:
        self.params = params
        self.sim = sim
        self.terrain_boxes = tuple(terrain_boxes)
        self.seed = seed
        self.model = compile_scene(params, self.terrain_boxes, sim.physics_dt)
        self.data = mujoco.MjData(self.model)
        m = self.model

        # sensordata layout
        self.sensor_slices = sensor_slices(m)
        sl = self.sensor_slices
        self._sl_q = joint_slice(m, "q")
        self._sl_qd = joint_slice(m, "qd")
        ft = [sl[f"{s}_ft_{k}"] for s in SIDES for k in ("force", "torque")]
        if any(ft[i].stop != ft[i + 1].start for i in range(3)):
            raise RuntimeError("F/T sensors are not contiguous")
        self._sl_ft = slice(ft[0].start, ft[-1].stop)
        self._sign = np.ones(m.nsensordata)
        """``sensordata`` times this is the record's data: the F/T readings negated (MuJoCo:
        the leg on the foot; the record: the foot on the leg)."""
        self._sign[self._sl_ft] = -1.0
        self._sl_lf, self._sl_lt, self._sl_rf, self._sl_rt = ft
        self._sl_sole_l = self._pair(sl["l_heel_touch"], sl["l_toe_touch"])
        self._sl_sole_r = self._pair(sl["r_heel_touch"], sl["r_toe_touch"])
        self._sl_quat = sl["imu_quat"]
        self._sl_gyro = sl["imu_gyro"]
        self._sl_accel = sl["imu_accel"]

        # state layout (compile_scene checked the joint order)
        self._qadr = np.array([m.joint(n).qposadr[0] for n in JOINT_NAMES])
        self._dofadr = np.array([m.joint(n).dofadr[0] for n in JOINT_NAMES])
        self._actadr = np.array([m.actuator(n).actadr[0] for n in JOINT_NAMES])
        self._filtered = self._actadr >= 0
        self._ctrl_lo = m.actuator_ctrlrange[:N_JOINTS, 0].copy()
        self._ctrl_hi = m.actuator_ctrlrange[:N_JOINTS, 1].copy()
        self._ub = m.body("upper_body").id
        self._feet = (m.body("l_foot").id, m.body("r_foot").id)

        # geoms whose contact with the world means a fall: robot geoms that collide, not soles
        soles = {m.geom(g).id for s in SIDES for g in sole_geom_names(s)}
        fall = np.zeros(m.ngeom, dtype=bool)
        for g in range(m.ngeom):
            if m.geom_bodyid[g] != 0 and m.geom_contype[g] != 0 and g not in soles:
                fall[g] = True
        self._fall_list: list[bool] = fall.tolist()
        """Per geom: its contact with the world means a fall."""

        self._flags = int(m.opt.disableflags)
        self._flags_nosensor = self._flags | int(mujoco.mjtDisableBit.mjDSBL_SENSOR)
        self._cos_tilt = math.cos(math.radians(MAX_TILT_DEG))
        self._imu_sigma = math.radians(sim.imu_noise_deg)
        self._ft_sigma = sim.ft_noise
        self._ftt_sigma = sim.ft_torque_noise
        self._noisy = self._imu_sigma > 0.0 or self._ft_sigma > 0.0 or self._ftt_sigma > 0.0
        self._opt = m.opt
        self._start_height = 0.0
        self._bad_command: str | None = None
        self._rng = np.random.default_rng(seed)
        self._noise = np.zeros((0, m.nsensordata))
        self._noise_quat = np.zeros((0, 4))
        self._noise_i = 0
        # views of the MjData arrays read or written every cycle (fixed buffers)
        d = self.data
        self._d_sensordata = d.sensordata
        self._d_ctrl = d.ctrl
        self._d_qpos = d.qpos
        self._d_qvel = d.qvel
        self._d_xmat = d.xmat
        self._d_warning_number = d.warning.number
        self.reset_standing()

    @staticmethod
    def _pair(a: slice, b: slice) -> slice | list[int]:
        if a.stop == b.start and a.stop - a.start == 1 and b.stop - b.start == 1:
            return slice(a.start, b.stop)
        return [a.start, b.start]

    # -- state ------------------------------------------------------------------------------

    @property
    def time(self) -> float:
        return float(self.data.time)

    @property
    def start_height(self) -> float:
        """Upper-body origin height at the last :meth:`reset` [m]."""
        return self._start_height

    def reset(self, base_pos: ArrayLike, base_quat: ArrayLike, q: ArrayLike) -> None:
        """Set the state: base pose, joint angles; zero velocities; servos holding ``q``.

        The actuator commands and the motor-lag filter states are set to ``q`` (clipped to
        the control range), so the servos start still. Time and the noise generator restart.
        """
        pos = np.asarray(base_pos, dtype=np.float64).reshape(3)
        quat = np.asarray(base_quat, dtype=np.float64).reshape(4)
        qj = np.asarray(q, dtype=np.float64).reshape(N_JOINTS)
        if not (np.all(np.isfinite(pos)) and np.all(np.isfinite(quat)) and np.all(np.isfinite(qj))):
            raise ValueError("reset: non-finite base pose or joint angles")
        norm = float(np.linalg.norm(quat))
        if norm < 1e-9:
            raise ValueError("reset: base_quat has zero norm")
        m, d = self.model, self.data
        mujoco.mj_resetData(m, d)
        d.qpos[0:3] = pos
        d.qpos[3:7] = quat / norm
        d.qpos[self._qadr] = qj
        d.qvel[:] = 0.0
        ctrl = np.clip(qj, self._ctrl_lo, self._ctrl_hi)
        d.ctrl[:N_JOINTS] = ctrl
        d.ctrl[N_JOINTS:] = 0.0
        d.act[self._actadr[self._filtered]] = ctrl[self._filtered]
        m.opt.disableflags = self._flags
        mujoco.mj_forward(m, d)
        self._start_height = float(pos[2])
        self._bad_command = None
        self._rng = np.random.default_rng(self.seed)
        self._noise = np.zeros((0, m.nsensordata))
        self._noise_quat = np.zeros((0, 4))
        self._noise_i = 0

    def reset_standing(self, knee: float = 0.3) -> None:
        """Reset to :func:`~eventwalk.robot.model.standing_pose` on the surface at the origin."""
        ground = surface_height_at(self.terrain_boxes, 0.0, 0.0)
        self.reset(*standing_pose(self.params, knee=knee, ground=ground))

    # -- the controller's interface ----------------------------------------------------------

    def _draw_noise(self) -> None:
        """The next block of noise: additive rows over sensordata and IMU rotation quaternions.

        Each cycle uses 15 standard normals in a fixed order (F/T forces left/right, torques
        left/right, IMU rotation vector), so the noise depends on the seed alone.
        """
        n = self._rng.standard_normal((_NOISE_BLOCK, 15))
        add = np.zeros((_NOISE_BLOCK, self.model.nsensordata))
        add[:, self._sl_lf] = self._ft_sigma * n[:, 0:3]
        add[:, self._sl_rf] = self._ft_sigma * n[:, 3:6]
        add[:, self._sl_lt] = self._ftt_sigma * n[:, 6:9]
        add[:, self._sl_rt] = self._ftt_sigma * n[:, 9:12]
        rot = np.empty((_NOISE_BLOCK, 4))
        rot[:, 0] = 1.0
        rot[:, 1:4] = (0.5 * self._imu_sigma) * n[:, 12:15]  # small rotation vector -> quat
        rot /= np.linalg.norm(rot, axis=1, keepdims=True)
        self._noise = add
        self._noise_quat = rot
        self._noise_i = 0

    def read_sensors(self) -> SensorRecord:
        """This cycle's sensor record, from ``data.sensordata`` only (see module docstring)."""
        sd = self._d_sensordata * self._sign  # a new array (the F/T sign of ``_sign``)
        quat = sd[self._sl_quat]
        if self._noisy:
            i = self._noise_i
            if i >= _NOISE_BLOCK or self._noise.shape[0] == 0:
                self._draw_noise()
                i = 0
            sd += self._noise[i]
            # the body-frame rotation error, in place (mju_mulQuat allows aliasing)
            mujoco.mju_mulQuat(quat, quat, self._noise_quat[i])
            self._noise_i = i + 1
        return SensorRecord(
            float(self.data.time),
            sd[self._sl_q],
            sd[self._sl_qd],
            quat,
            sd[self._sl_gyro],
            sd[self._sl_accel],
            Wrench(sd[self._sl_lf], sd[self._sl_lt]),
            Wrench(sd[self._sl_rf], sd[self._sl_rt]),
            sd[self._sl_sole_l],
            sd[self._sl_sole_r],
        )

    def apply(self, cmd: CommandRecord) -> None:
        """Set the joint position commands (clipped to the hardware ranges by MuJoCo).

        A non-finite or wrongly shaped command is not applied; :meth:`check` then reports
        ``"diverged: ..."``.
        """
        q = cmd.q_des
        if q.shape != (N_JOINTS,):
            self._bad_command = f"diverged: joint command of shape {q.shape}, not ({N_JOINTS},)"
            return
        if not _all_finite(q):
            bad = [JOINT_NAMES[i] for i in np.flatnonzero(~np.isfinite(q))]
            self._bad_command = f"diverged: non-finite joint command for {', '.join(bad)}"
            return
        ctrl = self._d_ctrl
        ctrl[:N_JOINTS] = q
        qd = cmd.qd_des
        if qd is None:
            ctrl[N_JOINTS:] = 0.0
        elif qd.shape == (N_JOINTS,) and _all_finite(qd):
            ctrl[N_JOINTS:] = qd
        else:
            self._bad_command = "diverged: non-finite or misshaped joint velocity command"

    def step(self) -> None:
        """Advance one control cycle (``physics_substeps`` physics steps)."""
        if self._bad_command is not None:
            raise SimulationDiverged(self._bad_command)
        m, d, opt = self.model, self.data, self._opt
        n = self.sim.physics_substeps
        if n > 1:
            opt.disableflags = self._flags_nosensor
            for _ in range(n - 1):
                mujoco.mj_step(m, d)
            opt.disableflags = self._flags
        mujoco.mj_step(m, d)

    # -- failure detection ---------------------------------------------------------------------

    def check(self) -> str | None:
        """A failure reason, or ``None`` while all is well. Call it every cycle.

        ``"diverged: ..."`` on a bad command, a MuJoCo warning (bad qacc/qpos/qvel/ctrl, full
        constraint buffers; MuJoCo resets the state after those), non-finite or runaway state
        (norm of qvel above ``MAX_QVEL``, of qpos above ``MAX_QPOS``). ``"fell: ..."`` when a
        robot geom other than the soles touches the ground or terrain, the upper body tilts
        more than ``MAX_TILT_DEG``, or the upper_body origin sinks below half its start
        height.
        """
        if self._bad_command is not None:
            return self._bad_command
        d = self.data
        if any(self._d_warning_number.tolist()):
            for w in _DIVERGENCE_WARNINGS:
                info = d.warning[w]
                if info.number > 0:
                    return f"diverged: MuJoCo warning {w.name} (info {info.lastinfo})"
        qvel, qpos = self._d_qvel, self._d_qpos
        v2 = float(qvel.dot(qvel))  # NaN fails the comparison too
        if not v2 < MAX_QVEL * MAX_QVEL:
            return f"diverged: |qvel| = {math.sqrt(v2):.3g} at t={d.time:.4f}"
        p2 = float(qpos.dot(qpos))
        if not p2 < MAX_QPOS * MAX_QPOS:
            return f"diverged: |qpos| = {math.sqrt(p2):.3g} at t={d.time:.4f}"
        if d.ncon:
            fall = self._fall_list
            for g1, g2 in d.contact.geom.tolist():  # (d.contact: the ncon active contacts)
                if fall[g1] or fall[g2]:
                    name = self.model.geom(g1 if fall[g1] else g2).name
                    return f"fell: {name} touches the ground at t={d.time:.3f}"
        zz = float(self._d_xmat[self._ub, 8])
        if zz < self._cos_tilt:
            tilt = math.degrees(math.acos(max(-1.0, min(1.0, zz))))
            return f"fell: upper body tilted {tilt:.0f} deg at t={d.time:.3f}"
        z = float(qpos[2])  # (qpos: the view of d.qpos)
        if z < 0.5 * self._start_height:
            return (
                f"fell: upper body at {z:.2f} m, below half its start height "
                f"{self._start_height:.2f} m at t={d.time:.3f}"
            )
        return None

    # -- ground truth (logging and metrics only) -------------------------------------------------

    def truth(self) -> GroundTruth:
        """Ground-truth base pose, CoM and feet (for logging and metrics, not the controller)."""
        d = self.data
        lf, rf = self._feet
        ub = self._ub
        xpos, xmat = d.xpos, self._d_xmat
        return GroundTruth(
            float(d.time),
            xpos[ub].copy(),
            mat_to_rpy(xmat[ub]),
            self._d_qvel[0:3].copy(),
            d.subtree_com[ub].copy(),
            xpos[lf].copy(),
            xpos[rf].copy(),
            mat_to_rpy(xmat[lf]),
            mat_to_rpy(xmat[rf]),
        )

    def joint_torques(self) -> FloatArray:
        """The actuators' torque on each joint in the last physics step [N m], JOINT_NAMES
        order: position loop plus damping loop, after the torque limits (``qfrc_actuator``).
        For logging only; a copy."""
        return self.data.qfrc_actuator[self._dofadr]
