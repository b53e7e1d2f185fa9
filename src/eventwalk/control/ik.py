"""Closed-form inverse (and forward) kinematics of the legs at 1 kHz.

Conventions are those of :mod:`eventwalk.robot.params`: the root body ``upper_body`` has its
origin at the pelvis joint point; the ``pelvis`` body turns about that point by
``pelvis_yaw`` (z) then ``pelvis_roll`` (x); the hip joints ``hip_yaw`` (z), ``hip_roll`` (x),
``hip_pitch`` (y) intersect at ``(0, +-hip_spacing/2, -pelvis_to_hip)`` in the pelvis frame;
``knee`` (y) is ``thigh_length`` below the hip, the ankle joints ``ankle_pitch`` (y),
``ankle_roll`` (x) intersect ``shank_length`` below the knee. So the foot (sole) orientation is

    R_foot = R_body Rz(pelvis_yaw) Rx(pelvis_roll) Rz(hip_yaw) Rx(hip_roll) Ry(hip_pitch)
             Ry(knee) Ry(ankle_pitch) Rx(ankle_roll)

and the ankle point is ``hip - thigh_length * R_thigh[:, 2] - shank_length * R_shank[:, 2]``.
The toe joint moves only the toe segment: it does not change the ankle pose and is passed
through.

Positions are 3-tuples and rotations row-major 9-tuples inside (arrays are accepted and
converted once); :func:`forward_feet` returns tuples.

The leg IK is Kajita's closed form ("Introduction to Humanoid Robotics", sec. 2.5) with the
pelvis joints' rotation in the hip frame. The knee takes the positive (flexed) branch, hip
yaw comes from ``atan2`` and stays near 0 for straight walking, so the solution is
continuous.

The kinematics proper (pelvis, one leg's IK, one leg's chain of frames, the range clip) is
scalar ``math`` on float tuples, compiled once by numba
(:data:`~eventwalk.control.kinematics.jit`: a fresh process loads the cached machine code);
:func:`solve`, :func:`forward_feet` and :func:`leg_frames` make one compiled call each.
``benchmarks/bench_ik.py`` times them.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from math import acos, atan2, cos, sin, sqrt
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from eventwalk.control.kinematics import Rows9 as Mat
from eventwalk.control.kinematics import Vec3 as Vec
from eventwalk.control.kinematics import as_rows9, as_vec3, jit
from eventwalk.robot.params import JOINT_NAMES, LEG_JOINTS, N_JOINTS, RobotParams
from eventwalk.types import FloatArray

__all__ = [
    "IKResult",
    "LegFrames",
    "RELAXED_ARM_POSE",
    "default_q",
    "forward_feet",
    "leg_frames",
    "solve",
]

RELAXED_ARM_POSE: dict[str, float] = {
    "r_shoulder_pitch": 0.0,
    "r_shoulder_roll": -0.12,
    "r_elbow": -0.35,
    "l_shoulder_pitch": 0.0,
    "l_shoulder_roll": 0.12,
    "l_elbow": -0.35,
}
"""Arms hanging slightly out and bent (inside the software ranges) [rad]."""

_IL, _IR = JOINT_NAMES.index("l_hip_yaw"), JOINT_NAMES.index("r_hip_yaw")
_ITL, _ITR = JOINT_NAMES.index("l_toe"), JOINT_NAMES.index("r_toe")
_LEG_JOINT_IDX = np.array([*range(_IL, _IL + 7), *range(_IR, _IR + 7)])
"""Both legs' joints (hip yaw .. toe), for the range test."""
_LEG_IDX = frozenset(JOINT_NAMES.index(f"{s}_{j}") for s in "lr" for j in LEG_JOINTS)
_UPPER_IDX = np.array([i for i in range(N_JOINTS) if i not in _LEG_IDX])
_NAME_IDX = {n: i for i, n in enumerate(JOINT_NAMES)}
# the entries of ``_Geom.consts``
_L1, _L2, _HALF_SPACING, _PELVIS_TO_HIP, _KNEE_LO, _KNEE_HI, _COS_KNEE_LO, _COS_KNEE_HI = range(8)


