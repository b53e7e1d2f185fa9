"""PiecewiseLinear and the ZMP waypoints."""

from __future__ import annotations

import numpy as np
import pytest

from eventwalk.config import GaitConfig
from eventwalk.planning.zmp import PiecewiseLinear, between_feet, stance_zmp


def _pl() -> PiecewiseLinear:
    return PiecewiseLinear([0.0, 1.0, 3.0], [[0.0, 1.0], [2.0, 1.0], [0.0, 5.0]])


def test_values_between_and_at_breakpoints() -> None:
    f = _pl()
    np.testing.assert_allclose(f.eval(0.5), [1.0, 1.0])
    np.testing.assert_allclose(f.eval(1.0), [2.0, 1.0])
    np.testing.assert_allclose(f.eval(2.0), [1.0, 3.0])
    np.testing.assert_allclose(f.eval(3.0), [0.0, 5.0])


def test_held_constant_outside() -> None:
    f = _pl()
    np.testing.assert_allclose(f.eval(-2.0), [0.0, 1.0])
    np.testing.assert_allclose(f.eval(10.0), [0.0, 5.0])
    np.testing.assert_allclose(f.deriv(np.array([-1.0, 3.0, 7.0])), np.zeros((3, 2)))


def test_vectorized_matches_scalar() -> None:
    f = _pl()
    t = np.linspace(-1.0, 4.0, 101)
    vec = f.eval(t)
    assert vec.shape == (101, 2)
    np.testing.assert_allclose(vec, np.array([f.eval(float(x)) for x in t]), atol=1e-15)


def test_derivative_is_the_slope() -> None:
    f = _pl()
    np.testing.assert_allclose(
        f.deriv(np.array([0.2, 0.99, 1.0, 2.5])), [[2.0, 0.0], [2.0, 0.0], [-1.0, 2.0], [-1.0, 2.0]]
    )
    t = np.linspace(0.05, 2.95, 30)
    eps = 1e-6
    fd = (f.eval(t + eps) - f.eval(t - eps)) / (2 * eps)
    np.testing.assert_allclose(f.deriv(t), fd, atol=1e-6)


def test_repeated_breakpoint_is_a_right_continuous_jump() -> None:
    f = PiecewiseLinear([0.0, 1.0, 1.0, 2.0], [0.0, 1.0, 5.0, 5.0])
    assert f.eval(1.0)[0] == pytest.approx(5.0)
    assert f.eval(0.999999)[0] == pytest.approx(1.0, abs=1e-5)
    assert f.eval(np.array([1.0]))[0, 0] == pytest.approx(5.0)


def test_shifted_and_validation() -> None:
    f = _pl().shifted(0.5)
    np.testing.assert_allclose(f.eval(1.5), [2.0, 1.0])
    with pytest.raises(ValueError):
        PiecewiseLinear([1.0, 0.0], [0.0, 1.0])
    with pytest.raises(ValueError):
        PiecewiseLinear([0.0, 1.0], [0.0, 1.0, 2.0])


def test_stance_zmp_offsets_point_inwards() -> None:
    g = GaitConfig()
    heel, toe = stance_zmp([1.0, 0.1, 0.0], "l", g)
    np.testing.assert_allclose(heel, [1.0 + g.zmp_heel_offset, 0.1 - g.zmp_inward_offset])
    np.testing.assert_allclose(toe, [1.0 + g.zmp_toe_offset, 0.1 - g.zmp_inward_offset])
    heel, toe = stance_zmp([1.0, -0.1, 0.0], "r", g)
    np.testing.assert_allclose(heel, [1.0 + g.zmp_heel_offset, -0.1 + g.zmp_inward_offset])
    np.testing.assert_allclose(between_feet([0, 0.1, 0], [0.2, -0.1, 0]), [0.1, 0.0])


def test_a_float_and_an_array_give_the_same_bits() -> None:
    """``eval`` of a float (the 1 kHz path) and of an array are one rule: bit for bit equal,
    signed zeros too, at jumps, at the ends and outside the range."""
    rng = np.random.default_rng(2)
    for k in range(60):
        n = int(rng.integers(1, 7))
        t = np.sort(rng.uniform(0.0, 3.0, n))
        if n > 2 and k % 3 == 0:
            t[2] = t[1]  # a jump
        scale = 0.0 if k % 7 == 0 else 1.0  # -0.0 values
        f = PiecewiseLinear(t, -scale * np.abs(rng.normal(size=(n, 2))))
        ts = np.concatenate([rng.uniform(-0.5, 3.5, 50), t, [t[0] - 1.0, t[-1] + 1.0]])
        vec = f.eval(ts)
        for i, x in enumerate(ts):
            one = f.eval(float(x))
            assert np.array_equal(one, vec[i]), (t, x)
            assert np.array_equal(np.signbit(one), np.signbit(vec[i])), (t, x)
