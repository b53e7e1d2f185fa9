"""Rotation helpers: definitions, round trips, and MuJoCo's quaternion convention."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from eventwalk.control.kinematics import (
    as_f64,
    as_floats,
    as_rows9,
    as_vec3,
    matrix_to_quat,
    matrix_to_rpy,
    matrix_to_ypr,
    quat_to_matrix,
    quat_to_rpy,
    rot_x,
    rot_y,
    rot_z,
    rpy_to_matrix,
)


def _random_rotations(n: int, seed: int = 0) -> list[np.ndarray]:
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        q = rng.normal(size=4)
        out.append(quat_to_matrix(q / np.linalg.norm(q)))
    return out


def test_elementary_rotations_are_right_handed() -> None:
    a = 0.3
    # a positive rotation about z turns x towards y, about x turns y towards z, about y z to x
    np.testing.assert_allclose(rot_z(a) @ [1, 0, 0], [math.cos(a), math.sin(a), 0], atol=1e-15)
    np.testing.assert_allclose(rot_x(a) @ [0, 1, 0], [0, math.cos(a), math.sin(a)], atol=1e-15)
    np.testing.assert_allclose(rot_y(a) @ [0, 0, 1], [math.sin(a), 0, math.cos(a)], atol=1e-15)
    for r in (rot_x(a), rot_y(a), rot_z(a)):
        np.testing.assert_allclose(r @ r.T, np.eye(3), atol=1e-15)
        assert np.linalg.det(r) == pytest.approx(1.0)


def test_rpy_is_zyx_and_round_trips() -> None:
    rng = np.random.default_rng(1)
    for _ in range(200):
        roll, pitch, yaw = rng.uniform(-3.1, 3.1), rng.uniform(-1.5, 1.5), rng.uniform(-3.1, 3.1)
        r = rpy_to_matrix(roll, pitch, yaw)
        np.testing.assert_allclose(r, rot_z(yaw) @ rot_y(pitch) @ rot_x(roll), atol=1e-14)
        np.testing.assert_allclose(matrix_to_rpy(r), (roll, pitch, yaw), atol=1e-12)
        np.testing.assert_allclose(matrix_to_ypr(r), (yaw, pitch, roll), atol=1e-12)


def test_rpy_gimbal_lock_keeps_the_heading() -> None:
    r = rot_z(0.4) @ rot_y(math.pi / 2)
    roll, pitch, yaw = matrix_to_rpy(r)
    assert pitch == pytest.approx(math.pi / 2)
    np.testing.assert_allclose(rpy_to_matrix(roll, pitch, yaw), r, atol=1e-12)


def test_quaternion_matches_mujoco_and_round_trips() -> None:
    # rotations near 180 deg about each axis exercise every branch of Shepperd's method
    special = [rot_x(math.pi - 1e-3), rot_y(math.pi - 1e-3), rot_z(math.pi), rot_x(math.pi)]
    for r in _random_rotations(200) + special:
        q = matrix_to_quat(r)
        assert q[0] >= 0.0
        assert np.linalg.norm(q) == pytest.approx(1.0)
        np.testing.assert_allclose(quat_to_matrix(q), r, atol=1e-12)
        mj = np.zeros(9)
        mujoco.mju_quat2Mat(mj, q)
        np.testing.assert_allclose(mj.reshape(3, 3), r, atol=1e-12)
        np.testing.assert_allclose(quat_to_rpy(q), matrix_to_rpy(r), atol=1e-10)


def test_quaternion_of_a_known_rotation() -> None:
    a = 0.7
    q = np.array([math.cos(a / 2), 0.0, math.sin(a / 2), 0.0])  # about y
    np.testing.assert_allclose(quat_to_matrix(q), rot_y(a), atol=1e-15)
    np.testing.assert_allclose(quat_to_matrix(2.5 * q), rot_y(a), atol=1e-15)  # normalised
    np.testing.assert_allclose(matrix_to_quat(rot_y(a)), q, atol=1e-15)
    roll, pitch, yaw = quat_to_rpy(q)
    assert (roll, yaw) == (pytest.approx(0.0, abs=1e-15), pytest.approx(0.0, abs=1e-15))
    assert pitch == pytest.approx(a)
    with pytest.raises(ValueError):
        quat_to_matrix(np.zeros(4))


def test_conversions_to_float_tuples() -> None:
    r = rot_y(0.3)
    rows = as_rows9(r)
    assert type(rows) is tuple and len(rows) == 9 and all(type(v) is float for v in rows)
    assert rows == tuple(r.reshape(9).tolist())
    assert as_rows9(rows) is rows  # a 9-tuple passes through
    assert as_vec3([1, 2, 3]) == (1.0, 2.0, 3.0) and type(as_vec3([1, 2, 3])[0]) is float
    p = (0.1, 0.2, 0.3)
    assert as_vec3(p) is p
    assert as_vec3(np.array(p, dtype=np.float32)) == tuple(np.float32(p).tolist())
    a = np.arange(3.0)
    assert as_f64(a) is a  # a float64 array passes through
    assert as_f64([1, 2]).dtype == np.float64
    assert as_floats(np.array([1, 2])) == [1.0, 2.0]
    with pytest.raises(ValueError):
        as_vec3([1.0, 2.0])
    with pytest.raises(ValueError):
        as_rows9(np.eye(2))
