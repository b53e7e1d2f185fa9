"""Hybrid position/force feedback control (method.md §6; Buschmann et al., IROS 2009).

The ideal pattern is modified in three steps every control cycle:

1. **Inclination control.** The upper body's roll/pitch error from the IMU gives a correcting
   moment added to the ideal (zero) contact moment about the reference ZMP::

       dT = Kp (phi_d - phi) + Kd (phid_d - phid),     phi_d = phid_d = 0

   A positive pitch (leaning forward) asks for a negative ground moment about y, i.e. a
   centre of pressure moved towards the toes, which rights the robot.
2. **Load split.** The desired total force ``F = (0, 0, m g)`` and moment act at the ZMP
   reference; foot ``i`` carries the share ``lambda_i`` of the load distribution::

       F_i = lambda_i F,   T_i = lambda_i (dT + (c_i - p_i) x F)

   with ``p_i`` the foot's ground point under the ankle and ``c_i`` its reference centre of
   pressure: the ZMP reference in single support; in double support the foot's own end of
   the ZMP ramp, so that ``sum_i lambda_i c_i`` is the ZMP reference (a CoP between the feet
   cannot be asked of either foot).
3. **Foot admittance** on the ideal foot poses (position-controlled robot, so force control
   means moving the foot targets). Per foot, for roll and pitch::

       d(dphi)/dt = K_T (T_meas - T_des) - dphi / tau

   with separate gains about x (roll, ``torque_gain_roll``) and y (pitch, ``torque_gain``).
   Each foot's reference CoP is first clipped into its sole less a margin
   (``cop_back``/``cop_front``/``cop_side``): in the first and the last double support one
   end of the ZMP ramp lies between the feet, and a CoP the sole cannot produce would only
   wind the admittance up against the sole's edge (both feet rolled the same way, the upper
   body tilted by up to a degree).
   ``T`` here is the moment the ground exerts on the foot about its ground point: a foot
   pushed harder on its heel than desired yields heel-up (positive pitch), which is how a
   compliant foot behaves, and moves the centre of pressure towards the desired one. (The
   method's ``K_T (T_d - T)`` is the same law written for the moment the foot exerts on the
   ground.) In double support the difference of the normal forces is controlled too::

       d(dz)/dt = K_F (dF_des - dF_meas) - dz / tau,   dF = F_left - F_right

   and the feet are moved by ``-dz/2`` (left) and ``+dz/2`` (right): a left foot that
   carries less than its share is lowered. The law's speed is limited
   (``max_foot_dz_rate``); and since the desired load of the foot that takes it over ramps
   up from zero, a foot whose share rises while it carries less than ``touchdown_force``
   (it touched down a millimetre short of the ground) is lowered at least at
   ``touchdown_speed``. A swing foot is position controlled: its
   offsets return to zero with ``tau``. Its planned load is zero, so when it touches the
   ground before the planned end of the swing (flat ground, the robot a millimetre lower
   than planned) a vertical law lifts it by ``d(dz_s)/dt = K_S F_s - dz_s / tau``
   instead of letting it push the robot over. That yield is a response to early contact,
   so it is off (``swing_yield=False``) in the paper's ``normal`` mode, whose swing foot is
   purely position controlled ("without either EC or LC response", method.md §6.3).
"""

from __future__ import annotations

import math
from typing import NamedTuple

from eventwalk.config import ControlConfig
from eventwalk.types import GRAVITY, LEFT, RIGHT, SIDES, Side

XY = tuple[float, float]
"""A horizontal point or moment ``(x, y)``."""


class Inclination(NamedTuple):
    """The upper body's roll and pitch from the IMU [rad] and their rates [rad/s]."""

    roll: float
    pitch: float
    roll_rate: float
    pitch_rate: float


class FootTask(NamedTuple):
    """What the stabilizer knows of one foot this cycle.

    Attributes:
        force_controlled: the foot is under force control (a stance foot, a foot in double
            support or gliding down); otherwise it is position controlled.
        contact: the foot is sensed in contact (debounced).
        share: its share of the load distribution (0..1).
        ground_xy: its planned ground point under the ankle.
        cop_ref: its reference centre of pressure (the ZMP reference for a single stance
            foot; in double support its own end of the ZMP ramp).
        fz: its measured normal force [N].
        cop: its measured centre of pressure (NaN when unloaded).
    """

    force_controlled: bool
    contact: bool
    share: float
    ground_xy: XY
    cop_ref: XY
    fz: float
    cop: XY


