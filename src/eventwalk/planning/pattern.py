"""The walking pattern generator (method.md §3-4): ideal ZMP, CoG, feet and load over time.

The :class:`~eventwalk.planning.timeline.Timeline` holds the phase segments (ZMP, feet,
load, support height). :meth:`PatternGenerator.replan` plans the upper body's horizontal
motion (x and y together, one factorization) over the horizon ``[t_now, T]`` by collocation
(:mod:`~eventwalk.planning.collocation`) of the three-mass ODE (paper eq. 1,
:mod:`~eventwalk.planning.three_mass`):

    a(t) xdd_b + b(t) x_b = r(t),  a = -(z_b - z_p),  b = zdd_b + g,

with the feet on their planned trajectories and ``z_b = z_s + cog_height`` (support height
plan, constant on flat ground), plus the offset ``dz`` of a
:class:`~eventwalk.planning.height_plan.HeightPlan` when one is attached
(``height_plan``). The ODE rows are weighted by ``m_b / sum_i m_i (zdd_i + g)`` so that
each residual is exactly the ZMP error it causes (the least-squares solution keeps the
ZMP implied by the three masses as close to the reference as the boundary conditions allow).

Boundary conditions: ``x_b(t_now)``, ``xd_b(t_now)`` hard (the running trajectory's), the
acceleration soft (weight ``CollocationConfig.initial_acc_weight``, in ZMP-error units, 0
disables it). Horizon end ``T``: the end of the ``horizon_steps``-th step counting the one
running at ``t_now`` (Lola: three), moved later by less than one knot interval so that the
reference's kinks fall on knots (:class:`~eventwalk.planning.collocation.CollocationGrid`,
``free_end``). In mid-walk the CoG cannot be at rest there; the soft terminal row is the
capture (divergent component) condition

    x_b(T) + xd_b(T) / omega = xi_T,   omega = sqrt(b(T) / -a(T)),

with ``xi_T`` the divergent component the walk ahead needs (:meth:`terminal_target`: the
body's equilibrium point ``x_eq = r / b`` -- the ZMP shifted by the feet's static moments,
exactly ``x_p`` for massless feet -- previewed over ``terminal_preview`` beyond ``T``;
``terminal_preview = 0`` gives ``xi_T = x_eq(T)``, the divergent component on the ZMP). When
the horizon reaches the end of the walk, ``T`` is the walk's end and the rows are
``x_b(T) = r(T)/b(T)``, ``xd_b(T) = 0`` (at rest over the final ZMP). Lola replans once per
step: the controller calls :meth:`replan` at the start of each step's DSP (and, later, every
cycle in the glide phase). The walk's first plan is :meth:`start` (from rest).

:meth:`PatternGenerator.sample` evaluates everything at one time, cheaply (1 kHz from Python).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from eventwalk.config import CollocationConfig, GaitConfig
from eventwalk.planning.bspline import SplineTrajectory
from eventwalk.planning.collocation import CollocationGrid, EndRow
from eventwalk.planning.footsteps import Footstep
from eventwalk.planning.height_plan import HeightPlan
from eventwalk.planning.segment import Segment
from eventwalk.planning.swing_foot import PiecewiseQuintic
from eventwalk.planning.three_mass import (
    ThreeMassParams,
    ode_coefficients,
    ode_rhs,
    zmp_error_weight,
)
from eventwalk.planning.timeline import References, Timeline
from eventwalk.planning.zmp import PiecewiseLinear
from eventwalk.types import LEFT, FloatArray, Side

_ZERO3 = np.zeros(3)
_ZERO3.setflags(write=False)
_PREVIEW_DT = 0.02
"""Grid of the terminal preview integral [s] (its error reaches the executed part of a plan
only through ``exp(-omega (T - t_next))``, about 0.5 %)."""


class PatternSample(NamedTuple):
    """The ideal pattern at one time.

    Attributes:
        t: time [s].
        phase: ``"DSP"`` or ``"SSP"`` (the nominal phase of the timeline).
        step: step number (``len(footsteps)`` in the final standing).
        zmp: (2,) ZMP reference (x, y).
        zmp_height: ground height under the ZMP.
        cog_pos, cog_vel, cog_acc: (3,) upper-body mass (x, y from the CoG plan, z from the
            height plan).
        foot_pos_left ... foot_acc_right: (3,) the ankles' ground points, world frame (the
            controller adds the ankle height).
        load_left: left foot's load share in [0, 1].
        support: ``"both"`` or the stance :class:`~eventwalk.types.Side`.
        segment_t0, segment_t1: the running timeline segment's window (e.g. the planned SSP).

    Arrays may be shared between samples: they are read-only or fresh (``cog_pos``,
    ``cog_vel`` and ``cog_acc`` are the rows of one fresh array).
    """

    t: float
    phase: str
    step: int
    zmp: FloatArray
    zmp_height: float
    cog_pos: FloatArray
    cog_vel: FloatArray
    cog_acc: FloatArray
    foot_pos_left: FloatArray
    foot_vel_left: FloatArray
    foot_acc_left: FloatArray
    foot_pos_right: FloatArray
    foot_vel_right: FloatArray
    foot_acc_right: FloatArray
    load_left: float
    support: str
    segment_t0: float
    segment_t1: float

    def foot(self, side: str) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Position, velocity, acceleration of foot ``side`` ('l' or 'r')."""
        if Side(side) is LEFT:
            return self.foot_pos_left, self.foot_vel_left, self.foot_acc_left
        return self.foot_pos_right, self.foot_vel_right, self.foot_acc_right