class IKResult(NamedTuple):
    """The joint solution of one IK call.

    Attributes:
        q: the 24 joint positions [rad], order of ``JOINT_NAMES``, inside the software ranges.
        limited: some joint was clipped to its software range (or a leg was out of reach),
            so the targets are not met exactly.
        limited_joints: the names of the clipped joints, in ``JOINT_NAMES`` order.
        reachable: both ankle targets lie within the legs' reach (hip-ankle distance inside
            the range the knee's software limits allow). When not, the knee is at its limit
            and the ankle sits at the nearest reachable point on the hip-ankle line.
    """

    q: FloatArray
    limited: bool
    limited_joints: tuple[str, ...]
    reachable: bool


class _Geom:
    """Per-``RobotParams`` constants of the IK, built once and cached."""

    __slots__ = ("params", "consts", "lo", "hi", "default_q")

    def __init__(self, params: RobotParams) -> None:
        self.params = params
        rng = [params.software_range(n) for n in JOINT_NAMES]
        self.lo = np.array([r[0] for r in rng])
        self.hi = np.array([r[1] for r in rng])
        klo, khi = params.software_range("l_knee")
        if khi <= 0.0 or khi > math.pi:
            raise ValueError(f"knee software range {klo, khi} leaves no flexed leg")
        knee_lo = max(klo, 0.0)
        self.consts = np.array([
            params.thigh_length, params.shank_length, 0.5 * params.hip_spacing,
            params.pelvis_to_hip, knee_lo, khi, math.cos(knee_lo), math.cos(khi),
        ])  # fmt: skip
        """The legs' lengths and the knee's range (indices ``_L1`` .. ``_COS_KNEE_HI``)."""
        q = np.zeros(N_JOINTS)
        for name, v in RELAXED_ARM_POSE.items():
            q[_NAME_IDX[name]] = v
        _clip(q, _UPPER_IDX, self.lo, self.hi)  # 0 may lie outside a software range
        self.default_q = q


_CACHE: dict[int, _Geom] = {}


def _geom(params: RobotParams) -> _Geom:
    g = _CACHE.get(id(params))
    if g is None or g.params is not params:
        if len(_CACHE) > 64:
            _CACHE.clear()
        g = _Geom(params)
        _CACHE[id(params)] = g
    return g


def default_q(params: RobotParams) -> FloatArray:
    """The default joint vector: legs and pelvis 0, relaxed arms, head 0 (clipped)."""
    return _geom(params).default_q.copy()


def _q_array(q: ArrayLike) -> FloatArray:
    qa = np.asarray(q, dtype=float)
    if qa.shape != (N_JOINTS,):
        raise ValueError(f"q must have {N_JOINTS} entries, got shape {qa.shape}")
    return qa


# --- compiled scalar kernels (row-major 9-tuples) ---------------------------------------


@jit
def _mul_rz(m: Mat, a: float) -> Mat:
    """``m @ Rz(a)``."""
    c, s = cos(a), sin(a)
    m0, m1, m2, m3, m4, m5, m6, m7, m8 = m
    return (
        m0 * c + m1 * s, m1 * c - m0 * s, m2,
        m3 * c + m4 * s, m4 * c - m3 * s, m5,
        m6 * c + m7 * s, m7 * c - m6 * s, m8,
    )  # fmt: skip


@jit
def _mul_rx(m: Mat, a: float) -> Mat:
    """``m @ Rx(a)``."""
    c, s = cos(a), sin(a)
    m0, m1, m2, m3, m4, m5, m6, m7, m8 = m
    return (
        m0, m1 * c + m2 * s, m2 * c - m1 * s,
        m3, m4 * c + m5 * s, m5 * c - m4 * s,
        m6, m7 * c + m8 * s, m8 * c - m7 * s,
    )  # fmt: skip


@jit
def _mul_ry(m: Mat, a: float) -> Mat:
    """``m @ Ry(a)``."""
    c, s = cos(a), sin(a)
    m0, m1, m2, m3, m4, m5, m6, m7, m8 = m
    return (
        m0 * c - m2 * s, m1, m0 * s + m2 * c,
        m3 * c - m5 * s, m4, m3 * s + m5 * c,
        m6 * c - m8 * s, m7, m6 * s + m8 * c,
    )  # fmt: skip


