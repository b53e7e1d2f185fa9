"""The load split (method.md §6, step 2 of control/stabilizer.py): each foot's desired and
measured ground moment about its ground point.

The desired total force ``F = (0, 0, m g)`` and moment act at the ZMP reference; foot ``i``
carries the share ``lambda_i`` of the load distribution::

    F_i = lambda_i F,   T_i = lambda_i (dT + (c_i - p_i) x F)

with ``p_i`` the foot's ground point under the ankle and ``c_i`` its reference centre of
pressure: the ZMP reference in single support; in double support the foot's own end of the
ZMP ramp, so that ``sum_i lambda_i c_i`` is the ZMP reference (a CoP between the feet cannot
be asked of either foot). The measured moment is the same cross product at the F/T sensor's
centre of pressure.

Each foot's reference CoP is first clipped into its sole less a margin
(``cop_back``/``cop_front``/``cop_side``): in the first and the last double support one end of
the ZMP ramp lies between the feet, and a CoP the sole cannot produce would only wind the
admittance up against the sole's edge (both feet rolled the same way, the upper body tilted
by up to a degree).
"""

from __future__ import annotations

import math

from eventwalk.config import ControlConfig
from eventwalk.jit import jit

XY = tuple[float, float]
"""A horizontal point or moment ``(x, y)``."""


@jit
def desired_foot_moment(share: float, d_moment: XY, cop_ref: XY, foot: XY, fz: float) -> XY:
    """Desired ground moment ``(T_x, T_y)`` on one foot about its ground point.

    ``T_i = lambda_i (dT + (c_i - p_i) x F)`` with ``F = (0, 0, fz)``:
    ``(p x F)_x = p_y fz`` and ``(p x F)_y = -p_x fz``.
    """
    dx = cop_ref[0] - foot[0]
    dy = cop_ref[1] - foot[1]
    return share * (d_moment[0] + dy * fz), share * (d_moment[1] - dx * fz)


@jit
def measured_foot_moment(fz: float, cop: XY, foot: XY) -> XY:
    """Measured ground moment ``(T_x, T_y)`` on a foot about its ground point, from its CoP
    (zero for an unloaded foot or an undefined CoP)."""
    if fz <= 0.0 or not (math.isfinite(cop[0]) and math.isfinite(cop[1])):
        return 0.0, 0.0
    return (cop[1] - foot[1]) * fz, -(cop[0] - foot[0]) * fz


@jit
def clip_cop_to_sole(cop: XY, foot: XY, back: float, front: float, side: float) -> XY:
    """``cop`` kept within ``back`` behind, ``front`` ahead of and ``side`` beside ``foot``."""
    dx = min(max(cop[0] - foot[0], -back), front)
    dy = min(max(cop[1] - foot[1], -side), side)
    return foot[0] + dx, foot[1] + dy


def clip_cop(cop: XY, foot: XY, cfg: ControlConfig) -> XY:
    """A foot's reference CoP kept inside its sole (less a margin, ``cfg.cop_*``).

    In the first and the last double support the ZMP ramp starts (ends) between the feet,
    so one foot's end of the ramp is outside it: the admittance would wind up against the
    sole's edge and tilt the robot.
    """
    return clip_cop_to_sole(
        (float(cop[0]), float(cop[1])), (float(foot[0]), float(foot[1])),
        float(cfg.cop_back), float(cfg.cop_front), float(cfg.cop_side),
    )  # fmt: skip
