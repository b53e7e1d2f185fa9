"""The walking controller on scripted sensor streams (no simulator).

The stream is the robot standing still in its initial pose, upright, with the load on the
feet that the plan expects: both feet in double support, the stance foot alone in single
support. A test then changes one thing (a tilted IMU, a swing foot that touches early or
late) and checks what the controller's stages make of it.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from eventwalk.config import GaitConfig, RunConfig
from eventwalk.control.kinematics import matrix_to_quat, rpy_to_matrix
from eventwalk.control.toe_off import ToeOff
from eventwalk.phases.base import Command
from eventwalk.planning.segment import Segment
from eventwalk.records import CommandRecord, SensorRecord, Wrench
from eventwalk.robot.params import JOINT_NAMES, RobotParams
from eventwalk.types import GRAVITY, PhaseName, Side
from eventwalk.walking.controller import WalkingController
from eventwalk.walking.telemetry import Telemetry

GAIT = dataclasses.replace(GaitConfig(), n_steps=2, stand_time=0.5)
DT = 0.001


def controller(mode: str = "impact+glide") -> WalkingController:
    return WalkingController(RunConfig(mode=mode, gait=GAIT))


def record(
    t: float,
    q: np.ndarray,
    load: dict[Side, float],
    imu_rpy: tuple[float, float, float] = (0.0, 0.0, 0.0),
) -> SensorRecord:
    """The sensors of the robot at rest: ``load`` [N] on each foot, its CoP under the
    sensor (no torque), the sole switches pressed when loaded."""

    def ft(side: Side) -> Wrench:
        return Wrench(np.array([0.0, 0.0, load[side]]), np.zeros(3))

    def sole(side: Side) -> np.ndarray:
        return np.full(2, 0.5 * load[side])

    return SensorRecord(
        t, q.copy(), np.zeros(24), matrix_to_quat(rpy_to_matrix(*imu_rpy)), np.zeros(3),
        np.array([0.0, 0.0, GRAVITY]), ft(Side.LEFT), ft(Side.RIGHT), sole(Side.LEFT),
        sole(Side.RIGHT),
    )  # fmt: skip


def planned_load(seg: Segment, weight: float) -> dict[Side, float]:
    """The load the plan expects: both feet in a DSP, the stance foot in an SSP."""
    if seg.kind == "DSP":
        return {Side.LEFT: 0.5 * weight, Side.RIGHT: 0.5 * weight}
    stance = Side(seg.stance)
    return {stance: weight, stance.other: 0.0}


def run(
    ctl: WalkingController, t_end: float, load_at=None, imu_rpy=(0.0, 0.0, 0.0)
) -> tuple[list[CommandRecord], list[Telemetry]]:
    """Feed the scripted stream until ``t_end``; ``load_at(t, seg)`` overrides the loads."""
    weight = ctl.stabilizer.weight
    _, _, q0 = ctl.initial_pose()
    tl = ctl.pattern.timeline
    cmds, tels = [], []
    for i in range(int(round(t_end / DT))):
        t = i * DT
        seg = tl.segment_at(t)
        load = planned_load(seg, weight) if load_at is None else load_at(t, seg)
        cmds.append(ctl.step(record(t, q0, load, imu_rpy)))
        assert ctl.telemetry is not None
        tels.append(ctl.telemetry)
    return cmds, tels


def first_ssp(ctl: WalkingController) -> tuple[int, Side, float, float]:
    """The first SSP's step, swing foot and planned window (before events move it)."""
    seg = next(s for s in ctl.pattern.timeline.segments if s.kind == "SSP")
    assert seg.swing is not None
    return seg.step, seg.swing, seg.t0, seg.t1


