"""The 1-D search of eqs. (S1-S2): the smallest change of a task that brings a joint to its
target, also where the IK clipped the joint and hid its deficit."""

from __future__ import annotations

import numpy as np
import pytest

from eventwalk.control import ik
from eventwalk.control.limit_search import smallest_enough

CLIP = -0.8
TARGET = -0.75


def joint(x: float, slope: float, need: float) -> ik.IKResult:
    """A joint ``q = TARGET + slope (x - need)``, clipped at ``CLIP`` like the IK's."""
    q = TARGET + slope * (x - need)
    clipped = q < CLIP
    return ik.IKResult(np.array([max(q, CLIP)]), bool(clipped), ("j",) if clipped else (), True)


def search(slope: float, need: float, plain: int | None = None) -> tuple[float, ik.IKResult,
                                                                          list[float]]:
    """The search on :func:`joint` from ``x = 0`` (4 iterations, ``x_max`` 1), and the
    ``x`` of every solve it made."""
    xs: list[float] = []

    def solve(x: float) -> ik.IKResult:
        xs.append(x)
        return joint(x, slope, need)

    x, res = smallest_enough(
        solve, 0, solve(0.0), 0.0, TARGET, CLIP, 1.0, 4, accept=1e-3, plain=plain
    )
    return x, res, xs


@pytest.mark.parametrize("plain", [None, 0])
@pytest.mark.parametrize("slope", [0.8, 1.0, 1.2])
@pytest.mark.parametrize("need", [0.3, 0.5, 0.7])
def test_a_clipped_joint_still_finds_the_smallest_x_that_is_enough(
    slope: float, need: float, plain: int | None
) -> None:
    # the joint is clipped at x = 0 (its deficit 0.05 shows, not the 0.24-0.84 it has);
    # four plain steps of 0.05 leave it clipped
    assert joint(0.0, slope, need).limited
    x, res, _ = search(slope, need, plain)
    assert not res.limited
    assert float(res.q[0]) == pytest.approx(TARGET, abs=0.01)
    assert x == pytest.approx(need, rel=0.01, abs=2e-3)


def test_without_a_clipped_solve_it_is_newtons_method_from_below() -> None:
    # slope 0.5 against the assumed 1: each step closes half the deficit, 4 solves at most
    x, res, xs = search(0.5, 0.04)
    assert np.all(np.diff(xs) > 0.0)  # from below, never past the need
    assert len(xs) == 5 and x == xs[-1] and x < 0.04
    assert float(res.q[0]) == pytest.approx(TARGET - 0.5 * 0.04 / 16)


def test_plain_steps_first_then_a_clipped_joint_doubles_them() -> None:
    x, res, xs = search(1.0, 0.7)
    steps = np.diff(xs)
    np.testing.assert_allclose(steps[:4], 0.05)  # (S1): the clipped deficit, 4 times
    np.testing.assert_allclose(steps[4:7], [0.1, 0.2, 0.4])  # (S2)
    assert x == pytest.approx(0.7) and not res.limited


def test_a_clipped_joint_doubles_its_step_and_takes_back_the_overshoot() -> None:
    x, res, xs = search(1.0, 0.4, plain=0)
    steps = np.diff(xs[:4])
    assert steps[1] == pytest.approx(2 * steps[0]) and steps[2] == pytest.approx(2 * steps[1])
    assert max(xs) > 0.4  # it overshot, then came back to the need
    assert x == pytest.approx(0.4, abs=1e-3) and not res.limited


def test_at_its_bound_it_returns_the_bound() -> None:
    def solve(x: float) -> ik.IKResult:
        return joint(x, 1.0, 2.0)  # more than x_max = 1 would bring

    x, res = smallest_enough(solve, 0, solve(0.0), 0.0, TARGET, CLIP, 1.0, 4)
    assert x == 1.0 and float(res.q[0]) < TARGET


def test_plain_steps_that_end_in_range_but_short_stay_there() -> None:
    # four clipped steps of 0.05 bring x to 0.2; a need of 0.22 leaves the joint in range
    # there (0.02 short of its target, 0.03 inside the clip): the search ends, as eq. (S1)
    x, res, _ = search(1.0, 0.22)
    assert x == pytest.approx(0.2) and not res.limited
    assert float(res.q[0]) == pytest.approx(TARGET - 0.02)
