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
from dataclasses import dataclass

import numpy as np

from eventwalk.config import ControlConfig
from eventwalk.records import FloatArray

G = 9.81


@dataclass(frozen=True, slots=True)
class FootOffsets:
    """The admittance's modification of the ideal foot poses.

    ``rot_left``/``rot_right`` are (roll, pitch) [rad] of the sole about the ankle;
    ``dz_left``/``dz_right`` vertical offsets [m].
    """

    rot_left: FloatArray
    rot_right: FloatArray
    dz_left: float
    dz_right: float


assert FootOffsets.__slots__ == ("rot_left", "rot_right", "dz_left", "dz_right")
_new = object.__new__
_set_rot_left, _set_rot_right, _set_dz_left, _set_dz_right = (
    getattr(FootOffsets, f).__set__ for f in FootOffsets.__slots__
)


def _foot_offsets(
    rot_left: FloatArray, rot_right: FloatArray, dz_left: float, dz_right: float
) -> FootOffsets:
    """``FootOffsets(...)`` built field by field (the same record, faster at 1 kHz)."""
    out = _new(FootOffsets)
    _set_rot_left(out, rot_left)
    _set_rot_right(out, rot_right)
    _set_dz_left(out, dz_left)
    _set_dz_right(out, dz_right)
    return out


@dataclass(frozen=True, slots=True)
class FootMeasurement:
    """Measured normal force [N] and centre of pressure (world x, y) of one foot.

    ``cop`` may be NaN when the foot carries no load.
    """

    fz: float
    cop: FloatArray


def inclination_moment(
    roll: float, pitch: float, roll_rate: float, pitch_rate: float, cfg: ControlConfig
) -> FloatArray:
    """The correcting moment ``dT = (dT_x, dT_y)`` of the inclination control [N m]."""
    return np.array(_inclination_moment(roll, pitch, roll_rate, pitch_rate, cfg))


def _inclination_moment(
    roll: float, pitch: float, roll_rate: float, pitch_rate: float, cfg: ControlConfig
) -> tuple[float, float]:
    """:func:`inclination_moment` as two floats (the 1 kHz path; scalar arithmetic)."""
    return (
        -cfg.incl_kp * roll - cfg.incl_kd * roll_rate,
        -cfg.incl_kp * pitch - cfg.incl_kd * pitch_rate,
    )


def desired_foot_moment(
    share: float, d_moment: FloatArray, zmp_ref: FloatArray, foot_xy: FloatArray, fz: float
) -> FloatArray:
    """Desired ground moment ``(T_x, T_y)`` on one foot about its ground point.

    ``T_i = lambda_i (dT + (p_zmp - p_i) x F)`` with ``F = (0, 0, fz)``:
    ``(p x F)_x = p_y fz`` and ``(p x F)_y = -p_x fz``.
    """
    return np.array(
        _desired_foot_moment(
            share, float(d_moment[0]), float(d_moment[1]), float(zmp_ref[0]),
            float(zmp_ref[1]), float(foot_xy[0]), float(foot_xy[1]), fz,
        )
    )  # fmt: skip


def _desired_foot_moment(
    share: float, dm_x: float, dm_y: float, ref_x: float, ref_y: float, foot_x: float,
    foot_y: float, fz: float,
) -> tuple[float, float]:
    """:func:`desired_foot_moment` on floats (the 1 kHz path; the same arithmetic)."""
    dx = ref_x - foot_x
    dy = ref_y - foot_y
    return share * (dm_x + dy * fz), share * (dm_y - dx * fz)


def clip_cop(cop: FloatArray, foot_xy: FloatArray, cfg: ControlConfig) -> FloatArray:
    """A foot's reference CoP kept inside its sole (less a margin, ``cfg.cop_*``).

    In the first and the last double support the ZMP ramp starts (ends) between the feet,
    so one foot's end of the ramp is outside it: the admittance would wind up against the
    sole's edge and tilt the robot.
    """
    return np.array(
        _clip_cop(float(cop[0]), float(cop[1]), float(foot_xy[0]), float(foot_xy[1]), cfg)
    )


def _clip_cop(
    cop_x: float, cop_y: float, foot_x: float, foot_y: float, cfg: ControlConfig
) -> tuple[float, float]:
    """:func:`clip_cop` on floats (the 1 kHz path; the same arithmetic)."""
    dx = min(max(cop_x - foot_x, -cfg.cop_back), cfg.cop_front)
    dy = min(max(cop_y - foot_y, -cfg.cop_side), cfg.cop_side)
    return foot_x + dx, foot_y + dy


def measured_foot_moment(meas: FootMeasurement, foot_xy: FloatArray) -> FloatArray:
    """Measured ground moment ``(T_x, T_y)`` on a foot about its ground point, from its CoP."""
    cop = np.asarray(meas.cop, dtype=float)
    return np.array(
        _measured_foot_moment(
            meas.fz, float(cop[0]), float(cop[1]), float(foot_xy[0]), float(foot_xy[1])
        )
    )


def _measured_foot_moment(
    fz: float, cop_x: float, cop_y: float, foot_x: float, foot_y: float
) -> tuple[float, float]:
    """:func:`measured_foot_moment` on floats (the 1 kHz path; the same arithmetic)."""
    if fz <= 0.0 or not (math.isfinite(cop_x) and math.isfinite(cop_y)):
        return 0.0, 0.0
    return (cop_y - foot_y) * fz, -(cop_x - foot_x) * fz


def _xy(a: FloatArray) -> tuple[float, float]:
    """The first two entries of a small array as floats."""
    v = a.tolist() if type(a) is np.ndarray else list(a)
    return float(v[0]), float(v[1])


