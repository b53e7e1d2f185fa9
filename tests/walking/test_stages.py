"""The controller's stateless stage functions (walking/stages.py), on hand-made records."""

from __future__ import annotations

import numpy as np
import pytest

from eventwalk.control.contact import Contact
from eventwalk.control.stabilizer import FootOffset, FootOffsets
from eventwalk.phases.base import Command
from eventwalk.planning.three_mass import ThreeMassParams
from eventwalk.types import LEFT, RIGHT, PhaseName, Side
from eventwalk.walking.stages import (
    COM_CORRECTION_GAIN,
    EYE9,
    ankle_points,
    estimate_anchor,
    heel_lift_foot,
    leg_targets,
    match_com,
    offset_targets,
    three_mass_com,
)

ANKLE = (0.01, 0.0, 0.1)


def command(
    phase: PhaseName = PhaseName.SSP, swing: Side | None = RIGHT, force: tuple[bool, bool] =
    (True, False), lower_swing: bool = False, left_x: float = 0.0, right_x: float = 0.3,
) -> Command:
    return Command(
        phase, 1, np.array([0.05, 0.1]), np.array([0.1, 0.0, 0.9]), np.zeros(3), np.zeros(3),
        np.array([left_x, 0.1, 0.02]), np.array([right_x, -0.1, 0.04]), 1.0, force[0],
        force[1], swing, lower_swing,
    )  # fmt: skip


def contact(left: bool, right: bool) -> Contact:
    return Contact({LEFT: left, RIGHT: right}, {LEFT: left, RIGHT: right})


def test_ankle_points_raise_the_ground_points() -> None:
    al, ar = ankle_points(command(), ANKLE)
    assert al == pytest.approx((0.01, 0.1, 0.12))
    assert ar == pytest.approx((0.31, -0.1, 0.14))


def test_the_estimate_is_anchored_at_the_force_controlled_feet_on_the_ground() -> None:
    # SSP, left stance: the left foot alone, the ground under it
    stance, anchor, ground = estimate_anchor(command(), contact(True, False), ANKLE)
    assert stance == LEFT and ground == pytest.approx(0.02)
    assert anchor[RIGHT] == pytest.approx((0.31, -0.1, 0.14))
    # both under force control, both down: both, the mean ground height
    stance, _, ground = estimate_anchor(
        command(PhaseName.DSP, None, (True, True)), contact(True, True), ANKLE
    )
    assert stance == "both" and ground == pytest.approx(0.03)
    # a gliding swing foot (force controlled) in the air does not anchor
    stance, _, _ = estimate_anchor(command(force=(True, True)), contact(True, False), ANKLE)
    assert stance == LEFT
    # no foot qualifies: the planned support (the swing foot's other one)
    stance, _, ground = estimate_anchor(command(force=(False, False)), contact(False, False),
                                        ANKLE)
    assert stance == LEFT and ground == pytest.approx(0.02)


def test_leg_targets_add_the_offsets_and_the_com_correction() -> None:
    cmd = command()
    plain = leg_targets(cmd, (0.0, 0.0, 0.05), (0.01, 0.0, 0.0), ANKLE)
    assert plain.body == pytest.approx((0.11, 0.0, 0.85))
    assert plain.rot_left == EYE9 and plain.rot_right == EYE9
    off = FootOffsets(FootOffset(0.0, 0.0, -0.01), FootOffset(0.1, 0.0, 0.02))
    x = offset_targets(plain, off)
    assert x.body == plain.body
    assert x.ankle_left[2] == pytest.approx(plain.ankle_left[2] - 0.01)
    assert x.ankle_right[2] == pytest.approx(plain.ankle_right[2] + 0.02)
    assert x.rot_right != EYE9 and x.rot_right[4] == pytest.approx(np.cos(0.1))


def test_three_mass_com_and_its_correction() -> None:
    masses = ThreeMassParams(m_body=60.0, m_foot=10.0, foot_height=0.05)
    mc = three_mass_com(masses, command())
    assert mc == pytest.approx(
        ((60 * 0.1 + 10 * 0.0 + 10 * 0.3) / 80, 0.0, (60 * 0.9 + 10 * 0.07 + 10 * 0.09) / 80)
    )
    m = match_com(mc, (mc[0] - 0.02, mc[1], mc[2] + 0.01), (0.001, 0.0, 0.0))
    assert m.model_com == mc
    g = COM_CORRECTION_GAIN
    assert m.correction == pytest.approx((0.001 + g * 0.02, 0.0, -g * 0.01))


def test_the_heel_may_lift_on_the_stance_foot_of_a_glide_or_the_rear_foot_of_a_dsp() -> None:
    assert heel_lift_foot(command(lower_swing=True)) is LEFT
    assert heel_lift_foot(command(PhaseName.DSP, None, left_x=0.4)) is RIGHT
    assert heel_lift_foot(command(PhaseName.DSP, None, left_x=0.0)) is LEFT
    assert heel_lift_foot(command()) is None  # an SSP without a glide
