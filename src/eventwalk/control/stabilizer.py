"""Hybrid position/force feedback control (method.md §6; Buschmann et al., IROS 2009).

The ideal pattern is modified in three steps every control cycle:

1. **Inclination control.** The upper body's roll/pitch error from the IMU gives a correcting
   moment added to the ideal (zero) contact moment about the reference ZMP::

       dT = Kp (phi_d - phi) + Kd (phid_d - phid),     phi_d = phid_d = 0

   A positive pitch (leaning forward) asks for a negative ground moment about y, i.e. a
   centre of pressure moved towards the toes, which rights the robot. Beyond the paper
   (``events.dcm_feedback``, the event-based modes), the DCM feedback's ZMP shift ``dp``
   (control/dcm_feedback.py, eq. X3) adds the moment of the load moved by it,
   ``dT += m g (dp_y, -dp_x)`` (eq. X4), so every loaded foot's reference CoP moves by ``dp``.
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
   Beyond the paper (``events.ankle_conform``, the event-based modes): an axis of a foot
   whose CoP misses its reference by more than ``e_c`` (``events.conform_cop_error``) while
   it stands alone (its planned load share ``lambda_i`` at least ``s_c``,
   ``events.conform_share``) and carries at least ``lambda_c m g``
   (``events.conform_load``) is *held* until the foot leaves the ground: it returns with
   ``tau_s`` (``events.conform_tau``) instead of ``tau``, and about x turns with ``K_T,s``
   (``events.conform_gain_roll``)::

       held:  |T_meas - T_des| > e_c F_z,  lambda_i >= s_c,  F_z >= lambda_c m g  (A1)
       d(dphi)/dt = K_T,s (T_meas - T_des) - dphi / tau_s     while held        (A2)

   so a sole on tilted support (a tile's edge under one side) keeps the tilt that brings
   its CoP to the reference: with the paper's ``tau`` the steady rotation is
   ``K_T tau dT``, 0.7 deg for a 30 N m moment error about x, and a foot across a 1 cm step
   stays on its edge. In double support the load moves between the feet and the CoPs run
   centimetres off their references on flat ground too: a foot held there rolls the robot
   by 2 deg (measured), so only a single stance foot is held (on flat ground ``impact``
   then walks bit-identical to the paper's law, ``impact+glide`` within 0.05 mm of ZMP RMS).
   A held foot whose CoP is pinned at its *inner* side edge (within ``conform_edge_band``
   of it, on the other foot's side; ``y_e`` is half the sole's width less the band) while
   the DCM feedback's shift ``dp_y`` (eq. X3) asks for the ZMP on the outer side rolls
   towards that side at the fixed speed ``w_e`` (``events.conform_edge_speed``; 0: off) instead of
   eq. (A2)'s moment law (``s``: +1 for the right foot, -1 for the left)::

       s (y_cop - y_p) > y_e,  s dp_y < 0:   d(dphi_x)/dt = -w_e sign(dp_y) - dphi_x / tau_s   (A3)

   A sole whose inner strip rests on a higher tile is supported on that strip alone, its
   CoP at the edge: the moment law turns it at ``K_T,s dT``, 0.15 rad/s for 25 N m, too
   slowly to bring the outer side down before the DCM has left the sole outwards (no step
   can catch a fall away from the other foot). A CoP at the outer edge with the DCM outside
   it is the walk's own weight shift, which the next step catches: (A3) leaves it alone.
   Along the sole the same holds for an end over lower ground: a heel that caught a drop's
   edge with the toe over the tread below, or a toe on a box with the heel in the air,
   presses only at the edge, its CoP pinned there, and the moment law turns it at
   ``K_T dT`` (0.18 rad/s for 30 N m) to the admittance's bound of 0.15 rad, where the toe
   of a sole 3 cm past a 4 cm drop needs 0.25 rad. A held foot whose CoP misses its
   reference by ``e_p`` along the sole (``events.conform_pitch_error``) while the sole area
   on the side of the reference (the toe segment for a reference ahead, the heel for one
   behind) carries at most the switch threshold ``F_s`` (``events.contact_touch``) turns
   that end down at the fixed speed ``w_p`` (``events.conform_pitch_speed``; 0: off), to
   ``phi_p`` (``events.conform_pitch_max``)::

       |T_y,meas - T_y,des| > e_p F_z,  F_area <= F_s:
           d(dphi_y)/dt = w_p sign(T_y,meas - T_y,des) - dphi_y / tau_s              (A4)

   until that end's switch closes (it found the ground) or the error falls under ``e_p``.
   On flat ground the end to be lowered is on the ground or a few millimetres above it:
   its switch closes within a few cycles and the moment law takes over. An end that carries
   load is never turned down (a robot leaning back on its heel, asked for a CoP further
   back). A pitch beyond 0.15 rad returns with the paper's ``tau`` once the foot leaves the
   ground.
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

The laws are scalar code compiled by numba (:data:`~eventwalk.control.kinematics.jit`):
:meth:`Stabilizer.update` is one compiled call that takes the gains, the last cycle's state
and this cycle's records as plain tuples and returns the new state and the offsets.
"""