class Stabilizer:
    """Inclination control, load split and foot admittance, integrated at the control rate."""

    def __init__(
        self, cfg: ControlConfig, total_mass: float, dt: float, *, swing_yield: bool = True
    ) -> None:
        self.cfg = cfg
        self.swing_gain = cfg.swing_force_gain if swing_yield else 0.0
        """``K_S`` in use: the config's, or 0 when the swing foot does not yield."""
        self.weight = total_mass * G
        self.dt = dt
        self.rot = {"l": np.zeros(2), "r": np.zeros(2)}
        self.dz = 0.0
        self.dz_swing = {"l": 0.0, "r": 0.0}
        self.last_d_moment = np.zeros(2)
        self.last_share = {"l": 0.5, "r": 0.5}

    def reset(self) -> None:
        self.rot = {"l": np.zeros(2), "r": np.zeros(2)}
        self.dz = 0.0
        self.last_share = {"l": 0.5, "r": 0.5}

    def update(
        self,
        *,
        roll: float,
        pitch: float,
        roll_rate: float,
        pitch_rate: float,
        cop_ref: dict[str, FloatArray],
        load_left: float,
        contact: dict[str, bool],
        force_controlled: dict[str, bool],
        feet_xy: dict[str, FloatArray],
        meas: dict[str, FootMeasurement],
    ) -> FootOffsets:
        """One control cycle.

        Args:
            roll, pitch: upper-body inclination from the IMU [rad].
            roll_rate, pitch_rate: its rate [rad/s].
            cop_ref: each foot's reference centre of pressure (x, y): the ZMP reference
                for a single stance foot; in double support each foot's own point of the
                ZMP ramp (so that the load-weighted mean is the ZMP reference).
            load_left: the load distribution's share of the left foot (0..1).
            contact: whether each foot (``"l"``, ``"r"``) is sensed in contact.
            force_controlled: whether each foot is under force control this cycle
                (stance feet, a foot in double support or gliding down); otherwise it is
                position controlled and its offsets decay.
            feet_xy: each foot's planned ground point (x, y).
            meas: each foot's measured normal force and CoP.
        """
        cfg = self.cfg
        dt = self.dt
        # scalar arithmetic (1 kHz), operation for operation that of the array functions
        dm_x, dm_y = _inclination_moment(roll, pitch, roll_rate, pitch_rate, cfg)
        self.last_d_moment = np.array((dm_x, dm_y))
        shares = {"l": load_left, "r": 1.0 - load_left}
        lim = cfg.max_foot_rotation
        gain_x, gain_y = cfg.torque_gain_roll, cfg.torque_gain
        decay = dt / cfg.torque_tau
        for side in ("l", "r"):
            rot = self.rot[side]
            r_x, r_y = _xy(rot)
            r_x -= r_x * decay
            r_y -= r_y * decay
            if force_controlled[side] and contact[side]:
                f_x, f_y = _xy(feet_xy[side])
                c_x, c_y = _xy(cop_ref[side])
                ref_x, ref_y = _clip_cop(c_x, c_y, f_x, f_y, cfg)
                des_x, des_y = _desired_foot_moment(
                    shares[side], dm_x, dm_y, ref_x, ref_y, f_x, f_y, self.weight
                )
                m = meas[side]
                c_x, c_y = _xy(m.cop)
                meas_x, meas_y = _measured_foot_moment(m.fz, c_x, c_y, f_x, f_y)
                # roll about x: a moment +x on the foot yields +x rotation, likewise y.
                r_x += gain_x * (meas_x - des_x) * dt
                r_y += gain_y * (meas_y - des_y) * dt
            rot[0] = min(max(r_x, -lim), lim)
            rot[1] = min(max(r_y, -lim), lim)
        # in double support the normal-force difference is controlled whether or not a foot
        # is sensed on the ground yet: an unloaded foot that should carry load is lowered
        both = force_controlled["l"] and force_controlled["r"]
        self.dz -= self.dz * (dt / cfg.force_tau)
        if both:
            df_des = (shares["l"] - shares["r"]) * self.weight
            df_meas = meas["l"].fz - meas["r"].fz
            # the admittance's speed is bounded (Lola's K_F ~ 1e-4 m/(N s) times its weight):
            # small corrections are fast, large height differences are found slowly
            rate = cfg.force_gain * (df_des - df_meas)
            lim = cfg.max_foot_dz_rate
            self.dz += (lim if rate > lim else -lim if rate < -lim else rate) * dt
            # touchdown: a foot taking the load (its share rising) that has not found the
            # ground yet is lowered at least at touchdown_speed; the law above starts slowly
            # because the desired load ramps up from zero (+dz lowers the left foot)
            for side, sign in (("l", 1.0), ("r", -1.0)):
                if shares[side] > self.last_share[side] and meas[side].fz < cfg.touchdown_force:
                    self.dz += sign * cfg.touchdown_speed * dt
        self.last_share = shares
        self.dz = float(min(max(self.dz, -cfg.max_foot_dz), cfg.max_foot_dz))
        # a position-controlled swing foot that touches the ground early carries no load in
        # the plan (share 0): its height yields to the sensed force until the DSP begins
        # in double support the lift is released (within ``swing_release`` s) and the
        # force-difference law above takes over
        release = dt / (cfg.swing_release if both else cfg.force_tau)
        for side in ("l", "r"):
            z = self.dz_swing[side] * (1.0 - release)
            if not force_controlled[side] and contact[side]:
                z += self.swing_gain * max(meas[side].fz, 0.0) * dt  # lift
            self.dz_swing[side] = float(min(max(z, -cfg.max_foot_dz), cfg.max_foot_dz))
        return _foot_offsets(
            self.rot["l"].copy(),
            self.rot["r"].copy(),
            -0.5 * self.dz + self.dz_swing["l"],
            0.5 * self.dz + self.dz_swing["r"],
        )
