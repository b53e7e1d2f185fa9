"""Every tunable number of eventwalk, typed and validated, with Lola's values as defaults.

A run is a pure function of ``(RunConfig, terrain, seed)``. Each section is a frozen
dataclass; :meth:`RunConfig.validate` checks every field against its allowed range and
raises :class:`ConfigError` with a one-line message naming the field and the range.

The robot's own parameter set (dimensions, masses, joint ranges, servo gains) lives in
:mod:`eventwalk.robot.params` and is part of :class:`RunConfig` as ``robot``.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
from dataclasses import dataclass, field
from typing import Any

from eventwalk.robot.params import RobotParams


class ConfigError(ValueError):
    """A configuration value outside its allowed range (one-line message)."""


def check_range(name: str, value: float, lo: float, hi: float) -> None:
    """Raise :class:`ConfigError` unless ``lo <= value <= hi`` and ``value`` is finite."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ConfigError(f"{name} must be a number in [{lo:g}, {hi:g}], got {value!r}")
    if not math.isfinite(value) or not lo <= value <= hi:
        raise ConfigError(f"{name} = {value!r} is out of range [{lo:g}, {hi:g}]")


def check_int(name: str, value: int, lo: int, hi: int) -> None:
    """Raise :class:`ConfigError` unless ``value`` is an integer in ``[lo, hi]``."""
    if isinstance(value, bool) or not isinstance(value, int):
        raise ConfigError(f"{name} must be an integer in [{lo}, {hi}], got {value!r}")
    if not lo <= value <= hi:
        raise ConfigError(f"{name} = {value} is out of range [{lo}, {hi}]")


@dataclass(frozen=True)
class GaitConfig:
    """Footstep and timing parameters (method.md §1, §4).

    ``step_time`` is one step, DSP plus SSP: ``t_d = dsp_fraction * step_time``,
    ``t_s = step_time - t_d`` (paper Fig. 3).
    """

    step_length: float = 0.30
    """Forward distance between consecutive footholds of the two feet [m]."""
    step_width: float = 0.19
    """Lateral distance between the two footholds [m] (Lola's hip spacing)."""
    step_time: float = 0.80
    """Duration of one step, DSP + SSP [s]."""
    dsp_fraction: float = 0.20
    """Share of ``step_time`` spent in double support."""
    n_steps: int = 20
    """Number of walking steps (the start and the stop step come on top)."""
    swing_height: float = 0.05
    """Clearance apex of the swing foot above the straight line between footholds [m]."""
    cog_height: float = 1.04
    """Height of the three-mass model's upper-body mass above the ground [m]."""
    start_time: float = 1.0
    """Standing time before the first step [s]."""
    stand_time: float = 2.0
    """Standing time after the last step [s]."""
    zmp_heel_offset: float = -0.03
    """ZMP at the start of an SSP, along the stance foot, from the ankle [m]."""
    zmp_toe_offset: float = 0.07
    """ZMP at the end of an SSP, along the stance foot, from the ankle [m]."""
    zmp_inward_offset: float = 0.02
    """Lateral ZMP offset from the ankle towards the body centre during an SSP [m]."""
    horizon_steps: int = 3
    """Steps in the CoG planning horizon (Lola: three)."""
    zmp_counter_fraction: float = 0.4
    """Share of ``start_time`` at which the initial DSP's ZMP passes its anticipatory
    counter-motion waypoint (solved by the first plan so that the walk starts from rest)."""

    @property
    def t_dsp(self) -> float:
        return self.dsp_fraction * self.step_time

    @property
    def t_ssp(self) -> float:
        return self.step_time - self.t_dsp

    def validate(self) -> None:
        check_range("gait.step_length", self.step_length, -0.3, 0.6)
        check_range("gait.step_width", self.step_width, 0.12, 0.35)
        check_range("gait.step_time", self.step_time, 0.3, 3.0)
        check_range("gait.dsp_fraction", self.dsp_fraction, 0.05, 0.6)
        check_int("gait.n_steps", self.n_steps, 1, 500)
        check_range("gait.swing_height", self.swing_height, 0.01, 0.2)
        check_range("gait.cog_height", self.cog_height, 0.7, 1.3)
        check_range("gait.start_time", self.start_time, 0.2, 10.0)
        check_range("gait.stand_time", self.stand_time, 0.0, 30.0)
        check_range("gait.zmp_heel_offset", self.zmp_heel_offset, -0.07, 0.1)
        check_range("gait.zmp_toe_offset", self.zmp_toe_offset, -0.07, 0.14)
        check_range("gait.zmp_inward_offset", self.zmp_inward_offset, -0.05, 0.07)
        check_int("gait.horizon_steps", self.horizon_steps, 2, 6)
        check_range("gait.zmp_counter_fraction", self.zmp_counter_fraction, 0.05, 0.95)