from __future__ import annotations

import math
from typing import NamedTuple, TypeVar

from eventwalk.config import ControlConfig
from eventwalk.control.kinematics import jit
from eventwalk.types import GRAVITY, LEFT, RIGHT, Side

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
        sole: its sole switches' normal forces, ``(heel, toe)`` [N].
    """

    force_controlled: bool
    contact: bool
    share: float
    ground_xy: XY
    cop_ref: XY
    fz: float
    cop: XY
    sole: XY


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


@jit
def _inclination_moment(inc: Inclination, kp: float, kd: float) -> XY:
    roll, pitch, roll_rate, pitch_rate = inc
    return -kp * roll - kd * roll_rate, -kp * pitch - kd * pitch_rate


def inclination_moment(inc: Inclination, cfg: ControlConfig) -> XY:
    """The correcting moment ``dT = (dT_x, dT_y)`` of the inclination control [N m]."""
    return _inclination_moment(_plain(inc), float(cfg.incl_kp), float(cfg.incl_kd))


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
def _clip_cop(cop: XY, foot: XY, back: float, front: float, side: float) -> XY:
    dx = min(max(cop[0] - foot[0], -back), front)
    dy = min(max(cop[1] - foot[1], -side), side)
    return foot[0] + dx, foot[1] + dy


def clip_cop(cop: XY, foot: XY, cfg: ControlConfig) -> XY:
    """A foot's reference CoP kept inside its sole (less a margin, ``cfg.cop_*``).

    In the first and the last double support the ZMP ramp starts (ends) between the feet,
    so one foot's end of the ramp is outside it: the admittance would wind up against the
    sole's edge and tilt the robot.
    """
    return _clip_cop(
        (float(cop[0]), float(cop[1])), (float(foot[0]), float(foot[1])),
        float(cfg.cop_back), float(cfg.cop_front), float(cfg.cop_side),
    )  # fmt: skip


@jit
def measured_foot_moment(fz: float, cop: XY, foot: XY) -> XY:
    """Measured ground moment ``(T_x, T_y)`` on a foot about its ground point, from its CoP
    (zero for an unloaded foot or an undefined CoP)."""
    if fz <= 0.0 or not (math.isfinite(cop[0]) and math.isfinite(cop[1])):
        return 0.0, 0.0
    return (cop[1] - foot[1]) * fz, -(cop[0] - foot[0]) * fz


class _Gains(NamedTuple):
    """The stabilizer's constants: :class:`ControlConfig`'s, ``K_S`` in use, the weight and
    the control cycle (the compiled step takes them as a plain tuple)."""

    incl_kp: float
    incl_kd: float
    torque_gain: float
    torque_gain_roll: float
    torque_tau: float
    max_foot_rotation: float
    cop_back: float
    cop_front: float
    cop_side: float
    force_gain: float
    force_tau: float
    max_foot_dz_rate: float
    max_foot_dz: float
    touchdown_force: float
    touchdown_speed: float
    swing_gain: float
    swing_release: float
    weight: float
    dt: float
    conform_tau: float
    conform_gain_roll: float
    conform_error: float
    conform_load: float
    conform_share: float
    conform_edge: float
    conform_edge_speed: float
    conform_pitch_error: float
    conform_pitch_speed: float
    conform_pitch_max: float
    conform_touch: float


class Conform(NamedTuple):
    """The constants of eqs. (A1-A4) (``EventConfig.conform_*``, beyond the paper)."""

    tau: float
    """``tau_s``: the return time constant of a held axis [s]."""
    gain_roll: float
    """``K_T,s``: the roll admittance of a held axis [rad / (N m s)]."""
    cop_error: float
    """``e_c``: the CoP error that holds an axis [m]."""
    load: float
    """``lambda_c``: the share of the weight the foot must carry."""
    share: float
    """``s_c``: the planned load share from which a foot stands alone."""
    edge: float = math.inf
    """``y_e``: the inward CoP offset from the foot's ground point beyond which the CoP is
    pinned at the sole's inner edge (eq. A3) [m]."""
    edge_speed: float = 0.0
    """``w_e``: the roll speed of eq. (A3) [rad/s] (0: off)."""
    pitch_error: float = math.inf
    """``e_p``: the CoP error along the sole beyond which eq. (A4) turns a held foot [m]."""
    pitch_speed: float = 0.0
    """``w_p``: the pitch speed of eq. (A4) [rad/s] (0: off)."""
    pitch_max: float = 0.0
    """Bound on a held foot's pitch under eq. (A4) [rad]."""
    touch: float = 0.0
    """``F_s``: the sole switch force above which a sole area is loaded (eq. A4) [N]."""


