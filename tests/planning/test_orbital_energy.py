"""Eqs. (6)-(10): the glide phase's orbital-energy foothold rule, on hand-checked numbers."""

import math

import pytest

from eventwalk.planning.orbital_energy import (
    GlideReference,
    blend_weight,
    energy_pivot,
    glide_foothold,
    orbital_energy,
    replan_next_foothold,
)

G = 9.81


def test_orbital_energy_by_hand():
    # xd = 0.5, x - pivot = -0.2, z = 1: 0.25 - 9.81 * 0.04 = -0.1424
    assert orbital_energy(0.8, 0.5, 1.0, 1.0) == pytest.approx(0.25 - 9.81 * 0.04)


def test_pivot_restores_the_energy_eq7():
    e_ref = orbital_energy(0.8, 0.5, 1.0, 1.0)
    # a faster CoG needs a pivot further ahead: sqrt((z/g)(xd^2 - E))
    xp = energy_pivot(0.9, 0.7, e_ref, 1.0, +1.0)
    assert xp == pytest.approx(0.9 + math.sqrt((0.49 + 0.1424) / 9.81))
    assert orbital_energy(0.9, 0.7, xp, 1.0) == pytest.approx(e_ref)
    # behind the CoG when the direction says so (a pivot on the other side)
    assert energy_pivot(0.9, 0.7, e_ref, 1.0, -1.0) == pytest.approx(0.9 - (xp - 0.9))


def test_no_real_pivot_holds_the_foot():
    e_ref = 0.5  # more energy than the pendulum has: xd^2 - E < 0
    assert energy_pivot(0.0, 0.3, e_ref, 1.0, 1.0) is None
    ref = GlideReference(n_x=0.0, n_xd=0.3, n_xp=0.3, z=1.0, e_ref=e_ref, direction=1.0)
    assert glide_foothold(ref, 0.3, 0.0, 0.3, 0.0, 0.75) is None


def test_foothold_is_continuous_at_the_start_of_the_glide_eq8():
    ref = GlideReference.at_end_of_ssp(n_x=0.86, n_xd=0.48, n_xp=1.05, z=1.04)
    pos, _ = glide_foothold(ref, 1.05, 0.86, 0.48, 1.0, 0.75)
    assert pos == pytest.approx(1.05, abs=1e-12)  # the printed sign of eq. 8 would jump here


def test_foothold_by_hand_eq8():
    ref = GlideReference.at_end_of_ssp(n_x=0.8, n_xd=0.5, n_xp=1.0, z=1.0)
    x, xd = 0.9, 0.7
    xp = energy_pivot(x, xd, ref.e_ref, 1.0, 1.0)
    pos, _ = glide_foothold(ref, 1.0, x, xd, 2.0, 0.75)
    # x_foot + (x - n_x) + k [(x_P - x) - (n_xP - n_x)]
    assert pos == pytest.approx(1.0 + 0.1 + 0.75 * ((xp - 0.9) - 0.2))


def test_foothold_velocity_is_the_derivative_of_eq8_eq9():
    ref = GlideReference.at_end_of_ssp(n_x=0.8, n_xd=0.5, n_xp=1.0, z=1.0)
    x, xd, xdd, dt = 0.9, 0.7, 2.0, 1e-6
    pos0, vel = glide_foothold(ref, 1.0, x, xd, xdd, 0.75)
    pos1, _ = glide_foothold(ref, 1.0, x + xd * dt, xd + xdd * dt, xdd, 0.75)
    assert vel == pytest.approx((pos1 - pos0) / dt, rel=1e-4)
    # and eq. 9 as printed: xd + k (z/g) xd xdd / (x_P - x)
    xp = energy_pivot(x, xd, ref.e_ref, 1.0, 1.0)
    assert vel == pytest.approx(xd + 0.75 * (1.0 / G) * xd * xdd / (xp - x))


def test_replanned_next_foothold_eq10():
    ref = GlideReference.at_end_of_ssp(n_x=0.8, n_xd=0.5, n_xp=1.0, z=1.0)
    # the planned CoG at the end of SSP n+1 is faster than the reference: the foothold moves
    # ahead, by k times the pivot change that restores E_ref
    x_next, nx, nxd = 1.3, 1.15, 0.8
    pivot = energy_pivot(nx, nxd, ref.e_ref, 1.0, 1.0)
    assert orbital_energy(nx, nxd, pivot, 1.0) == pytest.approx(ref.e_ref)
    new = replan_next_foothold(ref, x_next, nx, nxd, 0.75)
    assert new == pytest.approx(x_next + 0.75 * (pivot - x_next))
    assert new > x_next
    # at the reference energy already, nothing moves
    same = GlideReference.at_end_of_ssp(n_x=nx, n_xd=nxd, n_xp=x_next, z=1.0)
    assert replan_next_foothold(same, x_next, nx, nxd, 0.75) == pytest.approx(x_next)


def test_blend_into_eq8_starts_at_rest_and_ends_at_one():
    assert blend_weight(0.0, 0.1) == (0.0, 0.0)
    w, rate = blend_weight(0.05, 0.1)
    assert w == pytest.approx(0.5)
    assert rate == pytest.approx(1.5 / 0.1)  # 6 u (1 - u) / T at u = 1/2
    assert blend_weight(0.1, 0.1) == (1.0, 0.0)
    assert blend_weight(0.3, 0.1) == (1.0, 0.0)
    # the unblended paper rule
    assert blend_weight(0.0, 0.0) == (1.0, 0.0)
    # monotone, and its rate is its derivative
    ws = [blend_weight(0.001 * i, 0.1)[0] for i in range(101)]
    assert all(b >= a for a, b in zip(ws, ws[1:], strict=False))
    h = 1e-6
    num = (blend_weight(0.03 + h, 0.1)[0] - blend_weight(0.03 - h, 0.1)[0]) / (2 * h)
    assert blend_weight(0.03, 0.1)[1] == pytest.approx(num, rel=1e-6)


def test_the_foothold_takes_the_actual_pendulum_height() -> None:
    """impact+glide+height passes the time-varying height: ``None`` is the stored one; a
    taller pendulum (the CoG over a foot that went lower) puts the pivot further ahead."""
    from eventwalk.planning.orbital_energy import GlideReference, glide_foothold

    ref = GlideReference.at_end_of_ssp(0.0, 0.5, 0.15, 1.04)
    base = glide_foothold(ref, 0.3, 0.05, 0.6, 1.0, 0.75)
    same = glide_foothold(ref, 0.3, 0.05, 0.6, 1.0, 0.75, z=1.04)
    taller = glide_foothold(ref, 0.3, 0.05, 0.6, 1.0, 0.75, z=1.14)
    assert base is not None and same == base and taller is not None
    assert taller[0] > base[0]
