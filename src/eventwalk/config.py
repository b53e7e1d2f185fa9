"""Every tunable number of eventwalk, typed and validated, with Lola's values as defaults.

A run is a pure function of ``(RunConfig, terrain, seed)``. Each section is a frozen
dataclass whose fields declare their range and unit beside them
(``Annotated[float, Range(lo, hi, unit)]``, read by :mod:`eventwalk.checks`);
:meth:`RunConfig.validate` checks every field's type and range, then the checks that
involve several fields (:mod:`eventwalk.cross_checks`), and raises :class:`ConfigError`
with a one-line message naming the dotted field and its range. Files:
:mod:`eventwalk.config_file` (TOML).

The robot's own parameter set (dimensions, masses, joint ranges, servo gains) lives in
:mod:`eventwalk.robot.params` and is part of :class:`RunConfig` as ``robot``.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
from dataclasses import dataclass, field
from typing import Annotated, Any

from eventwalk.checks import (
    ConfigError,
    OneOf,
    Range,
    check_int,
    check_range,
    joined,
    validate_fields,
    within,
)
from eventwalk.cross_checks import check_feet, check_leg_reach, check_timing
from eventwalk.robot.params import RobotParams

__all__ = [
    "MODES",
    "CollocationConfig",
    "ConfigError",
    "ControlConfig",
    "EventConfig",
    "GaitConfig",
    "HeightConfig",
    "RunConfig",
    "SimConfig",
    "check_int",
    "check_range",
]


MIN_SSP = 0.15
"""Shortest single support phase [s] the gait may plan."""


@dataclass(frozen=True)
class GaitConfig:
    """Footstep and timing parameters (method.md §1, §4).

    ``step_time`` is one step, DSP plus SSP: ``t_d = dsp_fraction * step_time``,
    ``t_s = step_time - t_d`` (paper Fig. 3).
    """

    step_length: Annotated[float, Range(-0.3, 0.6, "m")] = 0.30
    """Forward distance between consecutive footholds of the two feet [m]."""
    step_width: Annotated[float, Range(0.12, 0.35, "m")] = 0.19
    """Lateral distance between the two footholds [m] (Lola's hip spacing)."""
    step_time: Annotated[float, Range(0.3, 3.0, "s")] = 0.80
    """Duration of one step, DSP + SSP [s]."""
    dsp_fraction: Annotated[float, Range(0.05, 0.6)] = 0.20
    """Share of ``step_time`` spent in double support."""
    n_steps: Annotated[int, Range(1, 500)] = 20
    """Number of walking steps (the start and the stop step come on top)."""
    swing_height: Annotated[float, Range(0.01, 0.2, "m")] = 0.05
    """Clearance apex of the swing foot above the straight line between footholds [m]."""
    cog_height: Annotated[float, Range(0.7, 1.3, "m")] = 1.04
    """Height of the three-mass model's upper-body mass above the ground [m]."""
    start_time: Annotated[float, Range(0.2, 10.0, "s")] = 1.0
    """Standing time before the first step [s]."""
    stand_time: Annotated[float, Range(0.0, 30.0, "s")] = 2.0
    """Standing time after the last step [s]."""
    zmp_heel_offset: Annotated[float, Range(-0.07, 0.1, "m")] = -0.03
    """ZMP at the start of an SSP, along the stance foot, from the ankle [m]."""
    zmp_toe_offset: Annotated[float, Range(-0.07, 0.14, "m")] = 0.07
    """ZMP at the end of an SSP, along the stance foot, from the ankle [m]."""
    zmp_inward_offset: Annotated[float, Range(-0.05, 0.07, "m")] = 0.02
    """Lateral ZMP offset from the ankle towards the body centre during an SSP [m]."""
    horizon_steps: Annotated[int, Range(2, 6)] = 3
    """Steps in the CoG planning horizon (Lola: three)."""
    zmp_counter_fraction: Annotated[float, Range(0.05, 0.95)] = 0.4
    """Share of ``start_time`` at which the initial DSP's ZMP passes its anticipatory
    counter-motion waypoint (solved by the first plan so that the walk starts from rest)."""

    @property
    def t_dsp(self) -> float:
        return self.dsp_fraction * self.step_time

    @property
    def t_ssp(self) -> float:
        return self.step_time - self.t_dsp

    def validate(self) -> None:
        """Raise :class:`ConfigError` unless every field is in its range."""
        validate_fields(self, "gait")

    def cross_check(self, prefix: str) -> None:
        """The SSP must leave the swing foot time: ``t_ssp >= MIN_SSP``."""
        within(joined(prefix, "dsp_fraction"), self.dsp_fraction, 0.05,
               1.0 - MIN_SSP / self.step_time, "",
               f"the SSP, step_time * (1 - dsp_fraction), lasts at least {MIN_SSP:g} s")


@dataclass(frozen=True)
class CollocationConfig:
    """Spline collocation of the CoG boundary value problem (method.md §3)."""

    knot_spacing: Annotated[float, Range(0.005, 0.2, "s")] = 0.04
    """Spacing of the cubic B-spline knots [s]."""
    points_per_interval: Annotated[int, Range(1, 8)] = 2
    """Collocation points per knot interval (over-determined for > 1)."""
    boundary_weight: Annotated[float, Range(1.0, 1e8)] = 1e3
    """Weight of the soft terminal boundary rows relative to the ODE rows."""
    initial_acc_weight: Annotated[float, Range(0.0, 1e8)] = 1.0
    """Weight of the soft initial-acceleration row at a replan, in ZMP-error units relative to
    one ODE row (0 disables it)."""
    terminal_preview: Annotated[float, Range(0.0, 10.0, "s")] = 1.5
    """Preview beyond the horizon's end for the terminal capture condition [s]: the divergent
    component's target is the ZMP ahead, exponentially weighted over this time (0: the ZMP
    at the horizon's end)."""

    def validate(self) -> None:
        """Raise :class:`ConfigError` unless every field is in its range."""
        validate_fields(self, "collocation")


@dataclass(frozen=True)
class ControlConfig:
    """Feedback control gains (method.md §6, Buschmann et al. IROS 2009)."""

    incl_kp: Annotated[float, Range(0.0, 1e5, "N m / rad")] = 600.0
    """Inclination control, proportional gain [N m / rad]."""
    incl_kd: Annotated[float, Range(0.0, 1e4, "N m s / rad")] = 60.0
    """Inclination control, derivative gain [N m s / rad]."""
    torque_gain: Annotated[float, Range(0.0, 1.0, "rad / (N m s)")] = 0.006
    """Foot torque admittance ``K_T`` about y (pitch: the CoP along the foot) [rad / (N m s)]
    (the method's 0.02 is for Lola's softer feet; with these contacts it oscillates)."""
    torque_gain_roll: Annotated[float, Range(0.0, 1.0, "rad / (N m s)")] = 0.002
    """Foot torque admittance ``K_T`` about x (roll: the CoP across the foot) [rad / (N m s)]."""
    torque_tau: Annotated[float, Range(0.005, 10.0, "s")] = 0.2
    """Foot torque admittance return time constant ``tau`` [s]."""
    force_gain: Annotated[float, Range(0.0, 0.01, "m / (N s)")] = 1e-3
    """Foot force-difference admittance ``K_F`` [m / (N s)]."""
    force_tau: Annotated[float, Range(0.005, 10.0, "s")] = 0.2
    """Foot force admittance return time constant [s]."""
    swing_force_gain: Annotated[float, Range(0.0, 0.1, "m / (N s)")] = 3e-3
    """Admittance ``K_S`` lifting a swing foot that touches before the planned end of its
    swing [m / (N s)] (its planned load is zero); in the modes with the impact phase only."""
    swing_release: Annotated[float, Range(0.002, 1.0, "s")] = 0.01
    """Time constant with which that lift is released once the DSP begins [s]."""
    max_foot_rotation: Annotated[float, Range(0.0, 0.5, "rad")] = 0.15
    """Clamp on the admittance foot rotation [rad]."""
    max_foot_dz_rate: Annotated[float, Range(0.001, 10.0, "m/s")] = 0.06
    """Speed limit of the force-difference admittance [m/s] (``K_F m g`` with Lola's
    ``K_F ~ 1e-4``): a foot that finds no ground in the DSP is lowered this fast."""
    touchdown_speed: Annotated[float, Range(0.0, 2.0, "m/s")] = 0.0
    """In double support, a foot whose load share rises but which carries less than
    ``touchdown_force`` is lowered at least this fast [m/s] (0 disables)."""
    touchdown_force: Annotated[float, Range(0.0, 600.0, "N")] = 50.0
    """Normal force [N] below which a foot taking the load has not found the ground."""
    max_foot_dz: Annotated[float, Range(0.0, 0.2, "m")] = 0.05
    """Clamp on the admittance foot height change in double support [m]."""
    swing_height_gain: Annotated[float, Range(0.0, 1000.0, "1/s")] = 20.0
    """Integral gain ``K`` of the swing foot's height feedback from the encoders [1/s]
    (:mod:`~eventwalk.control.swing_height`; 0: off)."""
    swing_height_clearance: Annotated[float, Range(-0.01, 0.01, "m")] = 0.001
    """Height above the stance foot's (loaded) level at which that feedback ends the swing
    [m]."""
    swing_height_max: Annotated[float, Range(0.0, 0.05, "m")] = 0.004
    """Bound on the swing height correction [m]."""
    swing_height_release: Annotated[float, Range(0.002, 1.0, "s")] = 0.02
    """Time constant with which the swing height correction is released after the SSP [s]."""
    max_glide_dz: Annotated[float, Range(0.0, 0.3, "m")] = 0.12
    """Clamp on how far the force control may lower a gliding swing foot [m]."""
    cop_back: Annotated[float, Range(0.0, 0.3, "m")] = 0.05
    """A foot's desired centre of pressure is kept at most this far behind its ankle [m]
    (the sole reaches 0.07 m back; a reference outside it winds the admittance up)."""
    cop_front: Annotated[float, Range(0.0, 0.3, "m")] = 0.08
    """... at most this far ahead of its ankle [m] (the heel segment ends 0.09 m ahead)."""
    cop_side: Annotated[float, Range(0.0, 0.2, "m")] = 0.055
    """... and at most this far to either side of its ankle [m] (half sole width 0.075)."""

    def validate(self) -> None:
        """Raise :class:`ConfigError` unless every field is in its range."""
        validate_fields(self, "control")


@dataclass(frozen=True)
class EventConfig:
    """Contact detection and the event phases (method.md §5, paper eqs. 2-10)."""

    contact_force: Annotated[float, Range(1.0, 600.0, "N")] = 60.0
    """F/T normal force above which a foot is in contact [N]."""
    contact_touch: Annotated[float, Range(0.1, 600.0, "N")] = 2.0
    """Sole switch force above which a sole area reports contact [N] (a switch: a foot
    resting on the ground with no load yet must register, or every on-time touchdown of a
    lag-free swing would start a glide)."""
    contact_debounce: Annotated[int, Range(1, 50)] = 3
    """Consecutive cycles a contact must persist before it counts."""
    liftoff_ignore: Annotated[float, Range(0.0, 0.9)] = 0.3
    """Share of the SSP at its start during which contact is ignored (lift-off)."""
    safety_margin: Annotated[float, Range(0.0, 0.1, "m")] = 0.03
    """ZMP safety margin behind the stance foot's front edge in the glide phase, eq. (4) [m]."""
    energy_k: Annotated[float, Range(0.0, 2.0)] = 0.75
    """Heuristic factor ``k`` of eq. (8)."""
    replan_glide_time: Annotated[float, Range(0.0, 5.0, "s")] = 0.2
    """Glide duration above which footstep ``n+1`` is replanned, eq. (10) [s]."""
    t_min: Annotated[float, Range(0.001, 0.5, "s")] = 0.001
    """Minimum DSP duration ``t_min`` of eq. (3) [s] (one control cycle)."""
    glide_lower_speed: Annotated[float, Range(0.0, 2.0, "m/s")] = 0.5
    """Speed at which the force control lowers a gliding swing foot at most [m/s]."""
    glide_force_gain: Annotated[float, Range(0.0, 0.1, "m / (N s)")] = 3e-3
    """Vertical admittance ``K_F`` lowering a gliding swing foot [m / (N s)]: with the load
    shifting towards the foot over a DSP's duration it reaches ``glide_lower_speed`` after
    about a quarter of it."""
    glide_blend_time: Annotated[float, Range(0.0, 1.0, "s")] = 0.0
    """Time over which the swing foot's eq. (8) motion is blended in at the glide start
    [s]. 0 (the default) is the paper's rule unblended: the foot starts moving with the
    CoG at once. A blend softens the foot's landing after a glide of a few milliseconds,
    but it leaves the foot behind the CoG in long glides (drops of 6-9 cm fall with 0.1 s);
    with the swing height feedback (``ControlConfig.swing_height_gain``) such short glides
    no longer occur on flat ground."""
    glide_lateral: bool = True
    """Apply the orbital-energy foothold rule (eqs. 7-9) in the frontal plane too (the paper
    derives it in the sagittal plane, "equivalent for the frontal plane"): without it the
    CoG's sideways drift during a long glide tips the robot over its landing foot."""
    glide_body_share: Annotated[float, Range(0.0, 1.0)] = 0.5
    """Share of a gliding swing foot's descent by which the upper body is lowered too (as
    the DSP's force-difference law shares it between the legs)."""
    nominal_window: Annotated[float, Range(0.0, 0.2, "s")] = 0.04
    """A touchdown this close to the planned end of the SSP is reported ``nominal`` [s]."""
    stop_time: Annotated[float, Range(0.001, 0.5, "s")] = 0.05
    """Duration of the impact phase's stop trajectory of the swing foot [s] (at most the
    rest of the SSP)."""
    partial_foothold: bool = False
    """Beyond the paper (``eventwalk.paper.BEYOND_PAPER``): keep the ZMP on the part of a
    standing foot's sole that carries load when its CoP cannot reach the reference (a heel
    or toe on an edge; control/foot_support.py, phases/partial_foothold.py). Event-based
    modes only. Off by default (``eventwalk.paper.EXPERIMENTAL``): measured, it breaks the
    paper's platform protocol at 6 cm and the obstacle scenario at 5.5-7 cm (docs/results.md)."""
    glide_deadband: bool = False
    """Beyond the paper: the glide's foothold rule (eq. 8) is weighted by how far the swing
    foot has been lowered, zero within ``deadband_height`` (planning/deadband.py). Off by
    default (``eventwalk.paper.EXPERIMENTAL``): measured, it ties the paper's controller on
    the benchmark (4 courses per family, seeds 0 and 1) and walks one obstacle height fewer
    (docs/results.md)."""
    deadband_height: Annotated[float, Range(0.0, 0.05, "m")] = 0.01
    """Descent below the planned height that moves no foothold [m]."""
    deadband_ramp: Annotated[float, Range(0.0, 0.05, "m")] = 0.01
    """Further descent over which the rule is blended in [m]."""
    partial_cop_error: Annotated[float, Range(0.005, 0.1, "m")] = 0.03
    """CoP error along the sole above which a loaded foot counts as partially supported [m]."""
    partial_time: Annotated[float, Range(0.001, 0.5, "s")] = 0.04
    """How long that error must last [s]."""
    partial_load: Annotated[float, Range(0.0, 1.0)] = 0.6
    """Share of the robot's weight the foot must carry for the test."""
    partial_margin: Annotated[float, Range(0.0, 0.05, "m")] = 0.015
    """The ZMP is kept this far inside the supported part of the sole [m]."""
    capture_step: bool = True
    """Beyond the paper: in the SSP, while the ZMP cannot follow its reference, the running
    step's foothold (and every later one) moves to capture the measured error of the CoM's
    divergent component (eqs. C1-C4, phases/capture_step.py); event-based modes only."""
    capture_deadband: Annotated[float, Range(0.0, 0.2, "m")] = 0.02
    """DCM error that moves no foothold [m] (above the error of undisturbed walking)."""
    capture_speed: Annotated[float, Range(0.0, 5.0, "m/s")] = 1.0
    """Speed limit of that motion [m/s]."""
    capture_max_x: Annotated[float, Range(0.0, 0.3, "m")] = 0.15
    """Largest foothold shift along the walk per step [m]."""
    capture_max_y: Annotated[float, Range(0.0, 0.3, "m")] = 0.08
    """Largest sideways foothold shift per step [m]."""
    capture_min_width: Annotated[float, Range(0.0, 0.3, "m")] = 0.14
    """Sideways distance the swing foot's foothold keeps from the stance foot [m]."""
    capture_until: Annotated[float, Range(0.0, 1.0)] = 0.7
    """Share of the SSP after which the foothold is no longer moved."""
    capture_zmp_error: Annotated[float, Range(0.0, 0.2, "m")] = 0.03
    """Measured ZMP behind the commanded one, against the DCM error, beyond which the foot
    counts as unable to stop the CoG [m] (eq. C4)."""
    capture_zmp_time: Annotated[float, Range(0.0, 0.5, "s")] = 0.03
    """How long that must last before the foothold moves [s]."""
    capture_settle: Annotated[float, Range(0.0, 0.5, "s")] = 0.05
    """Time into the SSP at which the CoM error's measurement starts (``e_0``) [s]: the
    estimate settles on the new stance foot."""
    capture_filter: Annotated[float, Range(0.001, 1.0, "s")] = 0.02
    """Time constant of the CoM error's rate filter [s]; the foothold moves from
    ``capture_settle + capture_filter`` into the SSP."""
    stub_relift: bool = True
    """Beyond the paper: a swing contact far from the foothold is a stub: the foot is lifted
    over it and goes on to its foothold (eqs. R0-R1, phases/stub.py); event-based modes."""
    stub_distance: Annotated[float, Range(0.0, 1.0, "m")] = 0.1
    """A contact this far from the foothold (horizontally) or further is a stub [m]."""
    stub_lift: Annotated[float, Range(0.0, 0.2, "m")] = 0.04
    """How high above where it touched the foot is lifted [m]."""
    stub_rest: Annotated[float, Range(0.0, 1.0, "s")] = 0.12
    """A stub needs at least this much of the SSP left [s] (else: an early contact)."""
    stub_ignore: Annotated[float, Range(0.0, 0.5, "s")] = 0.05
    """Contacts ignored after a re-lift while the foot lifts off [s]."""
    stub_max: Annotated[int, Range(0, 10)] = 2
    """Re-lifts per step at most."""
    capture_replan: Annotated[float, Range(0.0, 0.1, "m")] = 0.005
    """Foothold motion after which the CoG is replanned [m]."""
    edge_hold: bool = True
    """Beyond the paper: a foot that touched down early and, in the DSP that follows, cannot
    bring its CoP back to its reference (its rear is over an edge, e.g. a step up under the
    mid-foot) gets the ZMP planned on it kept on its supported front part, and the DSP is
    extended so that the CoG gets over that part before the rear foot lifts (eqs. E1-E3,
    phases/edge_hold.py); event-based modes only."""
    hold_cop_error: Annotated[float, Range(0.005, 0.1, "m")] = 0.03
    """CoP ahead of its reference by which the foot taking the load counts as resting on its
    front part only [m] (eq. E1)."""
    hold_time: Annotated[float, Range(0.001, 0.5, "s")] = 0.02
    """How long that must last [s]."""
    hold_load: Annotated[float, Range(0.0, 1.0)] = 0.2
    """Share of the robot's weight the foot must carry for the test."""
    hold_margin: Annotated[float, Range(0.0, 0.05, "m")] = 0.02
    """The ZMP is kept this far in front of the measured edge [m] (eq. E2)."""
    hold_min_rise: Annotated[float, Range(0.0, 0.1, "m")] = 0.005
    """The early touchdown must have found the ground at least this much above the stance
    foot's foothold for the edge hold [m]."""
    hold_extend: Annotated[float, Range(0.0, 3.0)] = 1.0
    """The DSP is extended by this share of its planned duration [-] (eq. E3)."""

    def validate(self) -> None:
        """Raise :class:`ConfigError` unless every field is in its range."""
        validate_fields(self, "events")


@dataclass(frozen=True)
class SimConfig:
    """Simulation settings: time step, limits of a run, sensor noise."""

    control_dt: Annotated[float, Range(0.0005, 0.005, "s")] = 0.001
    """Control cycle [s] (Lola: 1 ms)."""
    physics_substeps: Annotated[int, Range(1, 10)] = 2
    """Physics steps per control cycle."""
    max_time: Annotated[float, Range(0.1, 3600.0, "s")] = 60.0
    """Hard limit on simulated time [s]."""
    imu_noise_deg: Annotated[float, Range(0.0, 5.0, "deg")] = 0.02
    """Standard deviation of the IMU orientation noise [deg] (seeded)."""
    ft_noise: Annotated[float, Range(0.0, 50.0, "N")] = 1.0
    """Standard deviation of the F/T force noise [N] (seeded)."""
    ft_torque_noise: Annotated[float, Range(0.0, 5.0, "N m")] = 0.05
    """Standard deviation of the F/T torque noise [N m] (seeded)."""

    @property
    def physics_dt(self) -> float:
        return self.control_dt / self.physics_substeps

    def validate(self) -> None:
        """Raise :class:`ConfigError` unless every field is in its range."""
        validate_fields(self, "sim")


@dataclass(frozen=True)
class HeightConfig:
    """The body lowered into a glide: the mode ``impact+glide+height`` only (issue 10).

    See :mod:`eventwalk.planning.height_plan`, :mod:`eventwalk.phases.glide_height` and
    docs/height.md."""

    swing_slack: Annotated[float, Range(0.0, 0.2, "m")] = 0.06
    """In a glide the swing leg keeps this much vertical reach below its commanded foot;
    the upper body is lowered for the rest of the foot's descent [m]."""
    stance_margin: Annotated[float, Range(0.0, 0.1, "m")] = 0.025
    """The body is lowered no closer than this to the stance leg's lowest pose (joint
    ranges, knee torque; :mod:`eventwalk.planning.leg_reach`) [m]."""
    max_acc: Annotated[float, Range(0.1, 9.0, "m/s^2")] = 8.0
    """Largest vertical acceleration of the planned lowering and return [m/s^2]."""
    min_time: Annotated[float, Range(0.005, 1.0, "s")] = 0.02
    """Shortest duration of a lowering ramp (replanned every cycle of the glide) [s]."""
    return_steps: Annotated[int, Range(1, 6)] = 1
    """Steps after the touchdown over which the body returns to the nominal height above
    the new ground (1: with the support height's own blend, over the next step)."""
    settle_dsp: Annotated[float, Range(0.001, 0.5, "s")] = 0.08
    """Shortest DSP after a glide (eq. 3's ``t_min`` in this mode) [s]: the new foot takes
    the load before the one still up on the step lifts (with ``events.t_min``, 1 ms, the
    robot falls in the steps after drops of 9-10 cm)."""
    lower_speed: Annotated[float, Range(0.0, 3.0, "m/s")] = 1.0
    """Speed at which the force control lowers a gliding swing foot at most [m/s] (in this
    mode instead of ``events.glide_lower_speed``: a deep drop must be found quickly, the CoG
    runs ahead of the stance foot while it is sought)."""
    max_depth: Annotated[float, Range(0.0, 0.5, "m")] = 0.30
    """Clamp on how far the force control may lower a gliding swing foot [m] (in this mode
    instead of ``control.max_glide_dz``; the legs' reach limits it first)."""

    def validate(self) -> None:
        """Raise :class:`ConfigError` unless every field is in its range."""
        validate_fields(self, "height")


MODES = ("normal", "impact", "impact+glide", "impact+glide+height")


@dataclass(frozen=True)
class RunConfig:
    """Everything that determines a run, but the terrain and the seed."""

    mode: Annotated[str, OneOf(MODES)] = "normal"
    """Control mode: ``normal`` (clock-timed), ``impact`` (early contacts), ``impact+glide``
    (early and late contacts), ``impact+glide+height`` (and the body lowered into a glide,
    beyond the paper)."""
    gait: GaitConfig = field(default_factory=GaitConfig)
    collocation: CollocationConfig = field(default_factory=CollocationConfig)
    control: ControlConfig = field(default_factory=ControlConfig)
    events: EventConfig = field(default_factory=EventConfig)
    sim: SimConfig = field(default_factory=SimConfig)
    robot: RobotParams = field(default_factory=RobotParams)
    height: HeightConfig = field(default_factory=HeightConfig)
    """Used by ``impact+glide+height`` only (and only then part of :meth:`digest`)."""

    @property
    def impact_enabled(self) -> bool:
        return self.mode in ("impact", "impact+glide", "impact+glide+height")

    @property
    def glide_enabled(self) -> bool:
        return self.mode in ("impact+glide", "impact+glide+height")

    @property
    def height_enabled(self) -> bool:
        """The body is lowered into a glide (``impact+glide+height``)."""
        return self.mode == "impact+glide+height"

    def validate(self) -> RunConfig:
        """``self`` if every field is in its range and the sections fit together
        (:mod:`eventwalk.cross_checks`), else :class:`ConfigError`."""
        validate_fields(self, "")
        return self

    def cross_check(self, prefix: str) -> None:
        """The checks across sections (:mod:`eventwalk.cross_checks`)."""
        g, c, p = self.gait, self.control, self.robot
        check_leg_reach(p, cog_height=g.cog_height, swing_height=g.swing_height,
                        step_length=g.step_length, step_width=g.step_width)
        check_feet(p, step_width=g.step_width, on_sole={
            "gait.zmp_heel_offset": (g.zmp_heel_offset, "along"),
            "gait.zmp_toe_offset": (g.zmp_toe_offset, "along"),
            "gait.zmp_inward_offset": (g.zmp_inward_offset, "across"),
            "control.cop_back": (c.cop_back, "back"),
            "control.cop_front": (c.cop_front, "front"),
            "control.cop_side": (c.cop_side, "side"),
        })
        check_timing(t_dsp=g.t_dsp, t_min=self.events.t_min, step_time=g.step_time,
                     knot_spacing=self.collocation.knot_spacing,
                     contact_timeconst=p.contact_timeconst, physics_dt=self.sim.physics_dt)

    def replace(self, **sections: Any) -> RunConfig:
        """A copy with whole sections or ``mode`` replaced."""
        return dataclasses.replace(self, **sections)

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)

    def digest(self) -> str:
        """A stable hash of every value that acts in the mode (a sweep's cache key; the
        ``height`` section only in ``impact+glide+height``, so the paper's modes keep
        their keys)."""
        values = self.to_dict()
        if not self.height_enabled:
            del values["height"]
        text = json.dumps(values, sort_keys=True, default=str)
        return hashlib.sha256(text.encode()).hexdigest()[:16]
