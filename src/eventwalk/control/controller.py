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
from eventwalk.control.estimation import Estimate, EstimateParts, StateEstimator
from eventwalk.control.kinematics import rpy_to_matrix, rpy_to_rows
from eventwalk.control.lumping import lump_three_mass
from eventwalk.control.stabilizer import FootMeasurement, FootOffsets, Stabilizer
from eventwalk.control.swing_descent import SwingDescent
from eventwalk.control.swing_height import SwingHeightFeedback
from eventwalk.phases.base import Command, StepEvent
from eventwalk.phases.common import command_from_sample
from eventwalk.phases.machine import PhaseMachine
from eventwalk.planning.footsteps import plan_straight
from eventwalk.planning.pattern import PatternGenerator
from eventwalk.records import CommandRecord, FloatArray, SensorRecord
from eventwalk.robot.params import JOINT_NAMES

_EYE = np.eye(3)
_EYE9 = (1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0)
_QUAT_ID = np.array([1.0, 0.0, 0.0, 0.0])
_QUAT_ID4 = (1.0, 0.0, 0.0, 0.0)
Vec = tuple[float, float, float]
TOE_OFF_MARGIN = math.radians(3.0)
"""Toe-off keeps a trailing swing foot's ankle pitch this far inside its software range."""
REACH_MARGIN = math.radians(6.0)
"""A gliding swing foot is not lowered further once its knee is this close to straight."""
_KNEE = {s: JOINT_NAMES.index(f"{s}_knee") for s in ("l", "r")}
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
    cop_left: FloatArray
    """The left foot's measured centre of pressure, world xy (NaN when unloaded)."""
    cop_right: FloatArray
    foot_ref_left: FloatArray
    """The commanded ankle ground point of the left foot, world xyz (stabilizer and glide
    height offsets included)."""
    foot_ref_right: FloatArray


# fast construction of the per-cycle frozen records (every field set, as their __init__ does)
_new = object.__new__
assert Telemetry.__slots__ == (
    "t", "phase", "step", "zmp_ref", "zmp", "cog_ref", "cog", "pitch_deg", "roll_deg",
    "contact_left", "contact_right", "fz_left", "fz_right", "joint_limit", "cop_left",
    "cop_right", "foot_ref_left", "foot_ref_right",
)  # fmt: skip
_TEL_SET = tuple(getattr(Telemetry, f).__set__ for f in Telemetry.__slots__)
assert FootMeasurement.__slots__ == ("fz", "cop")
_set_meas_fz, _set_meas_cop = (getattr(FootMeasurement, f).__set__ for f in ("fz", "cop"))
assert CommandRecord.__slots__ == ("q_des", "qd_des")
_set_q_des, _set_qd_des = (getattr(CommandRecord, f).__set__ for f in ("q_des", "qd_des"))


