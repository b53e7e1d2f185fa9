"""The terrain box primitive."""

from __future__ import annotations

import numpy as np
import pytest

from eventwalk.sim.terrain_types import Box


def test_box_normalises_and_derives() -> None:
    b = Box(np.array([-1, -0.5, 0]), [2.0, 0.5, 0.1])
    assert b.min == (-1.0, -0.5, 0.0) and b.max == (2.0, 0.5, 0.1)
    assert b.friction == 1.0
    assert b.center == pytest.approx((0.5, 0.0, 0.05))
    assert b.half_size == pytest.approx((1.5, 0.5, 0.05))
    assert b.top == pytest.approx(0.1)
    assert (
        b == Box((-1, -0.5, 0), (2, 0.5, 0.1)) and len({b, Box((-1, -0.5, 0), (2, 0.5, 0.1))}) == 1
    )
    assert Box((0, 0, 0), (1, 1, 1), friction=0.3).friction == 0.3


@pytest.mark.parametrize(
    ("lo", "hi", "friction", "match"),
    [
        ((0, 0, 0), (1, 1, 0), 1.0, "exceed"),
        ((0, 0), (1, 1, 1), 1.0, "3 finite"),
        ((0, 0, float("nan")), (1, 1, 1), 1.0, "3 finite"),
        ((0, 0, 0), (1, 1, 1), 0.0, "positive"),
        ("abc", (1, 1, 1), 1.0, "3 numbers"),
    ],
)
def test_box_rejects_bad_values(
    lo: tuple[float, ...], hi: tuple[float, ...], friction: float, match: str
) -> None:
    with pytest.raises(ValueError, match=match):
        Box(lo, hi, friction)
