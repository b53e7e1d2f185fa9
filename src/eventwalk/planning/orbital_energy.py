"""The glide phase's swing-foot rule: keep the linear inverted pendulum's orbital energy
(paper eqs. 6-10, method.md §5). Pure functions, one horizontal axis at a time.

The linear inverted pendulum (eq. 6) ``xdd = (g/z)(x - x_P)`` has the orbital energy
(twice the paper's ``E``) about a pivot ``x_P``::

    E = xd^2 - (g/z) (x - x_P)^2

At the end of the SSP the reference ``E_ref`` is taken about the *planned swing foothold*
``n_xP`` (eq. 7, right side) and stored. While the CoG accelerates in the glide phase, the
pivot that restores ``E_ref`` is solved each cycle (eq. 7)::

    x_P = x + s sqrt((z/g)(xd^2 - E_ref)),   s = sign(n_xP - n_x)

(``s = +1`` forwards in x; in y the swing foot's side). The swing foothold follows (eq. 8,
with the sign method.md fixes, zero at the start of the glide phase)::

    x*_foot = x_foot + (x - n_x) + k [(x_P - x) - (n_xP - n_x)]

and its velocity is eq. (8)'s derivative (eq. 9)::

    xd*_foot = xd + k (z/g) xd xdd / (x_P - x)

When ``xd^2 < E_ref`` there is no real pivot: the foot is held (the caller keeps the last
value). Footstep ``n+1`` is replanned (eq. 10) with the same energy at the end of its SSP.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from eventwalk.types import GRAVITY


def orbital_energy(x: float, xd: float, pivot: float, z: float, g: float = GRAVITY) -> float:
    """``E = xd^2 - (g/z)(x - pivot)^2`` (eq. 7's sides)."""
    return xd * xd - (g / z) * (x - pivot) ** 2


def energy_pivot(
    x: float, xd: float, e_ref: float, z: float, direction: float, g: float = GRAVITY
) -> float | None:
    """The pivot ``x_P`` at which the pendulum at ``(x, xd)`` has the energy ``e_ref`` (eq. 7).

    ``direction`` is the side of the pivot (+1 ahead of the CoG, -1 behind). ``None`` when
    ``xd^2 < e_ref`` (no real root: hold the foot).
    """
    arg = (z / g) * (xd * xd - e_ref)
    if arg < 0.0:
        return None
    return x + math.copysign(math.sqrt(arg), direction)


@dataclass(frozen=True)
class GlideReference:
    """What the glide phase stores at the end of the SSP for one axis (eq. 7, right side).

    Attributes:
        n_x, n_xd: the CoG's position and velocity at the end of the SSP.
        n_xp: the planned swing foothold (the pivot of the reference energy).
        z: the pendulum's height.
        e_ref: ``n_xd^2 - (g/z)(n_x - n_xp)^2``.
        direction: the pivot's side, ``sign(n_xp - n_x)`` (+1 if equal).
    """

    n_x: float
    n_xd: float
    n_xp: float
    z: float
    e_ref: float
    direction: float

    @classmethod
    def at_end_of_ssp(
        cls, n_x: float, n_xd: float, n_xp: float, z: float, g: float = GRAVITY
    ) -> GlideReference:
        return cls(
            n_x=n_x,
            n_xd=n_xd,
            n_xp=n_xp,
            z=z,
            e_ref=orbital_energy(n_x, n_xd, n_xp, z, g),
            direction=1.0 if n_xp >= n_x else -1.0,
        )


def glide_foothold(
    ref: GlideReference,
    x_foot: float,
    x: float,
    xd: float,
    xdd: float,
    k: float,
    g: float = GRAVITY,
) -> tuple[float, float] | None:
    """The modified swing foothold and its velocity, eqs. (7)-(9).

    Args:
        ref: the values stored at the end of the SSP.
        x_foot: the planned swing foothold.
        x, xd, xdd: the CoG now.
        k: the heuristic factor of eq. (8) (paper: 0.75).

    Returns:
        ``(x*_foot, xd*_foot)``, or ``None`` when eq. (7) has no real root (hold the foot).
    """
    x_p = energy_pivot(x, xd, ref.e_ref, ref.z, ref.direction, g)
    if x_p is None:
        return None
    pos = x_foot + (x - ref.n_x) + k * ((x_p - x) - (ref.n_xp - ref.n_x))
    d = x_p - x
    vel = xd + (k * (ref.z / g) * xd * xdd / d if d != 0.0 else 0.0)
    return pos, vel


def blend_weight(t: float, t_blend: float) -> tuple[float, float]:
    """Weight ``s(t)`` and rate ``ds/dt`` of the blend into eq. (8) at the glide start.

    ``s = 3 u^2 - 2 u^3`` with ``u = t / t_blend`` clipped to [0, 1]: ``s(0) = 0`` and
    ``s'(0) = 0``, so the swing foot, at rest at the end of its planned swing, starts the
    eq. (8) motion (at the CoG's speed) without a velocity step. ``t_blend = 0`` is the
    paper's rule unblended (``s = 1``).
    """
    if t_blend <= 0.0 or t >= t_blend:
        return 1.0, 0.0
    u = max(t, 0.0) / t_blend
    return u * u * (3.0 - 2.0 * u), 6.0 * u * (1.0 - u) / t_blend


def replan_next_foothold(
    ref: GlideReference,
    x_next: float,
    next_x: float,
    next_xd: float,
    k: float,
    g: float = GRAVITY,
) -> float | None:
    """Footstep ``n+1`` from eq. (10), applied like eq. (8).

    The planned CoG at the end of SSP ``n+1`` (``next_x``, ``next_xd``) should have the
    reference energy about the new foothold: ``n+1_xP`` solves eq. (10) by eq. (7); the
    foothold moves by ``k`` times the change of the CoG-pivot distance (eq. 8's energy term;
    the CoG-displacement term is already in the plan the values come from)::

        x*_{n+1} = x_{n+1} + k [(n+1_xP - next_x) - (x_{n+1} - next_x)]

    Returns ``None`` when eq. (10) has no real root (keep the foothold).
    """
    pivot = energy_pivot(next_x, next_xd, ref.e_ref, ref.z, ref.direction, g)
    if pivot is None:
        return None
    return x_next + k * ((pivot - next_x) - (x_next - next_x))
