"""Closed-form forward kinematics of the legs at 1 kHz.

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

The chain (pelvis, one leg's chain of frames) is scalar ``math`` on float tuples, compiled
once by numba (:func:`~eventwalk.jit.jit`: a fresh process loads the cached
machine code); :func:`forward_feet` and :func:`leg_frames` make one compiled call each, and
the IK (:mod:`~eventwalk.control.ik`) and the state estimator call the kernels.
``benchmarks/bench_ik.py`` times them. The constants: :mod:`~eventwalk.control.leg_geometry`.
"""

from __future__ import annotations

from math import cos, sin
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from eventwalk.control.kinematics import Rows9 as Mat
from eventwalk.control.kinematics import Vec3 as Vec
from eventwalk.control.kinematics import as_rows9, as_vec3
from eventwalk.control.leg_geometry import (
    _HALF_SPACING,
    _IL,
    _IR,
    _L1,
    _L2,
    _PELVIS_TO_HIP,
    _geom,
    _q_array,
)
from eventwalk.jit import jit
from eventwalk.robot.params import RobotParams
from eventwalk.types import FloatArray

__all__ = ["FeetPose", "LegFrames", "forward_feet", "leg_frames"]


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
