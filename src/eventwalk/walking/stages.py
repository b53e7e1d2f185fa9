"""The control cycle's stateless parts: the records the controller's stages pass on, and the
functions from records to records they are made of.

Nothing here keeps state or holds a model: the stages of
:class:`~eventwalk.walking.controller.WalkingController` that do (the estimator, the
stabilizer, the descent, the IK, the phase machine) call these with their own state as
arguments. Points are float tuples, rotations row-major 9-tuples (docs/architecture.md).
"""

from __future__ import annotations

import math
from typing import NamedTuple

from eventwalk.control.contact import Contact, sole_forces
from eventwalk.control.estimation import Estimate
from eventwalk.control.foot_support import FootSupport
from eventwalk.control.kinematics import Rows9, rpy_to_rows
from eventwalk.control.stabilizer import FootOffsets, FootTask, Inclination
from eventwalk.phases.base import Command, PhaseFeedback
from eventwalk.planning.leg_reach import LegMargins, LegReach, margins
from eventwalk.planning.three_mass import ThreeMassParams
from eventwalk.planning.timeline import Timeline
from eventwalk.records import SensorRecord
from eventwalk.robot.params import RobotParams
from eventwalk.types import LEFT, RIGHT, SIDES, PhaseName, Side
from eventwalk.walking.telemetry import Telemetry

Vec3 = tuple[float, float, float]
XY = tuple[float, float]
EYE9: Rows9 = (1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0)
QUAT_ID = (1.0, 0.0, 0.0, 0.0)
COM_CORRECTION_GAIN = 0.5
"""Share of the whole-body CoM error corrected per cycle by the IK's body position."""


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


def ankle_points(cmd: Command, ankle: Vec3) -> tuple[Vec3, Vec3]:
    """The planned ankle points ``(left, right)``: the feet's ground points plus ``ankle``
    (the ankle point's offset from the sole's ground point)."""
    k0, k1, k2 = ankle
    l0, l1, l2 = cmd.foot_left.tolist()
    r0, r1, r2 = cmd.foot_right.tolist()
    return (l0 + k0, l1 + k1, l2 + k2), (r0 + k0, r1 + k1, r2 + k2)


def estimate_anchor(
    cmd: Command, contact: Contact, ankle: Vec3
) -> tuple[str, dict[Side, Vec3], float]:
    """What the state estimate is anchored at: the supporting feet (``"both"`` or a
    ``Side``), the planned ankle points and the ground height under the support.

    The feet under force control that are sensed on the ground support (a gliding swing
    foot in the air does not); if none is, the planned support does.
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
    al, ar = ankle_points(cmd, ankle)
    l2, r2 = float(cmd.foot_left[2]), float(cmd.foot_right[2])
    ground = 0.5 * (l2 + r2) if stance == "both" else (l2 if stance == LEFT else r2)
    return stance, {LEFT: al, RIGHT: ar}, ground


def cop_refs(t: float, cmd: Command, timeline: Timeline) -> tuple[XY, XY]:
    """Each foot's reference CoP: the ZMP, or in double support its end of the ramp."""
    zmp = cmd.zmp.tolist()
    if not (cmd.force_left and cmd.force_right) or cmd.phase != PhaseName.DSP:
        return (zmp[0], zmp[1]), (zmp[0], zmp[1])
    seg = timeline.segment_at(t)
    a0, a1 = seg.zmp0.tolist()
    b0, b1 = seg.zmp1.tolist()
    out: list[XY] = []
    for foot in (cmd.foot_left, cmd.foot_right):
        f0, f1, _ = foot.tolist()
        da = (a0 - f0) ** 2 + (a1 - f1) ** 2
        db = (b0 - f0) ** 2 + (b1 - f1) ** 2
        out.append((a0, a1) if da <= db else (b0, b1))
    return out[0], out[1]


def stabilizer_tasks(
    s: SensorRecord, cmd: Command, contact: Contact, est: Estimate,
    lowering: SwingLowering | None, cop_ref: tuple[XY, XY],
) -> tuple[Inclination, FootTask, FootTask]:
    """The stabilizer's input: the measured inclination and each foot's task. A lowered
    swing foot is not force controlled and the stance foot is the only support."""
    load_left = cmd.load_left
    force = {LEFT: cmd.force_left, RIGHT: cmd.force_right}
    if lowering is not None:
        force[lowering.side] = False
        load_left = 0.0 if lowering.side is LEFT else 1.0
    fl, fr = cmd.foot_left.tolist(), cmd.foot_right.tolist()
    gyro = s.imu_gyro.tolist()
    return (
        Inclination(math.radians(est.roll_deg), math.radians(est.pitch_deg), gyro[0], gyro[1]),
        FootTask(
            force[LEFT], contact.state[LEFT], load_left, (fl[0], fl[1]),
            cop_ref[0], est.fz_left, est.cop_left, sole_forces(s.sole_left),
        ),
        FootTask(
            force[RIGHT], contact.state[RIGHT], 1.0 - load_left, (fr[0], fr[1]),
            cop_ref[1], est.fz_right, est.cop_right, sole_forces(s.sole_right),
        ),
    )  # fmt: skip


def leg_targets(cmd: Command, body_offset: Vec3, correction: Vec3, ankle: Vec3) -> LegTargets:
    """The pattern's targets: body position ``x_b - body_offset + c`` (``c`` the CoM
    ``correction``) and the ankle poses, the feet's ground points raised by ``ankle``, level
    (the feedforward's targets; :func:`offset_targets` adds the stabilizer's offsets)."""
    c0, c1, c2 = correction
    g0, g1, g2 = cmd.cog_pos.tolist()
    b0, b1, b2 = body_offset
    body = (g0 - b0 + c0, g1 - b1 + c1, g2 - b2 + c2)
    al, ar = ankle_points(cmd, ankle)
    return LegTargets(body, al, EYE9, ar, EYE9)