@dataclass(frozen=True)
class ThreeMassTerms:
    """The ODE's terms at ``m`` times: ``a``, ``b`` (m,), ``r`` (m, 2), row weights (m,)."""

    refs: References
    a: FloatArray
    b: FloatArray
    r: FloatArray
    weight: FloatArray
    z_b: FloatArray
    zdd_b: FloatArray


class PatternGenerator:
    """Walking pattern generation for a list of footsteps (module doc).

    Args:
        gait, collocation: configuration.
        masses: the three-mass model.
        footsteps: steps ``0, 1, ...`` (e.g. :func:`~eventwalk.planning.footsteps.plan_straight`).
        left0, right0: the standing feet's ground points at ``t_start``.
        t_start: time of the walk's start.
    """

    def __init__(
        self,
        gait: GaitConfig,
        collocation: CollocationConfig,
        masses: ThreeMassParams,
        footsteps: Sequence[Footstep],
        *,
        left0: ArrayLike,
        right0: ArrayLike,
        t_start: float = 0.0,
    ) -> None:
        self.gait = gait
        self.collocation = collocation
        self.masses = masses
        self.timeline = Timeline(gait, footsteps, left0, right0, t_start)
        self.plan: SplineTrajectory | None = None
        self.height_plan: HeightPlan | None = None
        """The upper body's height offset beyond the support height (``None``: none)."""

    # ------------------------------------------------------------------ planning
    @property
    def footsteps(self) -> list[Footstep]:
        return list(self.timeline.footsteps)

    def horizon_end(self, t_now: float) -> tuple[float, bool]:
        """End of the planning horizon from ``t_now`` and whether it is the end of the walk."""
        tl = self.timeline
        step = tl.segment_at(t_now).step
        last = step + self.gait.horizon_steps - 1
        if last >= tl.n_steps - 1:
            return tl.t_end, True
        return tl.step_end(last), False

    def three_mass_terms(self, t: ArrayLike) -> ThreeMassTerms:
        """``a``, ``b``, ``r`` (x and y) and the ZMP-error row weights at the times ``t``."""
        prm = self.masses
        refs = self.timeline.evaluate(t)
        z_b = refs.support_height + self.gait.cog_height
        zdd_b = refs.support_height_acc
        if self.height_plan is not None:
            dz, _, dzdd = self.height_plan.evaluate(np.asarray(t, dtype=np.float64))
            z_b = z_b + dz
            zdd_b = zdd_b + dzdd
        z_p = refs.zmp_height
        a, b = ode_coefficients(prm, z_b, zdd_b, z_p)
        fz = refs.feet_pos[:, :, 2] + prm.foot_height
        fzdd = refs.feet_acc[:, :, 2]
        r = ode_rhs(
            prm, refs.zmp, z_p, zdd_b, refs.feet_pos[:, :, :2], refs.feet_acc[:, :, :2], fz, fzdd
        )
        w = zmp_error_weight(prm, zdd_b, fzdd)
        return ThreeMassTerms(refs, a, b, r, w, z_b, zdd_b)

    def rest_cog(self, t: float | None = None) -> FloatArray:
        """The body's static equilibrium (x, y) at ``t`` (default: the start): ``r / b``."""
        tt = self.timeline.t_start if t is None else t
        terms = self.three_mass_terms(np.array([tt]))
        out: FloatArray = terms.r[0] / terms.b[0]
        return out

    def start(self) -> SplineTrajectory:
        """First plan: from rest at :meth:`rest_cog` at the start of the walk.

        A walk cannot start from rest with a monotone ZMP ramp (the divergent component must
        first move towards the first stance foot, so the ZMP must first move away from it).
        The initial DSP's ZMP therefore gets an anticipatory counter-motion: a waypoint at
        ``t_start + zmp_counter_fraction * start_time``, offset from the nominal ramp by a
        free (x, y) found in the same least-squares problem as the CoG (the first plan's free
        right-side parameter, :meth:`CollocationGrid.solve_free`). The waypoint is stored as
        the initial segment's ZMP override, so reference and plan agree.
        """
        tl = self.timeline
        seg = tl.segments[0]
        tl.override_zmp(seg.t0, None)
        tc = seg.t0 + self.gait.zmp_counter_fraction * (seg.t1 - seg.t0)
        hat = PiecewiseLinear([seg.t0, tc, seg.t1], [0.0, 1.0, 0.0])
        plan, offset = self._solve(
            tl.t_start, self.rest_cog(), np.zeros(2), np.zeros(2), free_zmp=hat
        )
        mid = seg.zmp0 + seg.ramp(tc) * seg.dzmp
        tl.override_zmp(
            seg.t0, PiecewiseLinear([seg.t0, tc, seg.t1], [seg.zmp0, mid + offset, seg.zmp1])
        )
        return plan

    def replan(
        self,
        t_now: float,
        cog_pos: ArrayLike,
        cog_vel: ArrayLike,
        cog_acc: ArrayLike | None = None,
    ) -> SplineTrajectory:
        """Plan the CoG (x, y) from ``t_now`` over the horizon (module doc); returns the plan.

        ``cog_pos``, ``cog_vel`` (2,) are met exactly; ``cog_acc`` (2,) softly (optional).
        """
        return self._solve(t_now, cog_pos, cog_vel, cog_acc)[0]

    def _preview_times(self) -> FloatArray:
        P = self.collocation.terminal_preview
        n = max(1, math.ceil(P / _PREVIEW_DT)) if P > 0.0 else 0
        return np.linspace(0.0, P, n + 1)

    @staticmethod
    def _preview_weights(s: FloatArray, omega: float) -> FloatArray:
        """Weights ``w`` (sum 1) with ``int_0^P omega e^{-omega u} f(u) du + e^{-omega P} f(P)
        = w . f(s)``, exact for ``f`` linear between the uniform ``s``."""
        n = s.size - 1
        if n == 0:
            return np.ones(1)
        d = float(s[1] - s[0])
        e = math.exp(-omega * d)
        E0 = 1.0 - e
        E1 = (1.0 - e * (1.0 + omega * d)) / (omega * d)
        decay = np.exp(-omega * s[:-1])
        w = np.zeros(n + 1)
        w[:-1] += decay * (E0 - E1)
        w[1:] += decay * E1
        w[-1] += math.exp(-omega * float(s[-1]))
        return w

    def terminal_target(self, t_end: float) -> FloatArray:
        """Target of the divergent component ``x + xd/omega`` at ``t_end`` (x, y).

        ``xi = int_0^P omega e^{-omega s} x_eq(t_end + s) ds + e^{-omega P} x_eq(t_end + P)``,
        ``x_eq = r / b`` the body's equilibrium point from the reference (the ZMP for massless
        feet), ``omega = sqrt(b / -a)`` at ``t_end``, ``P = terminal_preview``. Integrated
        exactly for ``x_eq`` interpolated linearly on a 20 ms grid. ``P = 0`` gives the plain
        capture condition ``xi = x_eq(t_end)``. In steady walking the divergent component at
        the end of an SSP leads the ZMP by several centimetres; the preview makes consecutive
        once-per-step plans agree (without it they differ by a few millimetres of ZMP).
        """
        s = self._preview_times()
        terms = self.three_mass_terms(t_end + s)
        omega = math.sqrt(float(terms.b[0]) / -float(terms.a[0]))
        out: FloatArray = self._preview_weights(s, omega) @ (terms.r / terms.b[:, None])
        return out

    def _solve(
        self,
        t_now: float,
        cog_pos: ArrayLike,
        cog_vel: ArrayLike,
        cog_acc: ArrayLike | None,
        free_zmp: PiecewiseLinear | None = None,
    ) -> tuple[SplineTrajectory, FloatArray]:
        cfg = self.collocation
        t1, at_end = self.horizon_end(t_now)
        t1 = max(t1, t_now + 2.0 * cfg.knot_spacing)
        grid = CollocationGrid(t_now, t1, cfg, align=self.timeline.kinks(t_now, t1), free_end=True)
        t1 = grid.t1
        m = grid.points.size
        s = np.zeros(1) if at_end else self._preview_times()
        terms = self.three_mass_terms(np.concatenate((grid.points, t1 + s)))
        aT, bT = float(terms.a[m]), float(terms.b[m])
        kw: dict[str, object] = {}
        if at_end:
            kw["x1"] = terms.r[m] / bT
            kw["v1"] = np.zeros(2)
        else:
            omega = math.sqrt(bT / -aT)
            target = self._preview_weights(s, omega) @ (terms.r[m:] / terms.b[m:, None])
            kw["end_rows"] = (EndRow(pos=1.0, vel=1.0 / omega, target=target),)
        acc_w = cfg.initial_acc_weight
        if cog_acc is not None and acc_w > 0.0:
            # an acceleration error e moves the ZMP by about e |a| / b: same units as the rows
            kw["acc0"] = np.asarray(cog_acc, dtype=np.float64)
            kw["acc_weight"] = acc_w * abs(float(terms.a[0])) / float(terms.b[0])
        if free_zmp is not None:
            # a ZMP change dx_p changes r by dx_p / weight (weight = m_b / sum_i m_i (zdd_i+g))
            kw["free"] = free_zmp.eval(grid.points)[:, 0] / terms.weight[:m]
        plan, extra = grid.solve_free(
            terms.a[:m],
            terms.b[:m],
            terms.r[:m],
            np.asarray(cog_pos, dtype=np.float64).reshape(2),
            np.asarray(cog_vel, dtype=np.float64).reshape(2),
            weights=terms.weight[:m],
            **kw,  # type: ignore[arg-type]
        )
        self.plan = plan
        return plan, (extra[0] if extra.shape[0] else np.zeros(2))

    # ------------------------------------------------------------------ sampling
    def sample(self, t: float) -> PatternSample:
        """The ideal pattern at ``t`` (needs a plan: :meth:`start` or :meth:`replan` first)."""
        plan = self.plan
        if plan is None:
            raise RuntimeError("no CoG plan yet: call start() or replan() first")
        tl = self.timeline
        seg = tl.segments[tl.index_at(t)]
        d = seg.ramp_t1 - seg.t0
        s = (t - seg.t0) / d if d > 0.0 else 1.0
        s = 0.0 if s < 0.0 else (1.0 if s > 1.0 else s)
        if seg.zmp_override is not None:
            zmp = seg.zmp_override.eval(t)
        else:  # zmp0 + s dzmp, per component
            z0, z1 = seg.zmp0.tolist()
            d0, d1 = seg.dzmp.tolist()
            zmp = np.array((z0 + s * d0, z1 + s * d1))
        # the upper body's position, velocity, acceleration as the rows of one array: x, y
        # from the CoG plan, z from the support height (and the height plan)
        cog = plan.state_rows(t, np.empty((3, 3)))
        z, zd, zdd = tl.support_height(t)
        if self.height_plan is not None:
            dz, dzd, dzdd = self.height_plan.evaluate(float(t))
            z, zd, zdd = z + dz, zd + dzd, zdd + dzdd
        cog[0, 2] = z + self.gait.cog_height
        cog[1, 2] = zd
        cog[2, 2] = zdd
        lp, lv, la = seg.left, _ZERO3, _ZERO3
        rp, rv, ra = seg.right, _ZERO3, _ZERO3
        if seg.kind == "SSP":
            if seg.swing is LEFT:
                lp, lv, la = seg.swing_at(t)
            else:
                rp, rv, ra = seg.swing_at(t)
        return PatternSample(
            t,
            seg.kind,
            seg.step,
            zmp,
            seg.zp0 + s * (seg.zp1 - seg.zp0),
            cog[0],
            cog[1],
            cog[2],
            lp,
            lv,
            la,
            rp,
            rv,
            ra,
            seg.load0 + s * (seg.load1 - seg.load0),
            seg.support,
            seg.t0,
            seg.t1,
        )

    # ------------------------------------------------------------------ editing (events)
    def set_foothold(self, step: int, pos: ArrayLike) -> None:
        """See :meth:`Timeline.set_foothold`; takes effect in the plan at the next replan."""
        self.timeline.set_foothold(step, pos)

    def shift_after(self, t: float, dt: float) -> None:
        """See :meth:`Timeline.shift_after`; takes effect in the plan at the next replan."""
        self.timeline.shift_after(t, dt)

    def override_zmp(self, t: float, zmp: PiecewiseLinear | None) -> Segment:
        """See :meth:`Timeline.override_zmp`; takes effect in the plan at the next replan."""
        return self.timeline.override_zmp(t, zmp)

    def stop_swing(
        self, t: float, duration: float, hold_height: bool = False
    ) -> PiecewiseQuintic:
        """See :meth:`Timeline.stop_swing` (immediate in :meth:`sample`)."""
        return self.timeline.stop_swing(t, duration, hold_height)
