"""The walking timeline: its phase segments sampled (ZMP, feet, load, support height) and
edited for the events.

The segments and their layout: :mod:`~eventwalk.planning.segment`.

The support height ``z_s(t)`` (the upper body's height is ``z_s + cog_height``):
:mod:`~eventwalk.planning.support_height`. The ZMP's height ``z_p`` is the ground height
under the ZMP: interpolated with the ZMP between the two feet in a DSP.

Editing, for the event phases (method.md §5): :meth:`Timeline.set_foothold` (the foothold
actually reached; later footholds take over its height), :meth:`Timeline.shift_after` (delay
everything after a time), :meth:`Timeline.override_zmp` (replace a segment's ZMP by any
piecewise-linear function), :meth:`Timeline.stop_swing` (the impact phase's stop trajectory).
Each segment keeps the time base of its own nominal motion (``ramp_t1``, the swing trajectory's
duration): stretching a running segment holds the end of that motion, it never jumps.
"""

from __future__ import annotations

from bisect import bisect_right
from collections.abc import Sequence
from dataclasses import dataclass
from typing import overload

import numpy as np
from numpy.typing import ArrayLike

from eventwalk.config import GaitConfig
from eventwalk.planning.footsteps import Footstep, as_point, check_footsteps
from eventwalk.planning.segment import Segment, assign_geometry, segment_times
from eventwalk.planning.support_height import blend_height, height_blends
from eventwalk.planning.support_limits import SupportLimit
from eventwalk.planning.swing_foot import PiecewiseQuintic, least_jerk_end, stop_trajectory
from eventwalk.planning.swing_retarget import MIN_REST, relift_swing, retarget_swing
from eventwalk.planning.zmp import PiecewiseLinear
from eventwalk.types import LEFT, FloatArray, Side


@dataclass(frozen=True)
class References:
    """The timeline's references at ``m`` times (from :meth:`Timeline.evaluate`).

    ``feet_*`` have shape ``(2, m, 3)``, foot 0 the left, 1 the right (ground points).
    """

    t: FloatArray
    zmp: FloatArray
    zmp_height: FloatArray
    feet_pos: FloatArray
    feet_vel: FloatArray
    feet_acc: FloatArray
    support_height: FloatArray
    support_height_acc: FloatArray
    load_left: FloatArray


