"""Uniform cubic B-splines: the basis and the spline trajectory."""

from __future__ import annotations

import numpy as np
import pytest

from eventwalk.planning.bspline import SplineTrajectory, bspline_basis


def test_basis_partition_of_unity_and_derivatives() -> None:
    u = np.linspace(0.0, 1.0, 41)
    np.testing.assert_allclose(bspline_basis(u, 0).sum(axis=1), 1.0)
    np.testing.assert_allclose(bspline_basis(u, 1).sum(axis=1), 0.0, atol=1e-14)
    np.testing.assert_allclose(bspline_basis(u, 2).sum(axis=1), 0.0, atol=1e-14)
    eps = 1e-6
    for d in (1, 2, 3):
        fd = (bspline_basis(u + eps, d - 1) - bspline_basis(u - eps, d - 1)) / (2 * eps)
        np.testing.assert_allclose(bspline_basis(u, d), fd, atol=1e-6)
    with pytest.raises(ValueError):
        bspline_basis(u, 4)


def test_spline_continuity_and_derivatives() -> None:
    rng = np.random.default_rng(0)
    sp = SplineTrajectory(0.5, 0.1, rng.normal(size=(13, 2)))
    knots = 0.5 + 0.1 * np.arange(1, 10)
    for d in (0, 1, 2):
        np.testing.assert_allclose(sp.eval(knots - 1e-10, d), sp.eval(knots + 1e-10, d), atol=1e-6)
    t = 0.5 + 0.1 * (np.arange(10) + np.linspace(0.05, 0.95, 10))  # off the knots
    eps = 1e-6
    for d in (1, 2):
        fd = (sp.eval(t + eps, d - 1) - sp.eval(t - eps, d - 1)) / (2 * eps)
        np.testing.assert_allclose(sp.eval(t, d), fd, rtol=1e-6, atol=1e-4)
    for tt in (0.3, 0.5, 0.77, 1.5, 2.0):
        p, v, a = sp.state(tt)
        np.testing.assert_allclose(p, sp.eval(tt), atol=1e-13)
        np.testing.assert_allclose(v, sp.eval(tt, 1), atol=1e-12)
        np.testing.assert_allclose(a, sp.eval(tt, 2), atol=1e-10)
    assert sp.t1 == pytest.approx(1.5)
