"""The force control's lowering of a gliding swing foot (paper, glide phase; method.md §5).

In the glide phase the swing foot's planned vertical motion is over and the ground has not
been found. The foot is held, and the force control moves it instead: the load distribution
shifts towards it as in a DSP, so its desired normal force ``F_d`` grows while the measured
``F`` stays zero, and the foot is lowered by the admittance law of the vertical force
control, limited in speed::

    d(d)/dt = min(v_max, K_F max(F_d - F, 0)),    0 <= d <= d_max

(``K_F`` = ``EventConfig.glide_force_gain``, ``v_max`` = ``EventConfig.glide_lower_speed``,
``d_max`` = ``ControlConfig.max_glide_dz``). As the DSP's force-difference law does, the
descent is shared between the legs: the upper body is lowered by ``beta d``
(``EventConfig.glide_body_share``), the swing foot by ``d`` in the world, so the swing leg
extends by only ``(1 - beta) d``.

On contact the glide phase makes the foot's position the foothold (the plan then has the
new ground level and blends the upper body's height to it over the next step); the foot's
offset is folded into it, and the body's lowering fades out with that blend::

    body offset = -beta d (z_plan - z_new) / (z_old - z_new)

(continuous, and zero once the plan's upper body has reached the new level).
"""

from __future__ import annotations

from eventwalk.config import ControlConfig, EventConfig
from eventwalk.types import SIDES, Side


class SwingDescent:
    """The lowering of a gliding swing foot and of the upper body with it."""

    def __init__(self, control: ControlConfig, events: EventConfig, dt: float) -> None:
        self.gain = events.glide_force_gain
        self.limit = control.max_glide_dz
        self.speed = events.glide_lower_speed
        self.beta = events.glide_body_share
        self.dt = dt
        self.depth = {s: 0.0 for s in SIDES}
        """How far each foot has been lowered in the running glide [m] (>= 0)."""
        self._fade: tuple[float, float, float] | None = None
        """After a touchdown: (body lowering at contact, plan height then, plan height end)."""

    def lower(
        self, side: Side, f_desired: float, f_measured: float, at_reach: bool = False
    ) -> float:
        """Lower foot ``side`` for one cycle; returns the foot's offset (<= 0) [m].

        ``at_reach``: the leg is (nearly) stretched: the foot is raised back at the descent
        speed, so the search goes no further than the leg reaches while the foot moves on
        horizontally (the body's lowering may still bring it down).
        """
        if at_reach:
            self.depth[side] = max(self.depth[side] - self.speed * self.dt, 0.0)
            return -self.depth[side]
        rate = min(self.speed, self.gain * max(f_desired - f_measured, 0.0))
        self.depth[side] = min(self.depth[side] + rate * self.dt, self.limit)
        return -self.depth[side]

    def foot_offset(self, side: Side) -> float:
        """Vertical offset of foot ``side`` relative to the plan [m] (<= 0)."""
        return -self.depth[side]

    def touchdown(self, side: Side, plan_height: float) -> None:
        """Contact: the foot's offset is now in the plan; the body lowering fades out.

        ``plan_height`` is the planned upper-body height at contact; the plan now blends it
        down by the depth found.
        """
        d = self.depth[side]
        self.depth[side] = 0.0
        if d > 0.0:
            self._fade = (self.beta * d, plan_height, plan_height - d)

    def body_offset(self, plan_height: float) -> float:
        """Vertical offset of the upper body relative to the plan [m] (<= 0)."""
        lowering = self.beta * max(self.depth.values())
        if self._fade is not None:
            held, z_old, z_new = self._fade
            frac = (plan_height - z_new) / (z_old - z_new)
            if frac <= 0.0:
                self._fade = None
            else:
                lowering += held * min(frac, 1.0)
        return -lowering
