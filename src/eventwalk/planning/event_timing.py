"""Timing and ZMP of the event phases (paper eqs. 2-5, method.md §5). Pure functions.

* Early contact ends the SSP early (eq. 2): ``t*_s = t_s - t_i``, ``t_i`` the rest of the
  planned SSP, which the impact phase then lasts.
* Late contact extends the step by the glide phase ``t_g`` and shortens the next DSP
  (eq. 3): ``t*_d = max(t_d - t_g, t_min)``; when ``t_min`` binds, the following steps are
  shifted later by ``t_g - (t_d - t_min)``.
* In the glide phase the ZMP keeps the SSP's motion until the stance foot's front boundary
  less a safety margin, ``x_B``, and stops there (eq. 4): ``x_p = min(h_g t + c_g, x_B)``,
  ``y_p`` constant.
* In the shortened DSP it moves linearly to the new foot in ``t*_d`` (eq. 5):
  ``x_p = h_d t + c_d``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from eventwalk.planning.zmp import PiecewiseLinear


def shortened_ssp(t_s: float, t_i: float) -> float:
    """Eq. (2): the SSP's actual duration when the impact phase lasts ``t_i``."""
    if not 0.0 <= t_i <= t_s:
        raise ValueError(f"the impact phase t_i = {t_i} must lie within the SSP (0..{t_s})")
    return t_s - t_i


def shortened_dsp(t_d: float, t_g: float, t_min: float) -> float:
    """Eq. (3): the DSP's duration after a glide phase of ``t_g``."""
    if t_g < 0.0:
        raise ValueError(f"the glide duration t_g = {t_g} must be >= 0")
    return max(t_d - t_g, t_min)


def step_delay(t_d: float, t_g: float, t_min: float) -> float:
    """How much later the following steps start after a glide of ``t_g`` (eq. 3).

    The glide extends the step by ``t_g`` and the DSP gives back ``t_d - t*_d``.
    """
    return t_g - (t_d - shortened_dsp(t_d, t_g, t_min))


def glide_zmp(
    t0: float, zmp0: ArrayLike, velocity_x: float, x_boundary: float, horizon: float = 60.0
) -> PiecewiseLinear:
    """Eq. (4) from the end of the SSP at ``t0``: ``x_p = min(h_g (t - t0) + x_0, x_B)``.

    ``h_g`` = ``velocity_x`` (the SSP's ZMP velocity, continuity) and ``c_g`` = ``x_0``;
    ``y_p`` stays constant. A ZMP already at or past ``x_B``, or not moving forward, stays
    where it is. Returned as a :class:`PiecewiseLinear` in absolute time, held after
    ``horizon``.
    """
    z0 = np.asarray(zmp0, dtype=np.float64).reshape(2)
    x0 = float(z0[0])
    if velocity_x > 0.0 and x0 < x_boundary:
        t_b = t0 + (x_boundary - x0) / velocity_x
        return PiecewiseLinear(
            [t0, t_b, t_b + horizon], np.array([z0, [x_boundary, z0[1]], [x_boundary, z0[1]]])
        )
    return PiecewiseLinear([t0, t0 + horizon], np.array([z0, z0]))


def dsp_zmp(t0: float, zmp0: ArrayLike, zmp1: ArrayLike, duration: float) -> PiecewiseLinear:
    """Eq. (5): from ``zmp0`` at ``t0`` linearly to ``zmp1`` in ``duration`` (``t*_d``)."""
    if duration <= 0.0:
        raise ValueError(f"the DSP duration must be > 0, got {duration}")
    return PiecewiseLinear(
        [t0, t0 + duration], np.array([np.asarray(zmp0, float), np.asarray(zmp1, float)])
    )