def offset_targets(x: LegTargets, offsets: FootOffsets) -> LegTargets:
    """The pattern's targets ``x`` with the stabilizer's offsets: each ankle raised by its
    ``dz``, each sole rolled and pitched (the same body position)."""
    al, ar = x.ankle_left, x.ankle_right
    ol, orr = offsets.left, offsets.right
    return LegTargets(
        x.body,
        (al[0], al[1], al[2] + ol.dz),
        rpy_to_rows(ol.roll, ol.pitch, 0.0),
        (ar[0], ar[1], ar[2] + orr.dz),
        rpy_to_rows(orr.roll, orr.pitch, 0.0),
    )


def heel_lift_foot(cmd: Command) -> Side | None:
    """impact+glide+height: the supporting foot that may lift its heel (about the toe
    joint) when its ankle runs out of range: in a glide the stance foot, as the body sinks
    into it (the glide's ZMP is on the toe already); in a DSP the rear foot, still up on
    the step far behind the low body after a deep drop; else none."""
    sw = cmd.swing
    if sw is not None and cmd.lower_swing:
        return sw.other
    if cmd.phase == PhaseName.DSP:
        return LEFT if cmd.foot_left[0] < cmd.foot_right[0] else RIGHT
    return None


def three_mass_com(masses: ThreeMassParams, cmd: Command) -> Vec3:
    """The three-mass model's CoM of the command (eq. 1):
    ``(m_b x_b + m_f (x_l + o) + m_f (x_r + o)) / (m_b + 2 m_f)``, ``o`` the foot masses'
    height above the ground points."""
    mb, mf = masses.m_body, masses.m_foot
    tot = mb + 2.0 * mf
    o = masses.foot_height
    c0, c1, c2 = cmd.cog_pos.tolist()
    l0, l1, l2 = cmd.foot_left.tolist()
    r0, r1, r2 = cmd.foot_right.tolist()
    return (
        (mb * c0 + mf * l0 + mf * r0) / tot,
        (mb * c1 + mf * l1 + mf * r1) / tot,
        (mb * c2 + mf * (l2 + o) + mf * (r2 + o)) / tot,
    )


def match_com(model_com: Vec3, robot_com: Vec3, correction: Vec3) -> ComMatch:
    """The CoM ``correction`` advanced by ``COM_CORRECTION_GAIN`` times the error of the
    robot's whole-body CoM against the model's."""
    w0, w1, w2 = robot_com
    k0, k1, k2 = correction
    mc = model_com
    gain = COM_CORRECTION_GAIN
    return ComMatch(
        mc, (k0 + gain * (mc[0] - w0), k1 + gain * (mc[1] - w1), k2 + gain * (mc[2] - w2))
    )


def leg_margins(
    reach: LegReach, robot: RobotParams, cmd: Command, x: LegTargets
) -> LegMargins | None:
    """In a glide: the swing leg's slack and the stance leg's room of this command
    (:func:`~eventwalk.planning.leg_reach.margins`; the hips of the upright body)."""
    sw = cmd.swing
    if not cmd.lower_swing or sw is None:
        return None
    b0, b1, b2 = x.body
    half = 0.5 * robot.hip_spacing
    hip = {s: (b0, b1 + s.sign * half, b2 - robot.pelvis_to_hip) for s in SIDES}
    ankle = {Side.LEFT: x.ankle_left, Side.RIGHT: x.ankle_right}
    return margins(reach, hip[sw], ankle[sw], hip[sw.other], ankle[sw.other])


def phase_feedback(
    est: Estimate, lowering: SwingLowering | None, previous: PhaseFeedback,
    ankle_height: float, support: tuple[tuple[Side, FootSupport], ...] = (),
    leg: LegMargins | None = None, model_com: Vec3 | None = None,
    zmp_ref: XY | None = None, edge: tuple[tuple[Side, FootSupport], ...] = (),
) -> PhaseFeedback:
    """Where the feet are (ground points by the kinematics from the supporting foot), the
    latest lowering of each foot (``previous``'s, updated), the partial footholds, the legs'
    margins and the estimated CoM's and measured ZMP's errors against the command's
    (``model_com``, ``zmp_ref``), for the phases of the next cycle."""
    ah = ankle_height
    al, ar = est.ankle_left, est.ankle_right
    offset = previous.swing_offset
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


def telemetry(
    cmd: Command, contact: Contact, est: Estimate, offsets: FootOffsets, com: ComMatch,
    limited: bool,
) -> Telemetry:
    """What the controller logs of this cycle."""
    zr = cmd.zmp.tolist()
    fl, fr = cmd.foot_left.tolist(), cmd.foot_right.tolist()
    return Telemetry(
        est.t, cmd.phase, cmd.step, (zr[0], zr[1]), est.zmp, com.model_com, est.com,
        est.pitch_deg, est.roll_deg, contact.state[LEFT], contact.state[RIGHT],
        est.fz_left, est.fz_right, limited, est.cop_left, est.cop_right,
        (fl[0], fl[1], fl[2] + offsets.left.dz), (fr[0], fr[1], fr[2] + offsets.right.dz),
        est.ankle_left, est.ankle_right,
    )  # fmt: skip
