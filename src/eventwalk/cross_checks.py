"""The checks of a :class:`~eventwalk.config.RunConfig` that involve several sections.

:meth:`RunConfig.cross_check <eventwalk.config.RunConfig.cross_check>` calls them with the
fields they read (this module sits below ``config.py``: it imports only the robot's
parameters). Each field has passed its own range (:mod:`eventwalk.checks`) when these
run; each check names one field and the range it may take given the others, and says why.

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

**Feet.** The soles do not overlap (``w >= sole_width + 1 cm``), and the planned ZMP, the
stabilizer's CoP bounds and the ankle conform's edge band stay on the sole: from
``-heel_back`` to ``sole_length - heel_back`` along it, ``+-sole_width / 2`` across.

**Timing.** The minimum DSP of eq. (3) fits in the planned DSP (``t_min <= t_dsp``); a step
spans at least two collocation knot intervals; MuJoCo's contact time constant is at least
two physics steps (below that the soft contact is not resolved and MuJoCo stiffens it).
"""

from __future__ import annotations

import math

from eventwalk.checks import within
from eventwalk.robot.params import RobotParams

BODY_MASS_ABOVE_PELVIS = 0.05
"""Height of the upper-body mass above the pelvis joint, eq. (1) [m] (the controller plans
the standing pose with the same 5 cm)."""
SOLE_GAP = 0.01
"""Least lateral gap between the two soles [m]."""


def leg_span(a: float, b: float, knee: float) -> float:
    """Hip-to-ankle distance of a leg with thigh ``a``, shank ``b``, knee angle ``knee``
    [rad], eq. (2)."""
    return math.sqrt(a * a + b * b + 2.0 * a * b * math.cos(knee))


def check_leg_reach(robot: RobotParams, *, cog_height: float, swing_height: float,
                    step_length: float, step_width: float) -> None:
    """``gait.cog_height`` within the legs' reach, eqs. (1)-(3); ``gait.swing_height``
    within the swing leg's fold, eq. (4)."""
    p = robot
    klo, khi = p.software_range("l_knee")
    d_max = leg_span(p.thigh_length, p.shank_length, min(max(0.0, klo), khi))
    d_min = leg_span(p.thigh_length, p.shank_length, max(abs(klo), abs(khi)))
    base = BODY_MASS_ABOVE_PELVIS + p.pelvis_to_hip + p.ankle_height
    reach_sq = d_max**2 - (step_length / 2) ** 2 - ((step_width - p.hip_spacing) / 2) ** 2
    hi = base + math.sqrt(reach_sq) if reach_sq > 0.0 else -math.inf
    within("gait.cog_height", cog_height, base + d_min, hi, "m",
           f"the legs, {p.thigh_length:g} + {p.shank_length:g} m with the knee in "
           f"[{math.degrees(klo):.1f}, {math.degrees(khi):.1f}] deg, must reach "
           f"{step_length:g} m steps, {step_width:g} m apart: eqs. (1)-(3) of "
           "eventwalk.cross_checks")
    within("gait.swing_height", swing_height, 0.01, cog_height - base - d_min, "m",
           f"the swing leg folds to {d_min:.3f} m at most, eq. (4) of eventwalk.cross_checks")


def check_feet(robot: RobotParams, *, step_width: float,
               on_sole: dict[str, tuple[float, str]]) -> None:
    """The soles apart; each ``on_sole`` value ``(x, "along" | "back" | "front" | "side")``
    on the sole: a ZMP offset from the ankle along it or across it, a CoP bound."""
    p = robot
    within("gait.step_width", step_width, p.sole_width + SOLE_GAP, 0.35, "m",
           f"the soles, robot.sole_width = {p.sole_width:g} m, {SOLE_GAP:g} m apart at least")
    back, front, side = p.heel_back, p.sole_length - p.heel_back, p.sole_width / 2
    bounds = {"along": (-back, front), "back": (0.0, back), "front": (0.0, front),
              "side": (0.0, side), "across": (-side, side)}
    for name, (value, kind) in on_sole.items():
        lo, hi = bounds[kind]
        within(name, value, lo, hi, "m",
               "on the sole: robot.heel_back, robot.sole_length, robot.sole_width")


def check_timing(*, t_dsp: float, t_min: float, step_time: float, knot_spacing: float,
                 contact_timeconst: float, physics_dt: float) -> None:
    """``events.t_min`` within the DSP, two knot intervals a step, a contact time constant of
    two physics steps."""
    within("events.t_min", t_min, 0.001, t_dsp, "s",
           "at most the planned DSP, gait.dsp_fraction * gait.step_time")
    within("collocation.knot_spacing", knot_spacing, 0.005, step_time / 2,
           "s", "at least two knot intervals per step, gait.step_time")
    within("robot.contact_timeconst", contact_timeconst, 2 * physics_dt, 0.1,
           "s", "at least two physics steps, 2 sim.control_dt / sim.physics_substeps")
