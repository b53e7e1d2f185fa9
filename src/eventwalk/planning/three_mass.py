"""The three-mass model (paper eq. 1, method.md §2).

Point masses: the upper body ``m_b`` at ``(x_b, z_b)`` and two feet ``m_j`` at ``(x_j, z_j)``
(they stand for the legs' dynamics); ground (ZMP) height ``z_p``, ZMP ``x_p``. Zero moment
about the ZMP, per horizontal axis (the frontal plane, ``y``, is the same equation):

    sum_i m_i [ (x_i - x_p)(zdd_i + g) - (z_i - z_p) xdd_i ] = 0.              (1)

Solved for the ZMP (:func:`zmp_from_masses`):

    x_p = sum_i m_i [ x_i (zdd_i + g) - (z_i - z_p) xdd_i ] / sum_i m_i (zdd_i + g).

Solved for the upper body, with ``z_b(t)`` prescribed (time-varying in general), (1) is the
linear second-order ODE (:func:`ode_coefficients`, :func:`ode_rhs`)

    a(t) xdd_b + b(t) x_b = r(t),
    a = -(z_b - z_p),   b = zdd_b + g,
    r = (zdd_b + g) x_p - (1/m_b) sum_feet m_j [ (x_j - x_p)(zdd_j + g) - (z_j - z_p) xdd_j ].

With massless feet and constant height ``h`` it is the linear inverted pendulum
``xdd = (g/h)(x - x_p)``. If ``e = a xdd_b + b x_b - r`` is the residual of a trajectory, the
ZMP it implies is off the reference by exactly ``m_b e / sum_i m_i (zdd_i + g)``
(:func:`zmp_error_weight`).

Array conventions: horizontal quantities ``x_*`` have shape ``S`` or ``S + (d,)`` (``d`` axes,
e.g. x and y together); vertical quantities ``z_*`` have shape ``S`` and are broadcast over
the axes. Foot arrays carry a leading axis over the feet.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from eventwalk.robot.params import RobotParams
from eventwalk.types import GRAVITY, FloatArray


@dataclass(frozen=True)
class ThreeMassParams:
    """Masses of the three-mass model.

    Attributes:
        m_body: upper-body mass [kg] (> 0).
        m_foot: each foot mass [kg] (>= 0; 0 gives the linear inverted pendulum).
        g: gravity [m/s^2].
        foot_height: height of a foot mass above the foot's ground point [m] (the pattern
            generator's foot trajectories are ground points).
    """

    m_body: float
    m_foot: float
    g: float = GRAVITY
    foot_height: float = 0.0

    def __post_init__(self) -> None:
        if not self.m_body > 0.0 or not self.m_foot >= 0.0 or not self.g > 0.0:
            raise ValueError(f"need m_body > 0, m_foot >= 0, g > 0; got {self}")

    @property
    def total_mass(self) -> float:
        return self.m_body + 2.0 * self.m_foot

    @classmethod
    def from_robot(cls, robot: RobotParams, m_foot: float | None = None) -> ThreeMassParams:
        """Lump the robot: each foot mass the lower leg (shank, ankle, foot, toe) unless
        ``m_foot`` is given, the upper body the rest; foot masses at the ankle height."""
        if m_foot is None:
            m_foot = robot.mass_shank + robot.mass_ankle + robot.mass_foot + robot.mass_toe
        return cls(
            m_body=robot.total_mass - 2.0 * m_foot,
            m_foot=m_foot,
            foot_height=robot.ankle_height,
        )


def _vert(z: ArrayLike, horizontal_ndim: int) -> FloatArray:
    """Append an axis to a vertical array when the horizontal ones carry one (d axes)."""
    za = np.asarray(z, dtype=np.float64)
    if horizontal_ndim == za.ndim + 1:
        return za[..., None]
    return za


def ode_coefficients(
    params: ThreeMassParams, z_b: ArrayLike, zdd_b: ArrayLike, z_p: ArrayLike
) -> tuple[FloatArray, FloatArray]:
    """``a = -(z_b - z_p)`` and ``b = zdd_b + g`` of the upper-body ODE (module doc)."""
    a = -(np.asarray(z_b, dtype=np.float64) - np.asarray(z_p, dtype=np.float64))
    b = np.asarray(zdd_b, dtype=np.float64) + params.g
    return a, b


def ode_rhs(
    params: ThreeMassParams,
    x_p: ArrayLike,
    z_p: ArrayLike,
    zdd_b: ArrayLike,
    x_feet: ArrayLike,
    xdd_feet: ArrayLike,
    z_feet: ArrayLike,
    zdd_feet: ArrayLike,
) -> FloatArray:
    """Right side ``r`` of the upper-body ODE (module doc).

    Args:
        x_p: ZMP, shape ``S`` or ``S + (d,)``.
        z_p, zdd_b: ground height and upper-body vertical acceleration, shape ``S``.
        x_feet, xdd_feet: ``(n_feet,) + shape(x_p)``.
        z_feet, zdd_feet: ``(n_feet,) + S``.
    """
    xp = np.asarray(x_p, dtype=np.float64)
    nd = xp.ndim
    g = params.g
    zp = _vert(z_p, nd)
    r: FloatArray = (_vert(zdd_b, nd) + g) * xp
    if params.m_foot > 0.0:
        xf = np.asarray(x_feet, dtype=np.float64)
        xddf = np.asarray(xdd_feet, dtype=np.float64)
        zf = _vert(z_feet, nd + 1)
        zddf = _vert(zdd_feet, nd + 1)
        moment = ((xf - xp) * (zddf + g) - (zf - zp) * xddf).sum(axis=0)
        r = r - (params.m_foot / params.m_body) * moment
    return r


def zmp_error_weight(params: ThreeMassParams, zdd_b: ArrayLike, zdd_feet: ArrayLike) -> FloatArray:
    """``m_b / sum_i m_i (zdd_i + g)``: ODE residual -> ZMP error (shape ``S``)."""
    g = params.g
    den = params.m_body * (np.asarray(zdd_b, dtype=np.float64) + g)
    if params.m_foot > 0.0:
        den = den + params.m_foot * (np.asarray(zdd_feet, dtype=np.float64) + g).sum(axis=0)
    out: FloatArray = params.m_body / den
    return out


def zmp_from_masses(
    params: ThreeMassParams,
    x_b: ArrayLike,
    xdd_b: ArrayLike,
    z_b: ArrayLike,
    zdd_b: ArrayLike,
    x_feet: ArrayLike,
    xdd_feet: ArrayLike,
    z_feet: ArrayLike,
    zdd_feet: ArrayLike,
    z_p: ArrayLike = 0.0,
) -> FloatArray:
    """The ZMP implied by all three mass trajectories (eq. 1 solved for ``x_p``).

    ``x_p = sum_i m_i [x_i (zdd_i + g) - (z_i - z_p) xdd_i] / sum_i m_i (zdd_i + g)``.
    Shapes as in :func:`ode_rhs`; ``z_b``, ``zdd_b``, ``z_p`` of shape ``S`` (or scalars).
    """
    xb = np.asarray(x_b, dtype=np.float64)
    nd = xb.ndim
    g = params.g
    zp = _vert(z_p, nd)
    wb = params.m_body * (_vert(zdd_b, nd) + g)
    num = wb * xb - params.m_body * (_vert(z_b, nd) - zp) * np.asarray(xdd_b, dtype=np.float64)
    den = wb
    if params.m_foot > 0.0:
        xf = np.asarray(x_feet, dtype=np.float64)
        xddf = np.asarray(xdd_feet, dtype=np.float64)
        wf = params.m_foot * (_vert(zdd_feet, nd + 1) + g)
        zf = _vert(z_feet, nd + 1)
        num = num + (wf * xf - params.m_foot * (zf - zp) * xddf).sum(axis=0)
        den = den + wf.sum(axis=0)
    out: FloatArray = num / den
    return out
