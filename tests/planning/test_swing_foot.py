"""Quintic polynomials, the swing trajectory and the stop trajectory."""

from __future__ import annotations

import numpy as np
import pytest

from eventwalk.planning.swing_foot import (
    PiecewiseQuintic,
    least_jerk_end,
    quintic,
    quintic_coeffs,
    quintic_eval,
    stop_trajectory,
    swing_trajectory,
)


def test_quintic_meets_general_boundary_conditions() -> None:
    rng = np.random.default_rng(1)
    for _ in range(20):
        p0, v0, a0, p1, v1, a1 = rng.normal(size=(6, 3))
        T = float(rng.uniform(0.1, 2.0))
        c = quintic_coeffs(p0, v0, a0, p1, v1, a1, T)
        assert c.shape == (6, 3)
        for tau, (p, v, a) in ((0.0, (p0, v0, a0)), (T, (p1, v1, a1))):
            pos, vel, acc = quintic_eval(c, tau)
            np.testing.assert_allclose(pos, p, atol=1e-9)
            np.testing.assert_allclose(vel, v, atol=1e-9)
            np.testing.assert_allclose(acc, a, atol=1e-8)


def test_quintic_derivatives_are_consistent() -> None:
    traj = quintic([0.0, 1.0], [0.5, 0.0], [0.0, -1.0], [1.0, 0.0], [0.0, 0.2], [0.0, 0.0], 0.7)
    tau = np.linspace(0.01, 0.69, 50)
    eps = 1e-6
    p, v, a = traj.eval(tau)
    pp, vp, _ = traj.eval(tau + eps)
    pm, vm, _ = traj.eval(tau - eps)
    np.testing.assert_allclose(v, (pp - pm) / (2 * eps), atol=1e-6)
    np.testing.assert_allclose(a, (vp - vm) / (2 * eps), atol=1e-5)


def test_swing_trajectory_shape() -> None:
    start = np.array([0.0, 0.1, 0.0])
    end = np.array([0.6, 0.1, -0.03])
    T, height = 0.64, 0.06
    traj = swing_trajectory(start, end, T, height)
    p0, v0, a0 = traj.eval(0.0)
    p1, v1, a1 = traj.eval(T)
    np.testing.assert_allclose(p0, start, atol=1e-12)
    np.testing.assert_allclose(p1, end, atol=1e-12)
    for x in (v0, a0, v1, a1):
        np.testing.assert_allclose(x, 0.0, atol=1e-10)
    tau = np.linspace(0.0, T, 2001)
    p, v, a = traj.eval(tau)
    apex = max(start[2], end[2]) + height
    assert p[:, 2].max() == pytest.approx(apex, abs=1e-9)
    assert tau[np.argmax(p[:, 2])] == pytest.approx(T / 2, abs=1e-3)
    assert np.all(np.diff(p[:, 0]) >= -1e-12)  # monotonic forward
    np.testing.assert_allclose(p[:, 1], 0.1, atol=1e-12)
    # horizontally one quintic: the mid-swing point is half-way (symmetry)
    assert traj.eval(T / 2)[0][0] == pytest.approx(0.3, abs=1e-12)
    # C2 at the apex, where the vertical pieces meet
    eps = 1e-9
    for k in range(3):
        np.testing.assert_allclose(traj.eval(T / 2 - eps)[k], traj.eval(T / 2 + eps)[k], atol=1e-6)


def test_vectorized_matches_scalar_and_holds_outside() -> None:
    traj = swing_trajectory([0, 0, 0], [0.3, 0.05, 0.02], 0.5, 0.05)
    tau = np.array([-0.1, 0.0, 0.1, 0.25, 0.3, 0.5, 0.7])
    P, V, A = traj.eval(tau)
    for i, t in enumerate(tau):
        p, v, a = traj.eval(float(t))
        np.testing.assert_allclose(P[i], p, atol=1e-14)
        np.testing.assert_allclose(V[i], v, atol=1e-14)
        np.testing.assert_allclose(A[i], a, atol=1e-12)
    np.testing.assert_allclose(P[-1], [0.3, 0.05, 0.02], atol=1e-12)
    np.testing.assert_allclose(V[-1], 0.0, atol=1e-12)
    np.testing.assert_allclose(P[0], 0.0, atol=1e-12)


