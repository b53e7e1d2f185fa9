"""A height deadband for the glide's foothold response (small errors do no harm).

Beyond the paper (``EventConfig.glide_deadband``; docs/robustness.md). On rough ground a
tile a centimetre low ends every other swing a few milliseconds late; the glide phase then
moves the swing foot with the CoG (eq. 8) from the first cycle, a foothold change that a
centimetre of height error does not call for, and the changes add up over the steps. The
response is weighted by how far the force control has already lowered the foot below its
planned height, ``d = -dz_swing >= 0``::

    u = (d - h_0) / h_r  clipped to [0, 1],   w = 3 u^2 - 2 u^3                (D1)
    x*_foot = x_planned + w (x_foot,eq8 - x_planned)                            (D2)

and so is the shortening of the DSP after the glide (eq. 3) and footstep ``n+1``'s
replanning (eq. 10), by the weight at contact::

    t*_d,D = t_d - w (t_d - t*_d)            (eq. 10 only if w > 0)             (D3)

``h_0`` (``deadband_height``) is the deadband, ``h_r`` (``deadband_ramp``) the ramp to the
full rule; the smoothstep has ``w' = 0`` at both ends, so the foot gets no velocity step. A
real drop (several centimetres) runs the paper's rule after the first ``h_0 + h_r``.
"""

from __future__ import annotations


def deadband_weight(descent: float, height: float, ramp: float) -> float:
    """``w`` of eq. (D1) for a descent ``d`` [m] below the planned height."""
    if ramp <= 0.0:
        return 1.0 if descent >= height else 0.0
    u = (descent - height) / ramp
    u = 0.0 if u < 0.0 else (1.0 if u > 1.0 else u)
    return u * u * (3.0 - 2.0 * u)