@jit
def _pelvis(c: FloatArray, pb: Vec, rb: Mat, q_pyaw: float, q_proll: float) -> tuple[Mat, Vec, Vec]:
    """Pelvis rotation ``R_body Rz(pelvis_yaw) Rx(pelvis_roll)`` and the world positions of
    the left and right hip points."""
    rp = _mul_rx(_mul_rz(rb, q_pyaw), q_proll)
    hs, ph = c[_HALF_SPACING], c[_PELVIS_TO_HIP]
    bx = pb[0] - ph * rp[2]
    by = pb[1] - ph * rp[5]
    bz = pb[2] - ph * rp[8]
    hip_l = (bx + hs * rp[1], by + hs * rp[4], bz + hs * rp[7])
    hip_r = (bx - hs * rp[1], by - hs * rp[4], bz - hs * rp[7])
    return rp, hip_l, hip_r


@jit
def _clip(q: FloatArray, idx: np.ndarray, lo: FloatArray, hi: FloatArray) -> int:
    """Clip ``q[i]`` for ``i`` in ``idx`` into ``[lo[i], hi[i]]``; the clipped ``i`` as bits."""
    clipped = 0
    for i in idx:
        if q[i] < lo[i]:
            q[i] = lo[i]
            clipped |= 1 << i
        elif q[i] > hi[i]:
            q[i] = hi[i]
            clipped |= 1 << i
    return clipped


# --- inverse kinematics ---------------------------------------------------------------


@jit
def _leg_ik(c: FloatArray, q: FloatArray, i0: int, rp: Mat, hip: Vec, pa: Vec, f: Mat) -> bool:
    """One leg's six joints into ``q[i0:i0+6]`` (unclipped except the knee); reachable?"""
    l1, l2 = c[_L1], c[_L2]
    dx, dy, dz = hip[0] - pa[0], hip[1] - pa[1], hip[2] - pa[2]
    f00, f01, f02, f10, f11, f12, f20, f21, f22 = f
    # ankle -> hip in the foot frame
    rx = f00 * dx + f10 * dy + f20 * dz
    ry = f01 * dx + f11 * dy + f21 * dz
    rz = f02 * dx + f12 * dy + f22 * dz
    ck = (rx * rx + ry * ry + rz * rz - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)
    reachable = True
    if ck >= c[_COS_KNEE_LO]:  # too far: the knee would have to straighten past its limit
        kn = c[_KNEE_LO]
        reachable = ck <= c[_COS_KNEE_LO] + 1e-12
    elif ck <= c[_COS_KNEE_HI]:  # too close: the knee would have to fold past its limit
        kn = c[_KNEE_HI]
        reachable = ck >= c[_COS_KNEE_HI] - 1e-12
    else:
        kn = acos(ck)
    sk, ckn = sin(kn), cos(kn)
    # |ankle_roll| < 90 deg: with the foot pitched more than 90 deg against the hip-ankle
    # line (rz < 0) the roll keeps its sign and the pitch plane's z flips (Kajita's sign(rz))
    if rz >= 0.0:
        ar = atan2(ry, rz)
        ap = -atan2(rx, sqrt(ry * ry + rz * rz))
    else:
        ar = atan2(-ry, -rz)
        ap = -atan2(rx, -sqrt(ry * ry + rz * rz))
    ap -= atan2(l1 * sk, l2 + l1 * ckn)
    # Rz(hy) Rx(hr) Ry(hp) = Rp^T F Rx(-ar) Ry(-(ap + kn)); only 5 entries are needed
    p0, p1, p2, p3, p4, p5, p6, p7, p8 = rp
    m01 = p0 * f01 + p3 * f11 + p6 * f21
    m11 = p1 * f01 + p4 * f11 + p7 * f21
    m21 = p2 * f01 + p5 * f11 + p8 * f21
    m02 = p0 * f02 + p3 * f12 + p6 * f22
    m12 = p1 * f02 + p4 * f12 + p7 * f22
    m22 = p2 * f02 + p5 * f12 + p8 * f22
    m20 = p2 * f00 + p5 * f10 + p8 * f20
    ca, sa = cos(ar), sin(ar)
    n01 = ca * m01 - sa * m02
    n11 = ca * m11 - sa * m12
    n21 = ca * m21 - sa * m22
    u2 = m21 * sa + m22 * ca
    th = -(ap + kn)
    ct, st = cos(th), sin(th)
    n20 = m20 * ct - u2 * st
    n22 = m20 * st + u2 * ct
    q[i0] = atan2(-n01, n11)
    q[i0 + 1] = atan2(n21, sqrt(n01 * n01 + n11 * n11))
    q[i0 + 2] = atan2(-n20, n22)
    q[i0 + 3] = kn
    q[i0 + 4] = ap
    q[i0 + 5] = ar
    return reachable