def _measurement(fz: float, cop: FloatArray) -> FootMeasurement:
    m = _new(FootMeasurement)
    _set_meas_fz(m, fz)
    _set_meas_cop(m, cop)
    return m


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
        self._qn_prev: FloatArray | None = None
        self._q_last = q_stand
        self._knee_lo = p.software_range("l_knee")[0]
        self._last_body: tuple[float, float, float] = (0.0, 0.0, 0.0)
        self._qd = np.zeros(len(q_stand))
        self.pattern.start()
        self.machine = PhaseMachine(cfg, self.pattern)
        self.descent = SwingDescent(cfg.control, cfg.events, self.dt)
        self.swing_height = SwingHeightFeedback(cfg.control, self.dt)
        self.contacts = ContactDetector(cfg.events)
        # the swing foot's yield on an early touch is an early-contact response: not in
        # the clock-timed ``normal`` mode, whose swing foot is purely position controlled
        self.stabilizer = Stabilizer(
            cfg.control, float(model.body_mass.sum()), self.dt, swing_yield=cfg.impact_enabled
        )
        self.anchor: dict[str, FloatArray | Vec] = {
            "l": left0 + self.ankle,
            "r": right0 + self.ankle,
        }
        self.joint_limit = False
        self.limited_joints: set[str] = set()
        self.q_min = np.full(len(q_stand), np.inf)
        self.q_max = np.full(len(q_stand), -np.inf)
        self.telemetry: Telemetry | None = None
        self._parts: EstimateParts | None = None
        self._estimate_rec: Estimate | None = None
        self._model_com_of: tuple[Command, Vec] | None = None
        """The last command's three-mass CoM (computed once per cycle)."""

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
        return np.array(self._model_com(cmd))

    def _model_com(self, cmd: Command) -> Vec:
        """:meth:`model_com` in scalar arithmetic (the same operations per axis)."""
        m = self.masses
        mb, mf = m.m_body, m.m_foot
        tot = mb + 2.0 * mf
        c0, c1, c2 = cmd.cog_pos.tolist()
        l0, l1, l2 = cmd.foot_left.tolist()
        r0, r1, r2 = cmd.foot_right.tolist()
        o0, o1, o2 = self.foot_mass_offset.tolist()
        return (
            (mb * c0 + mf * (l0 + o0) + mf * (r0 + o0)) / tot,
            (mb * c1 + mf * (l1 + o1) + mf * (r1 + o1)) / tot,
            (mb * c2 + mf * (l2 + o2) + mf * (r2 + o2)) / tot,
        )

    @property
    def estimate_parts(self) -> EstimateParts | None:
        """The last cycle's state estimate as computed (:class:`EstimateParts`; cheaper to
        read than :attr:`estimate`)."""
        return self._parts

    @property
    def estimate(self) -> Estimate | None:
        """The last cycle's state estimate (the record is built when first asked for)."""
        est = self._estimate_rec
        if est is None and self._parts is not None:
            est = self._estimate_rec = self._parts.record()
        return est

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
        # scalar arithmetic throughout, operation for operation that of the array expressions
        # ``body = cog_pos - body_offset + com_correction``, ``ankle = foot + ankle offset``
        cc = self.com_correction
        c0, c1, c2 = cc.tolist()
        g0, g1, g2 = cmd.cog_pos.tolist()
        b0, b1, b2 = self.body_offset.tolist()
        body = (g0 - b0 + c0, g1 - b1 + c1, g2 - b2 + c2)
        k0, k1, k2 = self.ankle.tolist()
        l0, l1, l2 = cmd.foot_left.tolist()
        r0, r1, r2 = cmd.foot_right.tolist()
        if offsets is None:
            al = (l0 + k0, l1 + k1, l2 + k2)
            ar = (r0 + k0, r1 + k1, r2 + k2)
            rl = rr = _EYE9
        else:
            al = (l0 + k0, l1 + k1, l2 + k2 + offsets.dz_left)
            ar = (r0 + k0, r1 + k1, r2 + k2 + offsets.dz_right)
            rol, ror = offsets.rot_left.tolist(), offsets.rot_right.tolist()
            rl = rpy_to_rows(rol[0], rol[1], 0.0)
            rr = rpy_to_rows(ror[0], ror[1], 0.0)
        self._last_body = body
        res = self._solve_legs(cmd, body, al, rl, ar, rr)
        m0, m1, m2 = self.estimator.com_scalar(res.q, body, _QUAT_ID4)
        mc = self._model_com(cmd)
        self._model_com_of = (cmd, mc)
        gain = COM_CORRECTION_GAIN
        cc[0] = c0 + gain * (mc[0] - m0)
        cc[1] = c1 + gain * (mc[1] - m1)
        cc[2] = c2 + gain * (mc[2] - m2)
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

    def _nominal_q(self, cmd: Command, body: tuple[float, float, float]) -> FloatArray:
        """Joint positions of the pattern alone (no stabilizer offsets), for the feedforward."""
        k0, k1, k2 = self.ankle.tolist()
        l0, l1, l2 = cmd.foot_left.tolist()
        r0, r1, r2 = cmd.foot_right.tolist()
        al = (l0 + k0, l1 + k1, l2 + k2)
        ar = (r0 + k0, r1 + k1, r2 + k2)
        return self._solve_legs(cmd, body, al, _EYE9, ar, _EYE9).q

    def _solve_legs(
        self,
        cmd: Command,
        body: tuple[float, float, float],
        al: tuple[float, float, float],
        rl: ik.Mat,
        ar: tuple[float, float, float],
        rr: ik.Mat,
    ) -> ik.IKResult:
        """The leg IK of ankle targets ``al``/``ar`` (rotations row-major 9-tuples), with
        toe-off of a swing foot whose ankle would near its limit (:meth:`_toe_off`)."""
        res = ik.solve_scalar(self.robot, body, _EYE9, al, rl, ar, rr)
        sw = cmd.swing
        if (
            sw is not None
            and cmd.phase == "SSP"
            and not float(res.q[_ANKLE_PITCH[sw]]) >= self._ankle_lo + TOE_OFF_MARGIN
        ):  # (the toe-off's own early return, checked before building its arrays)
            res = self._toe_off(
                res, sw, np.array(body), np.array(al), np.array(rl).reshape(3, 3),
                np.array(ar), np.array(rr).reshape(3, 3),
            )  # fmt: skip
        return res

    def step(self, s: SensorRecord) -> CommandRecord:
        """One control cycle."""
        t = s.t
        contact = self.contacts.update(s)
        ctx = self.machine.ctx
        cmd = self.machine.update(t, contact)
        folded = bool(ctx.reset_offset)
        if folded:
            for side in ctx.reset_offset:  # a phase folded the foot's offset into the plan
                self.descent.touchdown(side, float(cmd.cog_pos[2]))
            ctx.reset_offset.clear()
        est = self._estimate_parts(s, cmd, contact)
        meas = {
            "l": _measurement(est.fz_left, est.cop_left),
            "r": _measurement(est.fz_right, est.cop_right),
        }
        force = {"l": cmd.force_left, "r": cmd.force_right}
        load_left = cmd.load_left
        sw = cmd.swing
        lower = cmd.lower_swing and sw is not None
        if lower:
            # glide: the swing foot is lowered by the force control (SwingDescent); the
            # stabilizer treats the stance foot as the only support
            assert sw is not None
            share = load_left if sw == "l" else 1.0 - load_left
            # the descent stops where the leg is stretched (its knee near the software limit)
            at_reach = self._q_last[_KNEE[sw]] < self._knee_lo + REACH_MARGIN
            ctx.swing_offset[sw] = self.descent.lower(
                sw, share * self.stabilizer.weight, meas[sw].fz, at_reach
            )
            force[sw] = False
            load_left = 0.0 if sw == "l" else 1.0
        gyro = s.imu_gyro
        fl, fr = cmd.foot_left, cmd.foot_right
        offsets = self.stabilizer.update(
            roll=math.radians(est.roll_deg),
            pitch=math.radians(est.pitch_deg),
            roll_rate=float(gyro[0]),
            pitch_rate=float(gyro[1]),
            cop_ref=self._cop_refs(t, cmd),
            load_left=load_left,
            contact=contact,
            force_controlled=force,
            feet_xy={"l": fl[:2], "r": fr[:2]},
            meas=meas,
        )
        dz_l, dz_r = offsets.dz_left, offsets.dz_right
        if lower:  # the glide's lowering of the swing foot
            if sw == "l":
                dz_l += self.descent.foot_offset("l")
            else:
                dz_r += self.descent.foot_offset("r")
        # the swing foot's height from the encoders (SwingHeightFeedback), in the SSP
        hl, hr = self.swing_height.update(
            sw if cmd.phase == "SSP" else None,
            (est.ankle_left, est.ankle_right),
            (cmd.foot_left, cmd.foot_right),
            touching=sw is not None
            and (self.contacts.left if sw == "l" else self.contacts.right).touching,
        )
        if lower or hl != 0.0 or hr != 0.0:
            offsets = replace(offsets, dz_left=dz_l + hl, dz_right=dz_r + hr)
        body_dz = self.descent.body_offset(float(cmd.cog_pos[2]))
        if body_dz != 0.0:
            cog = cmd.cog_pos.copy()
            cog[2] += body_dz
            cmd = replace(cmd, cog_pos=cog)
        res = self._ik(cmd, offsets)
        q = res.q
        self._q_last = q
        limited = res.limited
        if limited:
            self.joint_limit = True
            self.limited_joints.update(res.limited_joints)
        np.minimum(self.q_min, q, out=self.q_min)
        np.maximum(self.q_max, q, out=self.q_max)
        self._parts = est
        # where the feet are, by the kinematics from the supporting foot (ground points),
        # for the phases: a touchdown's height is where the foot actually stopped
        ah = self.robot.ankle_height
        ctx.feet_measured["l"] = (est.ankle_left[0], est.ankle_left[1], est.ankle_left[2] - ah)
        ctx.feet_measured["r"] = (est.ankle_right[0], est.ankle_right[1], est.ankle_right[2] - ah)
        self._estimate_rec = None
        mc = self._model_com_of
        cog_ref = np.array(mc[1] if mc is not None and mc[0] is cmd else self._model_com(cmd))
        tel = _new(Telemetry)
        (
            set_t, set_phase, set_step, set_zmp_ref, set_zmp, set_cog_ref, set_cog,
            set_pitch, set_roll, set_cl, set_cr, set_fzl, set_fzr, set_jl, set_copl, set_copr,
            set_frl, set_frr,
        ) = _TEL_SET  # fmt: skip
        set_t(tel, t)
        set_phase(tel, cmd.phase)
        set_step(tel, cmd.step)
        set_zmp_ref(tel, cmd.zmp)
        set_zmp(tel, est.zmp)
        set_cog_ref(tel, cog_ref)
        set_cog(tel, est.com)
        set_pitch(tel, est.pitch_deg)
        set_roll(tel, est.roll_deg)
        set_cl(tel, contact["l"])
        set_cr(tel, contact["r"])
        set_fzl(tel, est.fz_left)
        set_fzr(tel, est.fz_right)
        set_jl(tel, limited)
        set_copl(tel, est.cop_left)
        set_copr(tel, est.cop_right)
        set_frl(tel, cmd.foot_left + np.array((0.0, 0.0, offsets.dz_left)))
        set_frr(tel, cmd.foot_right + np.array((0.0, 0.0, offsets.dz_right)))
        self.telemetry = tel
        # velocity feedforward of the servos: the derivative of the *nominal* joint motion (the
        # IK of the pattern without the stabilizer's offsets, same body), unfiltered, so the
        # joints follow the pattern without lag; the stabilizer's small, fast corrections get
        # no feedforward (differentiated, they would drive the damping loop). In a cycle in
        # which a phase folded an offset into the plan (the nominal command jumps, the total
        # does not) the previous feedforward is kept.
        qd = self._qd
        qn = self._nominal_q(cmd, self._last_body)
        qn_prev = self._qn_prev
        if qn_prev is not None and not folded:
            np.subtract(qn, qn_prev, out=qd)
            qd /= self.dt
        self._qn_prev = qn
        out = _new(CommandRecord)
        _set_q_des(out, q)
        _set_qd_des(out, qd.copy())
        return out

    def _cop_refs(self, t: float, cmd: Command) -> dict[str, FloatArray]:
        """Each foot's reference CoP: the ZMP, or in double support its end of the ramp."""
        if not (cmd.force_left and cmd.force_right) or cmd.phase != "DSP":
            return {"l": cmd.zmp, "r": cmd.zmp}
        seg = self.pattern.timeline.segment_at(t)
        a, b = seg.zmp0, seg.zmp1
        a0, a1 = a.tolist()
        b0, b1 = b.tolist()
        out: dict[str, FloatArray] = {}
        for side, foot in (("l", cmd.foot_left), ("r", cmd.foot_right)):
            f0, f1, _ = foot.tolist()
            da = (a0 - f0) ** 2 + (a1 - f1) ** 2
            db = (b0 - f0) ** 2 + (b1 - f1) ** 2
            out[side] = a if da <= db else b
        return out

    def _estimate_parts(
        self, s: SensorRecord, cmd: Command, contact: dict[str, bool]
    ) -> EstimateParts:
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
        k0, k1, k2 = self.ankle.tolist()
        l0, l1, l2 = cmd.foot_left.tolist()
        r0, r1, r2 = cmd.foot_right.tolist()
        anchor = self.anchor
        anchor["l"] = (l0 + k0, l1 + k1, l2 + k2)
        anchor["r"] = (r0 + k0, r1 + k1, r2 + k2)
        ground = l2 if stance == "l" else r2
        if stance == "both":
            ground = 0.5 * (l2 + r2)
        return self.estimator.update_parts(s, stance, anchor, ground_z=ground)

    def _estimate(self, s: SensorRecord, cmd: Command, contact: dict[str, bool]) -> Estimate:
        """:meth:`_estimate_parts` as the :class:`Estimate` record."""
        return self._estimate_parts(s, cmd, contact).record()
