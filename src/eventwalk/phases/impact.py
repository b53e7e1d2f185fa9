"""The impact phase: the response to early contact (paper Fig. 4, eq. 2; method.md §5).

Contact sensed during the SSP ends it early, ``t*_s = t_s - t_i``; the impact phase lasts
the rest of the planned SSP, ``t_i``. On entry

* the swing foot is stopped at once with a *stop trajectory*: a quintic from its current
  position, velocity and acceleration to rest (:func:`~eventwalk.planning.swing_foot.
  stop_trajectory`), over ``EventConfig.stop_time`` or the rest of the SSP if shorter;
* the foothold actually reached (the stop trajectory's end) replaces the planned one, and
  every later foothold is planned at its height (the robot walks on at the level found).

During the phase the robot is in double support: both feet are force controlled, the load
distribution is the planned one (the ZMP is still on the stance foot, so the touching foot
is asked for no load and yields), and the ZMP and the CoG stay as planned. The planned DSP
follows at the planned time.

Beyond the paper (``EventConfig.stop_at_contact``, event-based modes): the least-jerk end
lies ``v_z T / 2 + a_z T^2 / 12`` below where the foot touched. A foot that meets ground it
did not expect in the middle of its descent (a step up, a heel on an edge the robot thought
it had passed, after a glide lowered the plan) is commanded down at up to 0.6 m/s, and the
stop trajectory then drives it 1.4 cm into the ground within ``T``: far faster than the force
control yields, so the new foot takes the robot's weight on whatever part of it touched and
lifts the stance foot off (split course 36 of seed 0: the stance foot carries no load for
150 ms, the whole robot stands on the inner corner of a heel on an edge and tips over it
sideways). After an early touchdown (not a nominal one, which meets the ground it
expected at the end of its descent) the stop trajectory then ends at the height where the
foot touched::

    p_end = (x_0 + v_x T / 2 + a_x T^2 / 12,  y_0 + v_y T / 2 + a_y T^2 / 12,  z_0)   (I1)

(``(x_0, y_0, z_0)``, ``v``, ``a``: the swing foot's commanded state at the contact); along
the ground the foot still stops on its least-jerk course. The quintic that ends where it
starts still dips below ``z_0`` and comes back: for ``a_z = 0`` it is
``z_0 + v_z T s (1 - s)^3 (1 + 3 s)``, ``s = t / T``, whose deepest point is
``16 |v_z| T / 81`` (at ``s = 1/3``), two fifths of the least-jerk end's ``|v_z| T / 2``.

Beyond the paper (``EventConfig.reglide``, ``impact+glide``): an early contact is not always
a foothold. The F/T sensor reads the swing foot's own inertia as a contact when its arc
turns (a stub's re-lift, a fast end of swing), and the stop trajectory then parks the foot
centimetres above the ground, where the DSP would shift the robot's weight onto it. At the
planned DSP, ``t = t_s``, a swing foot whose contact has been off for ``reglide_off``,

    c(t) = 0 for t in [t_s - reglide_off, t_s]                                  (RG1)

goes on as a late contact would: the glide phase (eqs. 3-10) holds the ZMP on the stance
foot and lowers the swing foot from where it stopped until it touches; that contact is the
foothold (every later one at its height) and the DSP is shortened by the glide (eq. 3). A
gap shorter than ``reglide_off`` is a bounce of a foot that is down: the DSP starts.
"""

from __future__ import annotations

import math

from eventwalk.phases.base import Command, Phase, PhaseContext
from eventwalk.phases.common import command_from_sample
from eventwalk.planning.event_timing import shortened_ssp
from eventwalk.planning.pattern import PatternSample
from eventwalk.types import PhaseName, Touchdown


class Impact(Phase):
    name = PhaseName.IMPACT

    def __init__(
        self, reglide: bool = False, off_time: float = 0.0, stop_at_contact: bool = False
    ) -> None:
        self.reglide = reglide
        """Whether a foot without contact at the planned DSP goes on as a glide."""
        self.off_time = off_time
        """How long its contact must have been off by then [s]."""
        self.stop_at_contact = stop_at_contact
        """Whether the stop trajectory ends at the touching height (eq. I1)."""
        self.off_since = math.inf
        """When the swing foot's contact last went off in this phase (inf: it is on)."""

    def enter(self, ctx: PhaseContext, sample: PatternSample) -> None:
        self.off_since = math.inf
        cur = ctx.current
        if cur is None:
            return
        t_i = max(cur.t1 - ctx.t, 0.0)
        shortened_ssp(cur.t1 - cur.t0, t_i)  # eq. (2): checks t_i lies within the SSP
        duration = max(min(ctx.cfg.events.stop_time, t_i), ctx.cfg.sim.control_dt)
        # eq. (I1): after an early touchdown, vertically where the foot touched
        hold = self.stop_at_contact and ctx.touchdown(cur.step) == Touchdown.EARLY
        traj = ctx.pattern.stop_swing(ctx.t, duration, hold_height=hold)
        end, _, _ = traj.end_state()
        ctx.pattern.set_foothold(cur.step, end)

    def command(self, ctx: PhaseContext, sample: PatternSample) -> Command:
        return command_from_sample(sample, PhaseName.IMPACT, force_left=True, force_right=True)

    def next_phase(self, ctx: PhaseContext, sample: PatternSample) -> PhaseName | None:
        cur = ctx.current
        if self.reglide and cur is not None:
            if ctx.contact[cur.swing]:
                self.off_since = math.inf
            elif self.off_since == math.inf:
                self.off_since = ctx.t
        if sample.phase != PhaseName.DSP:
            return None
        if ctx.t - self.off_since >= self.off_time:  # eq. (RG1); inf while in contact
            return PhaseName.GLIDE
        return PhaseName.DSP