class FootOffset(NamedTuple):
    """The admittance's modification of one ideal foot pose: the sole's roll and pitch about
    the ankle [rad] and a vertical offset [m]."""

    roll: float
    pitch: float
    dz: float


class FootOffsets(NamedTuple):
    """Both feet's :class:`FootOffset`."""

    left: FootOffset
    right: FootOffset

    def of(self, side: Side) -> FootOffset:
        return self.left if side is LEFT else self.right


def inclination_moment(inc: Inclination, cfg: ControlConfig) -> XY:
    """The correcting moment ``dT = (dT_x, dT_y)`` of the inclination control [N m]."""
    return (
        -cfg.incl_kp * inc.roll - cfg.incl_kd * inc.roll_rate,
        -cfg.incl_kp * inc.pitch - cfg.incl_kd * inc.pitch_rate,
    )


def desired_foot_moment(share: float, d_moment: XY, cop_ref: XY, foot: XY, fz: float) -> XY:
    """Desired ground moment ``(T_x, T_y)`` on one foot about its ground point.

    ``T_i = lambda_i (dT + (c_i - p_i) x F)`` with ``F = (0, 0, fz)``:
    ``(p x F)_x = p_y fz`` and ``(p x F)_y = -p_x fz``.
    """
    dx = cop_ref[0] - foot[0]
    dy = cop_ref[1] - foot[1]
    return share * (d_moment[0] + dy * fz), share * (d_moment[1] - dx * fz)


def clip_cop(cop: XY, foot: XY, cfg: ControlConfig) -> XY:
    """A foot's reference CoP kept inside its sole (less a margin, ``cfg.cop_*``).

    In the first and the last double support the ZMP ramp starts (ends) between the feet,
    so one foot's end of the ramp is outside it: the admittance would wind up against the
    sole's edge and tilt the robot.
    """
    dx = min(max(cop[0] - foot[0], -cfg.cop_back), cfg.cop_front)
    dy = min(max(cop[1] - foot[1], -cfg.cop_side), cfg.cop_side)
    return foot[0] + dx, foot[1] + dy


def measured_foot_moment(fz: float, cop: XY, foot: XY) -> XY:
    """Measured ground moment ``(T_x, T_y)`` on a foot about its ground point, from its CoP
    (zero for an unloaded foot or an undefined CoP)."""
    if fz <= 0.0 or not (math.isfinite(cop[0]) and math.isfinite(cop[1])):
        return 0.0, 0.0
    return (cop[1] - foot[1]) * fz, -(cop[0] - foot[0]) * fz