@dataclass(frozen=True)
class CollocationConfig:
    """Spline collocation of the CoG boundary value problem (method.md §3)."""

    knot_spacing: float = 0.04
    """Spacing of the cubic B-spline knots [s]."""
    points_per_interval: int = 2
    """Collocation points per knot interval (over-determined for > 1)."""
    boundary_weight: float = 1e3
    """Weight of the soft terminal boundary rows relative to the ODE rows."""
    initial_acc_weight: float = 1.0
    """Weight of the soft initial-acceleration row at a replan, in ZMP-error units relative to
    one ODE row (0 disables it)."""
    terminal_preview: float = 1.5
    """Preview beyond the horizon's end for the terminal capture condition [s]: the divergent
    component's target is the ZMP ahead, exponentially weighted over this time (0: the ZMP
    at the horizon's end)."""

    def validate(self) -> None:
        check_range("collocation.knot_spacing", self.knot_spacing, 0.005, 0.2)
        check_int("collocation.points_per_interval", self.points_per_interval, 1, 8)
        check_range("collocation.boundary_weight", self.boundary_weight, 1.0, 1e8)
        check_range("collocation.initial_acc_weight", self.initial_acc_weight, 0.0, 1e8)
        check_range("collocation.terminal_preview", self.terminal_preview, 0.0, 10.0)


