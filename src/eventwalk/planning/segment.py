"""The phase segments of a walk: what each one plans (ZMP ramp, feet, load, the support
height's blend) and how they are laid out from the footsteps and the gait timing.

The footsteps come from :mod:`~eventwalk.planning.footsteps`, the timing is paper Fig. 3.
Step ``k`` places foot ``s_k = footsteps[k].side`` at ``P_k``; its stance foot is the other
one. For ``K`` footsteps the segments are, in order:

====================  =============  ========================================================
segment               duration       ZMP (method.md §4)
====================  =============  ========================================================
DSP, step 0           ``start_time``  between the feet -> heel point of the first stance foot
SSP, step k           ``t_ssp``      heel point -> toe point of the stance foot
DSP, step k (k >= 1)  ``t_dsp``      toe point of the old stance foot -> heel point of the new
DSP, step K           ``t_dsp``      toe point of the last stance foot -> between the feet
DSP, step K (stand)   ``stand_time`` between the feet (omitted if ``stand_time == 0``)
====================  =============  ========================================================

The load share (:mod:`~eventwalk.planning.load`) moves with the ZMP ramp in a DSP, from the
foot being unloaded (``previous``) to the new stance foot (``stance``; ``'both'`` at the end).
The swing foot follows :func:`~eventwalk.planning.swing_foot.swing_trajectory` over the SSP
from its last foothold to ``P_k``; the other foot stands still.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from eventwalk.config import GaitConfig
from eventwalk.planning.footsteps import Footstep, other_side
from eventwalk.planning.load import support_share_left
from eventwalk.planning.support_limits import SupportLimit, clamp_zmp
from eventwalk.planning.swing_foot import PiecewiseQuintic, swing_trajectory
from eventwalk.planning.zmp import PiecewiseLinear, between_feet, stance_zmp
from eventwalk.types import LEFT, RIGHT, FloatArray, Side

_ZERO2 = np.zeros(2)
_ZERO2.setflags(write=False)


def frozen(a: ArrayLike) -> FloatArray:
    """``a`` as a read-only float array."""
    out = np.array(a, dtype=np.float64)
    out.setflags(write=False)
    return out


@dataclass(eq=False)
class Segment:
    """One phase segment of the timeline (mutable: the event phases edit it).

    Attributes:
        kind: ``"DSP"`` or ``"SSP"``.
        t0, t1: start and end time [s].
        step: the step it belongs to (``len(footsteps)`` for the final standing).
        stance: SSP: the stance foot. DSP: the foot that takes the load (the stance foot of
            the following SSP, ``'both'`` at the end of the walk).
        previous: DSP: the foot that is unloaded (``'both'`` at the start). SSP: ``stance``.
        swing: SSP: the swinging foot; DSP: ``None``.
        ramp_t1: end of the segment's nominal ZMP and load ramps (``t1`` unless stretched).
        zmp0, zmp1: nominal ZMP (x, y) at ``t0`` and ``ramp_t1``.
        zp0, zp1: ground height under ``zmp0`` and ``zmp1``.
        load0, load1: left load share at ``t0`` and ``ramp_t1``.
        left, right: the feet's ground points at ``t0`` (the standing foot's for the whole
            segment).
        swing_traj: SSP: the swing foot trajectory, local time ``t - t0``.
        height_from, height_to, blend_t1: DSP: the support-height blend started here, from
            ``t0`` to ``blend_t1``.
        zmp_override: replaces the nominal ZMP in this segment (absolute time).
        swing_override: ``(t_start, trajectory)``: from ``t_start`` the swing foot follows
            ``trajectory`` (local time ``t - t_start``) instead of ``swing_traj``.
    """

    kind: str
    t0: float
    t1: float
    step: int
    ramp_t1: float
    blend_t1: float = 0.0
    stance: Side | str = "both"
    previous: Side | str = "both"
    swing: Side | None = None
    zmp0: FloatArray = field(default_factory=lambda: _ZERO2)
    zmp1: FloatArray = field(default_factory=lambda: _ZERO2)
    dzmp: FloatArray = field(default_factory=lambda: _ZERO2)
    zp0: float = 0.0
    zp1: float = 0.0
    load0: float = 0.5
    load1: float = 0.5
    left: FloatArray = field(default_factory=lambda: frozen(np.zeros(3)))
    right: FloatArray = field(default_factory=lambda: frozen(np.zeros(3)))
    swing_traj: PiecewiseQuintic | None = None
    height_from: float = 0.0
    height_to: float = 0.0
    zmp_override: PiecewiseLinear | None = None
    swing_override: tuple[float, PiecewiseQuintic] | None = None

    @property
    def duration(self) -> float:
        return self.t1 - self.t0

    @property
    def support(self) -> str:
        """``"both"`` in a DSP, the stance side in an SSP."""
        return "both" if self.kind == "DSP" else self.stance

    def ramp(self, t: float) -> float:
        """Progress of the nominal ramps at ``t``, in [0, 1]."""
        d = self.ramp_t1 - self.t0
        if d <= 0.0:
            return 1.0
        s = (t - self.t0) / d
        return 0.0 if s < 0.0 else (1.0 if s > 1.0 else s)

    def swing_at(self, t: float) -> tuple[FloatArray, FloatArray, FloatArray]:
        """The swing foot's position, velocity, acceleration at ``t`` (SSP only)."""
        ov = self.swing_override
        if ov is not None and t >= ov[0]:
            return ov[1].eval(t - ov[0])
        if self.swing_traj is None:
            raise ValueError(f"no swing foot in a {self.kind}")
        return self.swing_traj.eval(t - self.t0)