class Stabilizer:
    """Inclination control, load split and foot admittance, integrated at the control rate.

    Args:
        cfg: the gains.
        total_mass: the robot's mass [kg] (the desired total normal force is its weight).
        dt: the control cycle [s].
        swing_yield: whether a position-controlled swing foot yields to an early touch.
    """

    def __init__(
        self, cfg: ControlConfig, total_mass: float, dt: float, *, swing_yield: bool = True
    ) -> None:
        self.cfg = cfg
        self.swing_gain = cfg.swing_force_gain if swing_yield else 0.0
        """``K_S`` in use: the config's, or 0 when the swing foot does not yield."""
        self.weight = total_mass * GRAVITY
        self.dt = dt
        self.rot: dict[Side, XY] = {s: (0.0, 0.0) for s in SIDES}
        """Each foot's admittance rotation (roll, pitch) [rad]."""
        self.dz = 0.0
        """The double support's force-difference offset (``+dz`` lowers the left foot) [m]."""
        self.dz_swing: dict[Side, float] = {s: 0.0 for s in SIDES}
        """Each foot's early-touch lift [m]."""
        self.last_share: dict[Side, float] = {s: 0.5 for s in SIDES}

    def update(self, inc: Inclination, left: FootTask, right: FootTask) -> FootOffsets:
        """One control cycle: the three steps of the module docstring."""
        feet = {LEFT: left, RIGHT: right}
        d_moment = inclination_moment(inc, self.cfg)
        for side, foot in feet.items():
            self.rot[side] = self._admittance(self.rot[side], foot, d_moment)
        both = left.force_controlled and right.force_controlled
        self.dz = self._force_difference(left, right, both)
        for side, foot in feet.items():
            self.dz_swing[side] = self._swing_lift(self.dz_swing[side], foot, both)
        return FootOffsets(
            FootOffset(*self.rot[LEFT], -0.5 * self.dz + self.dz_swing[LEFT]),
            FootOffset(*self.rot[RIGHT], 0.5 * self.dz + self.dz_swing[RIGHT]),
        )

    def _admittance(self, rot: XY, foot: FootTask, d_moment: XY) -> XY:
        """``d(dphi)/dt = K_T (T_meas - T_des) - dphi / tau`` about x and y, bounded."""
        cfg, dt = self.cfg, self.dt
        decay = dt / cfg.torque_tau
        r_x, r_y = rot
        r_x -= r_x * decay
        r_y -= r_y * decay
        if foot.force_controlled and foot.contact:
            ref = clip_cop(foot.cop_ref, foot.ground_xy, cfg)
            des_x, des_y = desired_foot_moment(
                foot.share, d_moment, ref, foot.ground_xy, self.weight
            )
            meas_x, meas_y = measured_foot_moment(foot.fz, foot.cop, foot.ground_xy)
            # roll about x: a moment +x on the foot yields +x rotation, likewise y.
            r_x += cfg.torque_gain_roll * (meas_x - des_x) * dt
            r_y += cfg.torque_gain * (meas_y - des_y) * dt
        lim = cfg.max_foot_rotation
        return min(max(r_x, -lim), lim), min(max(r_y, -lim), lim)

    def _force_difference(self, left: FootTask, right: FootTask, both: bool) -> float:
        """``d(dz)/dt = K_F (dF_des - dF_meas) - dz / tau`` in double support, bounded in
        speed and size, with the touchdown's minimum lowering speed."""
        cfg, dt = self.cfg, self.dt
        dz = self.dz
        dz -= dz * (dt / cfg.force_tau)
        # in double support the normal-force difference is controlled whether or not a foot
        # is sensed on the ground yet: an unloaded foot that should carry load is lowered
        if both:
            df_des = (left.share - right.share) * self.weight
            df_meas = left.fz - right.fz
            # the admittance's speed is bounded (Lola's K_F ~ 1e-4 m/(N s) times its weight):
            # small corrections are fast, large height differences are found slowly
            rate = cfg.force_gain * (df_des - df_meas)
            lim = cfg.max_foot_dz_rate
            dz += (lim if rate > lim else -lim if rate < -lim else rate) * dt
            # touchdown: a foot taking the load (its share rising) that has not found the
            # ground yet is lowered at least at touchdown_speed; the law above starts slowly
            # because the desired load ramps up from zero (+dz lowers the left foot)
            for side, foot in ((LEFT, left), (RIGHT, right)):
                if foot.share > self.last_share[side] and foot.fz < cfg.touchdown_force:
                    dz += side.sign * cfg.touchdown_speed * dt
        self.last_share = {LEFT: left.share, RIGHT: right.share}
        return float(min(max(dz, -cfg.max_foot_dz), cfg.max_foot_dz))

    def _swing_lift(self, z: float, foot: FootTask, both: bool) -> float:
        """``d(dz_s)/dt = K_S F_s - dz_s / tau`` for a position-controlled foot that touches.

        A swing foot that touches the ground early carries no load in the plan (share 0):
        its height yields to the sensed force until the DSP begins; in double support the
        lift is released (within ``swing_release`` s) and the force-difference law takes over.
        """
        cfg, dt = self.cfg, self.dt
        release = dt / (cfg.swing_release if both else cfg.force_tau)
        z = z * (1.0 - release)
        if not foot.force_controlled and foot.contact:
            z += self.swing_gain * max(foot.fz, 0.0) * dt  # lift
        return float(min(max(z, -cfg.max_foot_dz), cfg.max_foot_dz))
