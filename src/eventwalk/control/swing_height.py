"""Swing foot height feedback: the swing foot lands at the height the plan gives it.

The legs' inverse kinematics places the feet relative to the upper body. When the upper
body leans a little (the inclination control leaves a residual of a few tenths of a degree)
or the stance leg yields under its load, a foot 0.4 m in front of the stance foot ends its
swing a millimetre or two above the ground; on a compliant contact it then meets the ground
only as the load shifts onto it, tens of milliseconds after the planned end of the SSP, and
every such step would start a glide phase (method.md §5) on flat ground.

The encoders see the error: the kinematic chain from the stance foot to the swing foot gives
their height difference. During the SSP the difference from the planned one (less a
``clearance``: a foot at the stance foot's loaded depth would already carry load) is
integrated into a correction of the swing foot's height command::

    e   = (z_swing - z_stance)_encoders - (z_swing - z_stance)_plan - clearance
    du/dt = -K e,  |u| <= u_max         (SSP, swing foot not touching)
    du/dt = 0                           (SSP, swing foot touching: held)
    du/dt = -u / tau                    (otherwise: the correction is released)

(``K`` = ``ControlConfig.swing_height_gain``, ``clearance`` =
``ControlConfig.swing_height_clearance``, ``u_max`` = ``ControlConfig.swing_height_max``,
``tau`` = ``ControlConfig.swing_height_release``). It corrects millimetres: the bound and
the hold keep it from winding up against the ground when a tilted robot's swing foot is
blocked early (the contact responses deal with that). It uses joint encoders only, so it
cannot see the ground: a swing foot over a drop is held at the planned height above the
stance foot, as without it.
"""

from __future__ import annotations

from eventwalk.config import ControlConfig
from eventwalk.types import LEFT, RIGHT, SIDES, FloatArray, Side

Vec = FloatArray | tuple[float, float, float]


class SwingHeightFeedback:
    """The integrated height correction of each foot in swing."""

    def __init__(self, cfg: ControlConfig, dt: float) -> None:
        self.gain = cfg.swing_height_gain
        self.clearance = cfg.swing_height_clearance
        self.release = dt / cfg.swing_height_release
        self.limit = cfg.swing_height_max
        self.dt = dt
        self.dz = {s: 0.0 for s in SIDES}
        """Each foot's height correction [m]."""

    def update(
        self,
        swing: Side | None,
        measured: tuple[Vec, Vec],
        planned: tuple[Vec, Vec],
        touching: bool = False,
    ) -> tuple[float, float]:
        """One cycle. Returns the corrections ``(dz_left, dz_right)`` [m].

        Args:
            swing: the foot in swing this cycle (planned SSP), or ``None``.
            measured: the ankles' (left, right) positions by the encoders' kinematics.
            planned: the commanded (left, right) foot positions of the pattern.
            touching: the swing foot's sole or F/T senses the ground (raw, this cycle).
        """
        dz = self.dz
        for side in SIDES:
            if side != swing:
                dz[side] -= dz[side] * self.release
        if swing is not None and self.gain > 0.0 and not touching:
            i_sw, i_st = (0, 1) if swing is LEFT else (1, 0)
            e = (
                (float(measured[i_sw][2]) - float(measured[i_st][2]))
                - (float(planned[i_sw][2]) - float(planned[i_st][2]))
                - self.clearance
            )
            u = dz[swing] - self.gain * e * self.dt
            dz[swing] = min(max(u, -self.limit), self.limit)
        return dz[LEFT], dz[RIGHT]