class Timeline:
    """Phase segments of a walk (module doc), built from footsteps and the gait timing."""

    def __init__(
        self,
        gait: GaitConfig,
        footsteps: Sequence[Footstep],
        left0: ArrayLike,
        right0: ArrayLike,
        t_start: float = 0.0,
    ) -> None:
        check_footsteps(footsteps)
        self.gait = gait
        self.footsteps: list[Footstep] = list(footsteps)
        self.left0 = as_point(left0, "left0")
        self.right0 = as_point(right0, "right0")
        self.base_height = 0.5 * float(self.left0[2] + self.right0[2])
        self.support_limits: dict[Side, SupportLimit] = {}
        """Partial footholds: each foot's supported part (:meth:`limit_support`)."""
        self.segments = segment_times(gait, len(self.footsteps), float(t_start))
        self._reindex()
        self._assign_geometry()

    # ------------------------------------------------------------------ construction
    def _reindex(self) -> None:
        """Refresh the search list, the height blends and the packed per-segment arrays."""
        segs = self.segments
        self._starts = [s.t0 for s in segs]
        self._starts_arr = np.array(self._starts)
        self._pk_t0 = self._starts_arr
        self._pk_inv_d = np.array(
            [1.0 / (s.ramp_t1 - s.t0) if s.ramp_t1 > s.t0 else np.inf for s in segs]
        )
        self._pk_zmp0 = np.array([s.zmp0 for s in segs])
        self._pk_dzmp = np.array([s.dzmp for s in segs])
        self._pk_zp = np.array([(s.zp0, s.zp1 - s.zp0, s.load0, s.load1 - s.load0) for s in segs])
        self._pk_feet = np.array([(s.left, s.right) for s in segs])  # (n_seg, 2, 3)
        self._blends = height_blends(segs)

    def _assign_geometry(self) -> None:
        assign_geometry(self.segments, self.gait, self.footsteps, self.left0, self.right0,
                        self.base_height, self.support_limits)
        self._reindex()

    # ------------------------------------------------------------------ queries
    @property
    def t_start(self) -> float:
        return self.segments[0].t0

    @property
    def t_end(self) -> float:
        return self.segments[-1].t1

    @property
    def n_steps(self) -> int:
        """Number of footsteps (the final standing segments carry this step number)."""
        return len(self.footsteps)

    def index_at(self, t: float) -> int:
        """Index of the segment containing ``t`` (``t0 <= t < t1``; clamped to the ends)."""
        i = bisect_right(self._starts, t) - 1
        return 0 if i < 0 else i

    def segment_at(self, t: float) -> Segment:
        return self.segments[self.index_at(t)]

    def kinks(self, t0: float, t1: float) -> list[float]:
        """Times in ``(t0, t1)`` where the references kink (segment boundaries, ramp ends,
        ZMP override breakpoints), increasing."""
        out: set[float] = set()
        for seg in self.segments[self.index_at(t0) :]:
            if seg.t0 >= t1:
                break
            out.update(x for x in (seg.t0, seg.ramp_t1, seg.t1) if t0 < x < t1)
            if seg.zmp_override is not None:
                out.update(float(x) for x in seg.zmp_override.times if t0 < x < t1)
        return sorted(out)

    def step_start(self, step: int) -> float:
        """Start of step ``step`` (its DSP)."""
        for seg in self.segments:
            if seg.step == step:
                return seg.t0
        raise ValueError(f"no step {step}")

    def step_end(self, step: int) -> float:
        """End of step ``step`` (its SSP; the walk's end for the final standing)."""
        end = None
        for seg in self.segments:
            if seg.step == step:
                end = seg.t1
        if end is None:
            raise ValueError(f"no step {step}")
        return end

    @overload
    def support_height(self, t: float) -> tuple[float, float, float]: ...

    @overload
    def support_height(self, t: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]: ...

    def support_height(
        self, t: float | FloatArray
    ) -> tuple[float, float, float] | tuple[FloatArray, FloatArray, FloatArray]:
        """``z_s``, ``zd_s``, ``zdd_s`` at ``t``
        (:func:`~eventwalk.planning.support_height.blend_height`): floats for a float, arrays
        of the shape of ``t`` for an array (the same arithmetic)."""
        return blend_height(self.base_height, self._blends, t)

    def evaluate(self, t: ArrayLike) -> References:
        """All references at the increasing times ``t`` (m,), vectorized over the segments."""
        ts = np.asarray(t, dtype=np.float64).reshape(-1)
        segs = self.segments
        idx = np.searchsorted(self._starts_arr, ts, side="right") - 1
        np.maximum(idx, 0, out=idx)
        with np.errstate(invalid="ignore"):
            s = (ts - self._pk_t0[idx]) * self._pk_inv_d[idx]
        s = np.nan_to_num(s, nan=1.0)  # zero-length ramps: at their end
        np.clip(s, 0.0, 1.0, out=s)
        zmp = self._pk_zmp0[idx] + s[:, None] * self._pk_dzmp[idx]
        zp = self._pk_zp[idx]
        zmp_h = zp[:, 0] + s * zp[:, 1]
        load = zp[:, 2] + s * zp[:, 3]
        feet_pos = self._pk_feet[idx].transpose(1, 0, 2).copy()  # (2, m, 3)
        m = ts.size
        feet_vel = np.zeros((2, m, 3))
        feet_acc = np.zeros((2, m, 3))
        if m:
            i0, i1 = int(idx[0]), int(idx[-1])
            bounds = np.searchsorted(idx, np.arange(i0, i1 + 2), side="left")
            for i in range(i0, i1 + 1):
                lo, hi = int(bounds[i - i0]), int(bounds[i - i0 + 1])
                if hi <= lo:
                    continue
                seg = segs[i]
                if seg.zmp_override is not None:
                    zmp[lo:hi] = seg.zmp_override.eval(ts[lo:hi])
                if seg.kind != "SSP" or seg.swing_traj is None:
                    continue
                f = 0 if seg.swing is LEFT else 1
                ov = seg.swing_override
                cut = hi if ov is None else lo + int(np.searchsorted(ts[lo:hi], ov[0], side="left"))
                if cut > lo:
                    p, v, a = seg.swing_traj.eval_sorted(ts[lo:cut] - seg.t0)
                    feet_pos[f, lo:cut], feet_vel[f, lo:cut], feet_acc[f, lo:cut] = p, v, a
                if ov is not None and hi > cut:
                    p, v, a = ov[1].eval_sorted(ts[cut:hi] - ov[0])
                    feet_pos[f, cut:hi], feet_vel[f, cut:hi], feet_acc[f, cut:hi] = p, v, a
        zs, _, zsdd = self.support_height(ts)
        return References(ts, zmp, zmp_h, feet_pos, feet_vel, feet_acc, zs, zsdd, load)

    def zmp_reference(self) -> PiecewiseLinear:
        """The nominal ZMP of the whole walk as one :class:`PiecewiseLinear` (no overrides)."""
        times: list[float] = []
        values: list[FloatArray] = []
        for seg in self.segments:
            times += [seg.t0, seg.ramp_t1]
            values += [seg.zmp0, seg.zmp1]
            if seg.ramp_t1 < seg.t1:
                times.append(seg.t1)
                values.append(seg.zmp1)
        return PiecewiseLinear(times, np.array(values))

    # ------------------------------------------------------------------ editing
    def set_foothold(self, step: int, pos: ArrayLike) -> None:
        """Replace foothold ``step`` (e.g. where the foot actually touched down).

        Every later foothold takes over its ground height (its x, y are kept). The geometry of
        all segments is re-derived; times and overrides are kept. A swing in progress towards
        this foothold without a swing override would jump: stop it first (:meth:`stop_swing`).
        """
        p = as_point(pos, "foothold")
        if not 0 <= step < len(self.footsteps):
            raise ValueError(f"no step {step}")
        self.footsteps[step] = self.footsteps[step].with_pos(p)
        for j in range(step + 1, len(self.footsteps)):
            q = self.footsteps[j].pos.copy()
            q[2] = p[2]
            self.footsteps[j] = self.footsteps[j].with_pos(q)
        self._assign_geometry()

    def shift_footholds(self, step: int, dxy: ArrayLike, t: float) -> None:
        """Move foothold ``step`` and every later one by ``dxy = (dx, dy)`` (the capture
        step, :mod:`~eventwalk.phases.capture_step`); a swing towards foothold ``step``
        running at ``t`` is re-aimed from its state at ``t``
        (:func:`~eventwalk.planning.swing_retarget.retarget_swing`), so it does not jump."""
        d = np.zeros(3)
        d[:2] = np.asarray(dxy, dtype=np.float64).reshape(2)
        if not 0 <= step < len(self.footsteps):
            raise ValueError(f"no step {step}")
        seg = self.segment_at(t)
        src = self._swing_at(seg, step, t)
        for j in range(step, len(self.footsteps)):
            self.footsteps[j] = self.footsteps[j].with_pos(self.footsteps[j].pos + d)
        self._assign_geometry()
        if src is not None:
            end = self.footsteps[step].pos[:2]
            seg.swing_override = (t, retarget_swing(src[0], t - src[1], end))

    def relift_swing(self, t: float, lift: float) -> None:
        """Lift the swing foot running at ``t`` over what it touched, then on to its foothold
        by the SSP's end (:func:`~eventwalk.planning.swing_retarget.relift_swing`; the stub
        response, :mod:`~eventwalk.phases.stub`)."""
        seg = self.segment_at(t)
        src = self._swing_at(seg, seg.step, t)
        if src is None:
            raise ValueError(f"no swing foot to re-lift at t = {t} ({seg.kind})")
        end = self.footsteps[seg.step].pos
        seg.swing_override = (t, relift_swing(src[0], t - src[1], seg.ramp_t1 - t, end, lift))

    @staticmethod
    def _swing_at(seg: Segment, step: int, t: float) -> tuple[PiecewiseQuintic, float] | None:
        """The trajectory the swing foot of ``seg`` (towards foothold ``step``) follows at
        ``t`` and its start time; ``None`` if there is none or too little of it is left."""
        if seg.kind != "SSP" or seg.step != step or seg.ramp_t1 - t <= MIN_REST:
            return None
        ov = seg.swing_override
        if ov is not None and t >= ov[0]:
            return ov[1], ov[0]
        return (seg.swing_traj, seg.t0) if seg.swing_traj is not None else None

    def limit_support(self, side: Side, t: float, limit: SupportLimit) -> None:
        """Keep the ZMP planned on foot ``side`` in ``limit`` (eq. S3 of
        :mod:`~eventwalk.planning.support_limits`) while it stands where it was put down
        last before ``t`` (``limit.placement`` is replaced by that footstep's index)."""
        placement = -1
        for seg in self.segments:
            if seg.kind == "SSP" and seg.t0 <= t and self.footsteps[seg.step].side is side:
                placement = seg.step
        self.support_limits[side] = limit._replace(placement=placement)
        self._assign_geometry()

    def shift_after(self, t: float, dt: float) -> None:
        """Move every segment boundary at or after ``t`` by ``dt``.

        Segments starting at or after ``t`` move as a whole (with their nominal motions and
        overrides). The segment running at ``t`` is stretched (or shortened, ``dt < 0``): its
        nominal ramps and swing keep their time base, so after their original end they hold
        (stretching is continuous; shortening cuts the ramp short, so override the ZMP then).

        Raises:
            ValueError: a segment would get a negative duration or end before ``t``.
        """
        new = []
        for seg in self.segments:
            t0, t1 = seg.t0, seg.t1
            if t0 >= t:
                t0, t1 = t0 + dt, t1 + dt
            elif t1 >= t:
                t1 = t1 + dt
                if t1 < t:
                    raise ValueError(f"shift by {dt} would end segment {seg.kind} before {t}")
            if t1 < t0:
                raise ValueError(f"shift by {dt} gives a negative duration")
            new.append((t0, t1))
        for seg, (t0, t1) in zip(self.segments, new, strict=True):
            if seg.t0 >= t:
                seg.ramp_t1 += dt
                seg.blend_t1 += dt
                if seg.zmp_override is not None:
                    seg.zmp_override = seg.zmp_override.shifted(dt)
                if seg.swing_override is not None:
                    seg.swing_override = (seg.swing_override[0] + dt, seg.swing_override[1])
            seg.t0, seg.t1 = t0, t1
        self._reindex()

    def end_ramps_with_segment(self, t: float) -> Segment:
        """Let the nominal ZMP and load ramps of the segment running at ``t`` end with it.

        For a segment shortened by :meth:`shift_after` (the DSP after a glide phase, eq. 3):
        the load then shifts over the shortened duration instead of being cut short.
        """
        seg = self.segment_at(t)
        seg.ramp_t1 = seg.t1
        self._reindex()
        return seg

    def override_zmp(self, t: float, zmp: PiecewiseLinear | None) -> Segment:
        """Let the segment running at ``t`` follow ``zmp`` (absolute time; ``None``: nominal).

        E.g. the glide phase's ``x_p = min(h_g t + c_g, x_B)`` (eq. 4) or the shortened DSP's
        ramp to the new foot (eq. 5). Returns the segment.
        """
        seg = self.segment_at(t)
        if zmp is not None and zmp.dim != 2:
            raise ValueError(f"the ZMP override must have 2 components, got {zmp.dim}")
        seg.zmp_override = zmp
        return seg

    def stop_swing(
        self, t: float, duration: float, hold_height: bool = False
    ) -> PiecewiseQuintic:
        """Stop the swing foot from its state at ``t`` to rest in ``duration`` (paper eq. 2).

        The stop trajectory (:func:`~eventwalk.planning.swing_foot.stop_trajectory`) replaces
        the swing for the rest of the segment and ends at the least-jerk end point; with
        ``hold_height``, vertically at the height the foot has at ``t`` (eq. I1 of
        phases/impact.py).
        """
        seg = self.segment_at(t)
        if seg.kind != "SSP":
            raise ValueError(f"no swing foot to stop at t = {t} ({seg.kind})")
        p, v, a = seg.swing_at(t)
        end = None
        if hold_height:
            end = least_jerk_end(p, v, a, duration)
            end[2] = p[2]
        traj = stop_trajectory(p, v, a, duration, end)
        seg.swing_override = (t, traj)
        return traj
