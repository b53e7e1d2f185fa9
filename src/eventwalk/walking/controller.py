"""The walking controller: sensors in, joint position commands out (paper Fig. 2).

One control cycle (1 ms) is a fixed list of stages, each taking and returning small typed
records (the cycle's state between cycles is the controller's, assigned only in
:meth:`WalkingController.step`)::

    SensorRecord -> contact            Contact         debounced contact per foot
                 -> phase machine      Command         DSP/SSP/impact/glide (pattern sample)
                 -> fold offsets                       a touchdown moved the plan to the foot
                 -> estimation         Estimate        IMU, kinematics, F/T -> ZMP, CoM
                 -> swing lowering     SwingLowering   the glide's force-controlled descent
                 -> stabilizer         FootOffsets     inclination, load split, admittance
                 -> foot support       FootSupport     partial footholds (beyond the paper)
                 -> foot heights       FootOffsets     + descent and swing-height feedback
                 -> body lowering      Command         the glide's share of the descent
                 -> leg targets        LegTargets      body and ankle poses
                 -> leg IK             IKResult        closed form, toe-off
                 -> CoM matching       ComMatch        the body position's CoM correction
                 -> feedforward        FloatArray      nominal joint velocity
                 -> CommandRecord, Telemetry

The controller never touches a simulator: it reads :class:`~eventwalk.records.SensorRecord`
and answers with :class:`~eventwalk.records.CommandRecord`. It uses MuJoCo only as a
kinematics library on its own copy of the robot model (inside the estimator).
"""

from __future__ import annotations

import dataclasses
import math
from typing import NamedTuple

import numpy as np

from eventwalk.config import RunConfig
from eventwalk.control import ik
from eventwalk.control.contact import Contact, ContactDetector
from eventwalk.control.estimation import Estimate, StateEstimator
from eventwalk.control.foot_support import FootSupport, FootSupportEstimator
from eventwalk.control.kinematics import Rows9, rpy_to_rows
from eventwalk.control.lumping import lump_three_mass
from eventwalk.control.stabilizer import (
    FootOffset,
    FootOffsets,
    FootTask,
    Inclination,
    Stabilizer,
)
from eventwalk.control.swing_descent import SwingDescent
from eventwalk.control.swing_height import SwingHeightFeedback
from eventwalk.control.toe_off import ToeOff
from eventwalk.phases.base import Command, PhaseFeedback, StepEvent
from eventwalk.phases.common import command_from_sample
from eventwalk.phases.machine import PhaseMachine
from eventwalk.planning.footsteps import plan_straight
from eventwalk.planning.height_plan import HeightPlan
from eventwalk.planning.leg_reach import REACH_MARGIN, LegMargins, LegReach, margins
from eventwalk.planning.pattern import PatternGenerator
from eventwalk.records import CommandRecord, SensorRecord
from eventwalk.robot.params import JOINT_NAMES
from eventwalk.types import LEFT, RIGHT, SIDES, FloatArray, PhaseName, Side
from eventwalk.walking.telemetry import Telemetry

Vec3 = tuple[float, float, float]
XY = tuple[float, float]
_EYE = np.eye(3)
_EYE9: Rows9 = (1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0)
_QUAT_ID = (1.0, 0.0, 0.0, 0.0)
HEEL_LIFT = math.radians(8.0)
"""impact+glide+height: the stance heel may lift this far in a glide (the legs' reach counts
the ankle's range this much wider)."""
HEEL_LIFT_ITERATIONS = 12
"""impact+glide+height: toe-off iterations (a foot far behind the low body needs more)."""
COM_CORRECTION_GAIN = 0.5
"""Share of the whole-body CoM error corrected per cycle by the IK's body position."""
_KNEE = {s: JOINT_NAMES.index(f"{s}_knee") for s in SIDES}


class SwingLowering(NamedTuple):
    """The glide's force-controlled descent of the swing foot this cycle."""

    side: Side
    offset: float
    """The foot's vertical offset [m] (<= 0)."""


