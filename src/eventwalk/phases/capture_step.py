"""The capture step: the next foothold follows the measured divergent component (a strategy
of the machine; beyond the paper, ``EventConfig.capture_step``).

The paper's responses act on the *timing* of a step (eqs. 2-5) and, in the glide, on its
foothold (eqs. 7-9), both from the *planned* CoG. On ground that tips the robot (a heel or
a toe on an edge, a tile under part of a sole) the CoG leaves the plan while the feet still
land on time, and nothing moves the footholds. The capture step closes that loop with the
linear inverted pendulum's divergent component of motion (DCM, "capture point"),
``xi = c + c' / omega``, ``omega = sqrt(g / z_c)``:

* from ``capture_settle`` into the SSP (the estimate has settled on the new stance foot), the
  error of the whole-body CoM the controller estimates (encoders, IMU, anchored at the
  supporting foot) against the CoM of the command (:class:`~eventwalk.phases.base.
  PhaseFeedback` ``com_error``), ``e = c_est - c_cmd - e_0`` (x, y; ``e_0`` its value when
  the measurement starts), and its rate ``e'`` through a first-order filter of time
  constant ``capture_filter`` (C1);
* the DCM error ``e_xi = e + e' / omega`` (C2);
* the foothold shift that captures it where the SSP ends, ``t_1``: an error of the DCM
  grows as ``e^{omega t}`` while the ZMP stays put, so ``d = e_xi e^{omega (t_1 - t)}``,
  0 while ``|e_xi| <= capture_deadband`` (C3);
* along the walk it fires only while the measured ZMP is pinned on the wrong side of its
  reference, ``e_xi (p_meas - p_cmd) < 0`` and ``|p_meas - p_cmd| > capture_zmp_error``,
  for ``capture_zmp_time`` (C4): the CoM runs ahead while the ZMP stays behind (a heel on
  an edge), or lags while the ZMP stays ahead (a toe on a step). The foot cannot make the
  ZMP that would correct the error; while it can (the ZMP displaced the way the error
  needs) the stabilizer corrects it itself. Sideways (``capture_sideways``) the DCM error
  alone fires it, beyond the deadband, from ``capture_zmp_time`` into the measurement
  (C4y): half a sole's width (7.5 cm) is all the
  lateral authority an ankle has, and a tile's or a step's edge along the sole takes part
  of that away while the ZMP may still sit on the side the error needs (rough course 34 of
  seed 0: the CoP at the tile's edge, 4 cm off its reference, then at the sole's inner
  edge, while the CoM drifts 10 cm sideways in one SSP; docs/robustness.md, section 1);
* along the walk after an early touchdown (``capture_lag_after_early``), a CoM that lags,
  ``e_xi,x < -capture_deadband``, fires it alone too, from ``capture_zmp_time`` into the
  measurement (C4x): a foot that touched early found a step up, and the CoM must climb
  onto it. On stairs up the found heights are off by centimetres and the CoM lags as the
  robot climbs while the stance foot's ZMP follows its reference (or the foot turns on an
  edge), so C4 does not fire (stairs-up course 20 of seed 0 falls back without C4x and
  climbs with it; docs/robustness.md, section 1);
* and only on a stance foot whose touchdown was ``nominal`` or, with
  ``capture_after_early``, ``early`` (C5): a heel on an edge lands on time, a foot on a
  tile's edge early. After a late contact the glide has already answered, and the CoM's
  error in the next SSP is its transient, which the stabilizer absorbs (measured: with
  captures after glides, the obstacle scenario falls at 5-6.5 cm); except, with
  ``capture_after_late``, a CoM that lags along the walk (``e_xi,x < 0``, the foothold
  moves back only, and not sideways): the glide's foothold rule (eqs. 7-9, with its
  heuristic ``k``) may put the foot further ahead than the CoM's energy carries it, and a
  CoM that stalls over the new stance foot's heel leaves the stabilizer no ZMP behind it.

Then, up to ``capture_until`` of the SSP, the running step's foothold and every later one
move towards ``d`` (per axis, only growing, at most ``capture_speed`` fast and at most
``capture_max_x``/``capture_max_y``; sideways the swing foot keeps ``capture_min_width``
from the stance foot). The swing foot is re-aimed in flight (:func:`~eventwalk.planning.
swing_retarget.retarget_swing`) and the CoG replanned from the state commanded last
(continuity) each time the foothold has moved ``capture_replan``.

On flat ground neither condition holds (the flat-ground walks are bit-identical to the
paper's controller, ``benchmarks/regress_walk.py``). Measured, and not kept: an integral
law ``d' = K dz(e_xi)`` (it moved the footholds of the undisturbed steps around a drop and
halved the drop family's successes), replanning from the estimated state instead of
the commanded one (the commanded CoG jumps by the error; drops then collapse), and firing
whenever ``|p_meas - p_cmd| > capture_zmp_error`` whatever its side (seed 0, 40 courses:
split 27 -> 20, stairs-down 19 -> 23; it steps back 15 cm where the stabilizer was already
correcting a lag).
"""