def segment_times(gait: GaitConfig, n: int, t: float) -> list[Segment]:
    """The segments of a walk of ``n`` footsteps from ``t`` (the table above): their kinds,
    times and steps; the sides and geometry still unset (:func:`assign_geometry`)."""
    g = gait
    segs: list[Segment] = []

    def add(kind: str, dur: float, step: int) -> None:
        t0 = segs[-1].t1 if segs else t
        segs.append(Segment(kind=kind, t0=t0, t1=t0 + dur, step=step, ramp_t1=t0 + dur))

    for k in range(n):
        add("DSP", g.start_time if k == 0 else g.t_dsp, k)
        add("SSP", g.t_ssp, k)
        segs[-2].blend_t1 = segs[-1].t1
    add("DSP", g.t_dsp, n)
    if g.stand_time > 0.0:
        add("DSP", g.stand_time, n)
    segs[2 * n].blend_t1 = segs[-1].t1
    return segs



def assign_geometry(
    segments: Sequence[Segment],
    gait: GaitConfig,
    footsteps: Sequence[Footstep],
    left0: FloatArray,
    right0: FloatArray,
    base_height: float,
    support_limits: Mapping[Side, SupportLimit],
) -> None:
    """(Re)derive the ZMP, feet, load and heights of every segment from the footsteps (the
    feet start at ``left0``, ``right0``; the support height at ``base_height``), each stance
    ZMP kept on its foot's supported part (``support_limits``, eq. S3).

    Times, ``ramp_t1``/``blend_t1`` and the overrides are kept.
    """
    g = gait
    fs = footsteps
    n = len(fs)
    pos = {LEFT: left0, RIGHT: right0}
    prev_zmp = between_feet(left0, right0)
    prev_zp = base_height
    prev_support: Side | str = "both"
    height = base_height
    placed = {Side.LEFT: -1, Side.RIGHT: -1}

    def on_support(point: FloatArray, side: Side) -> FloatArray:
        limit = support_limits.get(side)
        if limit is None or limit.placement != placed[side]:
            return point
        return clamp_zmp(point, float(pos[side][0]), limit)

    for seg in segments:
        seg.left, seg.right = pos[LEFT], pos[RIGHT]
        if seg.kind == "SSP":
            swing = fs[seg.step].side
            stance = other_side(swing)
            heel, toe = stance_zmp(pos[stance], stance, g)
            heel, toe = on_support(heel, stance), on_support(toe, stance)
            seg.stance = seg.previous = stance
            seg.swing = swing
            seg.zmp0, seg.zmp1 = frozen(heel), frozen(toe)
            seg.zp0 = seg.zp1 = float(pos[stance][2])
            seg.load0 = seg.load1 = support_share_left(stance)
            seg.swing_traj = swing_trajectory(
                pos[swing], fs[seg.step].pos, seg.ramp_t1 - seg.t0, g.swing_height
            )
            pos[swing] = fs[seg.step].pos
            placed[swing] = seg.step
            prev_zmp, prev_zp, prev_support = toe, seg.zp0, stance
            seg.height_from = seg.height_to = height
        else:
            takes_load: Side | str = "both"
            if seg.step < n:
                takes_load = other_side(fs[seg.step].side)
                target = stance_zmp(pos[takes_load], takes_load, g)[0]
                target = on_support(target, takes_load)
                zp_target = float(pos[takes_load][2])
            else:
                target = between_feet(pos[LEFT], pos[RIGHT])
                zp_target = 0.5 * float(pos[LEFT][2] + pos[RIGHT][2])
            seg.stance, seg.previous, seg.swing = takes_load, prev_support, None
            seg.zmp0, seg.zmp1 = frozen(prev_zmp), frozen(target)
            seg.zp0, seg.zp1 = prev_zp, zp_target
            seg.load0 = support_share_left(prev_support)
            seg.load1 = support_share_left(takes_load)
            seg.swing_traj = None
            seg.height_from, seg.height_to = height, zp_target
            height = zp_target
            prev_zmp, prev_zp, prev_support = target, zp_target, takes_load
        seg.dzmp = frozen(seg.zmp1 - seg.zmp0)