class _State(NamedTuple):
    """What the stabilizer carries from one cycle to the next (a plain tuple for the
    compiled step)."""

    roll_left: float
    pitch_left: float
    roll_right: float
    pitch_right: float
    dz: float
    dz_swing_left: float
    dz_swing_right: float
    share_left: float
    share_right: float
    hold_left_roll: float
    hold_left_pitch: float
    hold_right_roll: float
    hold_right_pitch: float


_Record = TypeVar("_Record", Inclination, FootTask)


def _plain(record: _Record) -> _Record:
    """``record`` as a plain tuple (numba takes a plain tuple faster than a NamedTuple; the
    compiled code reads the fields by position)."""
    return tuple(record)  # type: ignore[return-value]


@jit
def _admittance(
    g: tuple[float, ...], r_x: float, r_y: float, hold_x: float, hold_y: float,
    foot: FootTask, d_moment: XY, shift_y: float, inner: float,
) -> tuple[float, float, float, float]:
    """``d(dphi)/dt = K_T (T_meas - T_des) - dphi / tau`` about x and y, bounded; an axis
    held by eq. (A1) (``hold_* = 1``) integrates with ``tau_s`` (and ``K_T,s`` about x), or
    about x at eq. (A3)'s fixed speed, about y at eq. (A4)'s. ``shift_y``: eq. (X4)'s
    ``m g dp_y`` (only its sign, the side of the DCM feedback's shift, is read); ``inner``:
    ``s``, the side of the other foot in y (+1 for the right foot, -1 for the left)."""
    (_, _, torque_gain, torque_gain_roll, torque_tau, max_rotation, cop_back, cop_front,
     cop_side, _, _, _, _, _, _, _, _, weight, dt, conform_tau, conform_gain_roll,
     conform_error, conform_load, conform_share, conform_edge, edge_speed, pitch_error,
     pitch_speed, pitch_max, touch) = g  # fmt: skip
    force_controlled, contact, share, ground_xy, cop_ref, fz, cop, sole = foot
    err_x = err_y = 0.0
    if force_controlled and contact:
        ref = _clip_cop(cop_ref, ground_xy, cop_back, cop_front, cop_side)
        des_x, des_y = desired_foot_moment(share, d_moment, ref, ground_xy, weight)
        meas_x, meas_y = measured_foot_moment(fz, cop, ground_xy)
        err_x, err_y = meas_x - des_x, meas_y - des_y
        # (A1): a loaded foot whose CoP misses its reference by e_c holds that axis
        if share >= conform_share and fz >= conform_load * weight:
            if abs(err_x) > conform_error * fz:
                hold_x = 1.0
            if abs(err_y) > conform_error * fz:
                hold_y = 1.0
    else:
        hold_x = hold_y = 0.0
    r_x -= r_x * (dt / (conform_tau if hold_x > 0.0 else torque_tau))
    r_y -= r_y * (dt / (conform_tau if hold_y > 0.0 else torque_tau))
    # roll about x: a moment +x on the foot yields +x rotation, likewise y.
    # (A3): a held foot whose CoP is pinned at its inner edge while the DCM feedback asks
    # the ZMP outwards rolls its outer side down (+y down for a shift +y)
    off_y = cop[1] - ground_xy[1]
    if (hold_x > 0.0 and edge_speed > 0.0 and off_y * inner > conform_edge
            and shift_y * inner < 0.0):
        r_x += (-edge_speed if shift_y > 0.0 else edge_speed) * dt
    else:
        r_x += (conform_gain_roll if hold_x > 0.0 else torque_gain_roll) * err_x * dt
    # (A4): a held foot whose CoP stays e_p off its reference along the sole (a heel on
    # an edge, the toe over lower ground; a toe on a box, the heel in the air) turns its
    # unsupported end down at w_p, to pitch_max
    lim_y = max_rotation
    if (hold_y > 0.0 and pitch_speed > 0.0 and abs(err_y) > pitch_error * fz
            and (sole[1] if err_y > 0.0 else sole[0]) <= touch):
        r_y += (pitch_speed if err_y > 0.0 else -pitch_speed) * dt
        lim_y = pitch_max
    else:
        r_y += torque_gain * err_y * dt
        if pitch_speed > 0.0:  # a pitch beyond max_rotation returns with tau, not at once
            lim_y = max(lim_y, min(abs(r_y), pitch_max))
    lim = max_rotation
    return min(max(r_x, -lim), lim), min(max(r_y, -lim_y), lim_y), hold_x, hold_y


