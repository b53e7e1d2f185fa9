"""Rough tiles: each off the expected level by at most the amplitude, level before/after."""

from __future__ import annotations

import pytest

from eventwalk.courses import generate
from eventwalk.courses.rough import ROUGH_LENGTH, TILE


@pytest.mark.parametrize("seed", range(10))
def test_tiles_within_the_amplitude(seed: int) -> None:
    t = generate("rough", seed)
    c = t.course
    assert c is not None
    a = c.difficulty_m
    assert t.start_height == pytest.approx(a)
    x0 = t.boxes[0].max[0]
    hs = [t.surface_height(x0 + 0.01 + 0.02 * i, -0.3 + 0.02 * j)
          for i in range(int(ROUGH_LENGTH / 0.02) - 1) for j in range(30)]
    assert all(-1e-12 <= h <= 2 * a + 1e-12 for h in hs)
    assert max(hs) - min(hs) > 0.5 * a  # the tiles differ
    assert t.surface_height(x0 + ROUGH_LENGTH + 0.05, 0.0) == pytest.approx(a)
    sizes = {round(b.max[0] - b.min[0], 9) for b in t.boxes[1:-1]}
    s = max(sizes)
    assert TILE[0] <= s <= TILE[1]
