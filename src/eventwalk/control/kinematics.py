"""Small rotation helpers for the 1 kHz control loop (pure NumPy / ``math``).

Conventions (see :mod:`eventwalk.robot.params`): right-handed rotations, column vectors,
``R`` maps a body's coordinates into the world (``p_world = R @ p_body``). Quaternions are
``(w, x, y, z)`` with ``w >= 0`` on output. Euler angles are the aerospace Z-Y-X sequence,
``R = rot_z(yaw) @ rot_y(pitch) @ rot_x(roll)``: roll about x, pitch about y, yaw about z.

Everything here is scalar ``math`` work plus one array construction, which is several
times faster than NumPy's vectorised routines on 3x3 data; the row-major cores
(:func:`rpy_to_rows`, :func:`quat_to_rows`) are compiled by numba, so the compiled kernels of
:mod:`eventwalk.control.estimation` call them too.

Inside the cycle points are 3-tuples (:data:`Vec3`) and rotations row-major 9-tuples
(:data:`Rows9`); :func:`as_vec3`, :func:`as_rows9`, :func:`as_floats` and :func:`as_f64`
convert the arguments of the control modules' functions once (tuples and float64 arrays pass
through).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from eventwalk.jit import jit
from eventwalk.types import FloatArray

Rows9 = tuple[float, float, float, float, float, float, float, float, float]
"""A 3x3 matrix as 9 floats, row-major."""
Vec3 = tuple[float, float, float]
"""A point or vector as 3 floats."""

_F64 = np.dtype(np.float64)

__all__ = [
    "Rows9",
    "Vec3",
    "as_f64",
    "as_floats",
    "as_rows9",
    "as_vec3",
    "matrix_to_quat",
    "matrix_to_rpy",
    "matrix_to_ypr",
    "quat_to_matrix",
    "quat_to_rows",
    "quat_to_rpy",
    "rot_x",
    "rot_y",
    "rot_z",
    "rpy_to_matrix",
    "rpy_to_rows",
]


def as_floats(a: ArrayLike) -> list[float]:
    """``a`` as a list of Python floats (no copy through ``asarray`` for a float64 array)."""
    if type(a) is np.ndarray and a.dtype is _F64:
        out: list[float] = a.tolist()
        return out
    return list(np.asarray(a, dtype=float).tolist())


def as_f64(a: ArrayLike) -> FloatArray:
    """``a`` as a float64 array (a float64 array passes through)."""
    if type(a) is np.ndarray and a.dtype is _F64:
        return a
    return np.asarray(a, dtype=float)


def as_rows9(rot: ArrayLike) -> Rows9:
    """A rotation as a row-major 9-tuple of floats (a 9-tuple passes through)."""
    if type(rot) is tuple and len(rot) == 9:
        return rot
    r = np.asarray(rot, dtype=float).reshape(9).tolist()
    return (r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8])


def as_vec3(p: ArrayLike) -> Vec3:
    """A point as a 3-tuple of floats (a 3-tuple passes through)."""
    if type(p) is tuple and len(p) == 3:
        return p
    x, y, z = as_floats(p)
    return (x, y, z)


def rot_x(a: float) -> FloatArray:
    """Rotation by ``a`` [rad] about x."""
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_y(a: float) -> FloatArray:
    """Rotation by ``a`` [rad] about y."""
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rot_z(a: float) -> FloatArray:
    """Rotation by ``a`` [rad] about z."""
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


@jit
def rpy_to_rows(roll: float, pitch: float, yaw: float) -> Rows9:
    """``rot_z(yaw) @ rot_y(pitch) @ rot_x(roll)`` as 9 floats, row-major: the scalar core of
    :func:`rpy_to_matrix`."""
    cr, sr = math.cos(roll), math.sin(roll)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    return (
        cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,
        sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,
        -sp, cp * sr, cp * cr,
    )  # fmt: skip


def rpy_to_matrix(roll: float, pitch: float, yaw: float) -> FloatArray:
    """``rot_z(yaw) @ rot_y(pitch) @ rot_x(roll)``."""
    return np.array(rpy_to_rows(roll, pitch, yaw)).reshape(3, 3)


def matrix_to_rpy(rot: ArrayLike) -> tuple[float, float, float]:
    """``(roll, pitch, yaw)`` of a rotation matrix, inverse of :func:`rpy_to_matrix`.

    ``pitch`` is in ``[-pi/2, pi/2]``; at the singularity (``|pitch| = pi/2``) roll is 0.
    """
    (r00, r01, _), (r10, r11, _), (r20, r21, r22) = np.asarray(rot, dtype=float).tolist()
    return _rpy(r00, r01, r10, r11, r20, r21, r22)


def matrix_to_ypr(rot: ArrayLike) -> tuple[float, float, float]:
    """``(yaw, pitch, roll)`` of a rotation matrix (same decomposition as ``matrix_to_rpy``)."""
    roll, pitch, yaw = matrix_to_rpy(rot)
    return yaw, pitch, roll


def _rpy(
    r00: float, r01: float, r10: float, r11: float, r20: float, r21: float, r22: float
) -> tuple[float, float, float]:
    cp = math.hypot(r21, r22)
    pitch = math.atan2(-r20, cp)
    if cp < 1e-12:  # gimbal lock: roll := 0, the whole heading goes into yaw
        return 0.0, pitch, math.atan2(-r01, r11)
    return math.atan2(r21, r22), pitch, math.atan2(r10, r00)


@jit
def quat_to_rows(w: float, x: float, y: float, z: float) -> Rows9:
    """The rotation matrix of quaternion ``(w, x, y, z)`` (normalised here) as 9 floats,
    row-major: the scalar core of :func:`quat_to_matrix`."""
    n = w * w + x * x + y * y + z * z
    if n < 1e-300:
        raise ValueError("zero quaternion")
    s = 2.0 / n
    xx, yy, zz = x * x * s, y * y * s, z * z * s
    xy, xz, yz = x * y * s, x * z * s, y * z * s
    wx, wy, wz = w * x * s, w * y * s, w * z * s
    return (
        1.0 - yy - zz, xy - wz, xz + wy,
        xy + wz, 1.0 - xx - zz, yz - wx,
        xz - wy, yz + wx, 1.0 - xx - yy,
    )  # fmt: skip


def quat_to_matrix(quat: ArrayLike) -> FloatArray:
    """Rotation matrix of a quaternion ``(w, x, y, z)`` (normalised here)."""
    w, x, y, z = np.asarray(quat, dtype=float).tolist()
    return np.array(quat_to_rows(w, x, y, z)).reshape(3, 3)


def quat_to_rpy(quat: ArrayLike) -> tuple[float, float, float]:
    """``(roll, pitch, yaw)`` of a quaternion ``(w, x, y, z)`` without building the matrix."""
    w, x, y, z = np.asarray(quat, dtype=float).tolist()
    r00, r01, _, r10, r11, _, r20, r21, r22 = quat_to_rows(w, x, y, z)
    return _rpy(r00, r01, r10, r11, r20, r21, r22)


def matrix_to_quat(rot: ArrayLike) -> FloatArray:
    """Quaternion ``(w, x, y, z)``, ``w >= 0``, of a rotation matrix (Shepperd's method)."""
    (m00, m01, m02), (m10, m11, m12), (m20, m21, m22) = np.asarray(rot, dtype=float).tolist()
    tr = m00 + m11 + m22
    if tr >= m00 and tr >= m11 and tr >= m22:
        s = 2.0 * math.sqrt(max(1.0 + tr, 0.0))
        w, x, y, z = 0.25 * s, (m21 - m12) / s, (m02 - m20) / s, (m10 - m01) / s
    elif m00 >= m11 and m00 >= m22:
        s = 2.0 * math.sqrt(max(1.0 + m00 - m11 - m22, 0.0))
        w, x, y, z = (m21 - m12) / s, 0.25 * s, (m01 + m10) / s, (m02 + m20) / s
    elif m11 >= m22:
        s = 2.0 * math.sqrt(max(1.0 + m11 - m00 - m22, 0.0))
        w, x, y, z = (m02 - m20) / s, (m01 + m10) / s, 0.25 * s, (m12 + m21) / s
    else:
        s = 2.0 * math.sqrt(max(1.0 + m22 - m00 - m11, 0.0))
        w, x, y, z = (m10 - m01) / s, (m02 + m20) / s, (m12 + m21) / s, 0.25 * s
    if w < 0.0:
        w, x, y, z = -w, -x, -y, -z
    n = math.sqrt(w * w + x * x + y * y + z * z)
    return np.array([w / n, x / n, y / n, z / n])