@jit
def _solve_legs(
    c: FloatArray, lo: FloatArray, hi: FloatArray, q: FloatArray,
    pb: Vec, rb: Mat, pl: Vec, fl: Mat, pr: Vec, fr: Mat,
) -> tuple[int, bool]:
    """Both legs into ``q`` (its pelvis joints given), clipped: ``(clipped bits, reachable)``
    (an unreachable leg's knee counts as clipped)."""
    rp, hip_l, hip_r = _pelvis(c, pb, rb, q[0], q[1])
    ok_l = _leg_ik(c, q, _IL, rp, hip_l, pl, fl)
    ok_r = _leg_ik(c, q, _IR, rp, hip_r, pr, fr)
    clipped = _clip(q, _LEG_JOINT_IDX, lo, hi)
    if not ok_l:
        clipped |= 1 << (_IL + 3)
    if not ok_r:
        clipped |= 1 << (_IR + 3)
    return clipped, ok_l and ok_r


def _upper(g: _Geom, q_upper: Mapping[str, float] | ArrayLike) -> FloatArray:
    """The joint vector of the default pose with the upper-body joints of ``q_upper``."""
    q = g.default_q.copy()
    if isinstance(q_upper, Mapping):
        for name, v in q_upper.items():
            i = _NAME_IDX.get(name)
            if i is None or i in _LEG_IDX:
                raise ValueError(f"q_upper: {name!r} is not a pelvis, arm or head joint")
            q[i] = float(v)
        return q
    arr = np.asarray(q_upper, dtype=float)
    if arr.shape != (N_JOINTS,):
        raise ValueError(f"q_upper must be a mapping or a ({N_JOINTS},) vector, got {arr.shape}")
    q[:] = 0.0
    q[_UPPER_IDX] = arr[_UPPER_IDX]
    return q


def solve(
    params: RobotParams,
    body_pos: ArrayLike,
    body_rot: ArrayLike,
    left_foot_pos: ArrayLike,
    left_foot_rot: ArrayLike,
    right_foot_pos: ArrayLike,
    right_foot_rot: ArrayLike,
    q_upper: Mapping[str, float] | Sequence[float] | FloatArray | None = None,
    toe_left: float = 0.0,
    toe_right: float = 0.0,
) -> IKResult:
    """Joint positions that put both ankles at their targets.

    Args:
        params: the robot.
        body_pos, body_rot: world pose of the ``upper_body`` origin (the pelvis joint point).
        left_foot_pos, right_foot_pos: world position of the ankle point (joint centre).
        left_foot_rot, right_foot_rot: world orientation of the sole (foot body).
        q_upper: the pelvis, arm and head joints: a mapping name -> angle overriding the
            default pose (pelvis and head 0, :data:`RELAXED_ARM_POSE`), or a full
            ``(24,)`` joint vector whose non-leg entries are used. The pelvis joints enter
            the leg IK.
        toe_left, toe_right: toe joint angles, passed through.

    Every joint is clipped to ``params.software_range``; clipped joints are reported in
    ``limited_joints``. An ankle target out of reach puts the knee at its limit, the
    ankle on the hip-ankle line at the nearest reachable distance, and clears
    ``reachable``.
    """
    g = _geom(params)
    if q_upper is None:
        q = g.default_q.copy()  # its upper-body joints are inside their ranges
        clipped = 0
    else:
        q = _upper(g, q_upper)
        clipped = _clip(q, _UPPER_IDX, g.lo, g.hi)
    q[_ITL] = toe_left
    q[_ITR] = toe_right
    legs, reachable = _solve_legs(
        g.consts, g.lo, g.hi, q, as_vec3(body_pos), as_rows9(body_rot), as_vec3(left_foot_pos),
        as_rows9(left_foot_rot), as_vec3(right_foot_pos), as_rows9(right_foot_rot),
    )  # fmt: skip
    clipped |= legs
    if not clipped:
        return IKResult(q, False, (), reachable)
    names = tuple(n for i, n in enumerate(JOINT_NAMES) if clipped >> i & 1)
    return IKResult(q, True, names, reachable)


