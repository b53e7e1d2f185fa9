"""Re-aiming a swing foot in flight at a new foothold, without a jump (beyond the paper).

A swing trajectory ``p(tau)`` (:func:`~eventwalk.planning.swing_foot.swing_trajectory`) is
re-aimed at local time ``tau_0`` at a new horizontal end point ``e = (e_x, e_y)``:

* horizontally (x, y), one quintic from the state at ``tau_0`` to rest at ``e`` over the
  rest of the swing ``T_r = T - tau_0`` (:func:`~eventwalk.planning.swing_foot.
  quintic_coeffs`): position, velocity and acceleration are continuous at ``tau_0``;
* vertically (z), the old trajectory's own motion, unchanged.

The result is a :class:`~eventwalk.planning.swing_foot.PiecewiseQuintic` in the local time
``s = tau - tau_0``, broken where the old one was (each piece is fixed by the states at its
ends, which reproduces both polynomials exactly). The capture step
(:mod:`eventwalk.phases.capture_step`) uses it as the segment's swing override.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from eventwalk.planning.swing_foot import PiecewiseQuintic, quintic_coeffs, quintic_eval

MIN_REST = 1e-3
"""Shortest rest of a swing [s] that is re-aimed (below it the foot is held where aimed)."""


def retarget_swing(traj: PiecewiseQuintic, tau0: float, end_xy: ArrayLike) -> PiecewiseQuintic:
    """``traj`` from local time ``tau0`` on, its horizontal end moved to ``end_xy`` (module doc).

    Raises:
        ValueError: less than :data:`MIN_REST` of the swing is left.
    """
    rest = traj.duration - tau0
    if rest < MIN_REST:
        raise ValueError(f"only {rest:.4f} s of the swing is left to re-aim")
    p, v, a = traj.eval(max(tau0, 0.0))
    cxy = quintic_coeffs(p[:2], v[:2], a[:2], np.asarray(end_xy, dtype=np.float64), 0.0, 0.0,
                         rest)
    inner = [float(b) - tau0 for b in traj.breaks[1:-1] if b - tau0 > MIN_REST
             and traj.duration - b > MIN_REST]
    breaks = [0.0, *inner, rest]
    coeffs = np.empty((len(breaks) - 1, 6, 3))
    for k in range(len(breaks) - 1):
        s0, s1 = breaks[k], breaks[k + 1]
        xy0, xy1 = quintic_eval(cxy, s0), quintic_eval(cxy, s1)
        z0 = traj.eval(tau0 + s0)
        z1 = traj.eval(tau0 + s1) if k < len(breaks) - 2 else traj.end_state()
        coeffs[k, :, :2] = quintic_coeffs(xy0[0], xy0[1], xy0[2], xy1[0], xy1[1], xy1[2], s1 - s0)
        coeffs[k, :, 2:] = quintic_coeffs(z0[0][2], z0[1][2], z0[2][2], z1[0][2], z1[1][2],
                                          z1[2][2], s1 - s0)
    return PiecewiseQuintic(breaks, coeffs)


def relift_swing(
    traj: PiecewiseQuintic, tau0: float, rest: float, end: ArrayLike, lift: float
) -> PiecewiseQuintic:
    """A swing that stubbed its toe at local time ``tau0`` of ``traj``: from the state there,
    in ``rest`` seconds, to rest at ``end`` (3-vector), lifted over the obstruction.

    Horizontally (x, y) one quintic to rest at ``end``; vertically two, from the state at
    ``tau0`` to rest at ``z_0 + lift`` at ``rest / 2`` (``z_0`` the height where the foot
    touched) and from there to rest at ``end``'s height, so the foot clears what it touched
    by ``lift`` before it moves on (eq. R1 of :mod:`eventwalk.phases.stub`).
    """
    if rest < 2.0 * MIN_REST:
        raise ValueError(f"only {rest:.4f} s of the swing is left to re-lift")
    e = np.asarray(end, dtype=np.float64).reshape(3)
    p, v, a = traj.eval(max(tau0, 0.0))
    half = 0.5 * rest
    apex = max(float(p[2]), float(e[2])) + lift
    cxy = quintic_coeffs(p[:2], v[:2], a[:2], e[:2], 0.0, 0.0, rest)
    pm, vm, am = quintic_eval(cxy, half)
    coeffs = np.empty((2, 6, 3))
    coeffs[0, :, :2] = cxy
    coeffs[1, :, :2] = quintic_coeffs(pm, vm, am, e[:2], 0.0, 0.0, half)
    coeffs[0, :, 2:] = quintic_coeffs(p[2], v[2], a[2], apex, 0.0, 0.0, half)
    coeffs[1, :, 2:] = quintic_coeffs(apex, 0.0, 0.0, e[2], 0.0, 0.0, half)
    return PiecewiseQuintic([0.0, half, rest], coeffs)
