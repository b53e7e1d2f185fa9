"""The foot admittance (method.md §6, step 3 of control/stabilizer.py): the foot targets
moved by the measured contact moments and forces.

The robot is position controlled, so force control means moving the ideal foot poses.
Per foot, for roll and pitch::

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
of a sole 3 cm past a 4 cm drop needs 0.25 rad. A held foot that stands alone (its
share at least ``s_c``) and whose CoP misses its reference by ``e_p`` along the sole
(``events.conform_pitch_error``) while the sole area
on the side of the reference (the toe segment for a reference ahead, the heel for one
behind) carries at most the switch threshold ``F_s`` (``events.contact_touch``) turns
that end down at the fixed speed ``w_p`` (``events.conform_pitch_speed``; 0: off), to
``phi_p`` (``events.conform_pitch_max``)::

    lambda_i >= s_c,  |T_y,meas - T_y,des| > e_p F_z,  F_area <= F_s:
        d(dphi_y)/dt = w_p sign(T_y,meas - T_y,des) - dphi_y / tau_s              (A4)

until that end's switch closes (it found the ground), the error falls under ``e_p``, or
the double support begins: a foot the other is taking the load from is about to lift,
and turning one end down about the ankle while the other rests on an edge (a toe on a
riser's edge, the heel turned down) raises the resting end's target into the edge.
Replayed, it pitched the body back (stairs-up course 1 of seed 0: 0.17 -> 0.30 rad in the
DSP, the body from -3.7 to -7.8 deg).
On flat ground the end to be lowered is on the ground or a few millimetres above it:
its switch closes within a few cycles and the moment law takes over. An end that carries
load is never turned down (a robot leaning back on its heel, asked for a CoP further
back). A pitch beyond 0.15 rad returns with the paper's ``tau`` once the foot leaves the
ground; while it stands, the moment law does not turn such a pitch further.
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

The laws are scalar code compiled by numba (:func:`~eventwalk.jit.jit`),
called once a cycle by control/stabilizer.py's compiled step with :class:`Gains` and each
foot's :class:`FootTask`.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from eventwalk.control.foot_moment import (
    XY,
    clip_cop_to_sole,
    desired_foot_moment,
    measured_foot_moment,
)
from eventwalk.jit import jit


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


class Gains(NamedTuple):
    """The stabilizer's constants: :class:`~eventwalk.config.ControlConfig`'s, ``K_S`` in
    use, the weight, the control cycle and :class:`Conform`'s (the compiled step takes them
    as a plain tuple and reads them by name)."""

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
    conform_cop_error: float
    conform_load: float
    conform_share: float
    conform_edge: float
    conform_edge_speed: float
    conform_pitch_error: float
    conform_pitch_speed: float
    conform_pitch_max: float
    conform_touch: float


@jit
def foot_rotation(
    g: Gains, r_x: float, r_y: float, hold_x: float, hold_y: float,
    foot: FootTask, d_moment: XY, shift_y: float, inner: float,
) -> tuple[float, float, float, float]:
    """``d(dphi)/dt = K_T (T_meas - T_des) - dphi / tau`` about x and y, bounded; an axis
    held by eq. (A1) (``hold_* = 1``) integrates with ``tau_s`` (and ``K_T,s`` about x), or
    about x at eq. (A3)'s fixed speed, about y at eq. (A4)'s. ``shift_y``: eq. (X4)'s
    ``m g dp_y`` (only its sign, the side of the DCM feedback's shift, is read); ``inner``:
    ``s``, the side of the other foot in y (+1 for the right foot, -1 for the left).
    Returns the new ``(dphi_x, dphi_y, hold_x, hold_y)``."""
    err_x = err_y = 0.0
    if foot.force_controlled and foot.contact:
        ref = clip_cop_to_sole(foot.cop_ref, foot.ground_xy, g.cop_back, g.cop_front,
                               g.cop_side)
        des_x, des_y = desired_foot_moment(foot.share, d_moment, ref, foot.ground_xy,
                                           g.weight)
        meas_x, meas_y = measured_foot_moment(foot.fz, foot.cop, foot.ground_xy)
        err_x, err_y = meas_x - des_x, meas_y - des_y
        # (A1): a loaded foot whose CoP misses its reference by e_c holds that axis
        if foot.share >= g.conform_share and foot.fz >= g.conform_load * g.weight:
            if abs(err_x) > g.conform_cop_error * foot.fz:
                hold_x = 1.0
            if abs(err_y) > g.conform_cop_error * foot.fz:
                hold_y = 1.0
    else:
        hold_x = hold_y = 0.0
    dt = g.dt
    r_x -= r_x * (dt / (g.conform_tau if hold_x > 0.0 else g.torque_tau))
    r_y -= r_y * (dt / (g.conform_tau if hold_y > 0.0 else g.torque_tau))
    # roll about x: a moment +x on the foot yields +x rotation, likewise y.
    # (A3): a held foot whose CoP is pinned at its inner edge while the DCM feedback asks
    # the ZMP outwards rolls its outer side down (+y down for a shift +y)
    off_y = foot.cop[1] - foot.ground_xy[1]
    edge_speed = g.conform_edge_speed
    if (hold_x > 0.0 and edge_speed > 0.0 and off_y * inner > g.conform_edge
            and shift_y * inner < 0.0):
        r_x += (-edge_speed if shift_y > 0.0 else edge_speed) * dt
    else:
        r_x += (g.conform_gain_roll if hold_x > 0.0 else g.torque_gain_roll) * err_x * dt
    # (A4): a held foot whose CoP stays e_p off its reference along the sole (a heel on
    # an edge, the toe over lower ground; a toe on a box, the heel in the air) turns its
    # unsupported end down at w_p, to pitch_max
    pitch_speed = g.conform_pitch_speed
    lim_y = g.max_foot_rotation
    beyond = min(abs(r_y), g.conform_pitch_max)  # what eq. (A4) turned beyond the bound
    lowered = foot.sole[1] if err_y > 0.0 else foot.sole[0]
    if (hold_y > 0.0 and pitch_speed > 0.0 and foot.share >= g.conform_share
            and abs(err_y) > g.conform_pitch_error * foot.fz and lowered <= g.conform_touch):
        r_y += (pitch_speed if err_y > 0.0 else -pitch_speed) * dt
        lim_y = g.conform_pitch_max
    else:
        r_y += g.torque_gain * err_y * dt
        if pitch_speed > 0.0:  # a pitch beyond max_rotation returns with tau, not at once,
            lim_y = max(lim_y, beyond)  # and the moment law does not turn it further
    lim = g.max_foot_rotation
    return min(max(r_x, -lim), lim), min(max(r_y, -lim_y), lim_y), hold_x, hold_y


@jit
def force_difference(g: Gains, dz: float, left: FootTask, right: FootTask,
                     last_share: XY) -> float:
    """``d(dz)/dt = K_F (dF_des - dF_meas) - dz / tau`` in double support, bounded in
    speed and size, with the touchdown's minimum lowering speed (``+dz`` lowers the left
    foot)."""
    dt = g.dt
    dz -= dz * (dt / g.force_tau)
    # in double support the normal-force difference is controlled whether or not a foot
    # is sensed on the ground yet: an unloaded foot that should carry load is lowered
    if left.force_controlled and right.force_controlled:
        df_des = (left.share - right.share) * g.weight
        df_meas = left.fz - right.fz
        # the admittance's speed is bounded (Lola's K_F ~ 1e-4 m/(N s) times its weight):
        # small corrections are fast, large height differences are found slowly
        rate = g.force_gain * (df_des - df_meas)
        lim = g.max_foot_dz_rate
        dz += (lim if rate > lim else -lim if rate < -lim else rate) * dt
        # touchdown: a foot taking the load (its share rising) that has not found the
        # ground yet is lowered at least at touchdown_speed; the law above starts slowly
        # because the desired load ramps up from zero (+dz lowers the left foot)
        if left.share > last_share[0] and left.fz < g.touchdown_force:
            dz += 1.0 * g.touchdown_speed * dt
        if right.share > last_share[1] and right.fz < g.touchdown_force:
            dz += -1.0 * g.touchdown_speed * dt
    return min(max(dz, -g.max_foot_dz), g.max_foot_dz)


@jit
def swing_lift(g: Gains, z: float, foot: FootTask, both: bool) -> float:
    """``d(dz_s)/dt = K_S F_s - dz_s / tau`` for a position-controlled foot that touches.

    A swing foot that touches the ground early carries no load in the plan (share 0):
    its height yields to the sensed force until the DSP begins; in double support the
    lift is released (within ``swing_release`` s) and the force-difference law takes over.
    """
    release = g.dt / (g.swing_release if both else g.force_tau)
    z = z * (1.0 - release)
    if not foot.force_controlled and foot.contact:
        z += g.swing_gain * max(foot.fz, 0.0) * g.dt  # lift
    return min(max(z, -g.max_foot_dz), g.max_foot_dz)