@jit
def _force_difference(
    g: tuple[float, ...], dz: float, left: FootTask, right: FootTask, last_share: XY
) -> float:
    """``d(dz)/dt = K_F (dF_des - dF_meas) - dz / tau`` in double support, bounded in
    speed and size, with the touchdown's minimum lowering speed."""
    (_, _, _, _, _, _, _, _, _, force_gain, force_tau, max_dz_rate, max_dz, touchdown_force,
     touchdown_speed, _, _, weight, dt, _, _, _, _, _, _, _, _, _, _, _) = g  # fmt: skip
    dz -= dz * (dt / force_tau)
    # in double support the normal-force difference is controlled whether or not a foot
    # is sensed on the ground yet: an unloaded foot that should carry load is lowered
    if left[0] and right[0]:
        share_l, fz_l, share_r, fz_r = left[2], left[5], right[2], right[5]
        df_des = (share_l - share_r) * weight
        df_meas = fz_l - fz_r
        # the admittance's speed is bounded (Lola's K_F ~ 1e-4 m/(N s) times its weight):
        # small corrections are fast, large height differences are found slowly
        rate = force_gain * (df_des - df_meas)
        lim = max_dz_rate
        dz += (lim if rate > lim else -lim if rate < -lim else rate) * dt
        # touchdown: a foot taking the load (its share rising) that has not found the
        # ground yet is lowered at least at touchdown_speed; the law above starts slowly
        # because the desired load ramps up from zero (+dz lowers the left foot)
        if share_l > last_share[0] and fz_l < touchdown_force:
            dz += 1.0 * touchdown_speed * dt
        if share_r > last_share[1] and fz_r < touchdown_force:
            dz += -1.0 * touchdown_speed * dt
    return min(max(dz, -max_dz), max_dz)


@jit
def _swing_lift(g: tuple[float, ...], z: float, foot: FootTask, both: bool) -> float:
    """``d(dz_s)/dt = K_S F_s - dz_s / tau`` for a position-controlled foot that touches.

    A swing foot that touches the ground early carries no load in the plan (share 0):
    its height yields to the sensed force until the DSP begins; in double support the
    lift is released (within ``swing_release`` s) and the force-difference law takes over.
    """
    (_, _, _, _, _, _, _, _, _, _, force_tau, _, max_dz, _, _, swing_gain, swing_release, _,
     dt, _, _, _, _, _, _, _, _, _, _, _) = g  # fmt: skip
    release = dt / (swing_release if both else force_tau)
    z = z * (1.0 - release)
    if not foot[0] and foot[1]:
        z += swing_gain * max(foot[5], 0.0) * dt  # lift
    return min(max(z, -max_dz), max_dz)