def _jerk_cost(traj: PiecewiseQuintic) -> float:
    c = traj.coeffs[0]
    tau = np.linspace(0.0, traj.duration, 4001)
    j = 6 * c[3] + 24 * c[4] * tau[:, None] + 60 * c[5] * tau[:, None] ** 2
    return float(np.trapezoid((j**2).sum(axis=1), tau))


def test_stop_trajectory_from_any_state_to_rest() -> None:
    p0, v0, a0 = np.array([0.2, 0.1, 0.04]), np.array([1.2, 0.0, -0.3]), np.array([-3.0, 0, 2.0])
    T = 0.1
    traj = stop_trajectory(p0, v0, a0, T)
    p, v, a = traj.eval(0.0)
    np.testing.assert_allclose(p, p0, atol=1e-12)
    np.testing.assert_allclose(v, v0, atol=1e-12)
    np.testing.assert_allclose(a, a0, atol=1e-10)
    p, v, a = traj.eval(T)
    np.testing.assert_allclose(p, p0 + v0 * T / 2 + a0 * T**2 / 12, atol=1e-12)
    np.testing.assert_allclose(v, 0.0, atol=1e-10)
    np.testing.assert_allclose(a, 0.0, atol=1e-8)
    # the default end point is the least-jerk one: moving it costs more jerk
    base = _jerk_cost(traj)
    p_end = traj.eval(T)[0]
    for d in (-0.002, 0.002):
        other = stop_trajectory(p0, v0, a0, T, end=p_end + d)
        assert _jerk_cost(other) > base
    held = stop_trajectory(p0, v0, a0, T, end=[0.3, 0.1, 0.0]).eval(1.0)
    np.testing.assert_allclose(held[0], [0.3, 0.1, 0.0], atol=1e-12)


def test_least_jerk_end_by_hand() -> None:
    # 0.1 - 0.6 * 0.05 / 2 + 2 * 0.05**2 / 12 = 0.1 - 0.015 + 0.000416667
    np.testing.assert_allclose(least_jerk_end([0.1], [-0.6], [2.0], 0.05), [0.0854166667],
                               atol=1e-10)


def test_a_stop_that_ends_where_it_started_dips_16_81_v_t() -> None:
    # eq. (I1) of phases/impact.py: z0 + v T s (1 - s)^3 (1 + 3 s), deepest at s = 1/3
    T, v = 0.05, -0.8
    traj = stop_trajectory([0.04], [v], [0.0], T, end=[0.04])
    s = np.linspace(0.0, 1.0, 3001)
    z = np.array([traj.eval(float(si) * T)[0][0] for si in s])
    np.testing.assert_allclose(z, 0.04 + v * T * s * (1 - s) ** 3 * (1 + 3 * s), atol=1e-12)
    assert z.min() == pytest.approx(0.04 - 16 * 0.8 * T / 81, abs=1e-9)  # 7.9 mm
    assert s[int(np.argmin(z))] == pytest.approx(1 / 3, abs=1e-3)


def test_invalid() -> None:
    with pytest.raises(ValueError):
        quintic_coeffs(0, 0, 0, 1, 0, 0, 0.0)
    with pytest.raises(ValueError):
        swing_trajectory([0, 0, 0], [1, 0, 0], 0.5, -0.1)


def test_unsorted_times_are_evaluated_in_their_order() -> None:
    traj = swing_trajectory([0, 0, 0], [0.3, 0.05, 0.02], 0.5, 0.05)
    tau = np.array([0.4, -0.1, 0.3, 0.7, 0.1, 0.25])
    order = np.argsort(tau)
    got = traj.eval(tau)
    want = traj.eval_sorted(tau[order])
    for g, w in zip(got, want, strict=True):
        assert np.array_equal(g[order], w)