@dataclass(frozen=True)
class ControlConfig:
    """Feedback control gains (method.md §6, Buschmann et al. IROS 2009)."""

    incl_kp: float = 600.0
    """Inclination control, proportional gain [N m / rad]."""
    incl_kd: float = 60.0
    """Inclination control, derivative gain [N m s / rad]."""
    torque_gain: float = 0.006
    """Foot torque admittance ``K_T`` about y (pitch: the CoP along the foot) [rad / (N m s)]
    (the method's 0.02 is for Lola's softer feet; with these contacts it oscillates)."""
    torque_gain_roll: float = 0.002
    """Foot torque admittance ``K_T`` about x (roll: the CoP across the foot) [rad / (N m s)]."""
    torque_tau: float = 0.2
    """Foot torque admittance return time constant ``tau`` [s]."""
    force_gain: float = 1e-3
    """Foot force-difference admittance ``K_F`` [m / (N s)]."""
    force_tau: float = 0.2
    """Foot force admittance return time constant [s]."""
    swing_force_gain: float = 3e-3
    """Admittance ``K_S`` lifting a swing foot that touches before the planned end of its
    swing [m / (N s)] (its planned load is zero); in the modes with the impact phase only."""
    swing_release: float = 0.01
    """Time constant with which that lift is released once the DSP begins [s]."""
    max_foot_rotation: float = 0.15
    """Clamp on the admittance foot rotation [rad]."""
    max_foot_dz_rate: float = 0.06
    """Speed limit of the force-difference admittance [m/s] (``K_F m g`` with Lola's
    ``K_F ~ 1e-4``): a foot that finds no ground in the DSP is lowered this fast."""
    touchdown_speed: float = 0.0
    """In double support, a foot whose load share rises but which carries less than
    ``touchdown_force`` is lowered at least this fast [m/s] (0 disables)."""
    touchdown_force: float = 50.0
    """Normal force [N] below which a foot taking the load has not found the ground."""
    max_foot_dz: float = 0.05
    """Clamp on the admittance foot height change in double support [m]."""
    swing_height_gain: float = 20.0
    """Integral gain ``K`` of the swing foot's height feedback from the encoders [1/s]
    (:mod:`~eventwalk.control.swing_height`; 0: off)."""
    swing_height_clearance: float = 0.001
    """Height above the stance foot's (loaded) level at which that feedback ends the swing
    [m]."""
    swing_height_max: float = 0.004
    """Bound on the swing height correction [m]."""
    swing_height_release: float = 0.02
    """Time constant with which the swing height correction is released after the SSP [s]."""
    max_glide_dz: float = 0.12
    """Clamp on how far the force control may lower a gliding swing foot [m]."""
    cop_back: float = 0.05
    """A foot's desired centre of pressure is kept at most this far behind its ankle [m]
    (the sole reaches 0.07 m back; a reference outside it winds the admittance up)."""
    cop_front: float = 0.08
    """... at most this far ahead of its ankle [m] (the heel segment ends 0.09 m ahead)."""
    cop_side: float = 0.055
    """... and at most this far to either side of its ankle [m] (half sole width 0.075)."""

    def validate(self) -> None:
        check_range("control.incl_kp", self.incl_kp, 0.0, 1e5)
        check_range("control.incl_kd", self.incl_kd, 0.0, 1e4)
        check_range("control.torque_gain", self.torque_gain, 0.0, 1.0)
        check_range("control.torque_gain_roll", self.torque_gain_roll, 0.0, 1.0)
        check_range("control.torque_tau", self.torque_tau, 0.005, 10.0)
        check_range("control.force_gain", self.force_gain, 0.0, 0.01)
        check_range("control.force_tau", self.force_tau, 0.005, 10.0)
        check_range("control.swing_force_gain", self.swing_force_gain, 0.0, 0.1)
        check_range("control.swing_release", self.swing_release, 0.002, 1.0)
        check_range("control.max_foot_rotation", self.max_foot_rotation, 0.0, 0.5)
        check_range("control.max_foot_dz", self.max_foot_dz, 0.0, 0.2)
        check_range("control.touchdown_speed", self.touchdown_speed, 0.0, 2.0)
        check_range("control.touchdown_force", self.touchdown_force, 0.0, 600.0)
        check_range("control.max_foot_dz_rate", self.max_foot_dz_rate, 0.001, 10.0)
        check_range("control.max_glide_dz", self.max_glide_dz, 0.0, 0.3)
        check_range("control.swing_height_gain", self.swing_height_gain, 0.0, 1000.0)
        check_range("control.swing_height_clearance", self.swing_height_clearance, -0.01, 0.01)
        check_range("control.swing_height_max", self.swing_height_max, 0.0, 0.05)
        check_range("control.swing_height_release", self.swing_height_release, 0.002, 1.0)
        check_range("control.cop_back", self.cop_back, 0.0, 0.3)
        check_range("control.cop_front", self.cop_front, 0.0, 0.3)
        check_range("control.cop_side", self.cop_side, 0.0, 0.2)


@dataclass(frozen=True)
class EventConfig:
    """Contact detection and the event phases (method.md §5, paper eqs. 2-10)."""

    contact_force: float = 60.0
    """F/T normal force above which a foot is in contact [N]."""
    contact_touch: float = 2.0
    """Sole switch force above which a sole area reports contact [N] (a switch: a foot
    resting on the ground with no load yet must register, or every on-time touchdown of a
    lag-free swing would start a glide)."""
    contact_debounce: int = 3
    """Consecutive cycles a contact must persist before it counts."""
    liftoff_ignore: float = 0.3
    """Share of the SSP at its start during which contact is ignored (lift-off)."""
    safety_margin: float = 0.03
    """ZMP safety margin behind the stance foot's front edge in the glide phase, eq. (4) [m]."""
    energy_k: float = 0.75
    """Heuristic factor ``k`` of eq. (8)."""
    replan_glide_time: float = 0.2
    """Glide duration above which footstep ``n+1`` is replanned, eq. (10) [s]."""
    t_min: float = 0.001
    """Minimum DSP duration ``t_min`` of eq. (3) [s] (one control cycle)."""
    glide_lower_speed: float = 0.5
    """Speed at which the force control lowers a gliding swing foot at most [m/s]."""
    glide_force_gain: float = 3e-3
    """Vertical admittance ``K_F`` lowering a gliding swing foot [m / (N s)]: with the load
    shifting towards the foot over a DSP's duration it reaches ``glide_lower_speed`` after
    about a quarter of it."""
    glide_blend_time: float = 0.0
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
    glide_body_share: float = 0.5
    """Share of a gliding swing foot's descent by which the upper body is lowered too (as
    the DSP's force-difference law shares it between the legs)."""
    nominal_window: float = 0.04
    """A touchdown this close to the planned end of the SSP is reported ``nominal`` [s]."""
    stop_time: float = 0.05
    """Duration of the impact phase's stop trajectory of the swing foot [s] (at most the
    rest of the SSP)."""

    def validate(self) -> None:
        check_range("events.contact_force", self.contact_force, 1.0, 600.0)
        check_range("events.contact_touch", self.contact_touch, 0.1, 600.0)
        check_int("events.contact_debounce", self.contact_debounce, 1, 50)
        check_range("events.liftoff_ignore", self.liftoff_ignore, 0.0, 0.9)
        check_range("events.safety_margin", self.safety_margin, 0.0, 0.1)
        check_range("events.energy_k", self.energy_k, 0.0, 2.0)
        check_range("events.replan_glide_time", self.replan_glide_time, 0.0, 5.0)
        check_range("events.t_min", self.t_min, 0.001, 0.5)
        check_range("events.glide_lower_speed", self.glide_lower_speed, 0.0, 2.0)
        check_range("events.nominal_window", self.nominal_window, 0.0, 0.2)
        check_range("events.glide_body_share", self.glide_body_share, 0.0, 1.0)
        check_range("events.glide_force_gain", self.glide_force_gain, 0.0, 0.1)
        check_range("events.glide_blend_time", self.glide_blend_time, 0.0, 1.0)
        check_range("events.stop_time", self.stop_time, 0.001, 0.5)