# --- forward kinematics ---------------------------------------------------------------


@jit
def _leg_chain(
    c: FloatArray, q: FloatArray, i0: int, rp: Mat, hip: Vec
) -> tuple[Mat, Vec, Mat, Vec, Mat]:
    """Thigh rotation, knee, shank rotation, ankle, foot rotation of one leg."""
    rt = _mul_ry(_mul_rx(_mul_rz(rp, q[i0]), q[i0 + 1]), q[i0 + 2])
    l1, l2 = c[_L1], c[_L2]
    knee = (hip[0] - l1 * rt[2], hip[1] - l1 * rt[5], hip[2] - l1 * rt[8])
    rs = _mul_ry(rt, q[i0 + 3])
    ankle = (knee[0] - l2 * rs[2], knee[1] - l2 * rs[5], knee[2] - l2 * rs[8])
    rf = _mul_rx(_mul_ry(rs, q[i0 + 4]), q[i0 + 5])
    return rt, knee, rs, ankle, rf


@jit
def _feet(c: FloatArray, q: FloatArray, pb: Vec, rb: Mat) -> tuple[Vec, Mat, Vec, Mat]:
    """Both ankle points and sole rotations."""
    rp, hip_l, hip_r = _pelvis(c, pb, rb, q[0], q[1])
    left = _leg_chain(c, q, _IL, rp, hip_l)
    right = _leg_chain(c, q, _IR, rp, hip_r)
    return left[3], left[4], right[3], right[4]


@jit
def _frames(
    c: FloatArray, q: FloatArray, pb: Vec, rb: Mat
) -> tuple[Mat, Vec, tuple[Mat, Vec, Mat, Vec, Mat], Vec, tuple[Mat, Vec, Mat, Vec, Mat]]:
    """Pelvis rotation, then each leg's hip point and chain (:func:`_leg_chain`)."""
    rp, hip_l, hip_r = _pelvis(c, pb, rb, q[0], q[1])
    return (
        rp, hip_l, _leg_chain(c, q, _IL, rp, hip_l), hip_r, _leg_chain(c, q, _IR, rp, hip_r)
    )


class FeetPose(NamedTuple):
    """The world ankle points (3-tuples) and sole rotations (row-major 9-tuples)."""

    ankle_left: Vec
    rot_left: Mat
    ankle_right: Vec
    rot_right: Mat


def forward_feet(
    params: RobotParams, q: ArrayLike, body_pos: ArrayLike, body_rot: ArrayLike
) -> FeetPose:
    """World ankle points and sole orientations of both legs.

    ``q`` is the 24-joint vector; ``body_pos``/``body_rot`` the ``upper_body`` pose.
    """
    al, fl, ar, fr = _feet(_geom(params).consts, _q_array(q), as_vec3(body_pos), as_rows9(body_rot))
    return FeetPose(al, fl, ar, fr)


class LegFrames(NamedTuple):
    """World frames along one leg (joint points and the rotations of the links below)."""

    hip: FloatArray
    thigh_rot: FloatArray
    knee: FloatArray
    shank_rot: FloatArray
    ankle: FloatArray
    foot_rot: FloatArray


def _np_mat(m: Mat) -> FloatArray:
    return np.array(m).reshape(3, 3)


def leg_frames(
    params: RobotParams, q: ArrayLike, body_pos: ArrayLike, body_rot: ArrayLike
) -> tuple[FloatArray, LegFrames, LegFrames]:
    """Pelvis rotation and both legs' frames ``(R_pelvis, left, right)`` in the world."""
    rp, hip_l, chain_l, hip_r, chain_r = _frames(
        _geom(params).consts, _q_array(q), as_vec3(body_pos), as_rows9(body_rot)
    )
    out = []
    for hip, (rt, knee, rs, ankle, rf) in ((hip_l, chain_l), (hip_r, chain_r)):
        out.append(
            LegFrames(
                np.array(hip), _np_mat(rt), np.array(knee), _np_mat(rs), np.array(ankle),
                _np_mat(rf),
            )
        )  # fmt: skip
    return _np_mat(rp), out[0], out[1]