def test_standing_stream_gives_finite_commands_near_the_initial_pose() -> None:
    ctl = controller()
    _, _, q0 = ctl.initial_pose()
    cmds, tels = run(ctl, 0.3)
    assert all(np.isfinite(c.q_des).all() and np.isfinite(c.qd_des).all() for c in cmds)
    assert cmds[0].qd_des is not None and not cmds[0].qd_des.any()  # no feedforward yet
    assert np.abs(cmds[-1].q_des - q0).max() < 0.05  # the initial DSP moves little
    tel = tels[-1]
    assert tel.phase == PhaseName.DSP and tel.contact_left and tel.contact_right
    assert not ctl.joint_limit
    # measured: both feet carry their half, the CoPs under the sensors, the ZMP between
    w = ctl.stabilizer.weight
    assert tel.fz_left > 0.5 * w and tel.fz_right > 0.5 * w  # the foot weight added back
    assert tel.zmp[1] == pytest.approx(0.5 * (tel.cop_left[1] + tel.cop_right[1]), abs=1e-9)
    assert tel.cop_left[1] > 0.0 > tel.cop_right[1]
    # the commanded ground points are the plan's plus the stabilizer's small offsets
    assert abs(tel.foot_ref_left[2]) < 0.01 and abs(tel.foot_ref_right[2]) < 0.01
    # the kinematics from the supporting feet puts the feet on the ground
    assert tel.ankle_left[2] == pytest.approx(ctl.robot.ankle_height, abs=1e-6)


def test_same_stream_same_commands() -> None:
    a, _ = run(controller(), 0.2)
    b, _ = run(controller(), 0.2)
    for x, y in zip(a, b, strict=True):
        np.testing.assert_array_equal(x.q_des, y.q_des)
        np.testing.assert_array_equal(x.qd_des, y.qd_des)


def test_a_forward_tilt_is_seen_and_answered() -> None:
    level, _ = run(controller(), 0.1)
    tilted, tels = run(controller(), 0.1, imu_rpy=(0.0, math.radians(2.0), 0.0))
    assert tels[-1].pitch_deg == pytest.approx(2.0, abs=1e-9)
    assert tels[-1].roll_deg == pytest.approx(0.0, abs=1e-9)
    # the inclination control changes the foot poses: the ankle joints differ
    assert np.abs(tilted[-1].q_des - level[-1].q_des).max() > 1e-4


def test_a_foot_without_load_loses_contact_after_the_debounce() -> None:
    ctl = controller()
    debounce = ctl.cfg.events.contact_debounce
    w = ctl.stabilizer.weight

    def load_at(t: float, seg: Segment) -> dict[Side, float]:
        return {Side.LEFT: w, Side.RIGHT: 0.0 if t >= 0.1 else 0.5 * w}

    _, tels = run(ctl, 0.1 + (debounce + 1) * DT, load_at)
    i = int(round(0.1 / DT))
    assert tels[i - 1].contact_right
    assert tels[i + debounce - 2].contact_right  # not yet: debounced
    assert not tels[-1].contact_right and tels[-1].contact_left


@pytest.mark.parametrize("mode", ["normal", "impact+glide"])
def test_a_late_touchdown_starts_the_glide_only_with_the_glide_mode(mode: str) -> None:
    ctl = controller(mode)
    step, swing, t0, t1 = first_ssp(ctl)
    late = 0.05  # the swing foot finds the ground 50 ms after the planned touchdown
    w = ctl.stabilizer.weight

    def load_at(t: float, seg: Segment) -> dict[Side, float]:
        if t < t0:
            return planned_load(seg, w)
        if t < t1 + late:
            return {swing: 0.0, swing.other: w}
        return {Side.LEFT: 0.5 * w, Side.RIGHT: 0.5 * w}

    _, tels = run(ctl, t1 + late + 0.05, load_at)
    phases = {tel.phase for tel in tels if t1 + 0.01 < tel.t < t1 + late}
    if mode == "impact+glide":
        assert phases == {PhaseName.GLIDE}
        (event,) = [e for e in ctl.events if e.step == step]
        assert event.kind == "late" and event.glide_s == pytest.approx(late, abs=0.01)
        # the glide lowers the swing foot below the plan by the force control
        gliding = [tel for tel in tels if tel.phase == PhaseName.GLIDE]
        ref = (lambda tel: tel.foot_ref_left) if swing is Side.LEFT else (
            lambda tel: tel.foot_ref_right
        )
        assert ref(gliding[-1])[2] < ref(gliding[0])[2]
    else:
        assert PhaseName.GLIDE not in phases
    assert tels[-1].phase == PhaseName.DSP


