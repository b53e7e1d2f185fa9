"""The foot's own inertial force, removed from its F/T sensor's normal force (eq. F1).

The F/T sensor sits between the leg and the foot, so it reads the ground reaction *plus*
the force that accelerates the foot (and its toe) below it. With ``m_b`` that mass, ``f``
the foot's wrench on the leg as the record holds it, ``F_g`` the ground reaction and
``a`` the world acceleration of the foot's centre of mass, Newton's law for the foot gives
``f = F_g + m_b (g - a)`` (``g = (0, 0, -9.81)``). In the sensor's (the sole's) frame::

    f_z^rest = f_z + m_b (e_z . R_s^T (s_imu + p_dd) - |g|)                  (F1)

is what the sensor would read for the same ground reaction with the foot at rest and
level (``f_z^rest = F_g,z - m_b |g|``, the reading the contact threshold was set for).
``R_s`` is the sole's rotation in the upper-body frame and ``p`` the foot's centre of mass
there, both from the encoders (:func:`eventwalk.control.leg_fk._feet` with the body at the
origin), ``p_dd`` its second difference over the last three control cycles, and ``s_imu =
R_b^T (a_imu - g)`` the IMU's specific force (the IMU is on the upper body; the terms of
the body's own rotation, ``w x (w x r)`` and ``dw/dt x r``, are left out: a few newtons at
walking rates).

Why it matters: at the fast end of a swing the servos can accelerate the foot at 8 g, and
the sensor then reads over 100 N for several milliseconds with the foot in the air, more
than the contact threshold: a false early contact, from which the plan's later footholds
follow a height that is not there (docs/robustness.md, stairs-up). The encoders see that
acceleration and eq. F1 takes it out; a real touchdown decelerates the foot upwards, which
eq. F1 adds, so it is seen no later. On Lola the second difference would be taken on
filtered encoder angles; the simulation's encoders are noise-free.
"""

from __future__ import annotations

import mujoco

from eventwalk.control.estimation import _in_subtree
from eventwalk.control.kinematics import Rows9, Vec3
from eventwalk.control.leg_fk import _feet
from eventwalk.control.leg_geometry import _geom, _q_array
from eventwalk.robot.params import RobotParams
from eventwalk.types import GRAVITY, LEFT, RIGHT, FloatArray, Side

_ORIGIN: Vec3 = (0.0, 0.0, 0.0)
_IDENTITY: Rows9 = (1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0)


def foot_mass_centre(model: mujoco.MjModel, side: Side) -> tuple[float, Vec3]:
    """The mass ``m_b`` under a foot's F/T sensor (the foot's subtree, as the state
    estimator's static compensation takes it) and its centre in the sole frame, the joints
    at zero [kg, m]."""
    foot = model.body(f"{side}_foot").id
    below = [b for b in range(model.nbody) if _in_subtree(model, b, foot)]
    d = mujoco.MjData(model)
    mujoco.mj_kinematics(model, d)
    masses = model.body_mass[below]
    m = float(masses.sum())
    c = d.xmat[foot].reshape(3, 3).T @ (masses @ d.xipos[below] / m - d.xpos[foot])
    return m, (float(c[0]), float(c[1]), float(c[2]))


class FootInertia:
    """Eq. F1 for both feet, one control cycle at a time.

    :meth:`update` returns ``f_z^rest - f_z`` per foot: 0 until three cycles are known.
    """

    def __init__(self, params: RobotParams, model: mujoco.MjModel, dt: float) -> None:
        self._consts = _geom(params).consts
        self._mass = {s: foot_mass_centre(model, s) for s in (LEFT, RIGHT)}
        self._inv_dt2 = 1.0 / (dt * dt)
        self._history: list[tuple[Vec3, Vec3]] = []
        """The feet's centres of mass of the last two cycles (upper-body frame)."""

    def update(self, q: FloatArray, imu_accel: FloatArray) -> tuple[float, float]:
        """The corrections ``(left, right)`` [N] to add to the F/T normal forces."""
        al, rl, ar, rr = _feet(self._consts, _q_array(q), _ORIGIN, _IDENTITY)
        ml, cl = self._mass[LEFT]
        mr, cr = self._mass[RIGHT]
        now = (_centre(al, rl, cl), _centre(ar, rr, cr))
        h = self._history
        h.append(now)
        if len(h) < 3:
            return 0.0, 0.0
        (l2, r2), (l1, r1) = h[0], h[1]
        del h[0]
        s = (float(imu_accel[0]), float(imu_accel[1]), float(imu_accel[2]))
        return (
            _correction(ml, rl, s, now[0], l1, l2, self._inv_dt2),
            _correction(mr, rr, s, now[1], r1, r2, self._inv_dt2),
        )


def _centre(a: Vec3, r: Rows9, c: Vec3) -> Vec3:
    """``a + R c`` with ``R`` row-major."""
    return (
        a[0] + r[0] * c[0] + r[1] * c[1] + r[2] * c[2],
        a[1] + r[3] * c[0] + r[4] * c[1] + r[5] * c[2],
        a[2] + r[6] * c[0] + r[7] * c[1] + r[8] * c[2],
    )


def _correction(
    m: float, r: Rows9, s: Vec3, p0: Vec3, p1: Vec3, p2: Vec3, inv_dt2: float
) -> float:
    """``m (e_z . R^T (s + p_dd) - |g|)`` of eq. F1, ``p_dd = (p0 - 2 p1 + p2) / dt^2``."""
    ax = s[0] + (p0[0] - 2.0 * p1[0] + p2[0]) * inv_dt2
    ay = s[1] + (p0[1] - 2.0 * p1[1] + p2[1]) * inv_dt2
    az = s[2] + (p0[2] - 2.0 * p1[2] + p2[2]) * inv_dt2
    return m * (r[2] * ax + r[5] * ay + r[8] * az - GRAVITY)
