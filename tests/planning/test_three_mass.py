"""The three-mass model, eq. (1): ODE terms and the ZMP they imply."""

from __future__ import annotations

import numpy as np
import pytest

from eventwalk.planning.three_mass import (
    ThreeMassParams,
    ode_coefficients,
    ode_rhs,
    zmp_error_weight,
    zmp_from_masses,
)
from eventwalk.robot.params import RobotParams

PRM = ThreeMassParams(m_body=50.0, m_foot=4.0)


def _random_state(rng: np.random.Generator, m: int, d: int) -> dict[str, np.ndarray]:
    return {
        "x_b": rng.normal(size=(m, d)),
        "xdd_b": rng.normal(size=(m, d)),
        "z_b": 0.9 + 0.05 * rng.normal(size=m),
        "zdd_b": rng.normal(size=m),
        "x_f": rng.normal(size=(2, m, d)),
        "xdd_f": 5 * rng.normal(size=(2, m, d)),
        "z_f": 0.05 * rng.uniform(size=(2, m)),
        "zdd_f": 3 * rng.normal(size=(2, m)),
        "z_p": 0.02 * rng.normal(size=m),
    }


def test_zmp_satisfies_the_zero_moment_equation() -> None:
    rng = np.random.default_rng(0)
    s = _random_state(rng, 50, 2)
    xp = zmp_from_masses(
        PRM,
        s["x_b"],
        s["xdd_b"],
        s["z_b"],
        s["zdd_b"],
        s["x_f"],
        s["xdd_f"],
        s["z_f"],
        s["zdd_f"],
        s["z_p"],
    )
    assert xp.shape == (50, 2)
    g = PRM.g
    zp = s["z_p"][:, None]
    moment = PRM.m_body * (
        (s["x_b"] - xp) * (s["zdd_b"][:, None] + g) - (s["z_b"][:, None] - zp) * s["xdd_b"]
    )
    for j in range(2):
        moment += PRM.m_foot * (
            (s["x_f"][j] - xp) * (s["zdd_f"][j][:, None] + g)
            - (s["z_f"][j][:, None] - zp) * s["xdd_f"][j]
        )
    np.testing.assert_allclose(moment, 0.0, atol=1e-10)


def test_ode_holds_exactly_for_the_implied_zmp() -> None:
    """A body trajectory and the ZMP it implies satisfy a xdd + b x = r (eq. 1 rearranged)."""
    rng = np.random.default_rng(1)
    s = _random_state(rng, 40, 1)
    xp = zmp_from_masses(
        PRM,
        s["x_b"],
        s["xdd_b"],
        s["z_b"],
        s["zdd_b"],
        s["x_f"],
        s["xdd_f"],
        s["z_f"],
        s["zdd_f"],
        s["z_p"],
    )
    a, b = ode_coefficients(PRM, s["z_b"], s["zdd_b"], s["z_p"])
    r = ode_rhs(PRM, xp, s["z_p"], s["zdd_b"], s["x_f"], s["xdd_f"], s["z_f"], s["zdd_f"])
    resid = a[:, None] * s["xdd_b"] + b[:, None] * s["x_b"] - r
    np.testing.assert_allclose(resid, 0.0, atol=1e-10)


def test_residual_to_zmp_error_weight() -> None:
    """Perturbing the body by dx (xdd fixed) leaves residual b dx; the ZMP moves by w b dx."""
    rng = np.random.default_rng(2)
    s = _random_state(rng, 30, 1)
    args = (s["z_b"], s["zdd_b"], s["x_f"], s["xdd_f"], s["z_f"], s["zdd_f"], s["z_p"])
    xp0 = zmp_from_masses(PRM, s["x_b"], s["xdd_b"], *args)
    xp1 = zmp_from_masses(PRM, s["x_b"] + 1e-3, s["xdd_b"], *args)
    _, b = ode_coefficients(PRM, s["z_b"], s["zdd_b"], s["z_p"])
    w = zmp_error_weight(PRM, s["zdd_b"], s["zdd_f"])
    np.testing.assert_allclose(xp1 - xp0, (w * b * 1e-3)[:, None], rtol=1e-9)


def test_massless_feet_give_the_inverted_pendulum() -> None:
    prm = ThreeMassParams(m_body=60.0, m_foot=0.0)
    h, g = 0.9, prm.g
    x = np.array([0.1, 0.0, -0.2])
    xdd = np.array([1.0, 0.0, 2.0])
    xp = zmp_from_masses(
        prm,
        x,
        xdd,
        np.full(3, h),
        np.zeros(3),
        np.zeros((2, 3)),
        np.zeros((2, 3)),
        np.zeros((2, 3)),
        np.zeros((2, 3)),
    )
    np.testing.assert_allclose(xp, x - h / g * xdd)
    a, b = ode_coefficients(prm, np.full(3, h), np.zeros(3), 0.0)
    r = ode_rhs(prm, xp, 0.0, np.zeros(3), 0, 0, 0, 0)
    np.testing.assert_allclose(a * xdd + b * x, r)


def test_static_feet_shift_the_equilibrium() -> None:
    # body at rest at x_eq, feet at rest at +-0.1 about 0.05: ZMP at the mass-weighted centre
    x_f = np.array([[0.15], [-0.05]])
    xp = zmp_from_masses(
        PRM,
        np.array([0.0]),
        np.zeros(1),
        np.full(1, 0.9),
        np.zeros(1),
        x_f,
        np.zeros((2, 1)),
        np.zeros((2, 1)),
        np.zeros((2, 1)),
    )
    assert xp[0] == pytest.approx(4.0 * 0.1 / 58.0)


def test_params() -> None:
    robot = RobotParams()
    prm = ThreeMassParams.from_robot(robot)
    assert prm.total_mass == pytest.approx(robot.total_mass)
    assert prm.m_foot == pytest.approx(
        robot.mass_shank + robot.mass_ankle + robot.mass_foot + robot.mass_toe
    )
    assert prm.foot_height == robot.ankle_height
    with pytest.raises(ValueError):
        ThreeMassParams(m_body=0.0, m_foot=1.0)
    with pytest.raises(ValueError):
        ThreeMassParams(m_body=10.0, m_foot=-1.0)