from __future__ import annotations

import math

from eventwalk.config import EventConfig
from eventwalk.filters import filter_gain, filtered_rate
from eventwalk.phases.base import PhaseContext
from eventwalk.types import GRAVITY, LEFT, PhaseName, Touchdown


def armed_by_touchdown(
    ctx: PhaseContext, step: int, after_early: bool, after_late: bool = False
) -> bool:
    """Eq. (C5): step ``step``'s touchdown was ``nominal`` (no event phase responded to it),
    or ``early`` if ``after_early`` (the impact phase stopped the foot), or ``late`` if
    ``after_late`` (a glide; then for a lagging CoM only, :class:`CaptureStep`)."""
    kind = ctx.touchdown(step)
    return (kind == Touchdown.NOMINAL or (after_early and kind == Touchdown.EARLY)
            or (after_late and kind == Touchdown.LATE))


def capture_target(xi: float, t_left: float, omega: float, deadband: float) -> float:
    """Eq. (C3): the foothold shift that captures a DCM error ``xi`` [m] growing for the
    ``t_left`` [s] left of the SSP, ``xi e^{omega t_left}``; 0 within the deadband."""
    return xi * math.exp(omega * max(t_left, 0.0)) if abs(xi) > deadband else 0.0


class CaptureStep:
    """Moves the running step's foothold with the measured DCM error (module doc)."""

    def __init__(self, ev: EventConfig, cog_height: float, dt: float) -> None:
        self.ev = ev
        self.omega = math.sqrt(GRAVITY / cog_height)
        self.dt = dt
        self.step = -1
        self.origin: tuple[float, float] | None = None
        """The CoM error at the start of the measurement (eq. C1's ``e_0``)."""
        self.error = (0.0, 0.0)
        self.rate = (0.0, 0.0)
        self.shift = [0.0, 0.0]
        """The running step's foothold shift so far [m] (x, y)."""
        self.unplanned = 0.0
        """Foothold motion since the CoG was last replanned [m]."""
        self.saturated = [0.0, 0.0]
        """How long eq. (C4) has held [s] (x, y): the ZMP pinned on the wrong side of its
        reference; sideways with ``capture_sideways`` (C4y), the time since the
        measurement began, so the foothold moves ``capture_zmp_time`` after it at the
        earliest on both axes."""
        self.armed = False
        """The stance foot of the running step touched down as eq. (C5) asks."""
        self.lag_only = False
        """It touched down late: only a CoM lagging along the walk moves the foothold."""
        self.lag_alone = False
        """It touched down early: a CoM lagging along the walk moves the foothold without
        eq. (C4) (C4x)."""

    def dcm_error(self) -> tuple[float, float]:
        """Eq. (C2) of the latest error."""
        e, r = self.error, self.rate
        return e[0] + r[0] / self.omega, e[1] + r[1] / self.omega

    def _measure(self, e: tuple[float, float]) -> None:
        """Eq. (C1): the error since ``e_0`` and its rate through a first-order filter."""
        if self.origin is None:
            self.origin, self.error, self.rate = e, (0.0, 0.0), (0.0, 0.0)
            return
        rel = (e[0] - self.origin[0], e[1] - self.origin[1])
        a, dt = filter_gain(self.dt, self.ev.capture_filter), self.dt
        r, last = self.rate, self.error
        self.rate = (filtered_rate(r[0], rel[0], last[0], a, dt),
                     filtered_rate(r[1], rel[1], last[1], a, dt))
        self.error = rel

    def apply(self, ctx: PhaseContext, phase: PhaseName) -> bool:
        """In the SSP, measure (eq. C1) and move the foothold (eq. C3). ``True`` if the
        pattern changed."""
        cur = ctx.current
        e = ctx.feedback.com_error
        if phase != PhaseName.SSP or cur is None or e is None or ctx.last is None:
            return False
        ev = self.ev
        if cur.step != self.step:
            self.step, self.shift, self.unplanned, self.origin = cur.step, [0.0, 0.0], 0.0, None
            self.saturated = [0.0, 0.0]
            self.armed = armed_by_touchdown(ctx, cur.step - 1, ev.capture_after_early,
                                            ev.capture_after_late)
            kind = ctx.touchdown(cur.step - 1)
            self.lag_only = self.armed and kind == Touchdown.LATE
            self.lag_alone = (self.armed and ev.capture_lag_after_early
                              and kind == Touchdown.EARLY)
        if not self.armed:
            return False
        t_in = ctx.t - cur.t0
        if t_in < ev.capture_settle or ctx.t > cur.t0 + ev.capture_until * (cur.t1 - cur.t0):
            return False
        self._measure(e)
        if t_in < ev.capture_settle + ev.capture_filter:
            return False
        xi = self.dcm_error()
        z_err = ctx.feedback.zmp_error or (0.0, 0.0)
        for i in (0, 1):  # eq. (C4): the ZMP is pinned on the wrong side of its reference
            lags = xi[i] * z_err[i] < 0.0 and abs(z_err[i]) > ev.capture_zmp_error
            lags = lags or (i == 1 and ev.capture_sideways)  # (C4y): sideways, e_xi alone
            lags = lags or (i == 0 and self.lag_alone and xi[0] < 0.0)  # (C4x)
            if self.lag_only and (i == 1 or xi[0] >= 0.0):  # (C5) after a late touchdown
                lags = False
            self.saturated[i] = self.saturated[i] + self.dt if lags else 0.0
        limit = (ev.capture_max_x, ev.capture_max_y)
        max_step = ev.capture_speed * self.dt
        d = [0.0, 0.0]
        for i in (0, 1):
            if self.saturated[i] < ev.capture_zmp_time:
                continue
            target = capture_target(xi[i], cur.t1 - ctx.t, self.omega, ev.capture_deadband)
            target = max(-limit[i], min(limit[i], target))
            have = self.shift[i]
            if abs(target) <= abs(have) or (have != 0.0 and target * have < 0.0):
                continue  # the shift only grows (eq. C3): the new plan absorbs the rest
            d[i] = max(-max_step, min(max_step, target - have))
        tl = ctx.pattern.timeline
        if d[1] != 0.0:  # sideways: the swing foot keeps its distance from the stance foot
            y_swing = float(tl.footsteps[cur.step].pos[1]) + d[1]
            y_stance = float(ctx.last.foot(cur.stance)[1])
            gap = (y_swing - y_stance) if cur.swing is LEFT else (y_stance - y_swing)
            if gap < ev.capture_min_width:
                d[1] += (ev.capture_min_width - gap) * (1.0 if cur.swing is LEFT else -1.0)
        if d[0] == 0.0 and d[1] == 0.0:
            return False
        seg = tl.segment_at(ctx.t)
        if seg.kind != "SSP" or seg.step != cur.step:
            return False
        tl.shift_footholds(cur.step, (d[0], d[1]), ctx.t)
        self.shift = [self.shift[0] + d[0], self.shift[1] + d[1]]
        self.unplanned += math.hypot(d[0], d[1])
        if self.unplanned < ev.capture_replan:
            return True
        self.unplanned = 0.0
        ctx.replan_from_last()
        return True
