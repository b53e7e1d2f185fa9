"""Drop then obstacle: a platform, the ground, a low box, the ground."""

from __future__ import annotations

import pytest

from eventwalk.courses import generate
from eventwalk.courses.obstacle import OBSTACLE_LENGTH


@pytest.mark.parametrize("seed", range(10))
def test_platform_then_box(seed: int) -> None:
    t = generate("drop+obstacle", seed)
    c = t.course
    assert c is not None
    platform, box = t.boxes
    assert platform.max[2] == pytest.approx(c.difficulty_m) == t.start_height
    assert 0.01 <= box.max[2] <= 0.03
    assert 0.2 <= box.min[0] - platform.max[0] <= 0.9
    assert box.max[0] - box.min[0] == pytest.approx(OBSTACLE_LENGTH)
    assert t.surface_height(0.5 * (platform.max[0] + box.min[0]), 0.0) == 0.0