@jit
def _step(
    g: tuple[float, ...], state: tuple[float, ...], inc: Inclination,
    left: FootTask, right: FootTask, shift_moment: XY,
) -> tuple[tuple[float, ...], tuple[float, float, float, float, float, float]]:
    """One control cycle (the three steps of the module docstring): the new state (as
    :class:`_State`) and the offsets ``(roll, pitch, dz)`` left, then right.
    ``shift_moment``: eq. (X4)'s ``m g (dp_y, -dp_x)``, added to the inclination's."""
    rl_x, rl_y, rr_x, rr_y, dz, sw_l, sw_r, share_l, share_r, hl_x, hl_y, hr_x, hr_y = state
    d_moment = _inclination_moment(inc, g[0], g[1])
    d_moment = (d_moment[0] + shift_moment[0], d_moment[1] + shift_moment[1])
    rl_x, rl_y, hl_x, hl_y = _admittance(
        g, rl_x, rl_y, hl_x, hl_y, left, d_moment, shift_moment[0], -1.0)
    rr_x, rr_y, hr_x, hr_y = _admittance(
        g, rr_x, rr_y, hr_x, hr_y, right, d_moment, shift_moment[0], 1.0)
    both = left[0] and right[0]
    dz = _force_difference(g, dz, left, right, (share_l, share_r))
    sw_l = _swing_lift(g, sw_l, left, both)
    sw_r = _swing_lift(g, sw_r, right, both)
    new = (rl_x, rl_y, rr_x, rr_y, dz, sw_l, sw_r, left[2], right[2], hl_x, hl_y, hr_x, hr_y)
    return new, (rl_x, rl_y, -0.5 * dz + sw_l, rr_x, rr_y, 0.5 * dz + sw_r)


class Stabilizer:
    """Inclination control, load split and foot admittance, integrated at the control rate.

    Args:
        cfg: the gains.
        total_mass: the robot's mass [kg] (the desired total normal force is its weight).
        dt: the control cycle [s].
        swing_yield: whether a position-controlled swing foot yields to an early touch.
        conform: the constants of eqs. (A1-A4) (beyond the paper); ``None``: the paper's
            law for every foot.
    """

    def __init__(
        self, cfg: ControlConfig, total_mass: float, dt: float, *, swing_yield: bool = True,
        conform: Conform | None = None,
    ) -> None:
        self.cfg = cfg
        self.swing_gain = cfg.swing_force_gain if swing_yield else 0.0
        """``K_S`` in use: the config's, or 0 when the swing foot does not yield."""
        self.weight = total_mass * GRAVITY
        self.dt = dt
        gains = _Gains(
            cfg.incl_kp, cfg.incl_kd, cfg.torque_gain, cfg.torque_gain_roll, cfg.torque_tau,
            cfg.max_foot_rotation, cfg.cop_back, cfg.cop_front, cfg.cop_side, cfg.force_gain,
            cfg.force_tau, cfg.max_foot_dz_rate, cfg.max_foot_dz, cfg.touchdown_force,
            cfg.touchdown_speed, self.swing_gain, cfg.swing_release, self.weight, dt,
            *(conform if conform is not None  # else no axis is ever held (e_c = inf)
              else Conform(cfg.torque_tau, cfg.torque_gain_roll, math.inf, math.inf, math.inf)),
        )  # fmt: skip
        self._gains = tuple(float(v) for v in gains)
        self._state: tuple[float, ...] = (
            0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.5, 0.5, 0.0, 0.0, 0.0, 0.0,
        )  # fmt: skip

    @property
    def state(self) -> _State:
        """The admittance's foot rotations [rad], the double support's force-difference
        offset (``+dz`` lowers the left foot) [m], the early-touch lifts [m], the last
        cycle's load shares and which axes eq. (A1) holds (1.0: held)."""
        return _State(*self._state)

    @property
    def rot(self) -> dict[Side, XY]:
        """Each foot's admittance rotation (roll, pitch) [rad]."""
        st = self.state
        return {LEFT: (st.roll_left, st.pitch_left), RIGHT: (st.roll_right, st.pitch_right)}

    def update(
        self, inc: Inclination, left: FootTask, right: FootTask,
        zmp_shift: XY = (0.0, 0.0),
    ) -> FootOffsets:
        """One control cycle: the three steps of the module docstring. ``zmp_shift``: the
        ZMP reference moved by the DCM feedback (control/dcm_feedback.py, eq. X3), added to
        the inclination's correcting moment as ``dT += m g (dp_y, -dp_x)``."""
        w = self.weight
        self._state, (a, b, c, d, e, f) = _step(
            self._gains, self._state, _plain(inc), _plain(left), _plain(right),
            (w * float(zmp_shift[1]), -(w * float(zmp_shift[0]))),
        )
        return FootOffsets(FootOffset(a, b, c), FootOffset(d, e, f))
