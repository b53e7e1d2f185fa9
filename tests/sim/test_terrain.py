from __future__ import annotations

import subprocess
import sys

import pytest

from eventwalk.sim.terrain import (
    DEFAULT_EDGE,
    SOLE_BACK,
    SOLE_FRONT,
    Terrain,
    TerrainError,
    flat,
    obstacle,
    platform,
    surface_height,
)
from eventwalk.sim.terrain_types import Box

# ankle footholds of the default gait: start step 0.15 m, then 0.3 m steps
FOOTHOLDS = [0.0, 0.15, 0.45, 0.75, 1.05, 1.35, 1.65, 1.95, 2.25]
FEET_Y = (-0.095, 0.095)


def sole_heights(t: Terrain, x: float) -> set[float]:
    """Surface heights under the sole of a foot with its ankle at ``x`` (heel, mid, toe)."""
    eps = 1e-6
    xs = (x - SOLE_BACK + eps, x, x + SOLE_FRONT - eps)
    return {surface_height(t, sx, y) for sx in xs for y in FEET_Y}


def test_sole_geometry() -> None:
    assert (SOLE_BACK, SOLE_FRONT) == pytest.approx((0.07, 0.15))


def test_flat() -> None:
    t = flat()
    assert t.boxes == () and t.start_height == 0.0 and t.name == "flat"
    assert surface_height(t, 3.0, -2.0) == 0.0


def test_platform_footholds() -> None:
    t = platform(0.05)
    assert t.start_height == 0.05
    assert len(t.boxes) == 1
    b = t.boxes[0]
    assert b.min == (-1.0, -0.6, 0.0) and b.max == (DEFAULT_EDGE, 0.6, 0.05)
    for x in FOOTHOLDS:
        expected = 0.05 if x <= 0.75 else 0.0
        assert sole_heights(t, x) == {expected}, x
    # the edge is between the toe at 0.75 and the heel at 1.05, with margin on both sides
    assert 0.75 + SOLE_FRONT + 0.03 < DEFAULT_EDGE < 1.05 - SOLE_BACK - 0.03
    # behind the start and beside the platform: ground
    assert surface_height(t, -1.5, 0.0) == 0.0 and surface_height(t, 0.0, 0.7) == 0.0


def test_platform_edge_parameter_and_zero_height() -> None:
    t = platform(0.02, length_ahead=1.5)
    assert sole_heights(t, 1.05) == {0.02} and sole_heights(t, 1.65) == {0.0}
    assert platform(0.0) == flat()
    with pytest.raises(TerrainError, match="platform height"):
        platform(-0.01)
    with pytest.raises(TerrainError, match="platform edge"):
        platform(0.05, length_ahead=0.0)


def test_obstacle_footholds() -> None:
    t = obstacle(0.04)
    assert t.start_height == 0.04
    heights = {x: sole_heights(t, x) for x in FOOTHOLDS}
    assert heights[0.75] == {0.04}
    assert heights[1.05] == {0.0}  # late contact
    assert heights[1.35] == {0.0}
    assert heights[1.65] == {0.02}  # early contact, fully under the sole
    assert heights[1.95] == {0.0}
    assert sole_heights(obstacle(0.04, obstacle_height=0.05), 1.65) == {0.05}
    # the obstacle's ends are clear of the neighbouring soles and of the sole on it
    ob = obstacle(0.04).boxes[1]
    assert 1.35 + SOLE_FRONT + 0.03 < ob.min[0] < 1.65 - SOLE_BACK - 0.03
    assert 1.65 + SOLE_FRONT + 0.03 < ob.max[0] < 1.95 - SOLE_BACK - 0.03


def test_obstacle_bad_input() -> None:
    with pytest.raises(TerrainError, match="obstacle height"):
        obstacle(0.04, obstacle_height=0.0)
    with pytest.raises(TerrainError, match="beyond the platform edge"):
        obstacle(0.04, obstacle_x=(0.5, 0.8))
    assert obstacle(0.0).start_height == 0.0


def test_surface_is_the_highest_box() -> None:
    t = Terrain("stack", (Box((0, 0, 0), (2, 2, 0.1)), Box((0.5, 0.5, 0), (1, 1, 0.3))))
    assert surface_height(t, 0.7, 0.7) == 0.3
    assert surface_height(t, 1.5, 1.5) == 0.1
    assert t.start_height == 0.1  # (0, 0) lies on the first box's corner


def test_digest() -> None:
    a = platform(0.05)
    assert a.digest() == platform(0.05).digest()
    assert (
        len({a.digest(), platform(0.051).digest(), flat().digest(), obstacle(0.05).digest()}) == 4
    )
    b = Terrain("x", (Box((0, 0, 0), (1, 1, 1), friction=0.5),))
    c = Terrain("y", (Box((0, 0, 0), (1, 1, 1), friction=0.6),))
    assert b.digest() != c.digest()
    # stable across processes (no salted hashing)
    code = "from eventwalk.sim.terrain import platform; print(platform(0.05).digest())"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == a.digest()
