"""Walking pattern generation: pure math, no simulator (method.md §2-4).

Modules: :mod:`.footsteps` (footholds), :mod:`.zmp` (piecewise-linear ZMP reference),
:mod:`.swing_foot` (quintics), :mod:`.load` (load distribution), :mod:`.three_mass` (eq. 1),
:mod:`.bspline` (cubic B-splines), :mod:`.collocation` (the CoG boundary value problem),
:mod:`.segment` (phase segments), :mod:`.timeline` (their references and editing),
:mod:`.support_height` (the support height's blends) and :mod:`.pattern` (the pattern
generator).
"""

from eventwalk.planning.bspline import SplineTrajectory, bspline_basis
from eventwalk.planning.collocation import CollocationGrid, EndRow, solve_bvp
from eventwalk.planning.footsteps import Footstep, other_side, plan_straight
from eventwalk.planning.load import load_share_left, support_share_left
from eventwalk.planning.pattern import PatternGenerator, PatternSample
from eventwalk.planning.segment import Segment
from eventwalk.planning.swing_foot import (
    PiecewiseQuintic,
    quintic,
    quintic_coeffs,
    quintic_eval,
    stop_trajectory,
    swing_trajectory,
)
from eventwalk.planning.three_mass import (
    ThreeMassParams,
    ode_coefficients,
    ode_rhs,
    zmp_error_weight,
    zmp_from_masses,
)
from eventwalk.planning.timeline import References, Timeline
from eventwalk.planning.zmp import PiecewiseLinear, between_feet, stance_zmp

__all__ = [
    "CollocationGrid",
    "EndRow",
    "Footstep",
    "PatternGenerator",
    "PatternSample",
    "PiecewiseLinear",
    "PiecewiseQuintic",
    "References",
    "Segment",
    "SplineTrajectory",
    "ThreeMassParams",
    "Timeline",
    "between_feet",
    "bspline_basis",
    "load_share_left",
    "ode_coefficients",
    "ode_rhs",
    "other_side",
    "plan_straight",
    "quintic",
    "quintic_coeffs",
    "quintic_eval",
    "solve_bvp",
    "stance_zmp",
    "stop_trajectory",
    "support_share_left",
    "swing_trajectory",
    "zmp_error_weight",
    "zmp_from_masses",
]