def test_an_early_touchdown_starts_the_impact_phase() -> None:
    ctl = controller("impact")
    step, swing, t0, t1 = first_ssp(ctl)
    w = ctl.stabilizer.weight
    t_touch = t0 + 0.6 * (t1 - t0)  # after the lift-off share

    def load_at(t: float, seg: Segment) -> dict[Side, float]:
        if t < t0:
            return planned_load(seg, w)
        return {swing: 200.0 if t >= t_touch else 0.0, swing.other: w}

    _, tels = run(ctl, t1 - 0.01, load_at)
    assert {tel.phase for tel in tels if tel.t > t_touch + 0.01} == {PhaseName.IMPACT}
    (event,) = [e for e in ctl.events if e.step == step]
    assert event.kind == "early"


def _side_loaded_stream(ctl: WalkingController, t_end: float) -> float:
    """The first SSP's stance foot carries the weight with its CoP 5 cm outwards (a sole
    across a tile's edge, only its outer part supported): its admittance roll at t_end."""
    weight = ctl.stabilizer.weight
    _, _, q0 = ctl.initial_pose()
    tl = ctl.pattern.timeline
    _, swing, _, _ = first_ssp(ctl)
    stance = swing.other
    out = 0.05 if stance is Side.LEFT else -0.05
    for i in range(int(round(t_end / DT))):
        t = i * DT
        seg = tl.segment_at(t)
        rec = record(t, q0, planned_load(seg, weight))
        if seg.kind == "SSP":  # tau_x = y_cop * f_z about the sensor: the CoP moved out
            ft = Wrench(np.array([0.0, 0.0, weight]), np.array([out * weight, 0.0, 0.0]))
            rec = rec._replace(**{"ft_left" if stance is Side.LEFT else "ft_right": ft})
        ctl.step(rec)
    return abs(ctl.stabilizer.rot[stance][0])


@pytest.mark.parametrize("mode", ["normal", "impact+glide"])
def test_a_side_loaded_stance_foot_keeps_its_tilt_in_the_event_modes(mode: str) -> None:
    # eqs. (A1, A2) of control/foot_admittance.py: held in the event-based modes only; the
    # paper's law (switch off, or the clock-timed mode) settles at K_T tau dT
    _, _, t0, t1 = first_ssp(controller(mode))
    t_end = t0 + 0.6 * (t1 - t0)

    def roll(conform: bool) -> float:
        ev = dataclasses.replace(RunConfig().events, ankle_conform=conform)
        cfg = RunConfig(mode=mode, gait=GAIT, events=ev)
        return _side_loaded_stream(WalkingController(cfg), t_end)

    on, off = roll(True), roll(False)
    assert off > 0.0
    if mode == "normal":
        assert on == off
    else:
        assert on > 2.0 * off


def _rear_foot_out_of_reach(mode: str, heel_lift: bool) -> tuple[float, float, bool]:
    """The leg IK of a DSP whose rear (left) foot is 5 cm below and 30 cm behind a high
    body over the front foot: the left knee, the left toe and whether a joint was clipped."""
    ev = dataclasses.replace(RunConfig().events, heel_lift=heel_lift)
    ctl = WalkingController(RunConfig(mode=mode, gait=GAIT, events=ev))
    cmd = Command(
        PhaseName.DSP, 1, np.array([0.15, 0.0]), np.array([0.15, 0.0, 1.05]), np.zeros(3),
        np.zeros(3), np.array([-0.15, 0.095, -0.05]), np.array([0.15, -0.095, 0.0]), 0.2,
        True, True,
    )  # fmt: skip
    sol = ctl._solve_legs(cmd, ctl._leg_targets(cmd))
    names = list(JOINT_NAMES)
    return float(sol.q[names.index("l_knee")]), float(sol.q[names.index("l_toe")]), sol.limited


