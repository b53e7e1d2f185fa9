"""Every tunable number of eventwalk, typed and validated, with Lola's values as defaults.

A run is a pure function of ``(RunConfig, terrain, seed)``. Each section is a frozen
dataclass whose fields declare their range and unit beside them
(``Annotated[float, Range(lo, hi, unit)]``, read by :mod:`eventwalk.checks`);
:meth:`RunConfig.validate` checks every field's type and range, then the checks that
involve several fields (:mod:`eventwalk.cross_checks`), and raises :class:`ConfigError`
with a one-line message naming the dotted field and its range. Files:
:mod:`eventwalk.config_file` (TOML).

The events' section, :class:`EventConfig`, is :mod:`eventwalk.event_config`. The robot's own
parameter set (dimensions, masses, joint ranges, servo gains) lives in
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
from eventwalk.event_config import EventConfig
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
            "events.conform_edge_band": (self.events.conform_edge_band, "side"),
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
