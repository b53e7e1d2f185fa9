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
2. **Load split** (control/foot_moment.py). The desired total force ``F = (0, 0, m g)``
   and moment act at the ZMP reference; foot ``i`` carries the share ``lambda_i``::

       F_i = lambda_i F,   T_i = lambda_i (dT + (c_i - p_i) x F)

   with ``p_i`` the foot's ground point and ``c_i`` its reference centre of pressure.
3. **Foot admittance** (control/foot_admittance.py, eqs. A1-A4 beyond the paper) on the
   ideal foot poses: per foot, for roll and pitch, and in double support for the
   difference of the normal forces ``dF = F_left - F_right``::

       d(dphi)/dt = K_T (T_meas - T_des) - dphi / tau
       d(dz)/dt   = K_F (dF_des - dF_meas) - dz / tau

   the feet moved by ``-dz/2`` (left) and ``+dz/2`` (right); a position-controlled swing
   foot that touches early yields, ``d(dz_s)/dt = K_S F_s - dz_s / tau``.

The laws are scalar code compiled by numba (:func:`~eventwalk.jit.jit`):
:meth:`Stabilizer.update` is one compiled call that takes the gains, the last cycle's state
and this cycle's records as plain tuples and returns the new state and the offsets.
"""

from __future__ import annotations

import math
from dataclasses import fields
from typing import NamedTuple, TypeVar

from eventwalk.config import ControlConfig
from eventwalk.control.foot_admittance import (
    Conform,
    FootTask,
    Gains,
    foot_rotation,
    force_difference,
    swing_lift,
)
from eventwalk.control.foot_moment import XY
from eventwalk.jit import jit
from eventwalk.types import GRAVITY, LEFT, RIGHT, Side

__all__ = [
    "Conform",
    "FootOffset",
    "FootOffsets",
    "FootTask",
    "Inclination",
    "Stabilizer",
    "inclination_moment",
]

_CONFIG_GAINS = tuple(
    name for name in Gains._fields if name in {f.name for f in fields(ControlConfig)})
"""The fields of :class:`Gains` that are :class:`~eventwalk.config.ControlConfig`'s (the
rest are built by :class:`Stabilizer`; a field of neither is a ``TypeError`` there)."""


class Inclination(NamedTuple):
    """The upper body's roll and pitch from the IMU [rad] and their rates [rad/s]."""

    roll: float
    pitch: float
    roll_rate: float
    pitch_rate: float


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
    """``record`` as a plain tuple (numba's dispatch takes a plain tuple faster than a
    NamedTuple; the compiled step rebuilds the NamedTuple and reads the fields by name)."""
    return tuple(record)  # type: ignore[return-value]


@jit
def _step(
    g: tuple[float, ...], state: tuple[float, ...], inc: Inclination,
    left: FootTask, right: FootTask, shift_moment: XY,
) -> tuple[tuple[float, ...], tuple[float, float, float, float, float, float]]:
    """One control cycle (the three steps of the module docstring): the new state (as
    :class:`_State`) and the offsets ``(roll, pitch, dz)`` left, then right.
    ``shift_moment``: eq. (X4)'s ``m g (dp_y, -dp_x)``, added to the inclination's."""
    gains, foot_l, foot_r = Gains(*g), FootTask(*left), FootTask(*right)
    rl_x, rl_y, rr_x, rr_y, dz, sw_l, sw_r, share_l, share_r, hl_x, hl_y, hr_x, hr_y = state
    # 1. inclination control, with eq. (X4)'s moment of the DCM feedback's shift
    d_moment = _inclination_moment(inc, gains.incl_kp, gains.incl_kd)
    d_moment = (d_moment[0] + shift_moment[0], d_moment[1] + shift_moment[1])
    # 2.-3. each foot's load split and admittance, then the double support's dz
    rl_x, rl_y, hl_x, hl_y = foot_rotation(
        gains, rl_x, rl_y, hl_x, hl_y, foot_l, d_moment, shift_moment[0], -1.0)
    rr_x, rr_y, hr_x, hr_y = foot_rotation(
        gains, rr_x, rr_y, hr_x, hr_y, foot_r, d_moment, shift_moment[0], 1.0)
    both = foot_l.force_controlled and foot_r.force_controlled
    dz = force_difference(gains, dz, foot_l, foot_r, (share_l, share_r))
    sw_l = swing_lift(gains, sw_l, foot_l, both)
    sw_r = swing_lift(gains, sw_r, foot_r, both)
    new = (rl_x, rl_y, rr_x, rr_y, dz, sw_l, sw_r, foot_l.share, foot_r.share,
           hl_x, hl_y, hr_x, hr_y)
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
        if conform is None:  # no axis is ever held (e_c = inf)
            conform = Conform(cfg.torque_tau, cfg.torque_gain_roll, math.inf, math.inf, math.inf)
        gains = Gains(
            **{name: getattr(cfg, name) for name in _CONFIG_GAINS},
            swing_gain=self.swing_gain, weight=self.weight, dt=dt,
            **{f"conform_{name}": value for name, value in conform._asdict().items()},
        )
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
