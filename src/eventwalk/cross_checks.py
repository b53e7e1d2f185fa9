"""The checks of a :class:`~eventwalk.config.RunConfig` that involve several sections.

Each field has passed its own range (:mod:`eventwalk.checks`) when these run; each check
names one field and the range it may take given the others, and says why.

**Leg reach.** The three-mass model's upper-body mass lies ``BODY_MASS_ABOVE_PELVIS``
above the pelvis joint (the controller's lumping of the default robot gives 5.4 cm; the
5 cm taken here err towards refusing), so the hip joints stand above the ankle axes at

    h = cog_height - BODY_MASS_ABOVE_PELVIS - pelvis_to_hip - ankle_height.          (1)

A leg of thigh ``a`` and shank ``b`` with the knee at ``theta`` spans, hip to ankle,

    d(theta) = sqrt(a^2 + b^2 + 2 a b cos(theta)),                                  (2)

longest (``d_max``) at the knee angle closest to 0 inside the knee's software range,
shortest (``d_min``) at its upper end. Standing needs ``d_min <= h``. In double support the
hips are midway between the footholds, half a step ``L/2`` ahead of the rear ankle and
``(w - s)/2`` beside it (step width ``w``, hip spacing ``s``), so both legs reach when

    h^2 + (L/2)^2 + ((w - s)/2)^2 <= d_max^2,                                       (3)

and the swing leg, lifted by the swing height ``z_sw`` under the hip, can fold that far when

    h - z_sw >= d_min.                                                              (4)

**Feet.** The soles do not overlap (``w >= sole_width + 1 cm``), and the planned ZMP and
the stabilizer's CoP bounds stay on the sole: from ``-heel_back`` to
``sole_length - heel_back`` along it, ``+-sole_width / 2`` across.

**Timing.** The minimum DSP of eq. (3) fits in the planned DSP (``t_min <= t_dsp``); a step
spans at least two collocation knot intervals; MuJoCo's contact time constant is at least
two physics steps (below that the soft contact is not resolved and MuJoCo stiffens it).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from eventwalk.checks import within

if TYPE_CHECKING:
    from eventwalk.config import RunConfig

BODY_MASS_ABOVE_PELVIS = 0.05
"""Height of the upper-body mass above the pelvis joint, eq. (1) [m] (the controller plans
the standing pose with the same 5 cm)."""
SOLE_GAP = 0.01
"""Least lateral gap between the two soles [m]."""


def leg_span(a: float, b: float, knee: float) -> float:
    """Hip-to-ankle distance of a leg with thigh ``a``, shank ``b``, knee angle ``knee``
    [rad], eq. (2)."""
    return math.sqrt(a * a + b * b + 2.0 * a * b * math.cos(knee))


def check_sections_fit(cfg: RunConfig) -> None:
    """Raise :class:`~eventwalk.checks.ConfigError` unless the sections fit together."""
    _check_leg_reach(cfg)
    _check_feet(cfg)
    _check_timing(cfg)


def _check_leg_reach(cfg: RunConfig) -> None:
    g, p = cfg.gait, cfg.robot
    klo, khi = p.software_range("l_knee")
    d_max = leg_span(p.thigh_length, p.shank_length, min(max(0.0, klo), khi))
    d_min = leg_span(p.thigh_length, p.shank_length, max(abs(klo), abs(khi)))
    base = BODY_MASS_ABOVE_PELVIS + p.pelvis_to_hip + p.ankle_height
    reach_sq = d_max**2 - (g.step_length / 2) ** 2 - ((g.step_width - p.hip_spacing) / 2) ** 2
    hi = base + math.sqrt(reach_sq) if reach_sq > 0.0 else -math.inf
    within("gait.cog_height", g.cog_height, base + d_min, hi, "m",
           f"the legs, {p.thigh_length:g} + {p.shank_length:g} m with the knee in "
           f"[{math.degrees(klo):.1f}, {math.degrees(khi):.1f}] deg, must reach "
           f"{g.step_length:g} m steps, {g.step_width:g} m apart: eqs. (1)-(3) of "
           "eventwalk.cross_checks")
    h = g.cog_height - base
    within("gait.swing_height", g.swing_height, 0.01, h - d_min, "m",
           f"the swing leg folds to {d_min:.3f} m at most, eq. (4) of eventwalk.cross_checks")


def _check_feet(cfg: RunConfig) -> None:
    g, c, p = cfg.gait, cfg.control, cfg.robot
    within("gait.step_width", g.step_width, p.sole_width + SOLE_GAP, 0.35, "m",
           f"the soles, robot.sole_width = {p.sole_width:g} m, {SOLE_GAP:g} m apart at least")
    back, front, side = -p.heel_back, p.sole_length - p.heel_back, p.sole_width / 2
    on_sole = "on the sole: robot.heel_back, robot.sole_length, robot.sole_width"
    within("gait.zmp_heel_offset", g.zmp_heel_offset, back, front, "m", on_sole)
    within("gait.zmp_toe_offset", g.zmp_toe_offset, back, front, "m", on_sole)
    within("gait.zmp_inward_offset", g.zmp_inward_offset, -side, side, "m", on_sole)
    within("control.cop_back", c.cop_back, 0.0, -back, "m", on_sole)
    within("control.cop_front", c.cop_front, 0.0, front, "m", on_sole)
    within("control.cop_side", c.cop_side, 0.0, side, "m", on_sole)


def _check_timing(cfg: RunConfig) -> None:
    g = cfg.gait
    within("events.t_min", cfg.events.t_min, 0.001, g.t_dsp, "s",
           "at most the planned DSP, gait.dsp_fraction * gait.step_time")
    within("collocation.knot_spacing", cfg.collocation.knot_spacing, 0.005, g.step_time / 2,
           "s", "at least two knot intervals per step, gait.step_time")
    within("robot.contact_timeconst", cfg.robot.contact_timeconst, 2 * cfg.sim.physics_dt, 0.1,
           "s", "at least two physics steps, 2 sim.control_dt / sim.physics_substeps")
