"""The walking controller: sensors in, joint position commands out (paper Fig. 2).

One control cycle (1 ms) is a fixed list of stages, each taking and returning small typed
records (the cycle's state between cycles is the controller's, assigned only in
:meth:`WalkingController.step`)::

    SensorRecord -> contact            Contact         debounced contact per foot
                 -> phase machine      Command         DSP/SSP/impact/glide (pattern sample)
                 -> fold offsets                       a touchdown moved the plan to the foot
                 -> estimation         Estimate        IMU, kinematics, F/T -> ZMP, CoM
                 -> swing lowering     SwingLowering   the glide's force-controlled descent
                 -> stabilizer         FootOffsets     inclination (+ the DCM feedback's
                                                       ZMP shift), load split, admittance
                 -> foot support       FootSupport     partial footholds (beyond the paper)
                 -> foot heights       FootOffsets     + descent and swing-height feedback
                 -> body lowering      Command         the glide's share of the descent
                 -> leg targets        LegTargets      body and ankle poses (the pattern's,
                                                       then with the offsets)
                 -> leg IK             IKResult        closed form, toe-off
                 -> stance hold        Vec3, IKResult  a stance ankle at its limit holds the
                                                       body back (beyond the paper)
                 -> CoM matching       ComMatch        the body position's CoM correction
                 -> feedforward        FloatArray      nominal joint velocity
                 -> CommandRecord, Telemetry

The stages that keep state (the estimator, the stabilizer, the descent, the IK, the phase
machine) are the controller's; the records they pass and the stateless arithmetic between
them are :mod:`eventwalk.walking.stages`.

The controller never touches a simulator: it reads :class:`~eventwalk.records.SensorRecord`
and answers with :class:`~eventwalk.records.CommandRecord`. It uses MuJoCo only as a
kinematics library on its own copy of the robot model (inside the estimator).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from eventwalk.config import RunConfig
from eventwalk.control import ik
from eventwalk.control.contact import Contact, ContactDetector
from eventwalk.control.dcm_feedback import DcmFeedback
from eventwalk.control.estimation import Estimate, StateEstimator
from eventwalk.control.foot_inertia import FootInertia
from eventwalk.control.foot_support import FootSupport, FootSupportEstimator
from eventwalk.control.lumping import lump_three_mass
from eventwalk.control.stabilizer import (
    Conform,
    FootOffset,
    FootOffsets,
    Stabilizer,
)
from eventwalk.control.stance_hold import StanceHold
from eventwalk.control.swing_descent import SwingDescent
from eventwalk.control.swing_height import SwingHeightFeedback
from eventwalk.control.toe_off import ToeOff
from eventwalk.phases.base import Command, PhaseFeedback, StepEvent
from eventwalk.phases.common import command_from_sample
from eventwalk.phases.machine import PhaseMachine
from eventwalk.planning.footsteps import plan_straight
from eventwalk.planning.height_plan import HeightPlan
from eventwalk.planning.leg_reach import REACH_MARGIN, LegReach
from eventwalk.planning.pattern import PatternGenerator
from eventwalk.records import CommandRecord, SensorRecord
from eventwalk.robot.params import JOINT_NAMES
from eventwalk.types import LEFT, RIGHT, SIDES, FloatArray, PhaseName, Side
from eventwalk.walking.stages import (
    EYE9,
    QUAT_ID,
    ComMatch,
    LegTargets,
    SwingLowering,
    Vec3,
    cop_refs,
    estimate_anchor,
    heel_lift_foot,
    leg_margins,
    leg_targets,
    match_com,
    offset_targets,
    phase_feedback,
    stabilizer_tasks,
    telemetry,
    three_mass_com,
)
from eventwalk.walking.telemetry import Telemetry

_EYE = np.eye(3)
HEEL_LIFT = math.radians(8.0)
"""impact+glide+height: the stance heel may lift this far in a glide (the legs' reach counts
the ankle's range this much wider)."""
HEEL_LIFT_ITERATIONS = 12
"""impact+glide+height: toe-off iterations (a foot far behind the low body needs more)."""
_KNEE = {s: JOINT_NAMES.index(f"{s}_knee") for s in SIDES}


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
        self.contacts = ContactDetector(
            cfg.events,
            FootInertia(p, self.estimator.model, self.dt)
            if cfg.events.ft_inertia and cfg.impact_enabled else None,
        )  # beyond the paper: eq. F1, event-based modes
        # the swing foot's yield on an early touch is an early-contact response: not in
        # the clock-timed ``normal`` mode, whose swing foot is purely position controlled
        ev = cfg.events
        self.stabilizer = Stabilizer(
            cfg.control, float(self.estimator.model.body_mass.sum()), self.dt,
            swing_yield=cfg.impact_enabled,
            conform=Conform(
                ev.conform_tau, ev.conform_gain_roll, ev.conform_cop_error, ev.conform_load,
                ev.conform_share, 0.5 * p.sole_width - ev.conform_edge_band,
                ev.conform_edge_speed, ev.conform_pitch_error, ev.conform_pitch_speed,
                ev.conform_pitch_max, ev.contact_touch,
            ) if ev.ankle_conform and cfg.impact_enabled else None,
        )  # fmt: skip  (beyond the paper: a foot on tilted support keeps its tilt, A1-A4)
        self.foot_support = (
            FootSupportEstimator(ev, p, self.stabilizer.weight, self.dt)
            if ev.partial_foothold and cfg.impact_enabled else None
        )  # beyond the paper: partial footholds (event-based modes)
        self.edge_support = (
            FootSupportEstimator(ev, p, self.stabilizer.weight, self.dt, edge=True)
            if ev.edge_hold and cfg.impact_enabled else None
        )  # beyond the paper: a foot resting on its front part in a DSP (phases/edge_hold.py)
        self.dcm = (
            DcmFeedback(ev, gait.cog_height, self.dt)
            if ev.dcm_feedback and cfg.impact_enabled else None
        )  # beyond the paper: the ZMP follows the measured DCM (eqs. X1-X3)
        self._toe_off = ToeOff(p) if self.reach is None else ToeOff(p, HEEL_LIFT_ITERATIONS)
        self._knee_lo = p.software_range("l_knee")[0]
        self._reach_lift = ev.heel_lift and cfg.impact_enabled and self.reach is None
        """Beyond the paper: eq. (H1)'s heel lift (the height mode has its own)."""
        self._stance_hold = (
            StanceHold(p) if ev.stance_hold and cfg.impact_enabled else None
        )
        """Beyond the paper: a stance ankle at its limit holds the body back (eq. H2)."""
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
            targets = self._leg_targets(cmd)
            sol = self._solve_legs(cmd, targets)
            self.com_correction = self._match_com(cmd, targets.body, sol.q).correction
        return np.array(self._leg_targets(cmd).body), np.array(QUAT_ID), sol.q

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
        nominal = self._leg_targets(cmd)
        targets = offset_targets(nominal, offsets)
        body, sol = self._hold_stance(cmd, targets, self._solve_legs(cmd, targets))
        com = self._match_com(cmd, body, sol.q)
        qd = self._feedforward(cmd, nominal)
        # the state for the next cycle (a held body keeps the correction: eq. H2)
        self.com_correction = com.correction if body == targets.body else self.com_correction
        self._q_last = sol.q
        self.joint_limit |= sol.limited
        self.limited_joints.update(sol.limited_joints)
        leg = None if self.reach is None else leg_margins(self.reach, self.robot, cmd, targets)
        self._feedback = phase_feedback(
            est, lowering, self._feedback, self.robot.ankle_height, support, leg, com.model_com,
            (float(cmd.zmp[0]), float(cmd.zmp[1])), edge,
        )
        self.telemetry = telemetry(cmd, contact, est, offsets, com, sol.limited)
        return CommandRecord(sol.q, qd)

    def _estimate(self, s: SensorRecord, cmd: Command, contact: Contact) -> Estimate:
        """State estimate anchored at the supporting feet (:func:`stages.estimate_anchor`)."""
        stance, anchor, ground = estimate_anchor(cmd, contact, self.ankle)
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
        """The stabilizer's foot offsets (its tasks: :func:`stages.stabilizer_tasks`)."""
        cop_ref = cop_refs(s.t, cmd, self.pattern.timeline)
        tasks = stabilizer_tasks(s, cmd, contact, est, lowering, cop_ref)
        if self.dcm is None:
            return self.stabilizer.update(*tasks)
        return self.stabilizer.update(*tasks, self.dcm.update(self._feedback.com_error))

    def _foot_support(
        self, t: float, cmd: Command, contact: Contact, est: Estimate,
        lowering: SwingLowering | None,
    ) -> tuple[tuple[Side, FootSupport], ...]:
        """Partial footholds of the standing feet (:class:`FootSupportEstimator`)."""
        if self.foot_support is None:
            return ()
        # the stance foot of an SSP (the DSP's, impact's and glide's CoPs are in
        # transition: a lag there is no edge)
        watched = {side: cmd.phase == PhaseName.SSP and cmd.swing is side.other
                   for side in SIDES}
        return self._watch_soles(self.foot_support, t, cmd, contact, est, watched)

    def _edge_support(
        self, s: SensorRecord, cmd: Command, contact: Contact, est: Estimate
    ) -> tuple[tuple[Side, FootSupport], ...]:
        """The foot taking the load in a walking DSP, if its CoP stays ahead of its
        reference (its rear over an edge; :mod:`~eventwalk.phases.edge_hold`, eq. E1)
        while its heel segment's switch is closed (a foot still coming down onto its heel
        from its toe tip is not resting on its front part)."""
        if self.edge_support is None:
            return ()
        heel = {LEFT: float(s.sole_left[0]), RIGHT: float(s.sole_right[0])}
        touch = self.cfg.events.contact_touch
        seg = self.pattern.timeline.segment_at(s.t)
        walking = (
            cmd.phase == PhaseName.DSP and cmd.force_left and cmd.force_right
            and 1 <= seg.step < self.pattern.timeline.n_steps
        )
        watched = {side: walking and seg.stance == side and heel[side] > touch
                   for side in SIDES}
        found = self._watch_soles(self.edge_support, s.t, cmd, contact, est, watched)
        back = -self.robot.heel_back
        return tuple((side, f) for side, f in found if f.lo > back)  # rear unsupported

    def _watch_soles(
        self, watcher: FootSupportEstimator, t: float, cmd: Command, contact: Contact,
        est: Estimate, watched: dict[Side, bool],
    ) -> tuple[tuple[Side, FootSupport], ...]:
        """Feed each foot's CoP and its reference to ``watcher`` (watched while in contact
        and ``watched[side]``); the feet it reports."""
        refs = cop_refs(t, cmd, self.pattern.timeline)
        out = []
        for i, side in enumerate(SIDES):
            cop = est.cop_left if side is Side.LEFT else est.cop_right
            fz = est.fz_left if side is Side.LEFT else est.fz_right
            found = watcher.update(
                side, watched[side] and contact.state[side], fz, cop[0], refs[i][0],
                float(cmd.foot(side)[0]),
            )
            if found is not None:
                out.append((side, found))
        return tuple(out)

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

    def _leg_targets(self, cmd: Command) -> LegTargets:
        """The pattern's IK targets (:func:`stages.leg_targets`) with this cycle's CoM
        correction (``step`` adds the offsets: :func:`stages.offset_targets`)."""
        return leg_targets(cmd, self.body_offset, self.com_correction, self.ankle)

    def _solve_legs(self, cmd: Command, x: LegTargets) -> ik.IKResult:
        """The leg IK of the targets, with toe-off of a swing foot whose ankle would near its
        limit (:class:`~eventwalk.control.toe_off.ToeOff`)."""
        res = ik.solve(
            self.robot, x.body, EYE9, x.ankle_left, x.rot_left, x.ankle_right, x.rot_right
        )
        sw = cmd.swing
        if sw is not None and cmd.phase == PhaseName.SSP and self._lift_needed(res, sw):
            res = self._lift(res, sw, x)
        elif self.reach is not None or self._reach_lift:
            res = self._heel_lift(cmd, res, x)
        return res

    def _hold_stance(
        self, cmd: Command, x: LegTargets, res: ik.IKResult
    ) -> tuple[Vec3, ik.IKResult]:
        """The body and the leg IK (``res``: of ``x``) with, in single support, the body held
        back as far as the stance ankle needs (eq. H2,
        :class:`~eventwalk.control.stance_hold.StanceHold`)."""
        sw = cmd.swing
        if self._stance_hold is None or sw is None or not self._stance_hold.clipped(res, sw.other):
            return x.body, res
        b0, b1, b2 = x.body

        def held(s: float) -> ik.IKResult:
            return self._solve_legs(cmd, x._replace(body=(b0 - s, b1, b2)))

        s, res = self._stance_hold.solve(held, res, sw.other)
        return (b0 - s, b1, b2), res

    def _lift_needed(self, res: ik.IKResult, foot: Side) -> bool:
        """``foot``'s ankle nears its limit, or (``events.heel_lift``) its leg its reach."""
        return self._toe_off.needed(res, foot) or (
            self._reach_lift and self._toe_off.needs_reach(res, foot)
        )

    def _lift(self, res: ik.IKResult, foot: Side, x: LegTargets) -> ik.IKResult:
        """The toe-off's IK of ``foot``: by eq. (H1)'s pitch at least with
        ``events.heel_lift``."""
        theta0 = 0.0
        if self._reach_lift and self._toe_off.needs_reach(res, foot):
            theta0 = self._toe_off.reach_pitch(
                foot, x.body, x.ankle_left if foot is LEFT else x.ankle_right
            )
            if theta0 <= 0.0 and not self._toe_off.needed(res, foot):
                return res
        return self._toe_off.solve(
            res, foot, x.body, x.ankle_left, x.rot_left, x.ankle_right, x.rot_right, theta0
        )

    def _heel_lift(self, cmd: Command, res: ik.IKResult, x: LegTargets) -> ik.IKResult:
        """The toe-off's IK for a supporting foot (:func:`stages.heel_lift_foot`) whose ankle
        runs out of range or, with ``events.heel_lift``, whose leg runs out of reach
        (eq. H1)."""
        foot = heel_lift_foot(cmd)
        if foot is None or not self._lift_needed(res, foot):
            return res
        return self._lift(res, foot, x)

    def _match_com(self, cmd: Command, body: Vec3, q: FloatArray) -> ComMatch:
        """The CoM correction ``c`` of the body position.

        The upper body's position is chosen so that the robot's whole-body centre of mass
        (computed with the controller's own kinematic model) is the three-mass model's
        (eq. 1), ``(m_b x_b + m_f (x_l + o) + m_f (x_r + o)) / (m_b + 2 m_f)``: ``c``
        integrates the CoM error of the previous cycles' solutions (one forward kinematics
        per cycle; at 1 kHz it converges within a few cycles and removes the error of
        lumping the thighs into the upper body).
        """
        robot_com = self.estimator.com(q, body, QUAT_ID)
        return match_com(three_mass_com(self.masses, cmd), robot_com, self.com_correction)

    def _feedforward(self, cmd: Command, nominal: LegTargets) -> FloatArray:
        """The servos' velocity feedforward: the derivative of the *nominal* joint motion.

        The IK of the pattern's targets ``nominal`` (without the stabilizer's offsets, the
        same body), unfiltered, so the joints follow the pattern without lag; the
        stabilizer's small, fast corrections get no feedforward (differentiated, they would
        drive the damping loop). In a cycle in which a phase folded an offset into the plan
        (the nominal command jumps, the total does not) the previous feedforward is kept.
        """
        qn = self._solve_legs(cmd, nominal).q
        qn_prev = self._qn_prev
        if qn_prev is not None and not cmd.folded:
            self._qd = (qn - qn_prev) / self.dt
        self._qn_prev = qn
        return self._qd.copy()
