"""The smallest change of an IK task that brings one joint inside its range (a 1-D search).

The toe-off (a swing foot pitched about its toe, :mod:`~eventwalk.control.toe_off`) and the
stance hold (the body held back over a stance foot, :mod:`~eventwalk.control.stance_hold`)
each move an IK target by one scalar ``x >= x_0`` until a joint ``q(x)``, which grows with
``x`` at about a known ``slope``, reaches its ``target``. From a joint short of it, the
Newton step

    x <- x + (target - q(x)) / slope                                              (S1)

converges from below (``q`` is close to linear in ``x``). The IK clips every joint to its
software range, and a clipped joint hides how far short it is: its deficit is then a lower
bound. A joint that the first ``plain`` steps of (S1) (each at least ``min_step`` while
clipped) left clipped goes on, doubling its steps while clipped

    dx_k = max((target - q(x)) / slope, 2 dx_{k-1}, min_step)   while q(x) = clip   (S2)

until it comes inside its range; a step that overshot the target by more than ``accept``
is then taken back by (S1) from above, inside the bracket of the largest ``x`` found short
and the smallest found enough (bisection when (S1) leaves it). A search that the plain
steps do not leave clipped is (S1) alone, so (S2) changes only what would have ended
clipped. (Where the plain steps end unclipped but short of the target, they stay so: the
joint is in range, inside the margin the target keeps, and ``x`` steps by at most that
margin's worth where the plain steps stop sufficing.)
"""

from __future__ import annotations

from collections.abc import Callable

from eventwalk.control import ik


def at_clip(q: float, clip: float) -> bool:
    """The IK clipped a joint at ``q`` to its lower bound ``clip`` (then its deficit is only
    a lower bound)."""
    return q <= clip + 1e-12


def smallest_enough(
    solve: Callable[[float], ik.IKResult], joint: int, res: ik.IKResult, x: float,
    target: float, clip: float, x_max: float, iterations: int, *, slope: float = 1.0,
    accept: float = 0.0, min_step: float = 0.0, plain: int | None = None,
) -> tuple[float, ik.IKResult]:
    """``(x, solve(x))`` of the smallest ``x`` (from ``x``, whose solve is ``res``, up to
    ``x_max``) that brings ``res.q[joint]`` to ``target`` (eqs. S1-S2; ``clip``: where the
    IK clips the joint).

    The first ``plain`` solves (default ``iterations``) take the steps of (S1) (at least
    ``min_step`` from a clipped joint). If they left it clipped, at most ``2 iterations``
    solves more follow, a clipped one doubling its step (S2). A solve at ``x > 0`` that
    reaches the target ends the search, unless it came after the plain steps and overshot
    by more than ``accept``. If the last solve is clipped again, the smallest solve found
    enough is returned.
    """
    n_plain = iterations if plain is None else plain
    short, enough, step = x, x_max, 0.0
    rescue = False  # the plain steps left the joint clipped
    best: ik.IKResult | None = None  # the solve of the smallest x found enough
    for n in range(n_plain + 2 * iterations):
        q = float(res.q[joint])
        clipped = at_clip(q, clip)
        if q >= target - 1e-9 and x > 0.0:
            if not rescue or q <= target + accept:
                break
            best, enough = res, x  # past the target by a doubled step: back, by (S1)
            x = x + (target - q) / slope
            if x <= short:
                x = 0.5 * (short + enough)
        elif x >= x_max or (n >= n_plain and not rescue and not clipped):
            break
        else:
            rescue |= n >= n_plain
            short = x
            deficit = (target - q) / slope
            if clipped:
                step = max(deficit, 2.0 * step if rescue else 0.0, min_step)
            else:
                step = deficit
            x = min(x + step, x_max)
            if best is not None and x >= enough:
                x = 0.5 * (short + enough)
        res = solve(x)
    if best is not None and at_clip(float(res.q[joint]), clip):
        return enough, best
    return x, res
