"""The walking controller: sensors in, joint position commands out (paper Fig. 2).

One control cycle (1 ms), as data flows::

    SensorRecord -> contact detection -> state machine (DSP/SSP/impact/glide)
                 -> pattern sample (replanned once per step) -> phase command
                 -> estimation (IMU, kinematics, F/T -> ZMP, CoG)
                 -> stabilizer (inclination control, load split, foot admittance)
                 -> inverse kinematics -> CommandRecord

The controller never touches a simulator: it reads :class:`~eventwalk.records.SensorRecord`
and answers with :class:`~eventwalk.records.CommandRecord`. It uses MuJoCo only as a
kinematics library on its own copy of the robot model (inside the estimator).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from eventwalk.config import RunConfig
from eventwalk.control import ik
from eventwalk.control.contact import ContactDetector
from eventwalk.control.estimation import Estimate, StateEstimator
from eventwalk.control.kinematics import rpy_to_matrix
from eventwalk.control.lumping import lump_three_mass
from eventwalk.control.stabilizer import FootMeasurement, FootOffsets, Stabilizer
from eventwalk.control.swing_descent import SwingDescent
from eventwalk.phases.base import Command, StepEvent
from eventwalk.phases.common import command_from_sample
from eventwalk.phases.machine import PhaseMachine
from eventwalk.planning.footsteps import plan_straight
from eventwalk.planning.pattern import PatternGenerator
from eventwalk.records import CommandRecord, FloatArray, SensorRecord
from eventwalk.robot.params import JOINT_NAMES

_EYE = np.eye(3)
_QUAT_ID = np.array([1.0, 0.0, 0.0, 0.0])
VELOCITY_FILTER = 0.05
"""Per-cycle gain of the first-order filter on the velocity feedforward (20 ms at 1 kHz)."""
TOE_OFF_MARGIN = math.radians(3.0)
"""Toe-off keeps a trailing swing foot's ankle pitch this far inside its software range."""
TOE_OFF_MAX = math.radians(40.0)
"""Largest toe-off pitch (inside the toe joint's software range)."""
TOE_OFF_ITERATIONS = 4
_ANKLE_PITCH = {s: JOINT_NAMES.index(f"{s}_ankle_pitch") for s in ("l", "r")}
COM_CORRECTION_GAIN = 0.5
"""Share of the whole-body CoM error corrected per cycle by the IK's body position."""


@dataclass(frozen=True, slots=True)
class Telemetry:
    """What the controller logs each cycle (world frame, SI units)."""

    t: float
    phase: str
    step: int
    zmp_ref: FloatArray
    zmp: FloatArray
    cog_ref: FloatArray
    cog: FloatArray
    pitch_deg: float
    roll_deg: float
    contact_left: bool
    contact_right: bool
    fz_left: float
    fz_right: float
    joint_limit: bool


