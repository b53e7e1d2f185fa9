"""Closed-form inverse kinematics of the legs at 1 kHz.

The conventions (the chain of joints from the ``upper_body`` to the sole) are those of the
forward kinematics, :mod:`~eventwalk.control.leg_fk`. Positions are 3-tuples and rotations
row-major 9-tuples inside (arrays are accepted and converted once).

The leg IK is Kajita's closed form ("Introduction to Humanoid Robotics", sec. 2.5) with the
pelvis joints' rotation in the hip frame. The knee takes the positive (flexed) branch, hip
yaw comes from ``atan2`` and stays near 0 for straight walking, so the solution is
continuous.

The kinematics proper (one leg's IK, the range clip) is scalar ``math`` on float tuples,
compiled once by numba (:func:`~eventwalk.jit.jit`: a fresh process loads the
cached machine code); :func:`solve` makes one compiled call. ``benchmarks/bench_ik.py``
times it.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from math import acos, atan2, cos, sin, sqrt
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from eventwalk.control.kinematics import Rows9 as Mat
from eventwalk.control.kinematics import Vec3 as Vec
from eventwalk.control.kinematics import as_rows9, as_vec3
from eventwalk.control.leg_fk import _pelvis
from eventwalk.control.leg_geometry import (
    _COS_KNEE_HI,
    _COS_KNEE_LO,
    _IL,
    _IR,
    _KNEE_HI,
    _KNEE_LO,
    _L1,
    _L2,
    _LEG_IDX,
    _NAME_IDX,
    _UPPER_IDX,
    _clip,
    _Geom,
    _geom,
)
from eventwalk.jit import jit
from eventwalk.robot.params import JOINT_NAMES, N_JOINTS, RobotParams
from eventwalk.types import FloatArray

__all__ = ["IKResult", "solve"]

_ITL, _ITR = JOINT_NAMES.index("l_toe"), JOINT_NAMES.index("r_toe")
_LEG_JOINT_IDX = np.array([*range(_IL, _IL + 7), *range(_IR, _IR + 7)])
"""Both legs' joints (hip yaw .. toe), for the range test."""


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


# --- inverse kinematics (compiled scalar kernels, row-major 9-tuples) -------------------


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