class LegTargets(NamedTuple):
    """The IK's task: the upper body's position and the ankles' poses (world frame)."""

    body: Vec3
    ankle_left: Vec3
    rot_left: Rows9
    ankle_right: Vec3
    rot_right: Rows9


class ComMatch(NamedTuple):
    """The three-mass model's CoM of the command and the updated body-position correction."""

    model_com: Vec3
    correction: Vec3


class WalkingController:
    """Lola's walking control for one walk (pattern, state machine, feedback, IK).

    Args:
        cfg: the run configuration (mode, gait, gains, events, robot).
        ground_z: the height of the ground the robot stands on at the start; it plans for
            flat ground at that height (it never sees the terrain).
    """

    def __init__(self, cfg: RunConfig, ground_z: float = 0.0) -> None:
        self.cfg = cfg
        self.robot = p = cfg.robot
        gait = cfg.gait
        self.dt = cfg.sim.control_dt
        self.ankle = (0.0, 0.0, p.ankle_height)
        half = 0.5 * gait.step_width
        left0 = np.array([0.0, half, ground_z])
        right0 = np.array([0.0, -half, ground_z])
        self.estimator = StateEstimator(p)
        # the three-mass model, lumped in the standing pose: ankles under the hips, the
        # upper-body origin at about the planned height
        body0 = np.array([0.0, 0.0, ground_z + gait.cog_height - 0.05])
        z = ground_z + p.ankle_height
        q_stand = ik.solve(p, body0, _EYE, (0.0, half, z), _EYE, (0.0, -half, z), _EYE).q
        lumping = lump_three_mass(self.estimator, q_stand, body0, p.ankle_height)
        self.masses = lumping.masses
        self.body_offset: Vec3 = tuple(lumping.body_offset.tolist())
        self.pattern = PatternGenerator(
            gait, cfg.collocation, self.masses, plan_straight(gait, left0, right0),
            left0=left0, right0=right0,
        )  # fmt: skip
        if cfg.height_enabled:  # impact+glide+height: the body's height plan in the pattern
            self.pattern.height_plan = HeightPlan(self.pattern.timeline.support_height)
        self.pattern.start()
        self.machine = PhaseMachine(cfg, self.pattern)
        self.reach = LegReach(p, heel_lift=HEEL_LIFT) if cfg.height_enabled else None
        """The legs' reach (impact+glide+height: the glide lowers the body by the margins)."""
        if self.reach is None:
            self.descent = SwingDescent(cfg.control, cfg.events, self.dt)
        else:  # the body's lowering is the height plan's, the foot's depth the legs' reach
            self.descent = SwingDescent(
                dataclasses.replace(cfg.control, max_glide_dz=cfg.height.max_depth),
                dataclasses.replace(
                    cfg.events, glide_body_share=0.0, glide_lower_speed=cfg.height.lower_speed
                ),
                self.dt,
            )  # fmt: skip
        self.swing_height = SwingHeightFeedback(cfg.control, self.dt)
        self.contacts = ContactDetector(cfg.events)
        # the swing foot's yield on an early touch is an early-contact response: not in
        # the clock-timed ``normal`` mode, whose swing foot is purely position controlled
        self.stabilizer = Stabilizer(
            cfg.control, float(self.estimator.model.body_mass.sum()), self.dt,
            swing_yield=cfg.impact_enabled,
        )  # fmt: skip
        ev = cfg.events
        self.foot_support = (
            FootSupportEstimator(ev, p, self.stabilizer.weight, self.dt)
            if ev.partial_foothold and cfg.impact_enabled else None
        )  # beyond the paper: partial footholds (event-based modes)
        self.edge_support = (
            FootSupportEstimator(ev, p, self.stabilizer.weight, self.dt, edge=True)
            if ev.edge_hold and cfg.impact_enabled else None
        )  # beyond the paper: a foot resting on its front part in a DSP (phases/edge_hold.py)
        self._toe_off = ToeOff(p) if self.reach is None else ToeOff(p, HEEL_LIFT_ITERATIONS)
        self._knee_lo = p.software_range("l_knee")[0]
        # the state carried from one cycle to the next (assigned in ``step`` only)
        self.com_correction: Vec3 = (0.0, 0.0, 0.0)
        self.joint_limit = False
        self.limited_joints: set[str] = set()
        self.telemetry: Telemetry | None = None
        self._q_last: FloatArray = q_stand
        self._qn_prev: FloatArray | None = None
        self._qd: FloatArray = np.zeros(len(q_stand))
        self._feedback = PhaseFeedback({}, {s: 0.0 for s in SIDES})

    # ------------------------------------------------------------------ queries
    def initial_pose(self) -> tuple[FloatArray, FloatArray, FloatArray]:
        """``(base_pos, base_quat, q)`` of the robot standing at the start of the walk."""
        cmd = command_from_sample(self.pattern.sample(0.0), PhaseName.DSP)
        for _ in range(20):  # converge the CoM correction
            targets = self._leg_targets(cmd, None)
            sol = self._solve_legs(cmd, targets)
            self.com_correction = self._match_com(cmd, targets.body, sol.q).correction
        return np.array(self._leg_targets(cmd, None).body), np.array(_QUAT_ID), sol.q

    @property
    def events(self) -> list[StepEvent]:
        return self.machine.ctx.events

    @property
    def phase(self) -> PhaseName:
        return self.machine.name

    @property
    def done_time(self) -> float:
        """The planned end of the walk (standing time included) [s]."""
        return float(self.pattern.timeline.t_end)

    # ------------------------------------------------------------------ cycle
    def step(self, s: SensorRecord) -> CommandRecord:
        """One control cycle: the stages of the module docstring, in order."""
        contact = self.contacts.update(s)
        cmd = self.machine.update(s.t, contact.state, self._feedback)
        for side in cmd.folded:  # a phase folded the foot's offset into the plan
            self.descent.touchdown(side, float(cmd.cog_pos[2]))
        est = self._estimate(s, cmd, contact)
        lowering = self._lower_swing(cmd, est)
        offsets = self._stabilize(s, cmd, contact, est, lowering)
        support = self._foot_support(s.t, cmd, contact, est, lowering)
        edge = self._edge_support(s, cmd, contact, est)
        offsets = self._foot_heights(cmd, est, contact, offsets, lowering)
        cmd = self._lower_body(cmd)
        targets = self._leg_targets(cmd, offsets)
        sol = self._solve_legs(cmd, targets)
        com = self._match_com(cmd, targets.body, sol.q)
        qd = self._feedforward(cmd, targets.body)
        # the state for the next cycle
        self.com_correction = com.correction
        self._q_last = sol.q
        self.joint_limit |= sol.limited
        self.limited_joints.update(sol.limited_joints)
        self._feedback = self._phase_feedback(
            est, lowering, support, self._leg_margins(cmd, targets), com.model_com,
            (float(cmd.zmp[0]), float(cmd.zmp[1])), edge,
        )
        self.telemetry = self._telemetry(cmd, contact, est, offsets, com, sol.limited)
        return CommandRecord(sol.q, qd)

    def _estimate(self, s: SensorRecord, cmd: Command, contact: Contact) -> Estimate:
        """State estimate anchored at the supporting feet.

        The feet under force control that are sensed on the ground anchor the base (a
        gliding swing foot in the air does not); if none is, the planned support does.
        """
        left = cmd.force_left and (contact.state[LEFT] or cmd.swing is not LEFT)
        right = cmd.force_right and (contact.state[RIGHT] or cmd.swing is not RIGHT)
        stance: str
        if left and right:
            stance = "both"
        elif left:
            stance = LEFT
        elif right:
            stance = RIGHT
        else:
            stance = "both" if cmd.swing is None else cmd.swing.other
        k0, k1, k2 = self.ankle
        l0, l1, l2 = cmd.foot_left.tolist()
        r0, r1, r2 = cmd.foot_right.tolist()
        anchor = {LEFT: (l0 + k0, l1 + k1, l2 + k2), RIGHT: (r0 + k0, r1 + k1, r2 + k2)}
        ground = 0.5 * (l2 + r2) if stance == "both" else (l2 if stance == LEFT else r2)
        return self.estimator.update(s, stance, anchor, ground_z=ground)

    def _lower_swing(self, cmd: Command, est: Estimate) -> SwingLowering | None:
        """Glide: the swing foot is lowered by the force control (:class:`SwingDescent`),
        no further than the leg reaches (its knee near the software limit)."""
        sw = cmd.swing
        if not cmd.lower_swing or sw is None:
            return None
        share = cmd.load_left if sw is LEFT else 1.0 - cmd.load_left
        at_reach = self._q_last[_KNEE[sw]] < self._knee_lo + REACH_MARGIN
        fz = est.fz_left if sw is LEFT else est.fz_right
        return SwingLowering(
            sw, self.descent.lower(sw, share * self.stabilizer.weight, fz, at_reach)
        )

    def _stabilize(
        self, s: SensorRecord, cmd: Command, contact: Contact, est: Estimate,
        lowering: SwingLowering | None,
    ) -> FootOffsets:
        """The stabilizer's foot offsets; a lowered swing foot is not force controlled and
        the stance foot is the only support."""
        load_left = cmd.load_left
        force = {LEFT: cmd.force_left, RIGHT: cmd.force_right}
        if lowering is not None:
            force[lowering.side] = False
            load_left = 0.0 if lowering.side is LEFT else 1.0
        cop_ref = self._cop_refs(s.t, cmd)
        fl, fr = cmd.foot_left.tolist(), cmd.foot_right.tolist()
        gyro = s.imu_gyro.tolist()
        return self.stabilizer.update(
            Inclination(
                math.radians(est.roll_deg), math.radians(est.pitch_deg), gyro[0], gyro[1]
            ),
            FootTask(
                force[LEFT], contact.state[LEFT], load_left, (fl[0], fl[1]),
                cop_ref[0], est.fz_left, est.cop_left,
            ),
            FootTask(
                force[RIGHT], contact.state[RIGHT], 1.0 - load_left, (fr[0], fr[1]),
                cop_ref[1], est.fz_right, est.cop_right,
            ),
        )  # fmt: skip

    def _foot_support(
        self, t: float, cmd: Command, contact: Contact, est: Estimate,
        lowering: SwingLowering | None,
    ) -> tuple[tuple[Side, FootSupport], ...]:
        """Partial footholds of the standing feet (:class:`FootSupportEstimator`)."""
        if self.foot_support is None:
            return ()
        refs = self._cop_refs(t, cmd)
        out = []
        for i, side in enumerate(SIDES):
            # the stance foot of an SSP (the DSP's, impact's and glide's CoPs are in
            # transition: a lag there is no edge)
            standing = cmd.phase == PhaseName.SSP and cmd.swing is side.other
            cop = est.cop_left if side is Side.LEFT else est.cop_right
            fz = est.fz_left if side is Side.LEFT else est.fz_right
            found = self.foot_support.update(
                side, standing and contact.state[side], fz, cop[0], refs[i][0],
                float(cmd.foot(side)[0]),
            )
            if found is not None:
                out.append((side, found))
        return tuple(out)

    def _edge_support(
        self, s: SensorRecord, cmd: Command, contact: Contact, est: Estimate
    ) -> tuple[tuple[Side, FootSupport], ...]:
        """The foot taking the load in a walking DSP, if its CoP stays ahead of its
        reference (its rear over an edge; :mod:`~eventwalk.phases.edge_hold`, eq. E1)
        while its heel segment's switch is closed (a foot still coming down onto its heel
        from its toe tip is not resting on its front part)."""
        if self.edge_support is None:
            return ()
        t = s.t
        heel = {LEFT: float(s.sole_left[0]), RIGHT: float(s.sole_right[0])}
        touch = self.cfg.events.contact_touch
        seg = self.pattern.timeline.segment_at(t)
        walking = (
            cmd.phase == PhaseName.DSP and cmd.force_left and cmd.force_right
            and 1 <= seg.step < self.pattern.timeline.n_steps
        )
        refs = self._cop_refs(t, cmd)
        out = []
        for i, side in enumerate(SIDES):
            taking = walking and seg.stance == side and heel[side] > touch
            cop = est.cop_left if side is Side.LEFT else est.cop_right
            fz = est.fz_left if side is Side.LEFT else est.fz_right
            found = self.edge_support.update(
                side, taking and contact.state[side], fz, cop[0], refs[i][0],
                float(cmd.foot(side)[0]),
            )
            if found is not None and found.lo > -self.robot.heel_back:  # rear unsupported
                out.append((side, found))
        return tuple(out)

    def _cop_refs(self, t: float, cmd: Command) -> tuple[XY, XY]:
        """Each foot's reference CoP: the ZMP, or in double support its end of the ramp."""
        zmp = cmd.zmp.tolist()
        if not (cmd.force_left and cmd.force_right) or cmd.phase != PhaseName.DSP:
            return (zmp[0], zmp[1]), (zmp[0], zmp[1])
        seg = self.pattern.timeline.segment_at(t)
        a0, a1 = seg.zmp0.tolist()
        b0, b1 = seg.zmp1.tolist()
        out: list[XY] = []
        for foot in (cmd.foot_left, cmd.foot_right):
            f0, f1, _ = foot.tolist()
            da = (a0 - f0) ** 2 + (a1 - f1) ** 2
            db = (b0 - f0) ** 2 + (b1 - f1) ** 2
            out.append((a0, a1) if da <= db else (b0, b1))
        return out[0], out[1]

    def _foot_heights(
        self, cmd: Command, est: Estimate, contact: Contact, offsets: FootOffsets,
        lowering: SwingLowering | None,
    ) -> FootOffsets:
        """The stabilizer's offsets plus the glide's lowering of the swing foot and, in the
        SSP, the swing foot's height from the encoders (:class:`SwingHeightFeedback`)."""
        dz = {LEFT: offsets.left.dz, RIGHT: offsets.right.dz}
        if lowering is not None:
            dz[lowering.side] += self.descent.foot_offset(lowering.side)
        sw = cmd.swing
        height = self.swing_height.update(
            sw if cmd.phase == PhaseName.SSP else None,
            (est.ankle_left, est.ankle_right),
            (cmd.foot_left, cmd.foot_right),
            touching=sw is not None and contact.touching[sw],
        )
        ol, orr = offsets
        return FootOffsets(
            FootOffset(ol.roll, ol.pitch, dz[LEFT] + height[0]),
            FootOffset(orr.roll, orr.pitch, dz[RIGHT] + height[1]),
        )

    def _lower_body(self, cmd: Command) -> Command:
        """The upper body's share of the glide's descent (:meth:`SwingDescent.body_offset`)."""
        body_dz = self.descent.body_offset(float(cmd.cog_pos[2]))
        if body_dz == 0.0:
            return cmd
        cog = cmd.cog_pos.copy()
        cog[2] += body_dz
        return cmd._replace(cog_pos=cog)

    def _leg_targets(self, cmd: Command, offsets: FootOffsets | None) -> LegTargets:
        """Body position ``x_b - offset + c`` (``c`` the CoM correction, :meth:`_match_com`)
        and the ankle poses: the feet's ground points raised by the ankle height, with the
        stabilizer's offsets (``None``: the pattern alone)."""
        c0, c1, c2 = self.com_correction
        g0, g1, g2 = cmd.cog_pos.tolist()
        b0, b1, b2 = self.body_offset
        body = (g0 - b0 + c0, g1 - b1 + c1, g2 - b2 + c2)
        k0, k1, k2 = self.ankle
        l0, l1, l2 = cmd.foot_left.tolist()
        r0, r1, r2 = cmd.foot_right.tolist()
        if offsets is None:
            return LegTargets(
                body, (l0 + k0, l1 + k1, l2 + k2), _EYE9, (r0 + k0, r1 + k1, r2 + k2), _EYE9
            )
        ol, orr = offsets.left, offsets.right
        return LegTargets(
            body,
            (l0 + k0, l1 + k1, l2 + k2 + ol.dz),
            rpy_to_rows(ol.roll, ol.pitch, 0.0),
            (r0 + k0, r1 + k1, r2 + k2 + orr.dz),
            rpy_to_rows(orr.roll, orr.pitch, 0.0),
        )

    def _solve_legs(self, cmd: Command, x: LegTargets) -> ik.IKResult:
        """The leg IK of the targets, with toe-off of a swing foot whose ankle would near its
        limit (:class:`~eventwalk.control.toe_off.ToeOff`)."""
        res = ik.solve(
            self.robot, x.body, _EYE9, x.ankle_left, x.rot_left, x.ankle_right, x.rot_right
        )
        sw = cmd.swing
        if sw is not None and cmd.phase == PhaseName.SSP and self._toe_off.needed(res, sw):
            res = self._toe_off.solve(
                res, sw, x.body, x.ankle_left, x.rot_left, x.ankle_right, x.rot_right
            )
        elif self.reach is not None:
            res = self._heel_lift(cmd, res, x)
        return res

    def _heel_lift(self, cmd: Command, res: ik.IKResult, x: LegTargets) -> ik.IKResult:
        """impact+glide+height: a supporting foot whose ankle runs out of range lifts its
        heel about the toe joint (the toe-off's IK): in a glide the stance foot, as the body
        sinks into it (the glide's ZMP is on the toe already); in a DSP the rear foot, still
        up on the step far behind the low body after a deep drop."""
        sw = cmd.swing
        if sw is not None and cmd.lower_swing:
            foot = sw.other
        elif cmd.phase == PhaseName.DSP:
            foot = LEFT if cmd.foot_left[0] < cmd.foot_right[0] else RIGHT
        else:
            return res
        if not self._toe_off.needed(res, foot):
            return res
        return self._toe_off.solve(
            res, foot, x.body, x.ankle_left, x.rot_left, x.ankle_right, x.rot_right
        )
        return res

    def _match_com(self, cmd: Command, body: Vec3, q: FloatArray) -> ComMatch:
        """The CoM correction ``c`` of the body position.

        The upper body's position is chosen so that the robot's whole-body centre of mass
        (computed with the controller's own kinematic model) is the three-mass model's
        (eq. 1), ``(m_b x_b + m_f (x_l + o) + m_f (x_r + o)) / (m_b + 2 m_f)``: ``c``
        integrates the CoM error of the previous cycles' solutions (one forward kinematics
        per cycle; at 1 kHz it converges within a few cycles and removes the error of
        lumping the thighs into the upper body).
        """
        m = self.masses
        mb, mf = m.m_body, m.m_foot
        tot = mb + 2.0 * mf
        o = m.foot_height  # the foot masses' height above the ground points
        c0, c1, c2 = cmd.cog_pos.tolist()
        l0, l1, l2 = cmd.foot_left.tolist()
        r0, r1, r2 = cmd.foot_right.tolist()
        mc = (
            (mb * c0 + mf * l0 + mf * r0) / tot,
            (mb * c1 + mf * l1 + mf * r1) / tot,
            (mb * c2 + mf * (l2 + o) + mf * (r2 + o)) / tot,
        )
        w0, w1, w2 = self.estimator.com(q, body, _QUAT_ID)
        k0, k1, k2 = self.com_correction
        gain = COM_CORRECTION_GAIN
        return ComMatch(
            mc, (k0 + gain * (mc[0] - w0), k1 + gain * (mc[1] - w1), k2 + gain * (mc[2] - w2))
        )

    def _feedforward(self, cmd: Command, body: Vec3) -> FloatArray:
        """The servos' velocity feedforward: the derivative of the *nominal* joint motion.

        The IK of the pattern without the stabilizer's offsets (same body), unfiltered, so
        the joints follow the pattern without lag; the stabilizer's small, fast corrections
        get no feedforward (differentiated, they would drive the damping loop). In a cycle
        in which a phase folded an offset into the plan (the nominal command jumps, the
        total does not) the previous feedforward is kept.
        """
        pattern = self._leg_targets(cmd, None)
        nominal = LegTargets(body, *pattern[1:])
        qn = self._solve_legs(cmd, nominal).q
        qn_prev = self._qn_prev
        if qn_prev is not None and not cmd.folded:
            self._qd = (qn - qn_prev) / self.dt
        self._qn_prev = qn
        return self._qd.copy()

    def _leg_margins(self, cmd: Command, x: LegTargets) -> LegMargins | None:
        """In a glide of ``impact+glide+height``: the swing leg's slack and the stance leg's
        room of this command (:func:`~eventwalk.planning.leg_reach.margins`; the hips of the
        upright body)."""
        sw = cmd.swing
        if self.reach is None or not cmd.lower_swing or sw is None:
            return None
        b0, b1, b2 = x.body
        p = self.robot
        half = 0.5 * p.hip_spacing
        hip = {s: (b0, b1 + s.sign * half, b2 - p.pelvis_to_hip) for s in SIDES}
        ankle = {Side.LEFT: x.ankle_left, Side.RIGHT: x.ankle_right}
        return margins(self.reach, hip[sw], ankle[sw], hip[sw.other], ankle[sw.other])

    def _phase_feedback(
        self, est: Estimate, lowering: SwingLowering | None,
        support: tuple[tuple[Side, FootSupport], ...] = (), leg: LegMargins | None = None,
        model_com: Vec3 | None = None, zmp_ref: tuple[float, float] | None = None,
        edge: tuple[tuple[Side, FootSupport], ...] = (),
    ) -> PhaseFeedback:
        """Where the feet are (ground points by the kinematics from the supporting foot),
        the latest lowering of each foot, the partial footholds, the legs' margins and the
        estimated CoM's error against the command's, for the phases of the next cycle."""
        ah = self.robot.ankle_height
        al, ar = est.ankle_left, est.ankle_right
        offset = self._feedback.swing_offset
        if lowering is not None:
            offset = {**offset, lowering.side: lowering.offset}
        com_error = None if model_com is None else (
            est.com[0] - model_com[0], est.com[1] - model_com[1])
        zx, zy = est.zmp
        zmp_error = None if zmp_ref is None or zx != zx else (zx - zmp_ref[0], zy - zmp_ref[1])
        return PhaseFeedback(
            {LEFT: (al[0], al[1], al[2] - ah), RIGHT: (ar[0], ar[1], ar[2] - ah)},
            offset,
            support,
            leg,
            com_error,
            zmp_error,
            edge,
        )

    def _telemetry(
        self, cmd: Command, contact: Contact, est: Estimate, offsets: FootOffsets,
        com: ComMatch, limited: bool,
    ) -> Telemetry:
        zr = cmd.zmp.tolist()
        fl, fr = cmd.foot_left.tolist(), cmd.foot_right.tolist()
        return Telemetry(
            est.t, cmd.phase, cmd.step, (zr[0], zr[1]), est.zmp, com.model_com, est.com,
            est.pitch_deg, est.roll_deg, contact.state[LEFT], contact.state[RIGHT],
            est.fz_left, est.fz_right, limited, est.cop_left, est.cop_right,
            (fl[0], fl[1], fl[2] + offsets.left.dz), (fr[0], fr[1], fr[2] + offsets.right.dz),
            est.ankle_left, est.ankle_right,
        )  # fmt: skip