class WalkingController:
    """Lola's walking control for one walk (pattern, state machine, feedback, IK).

    Args:
        cfg: the run configuration (mode, gait, gains, events, robot).
        ground_z: the height of the ground the robot stands on at the start; it plans for
            flat ground at that height (it never sees the terrain).
    """

    def __init__(self, cfg: RunConfig, ground_z: float = 0.0) -> None:
        self.cfg = cfg
        self.robot = cfg.robot
        gait = cfg.gait
        p = self.robot
        self.dt = cfg.sim.control_dt
        self.ankle = np.array([0.0, 0.0, p.ankle_height])
        half = 0.5 * gait.step_width
        left0 = np.array([0.0, half, ground_z])
        right0 = np.array([0.0, -half, ground_z])
        self.estimator = StateEstimator(p)
        model = self.estimator.model
        # the three-mass model, lumped in the standing pose: ankles under the hips, the
        # upper-body origin at about the planned height
        body0 = np.array([0.0, 0.0, ground_z + gait.cog_height - 0.05])
        q_stand = self._standing_q(body0, ground_z)
        lumping = lump_three_mass(self.estimator, q_stand, body0, p.ankle_height)
        self.masses = lumping.masses
        self.body_offset = lumping.body_offset
        self.foot_mass_offset = np.array([0.0, 0.0, self.masses.foot_height])
        self.footsteps = plan_straight(gait, left0, right0)
        self.pattern = PatternGenerator(
            gait, cfg.collocation, self.masses, self.footsteps, left0=left0, right0=right0
        )
        self.com_correction = np.zeros(3)
        self._ankle_lo = p.software_range("r_ankle_pitch")[0]
        self._q_prev: FloatArray | None = None
        self._qd = np.zeros(len(q_stand))
        self.pattern.start()
        self.machine = PhaseMachine(cfg, self.pattern)
        self.descent = SwingDescent(cfg.control, cfg.events, self.dt)
        self.contacts = ContactDetector(cfg.events)
        self.stabilizer = Stabilizer(cfg.control, float(model.body_mass.sum()), self.dt)
        self.anchor = {"l": left0 + self.ankle, "r": right0 + self.ankle}
        self.joint_limit = False
        self.limited_joints: set[str] = set()
        self.q_min = np.full(len(q_stand), np.inf)
        self.q_max = np.full(len(q_stand), -np.inf)
        self.telemetry: Telemetry | None = None
        self.estimate: Estimate | None = None

    # ------------------------------------------------------------------ setup
    def _standing_q(self, body: FloatArray, ground_z: float) -> FloatArray:
        """Joint angles standing with the ankles under the hips, feet flat on ``ground_z``."""
        p = self.robot
        half = 0.5 * self.cfg.gait.step_width
        z = ground_z + p.ankle_height
        res = ik.solve(
            p, body, _EYE, np.array([0.0, half, z]), _EYE, np.array([0.0, -half, z]), _EYE
        )
        return res.q

    def model_com(self, cmd: Command) -> FloatArray:
        """Whole-body centre of mass of the three-mass model for a command (eq. 1's masses)."""
        m = self.masses
        return (
            m.m_body * cmd.cog_pos
            + m.m_foot * (cmd.foot_left + self.foot_mass_offset)
            + m.m_foot * (cmd.foot_right + self.foot_mass_offset)
        ) / (m.m_body + 2.0 * m.m_foot)

    def initial_pose(self) -> tuple[FloatArray, FloatArray, FloatArray]:
        """``(base_pos, base_quat, q)`` of the robot standing at the start of the walk."""
        cmd = command_from_sample(self.pattern.sample(0.0), "DSP")
        for _ in range(20):  # converge the CoM correction
            res = self._ik(cmd, None)
        body = cmd.cog_pos - self.body_offset + self.com_correction
        return body, _QUAT_ID.copy(), res.q

    @property
    def events(self) -> list[StepEvent]:
        return self.machine.ctx.events

    @property
    def phase(self) -> str:
        return self.machine.name

    @property
    def done_time(self) -> float:
        """The planned end of the walk (standing time included) [s]."""
        return float(self.pattern.timeline.t_end)

    # ------------------------------------------------------------------ cycle
    def _ik(self, cmd: Command, offsets: FootOffsets | None) -> ik.IKResult:
        """Joint positions for the commanded task-space targets.

        The upper body's position is chosen so that the robot's whole-body centre of mass
        (computed with the controller's own kinematic model) is the three-mass model's
        (eq. 1): the commanded body position is ``x_b - offset + c`` where the correction
        ``c`` integrates the CoM error of the previous cycles' solutions (one forward
        kinematics per cycle; at 1 kHz it converges within a few cycles and removes the
        error of lumping the thighs into the upper body).
        """
        p = self.robot
        body = cmd.cog_pos - self.body_offset + self.com_correction
        al = cmd.foot_left + self.ankle
        ar = cmd.foot_right + self.ankle
        if offsets is None:
            rl = rr = _EYE
        else:
            al = al.copy()
            ar = ar.copy()
            al[2] += offsets.dz_left
            ar[2] += offsets.dz_right
            rl = rpy_to_matrix(float(offsets.rot_left[0]), float(offsets.rot_left[1]), 0.0)
            rr = rpy_to_matrix(float(offsets.rot_right[0]), float(offsets.rot_right[1]), 0.0)
        res = ik.solve(p, body, _EYE, al, rl, ar, rr)
        if cmd.swing is not None and cmd.phase == "SSP":
            res = self._toe_off(res, cmd.swing, body, al, rl, ar, rr)
        com = self.estimator.com(res.q, body, _QUAT_ID)
        self.com_correction += COM_CORRECTION_GAIN * (self.model_com(cmd) - com)
        return res

    def _toe_off(
        self,
        res: ik.IKResult,
        swing: str,
        body: FloatArray,
        al: FloatArray,
        rl: FloatArray,
        ar: FloatArray,
        rr: FloatArray,
    ) -> ik.IKResult:
        """Lift the heel of a trailing swing foot about its toe joint (toe-off).

        A foot lifted far behind the body would need more ankle dorsiflexion than the joint
        has. Before that, the foot pitches toes-down by ``theta`` about the toe joint's axis
        on the sole, the toe segment staying level where the plan has it (toe joint
        ``-theta``), so the ankle's angle stays ``TOE_OFF_MARGIN`` inside its range; as the
        foot swings forward ``theta`` returns to zero. Continuous in ``theta``.
        """
        p = self.robot
        i = _ANKLE_PITCH[swing]
        lo = self._ankle_lo + TOE_OFF_MARGIN
        if float(res.q[i]) >= lo:
            return res
        toe_x = p.sole_length - p.heel_back - p.toe_length
        h = p.ankle_height
        theta = 0.0
        for _ in range(TOE_OFF_ITERATIONS):
            # the ankle's deficit adds to the pitch (the leg changes little between solves)
            theta = min(theta + lo - float(res.q[i]), TOE_OFF_MAX)
            # rotate the foot about the toe joint's axis point (toe_x, 0, -h)
            c, s_ = math.cos(theta), math.sin(theta)
            shift = np.array([toe_x * (1.0 - c) + h * s_, 0.0, toe_x * s_ + h * (c - 1.0)])
            pitch = rpy_to_matrix(0.0, theta, 0.0)
            if swing == "l":
                res = ik.solve(p, body, _EYE, al + shift, rl @ pitch, ar, rr, toe_left=-theta)
            else:
                res = ik.solve(p, body, _EYE, al, rl, ar + shift, rr @ pitch, toe_right=-theta)
            if float(res.q[i]) >= lo - 1e-9 or theta >= TOE_OFF_MAX:
                break
        return res

    def step(self, s: SensorRecord) -> CommandRecord:
        """One control cycle."""
        t = s.t
        contact = self.contacts.update(s)
        ctx = self.machine.ctx
        cmd = self.machine.update(t, contact)
        for side in ctx.reset_offset:  # a phase folded the foot's offset into the plan
            self.descent.touchdown(side, float(cmd.cog_pos[2]))
        ctx.reset_offset.clear()
        est = self._estimate(s, cmd, contact)
        meas = {
            "l": FootMeasurement(est.fz_left, est.cop_left),
            "r": FootMeasurement(est.fz_right, est.cop_right),
        }
        force = {"l": cmd.force_left, "r": cmd.force_right}
        load_left = cmd.load_left
        if cmd.lower_swing and cmd.swing is not None:
            # glide: the swing foot is lowered by the force control (SwingDescent); the
            # stabilizer treats the stance foot as the only support
            sw = cmd.swing
            share = load_left if sw == "l" else 1.0 - load_left
            ctx.swing_offset[sw] = self.descent.lower(
                sw, share * self.stabilizer.weight, meas[sw].fz
            )
            force[sw] = False
            load_left = 0.0 if sw == "l" else 1.0
        gyro = s.imu_gyro
        offsets = self.stabilizer.update(
            roll=math.radians(est.roll_deg),
            pitch=math.radians(est.pitch_deg),
            roll_rate=float(gyro[0]),
            pitch_rate=float(gyro[1]),
            cop_ref=self._cop_refs(t, cmd),
            load_left=load_left,
            contact=contact,
            force_controlled=force,
            feet_xy={"l": cmd.foot_left[:2], "r": cmd.foot_right[:2]},
            meas=meas,
        )
        if cmd.lower_swing and cmd.swing is not None:
            lowered = self.descent.foot_offset(cmd.swing)
            if cmd.swing == "l":
                offsets = replace(offsets, dz_left=offsets.dz_left + lowered)
            else:
                offsets = replace(offsets, dz_right=offsets.dz_right + lowered)
        body_dz = self.descent.body_offset(float(cmd.cog_pos[2]))
        if body_dz != 0.0:
            cog = cmd.cog_pos.copy()
            cog[2] += body_dz
            cmd = replace(cmd, cog_pos=cog)
        res = self._ik(cmd, offsets)
        if res.limited:
            self.joint_limit = True
            self.limited_joints.update(res.limited_joints)
        np.minimum(self.q_min, res.q, out=self.q_min)
        np.maximum(self.q_max, res.q, out=self.q_max)
        self.estimate = est
        self.telemetry = Telemetry(
            t=t,
            phase=cmd.phase,
            step=cmd.step,
            zmp_ref=cmd.zmp,
            zmp=est.zmp,
            cog_ref=self.model_com(cmd),
            cog=est.com,
            pitch_deg=est.pitch_deg,
            roll_deg=est.roll_deg,
            contact_left=contact["l"],
            contact_right=contact["r"],
            fz_left=est.fz_left,
            fz_right=est.fz_right,
            joint_limit=res.limited,
        )
        q = res.q
        if self._q_prev is not None:
            # velocity feedforward of the servos: the command's derivative, low-passed so the
            # force control's small corrections are not amplified by the damping gain
            self._qd += VELOCITY_FILTER * ((q - self._q_prev) / self.dt - self._qd)
        self._q_prev = q
        return CommandRecord(q_des=q, qd_des=self._qd.copy())

    def _cop_refs(self, t: float, cmd: Command) -> dict[str, FloatArray]:
        """Each foot's reference CoP: the ZMP, or in double support its end of the ramp."""
        if not (cmd.force_left and cmd.force_right) or cmd.phase != "DSP":
            return {"l": cmd.zmp, "r": cmd.zmp}
        seg = self.pattern.timeline.segment_at(t)
        a, b = seg.zmp0, seg.zmp1
        out: dict[str, FloatArray] = {}
        for side, foot in (("l", cmd.foot_left), ("r", cmd.foot_right)):
            da = (a[0] - foot[0]) ** 2 + (a[1] - foot[1]) ** 2
            db = (b[0] - foot[0]) ** 2 + (b[1] - foot[1]) ** 2
            out[side] = a if da <= db else b
        return out

    def _estimate(self, s: SensorRecord, cmd: Command, contact: dict[str, bool]) -> Estimate:
        """State estimate anchored at the supporting feet.

        The feet under force control that are sensed on the ground anchor the base (a
        gliding swing foot in the air does not); if none is, the planned support does.
        """
        left = cmd.force_left and (contact["l"] or cmd.swing != "l")
        right = cmd.force_right and (contact["r"] or cmd.swing != "r")
        if left and right:
            stance = "both"
        elif left:
            stance = "l"
        elif right:
            stance = "r"
        else:
            stance = "r" if cmd.swing == "l" else "l" if cmd.swing == "r" else "both"
        self.anchor["l"] = cmd.foot_left + self.ankle
        self.anchor["r"] = cmd.foot_right + self.ankle
        ground = float(cmd.foot_left[2] if stance == "l" else cmd.foot_right[2])
        if stance == "both":
            ground = 0.5 * float(cmd.foot_left[2] + cmd.foot_right[2])
        return self.estimator.update(s, stance, self.anchor, ground_z=ground)

