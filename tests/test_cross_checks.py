"""The checks between sections: leg reach (eqs. 1-4), soles, timing."""

from __future__ import annotations

import math

import pytest

from eventwalk.checks import ConfigError, replaced
from eventwalk.config import RunConfig
from eventwalk.cross_checks import BODY_MASS_ABOVE_PELVIS, leg_span


def with_values(**dotted: float) -> RunConfig:
    cfg = RunConfig()
    for name, value in dotted.items():
        cfg = replaced(cfg, name.replace("__", "."), value)
    return cfg


def refusal(cfg: RunConfig) -> str:
    with pytest.raises(ConfigError) as e:
        cfg.validate()
    assert "\n" not in str(e.value)
    return str(e.value)


def test_leg_span_is_the_law_of_cosines() -> None:
    assert leg_span(0.44, 0.44, 0.0) == pytest.approx(0.88)
    assert leg_span(0.4, 0.3, math.pi / 2) == pytest.approx(0.5)
    assert leg_span(0.44, 0.44, math.pi) == pytest.approx(0.0)


def _cog_bounds(cfg: RunConfig) -> tuple[float, float]:
    """The reachable CoG heights, from eqs. (1)-(3) written out for the default robot."""
    p, g = cfg.robot, cfg.gait
    klo, khi = p.software_range("l_knee")
    base = BODY_MASS_ABOVE_PELVIS + p.pelvis_to_hip + p.ankle_height
    d_max = math.sqrt(2 * 0.44**2 * (1 + math.cos(klo)))
    d_min = math.sqrt(2 * 0.44**2 * (1 + math.cos(khi)))
    lat = (g.step_width - p.hip_spacing) / 2
    return base + d_min, base + math.sqrt(d_max**2 - (g.step_length / 2) ** 2 - lat**2)


def test_cog_height_within_the_legs_reach() -> None:
    lo, hi = _cog_bounds(RunConfig())
    assert 0.7 < lo < 1.04 < hi < 1.3
    with_values(gait__cog_height=hi - 1e-6).validate()
    with_values(gait__cog_height=lo + 0.02, gait__swing_height=0.01).validate()
    msg = refusal(with_values(gait__cog_height=hi + 1e-3))
    assert msg.startswith(f"gait.cog_height = {hi + 1e-3!r} is out of range [{lo:g}, {hi:g}]")
    assert "0.44 + 0.44 m" in msg and "0.3 m steps" in msg
    # longer steps reach less high
    _, hi_long = _cog_bounds(with_values(gait__step_length=0.6))
    assert hi_long < hi
    assert "gait.cog_height = 1.04 is out of range" in refusal(
        with_values(gait__step_length=0.6, robot__thigh_length=0.4, robot__shank_length=0.4))


def test_shorter_legs_need_a_lower_cog() -> None:
    short = with_values(robot__thigh_length=0.3, robot__shank_length=0.3)
    assert refusal(short).startswith("gait.cog_height = 1.04 is out of range")
    replaced(short, "gait.cog_height", 0.76).validate()


def test_the_knee_software_range_bounds_the_reach() -> None:
    # a 14 deg margin leaves the knee [9.5, 106] deg: it no longer stretches to 1.105 m
    with_values(gait__cog_height=1.105).validate()
    msg = refusal(with_values(gait__cog_height=1.105, robot__software_margin_deg=14.0))
    assert msg.startswith("gait.cog_height = 1.105") and "knee in [9.5, 106.0] deg" in msg


def test_swing_height_within_the_swing_legs_fold() -> None:
    cfg = with_values(gait__cog_height=0.75)
    d_min = leg_span(0.44, 0.44, cfg.robot.software_range("l_knee")[1])
    room = 0.75 - BODY_MASS_ABOVE_PELVIS - 0.10 - 0.09 - d_min
    replaced(cfg, "gait.swing_height", room - 1e-6).validate()
    msg = refusal(replaced(cfg, "gait.swing_height", room + 1e-3))
    assert msg.startswith("gait.swing_height = ") and f"[0.01, {room:g}] m" in msg


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"gait__step_width": 0.155}, "gait.step_width = 0.155 is out of range [0.16, 0.35] m"),
        ({"robot__sole_width": 0.2}, "gait.step_width = 0.19 is out of range [0.21, 0.35] m"),
        ({"gait__zmp_heel_offset": -0.065, "robot__heel_back": 0.06},
         "gait.zmp_heel_offset = -0.065 is out of range [-0.06, 0.16] m (on the sole"),
        ({"gait__zmp_toe_offset": 0.13, "robot__sole_length": 0.18},
         "gait.zmp_toe_offset = 0.13 is out of range [-0.07, 0.11] m"),
        ({"gait__zmp_inward_offset": 0.06, "robot__sole_width": 0.1},
         "gait.zmp_inward_offset = 0.06 is out of range [-0.05, 0.05] m"),
        ({"control__cop_back": 0.08}, "control.cop_back = 0.08 is out of range [0, 0.07] m"),
        ({"control__cop_front": 0.2}, "control.cop_front = 0.2 is out of range [0, 0.15] m"),
        ({"control__cop_side": 0.08}, "control.cop_side = 0.08 is out of range [0, 0.075] m"),
        ({"events__conform_edge_band": 0.08},
         "events.conform_edge_band = 0.08 is out of range [0, 0.075] m (on the sole"),
        ({"gait__dsp_fraction": 0.55, "gait__step_time": 0.3},
         "gait.dsp_fraction = 0.55 is out of range [0.05, 0.5] (the SSP"),
        ({"events__t_min": 0.2}, "events.t_min = 0.2 is out of range [0.001, 0.16] s"),
        ({"collocation__knot_spacing": 0.2, "gait__step_time": 0.35},
         "collocation.knot_spacing = 0.2 is out of range [0.005, 0.175] s"),
        ({"robot__contact_timeconst": 0.002, "sim__control_dt": 0.004, "sim__physics_substeps": 2},
         "robot.contact_timeconst = 0.002 is out of range [0.004, 0.1] s (at least two physics"),
    ],
)
def test_feet_and_timing(changes: dict[str, float], message: str) -> None:
    assert message in refusal(with_values(**changes))


def test_the_boundaries_pass() -> None:
    with_values(gait__step_width=0.16, control__cop_back=0.07, control__cop_side=0.075,
                events__t_min=0.16).validate()
    with_values(gait__dsp_fraction=0.5, gait__step_time=0.3).validate()