@pytest.mark.parametrize("mode", ["normal", "impact", "impact+glide"])
def test_a_rear_leg_out_of_reach_lifts_its_heel_in_the_event_modes(mode: str) -> None:
    # eq. (H1) of control/toe_off.py (events.heel_lift): in a DSP the rear foot stands on
    # its toe instead of locking its knee at the software limit; not in the paper's
    # controller (switch off) nor in the clock-timed mode
    knee_lo = RobotParams().software_range("l_knee")[0]
    knee, toe, limited = _rear_foot_out_of_reach(mode, True)
    off = _rear_foot_out_of_reach(mode, False)
    assert off[2] and off[0] == pytest.approx(knee_lo) and off[1] == 0.0
    if mode == "normal":
        assert (knee, toe, limited) == off
    else:
        assert not limited and toe < -0.05
        assert knee == pytest.approx(ToeOff(RobotParams()).knee_min, abs=1e-3)


def _stance_ahead(mode: str, stance_hold: bool) -> tuple[float, float, bool]:
    """The leg IK of an SSP on the right foot whose CoG the plan puts 12 cm ahead of it and
    low (the stance ankle past its dorsiflexion limit): the body's shift along x, the right
    ankle's pitch and whether a joint was clipped."""
    ev = dataclasses.replace(RunConfig().events, stance_hold=stance_hold)
    ctl = WalkingController(RunConfig(mode=mode, gait=GAIT, events=ev))
    cmd = Command(
        PhaseName.SSP, 1, np.array([0.0, -0.095]), np.array([0.12, 0.0, 0.90]), np.zeros(3),
        np.zeros(3), np.array([0.45, 0.095, 0.08]), np.array([0.0, -0.095, 0.0]), 0.0,
        False, True, Side.LEFT,
    )  # fmt: skip
    targets = ctl._leg_targets(cmd)
    body, sol = ctl._hold_stance(cmd, targets, ctl._solve_legs(cmd, targets))
    assert body[1:] == targets.body[1:]
    return body[0] - targets.body[0], float(sol.q[JOINT_NAMES.index("r_ankle_pitch")]), sol.limited


@pytest.mark.parametrize("mode", ["normal", "impact", "impact+glide"])
def test_a_stance_ankle_at_its_limit_holds_the_body_back_in_the_event_modes(mode: str) -> None:
    # eq. (H2) of control/stance_hold.py (events.stance_hold): the body's target moves back
    # instead of the stance ankle being clipped; not with the switch off, nor in the
    # clock-timed mode
    clip = RobotParams().software_range("r_ankle_pitch")[0]
    off = _stance_ahead(mode, False)
    assert off == (0.0, pytest.approx(clip), True)
    shift, ankle, limited = _stance_ahead(mode, True)
    if mode == "normal":
        assert (shift, ankle, limited) == off
    else:
        assert -0.15 < shift < -0.01 and not limited
        assert ankle == pytest.approx(clip, abs=0.003) and ankle > clip


def _stage_of(ctl: WalkingController, switch: str) -> object:
    """The stage that ``events.<switch>`` adds to the controller (``None``: not built)."""
    return ctl.contacts.inertia if switch == "ft_inertia" else ctl.dcm


@pytest.mark.parametrize("switch", ["ft_inertia", "dcm_feedback"])
@pytest.mark.parametrize(("mode", "on", "built"), [
    ("impact+glide", True, True), ("impact", True, True), ("normal", True, False),
    ("impact+glide", False, False), ("impact+glide+height", True, True),
])  # fmt: skip
def test_the_switches_of_a_stage_act_in_the_event_modes_only(
    switch: str, mode: str, on: bool, built: bool
) -> None:
    # eq. (F1) of control/foot_inertia.py (events.ft_inertia, in the contact test) and
    # eqs. (X1-X3) of control/dcm_feedback.py (events.dcm_feedback, in the stabilizer):
    # stages of the event-based modes; the clock-timed mode is the paper's
    ev = dataclasses.replace(RunConfig().events, **{switch: on})
    ctl = WalkingController(RunConfig(mode=mode, gait=GAIT, events=ev))
    assert (_stage_of(ctl, switch) is not None) is built