@dataclass(frozen=True)
class SimConfig:
    """Simulation settings: time step, limits of a run, sensor noise."""

    control_dt: float = 0.001
    """Control cycle [s] (Lola: 1 ms)."""
    physics_substeps: int = 2
    """Physics steps per control cycle."""
    max_time: float = 60.0
    """Hard limit on simulated time [s]."""
    imu_noise_deg: float = 0.02
    """Standard deviation of the IMU orientation noise [deg] (seeded)."""
    ft_noise: float = 1.0
    """Standard deviation of the F/T force noise [N] (seeded)."""
    ft_torque_noise: float = 0.05
    """Standard deviation of the F/T torque noise [N m] (seeded)."""

    @property
    def physics_dt(self) -> float:
        return self.control_dt / self.physics_substeps

    def validate(self) -> None:
        check_range("sim.control_dt", self.control_dt, 0.0005, 0.005)
        check_int("sim.physics_substeps", self.physics_substeps, 1, 10)
        check_range("sim.max_time", self.max_time, 0.1, 3600.0)
        check_range("sim.imu_noise_deg", self.imu_noise_deg, 0.0, 5.0)
        check_range("sim.ft_noise", self.ft_noise, 0.0, 50.0)
        check_range("sim.ft_torque_noise", self.ft_torque_noise, 0.0, 5.0)


MODES = ("normal", "impact", "impact+glide")


@dataclass(frozen=True)
class RunConfig:
    """Everything that determines a run, but the terrain and the seed."""

    mode: str = "normal"
    gait: GaitConfig = field(default_factory=GaitConfig)
    collocation: CollocationConfig = field(default_factory=CollocationConfig)
    control: ControlConfig = field(default_factory=ControlConfig)
    events: EventConfig = field(default_factory=EventConfig)
    sim: SimConfig = field(default_factory=SimConfig)
    robot: RobotParams = field(default_factory=RobotParams)

    @property
    def impact_enabled(self) -> bool:
        return self.mode in ("impact", "impact+glide")

    @property
    def glide_enabled(self) -> bool:
        return self.mode == "impact+glide"

    def validate(self) -> RunConfig:
        if self.mode not in MODES:
            raise ConfigError(f"mode = {self.mode!r} is not one of {', '.join(MODES)}")
        self.gait.validate()
        self.collocation.validate()
        self.control.validate()
        self.events.validate()
        self.sim.validate()
        self.robot.validate()
        return self

    def replace(self, **sections: Any) -> RunConfig:
        """A copy with whole sections or ``mode`` replaced."""
        return dataclasses.replace(self, **sections)

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)

    def digest(self) -> str:
        """A stable hash of every value (used as part of a sweep's cache key)."""
        text = json.dumps(self.to_dict(), sort_keys=True, default=str)
        return hashlib.sha256(text.encode()).hexdigest()[:16]
