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


def test_turned_box_covers_its_rotated_footprint() -> None:
    b = Box((-1.0, -0.1, 0.0), (1.0, 0.1, 0.05), yaw_deg=90.0)  # now 0.2 long, 2 wide in x/y
    assert b.covers(0.0, 0.9) and b.covers(0.09, -0.9)
    assert not b.covers(0.9, 0.0) and not b.covers(0.11, 0.0)
    c = Box((0.0, 0.0, 0.0), (2.0, 1.0, 0.1), yaw_deg=30.0)  # centre (1, 0.5)
    # the corner (2, 1) turned by 30 deg about the centre: (1.6160, 1.4330), just inside
    assert c.covers(1.6160, 1.4329) and not c.covers(1.6160, 1.4340)
    assert not c.covers(2.0, 0.0)  # an unturned corner, now outside
    flat = Box((0.0, 0.0, 0.0), (2.0, 1.0, 0.1))
    assert flat.covers(2.0, 1.0) and not flat.covers(2.0 + 1e-12, 1.0)  # edges included
    with pytest.raises(ValueError, match="yaw_deg must be in"):
        Box((0, 0, 0), (1, 1, 1), yaw_deg=-90.0)


def test_turned_box_in_the_model() -> None:
    import mujoco

    from eventwalk.robot.params import RobotParams
    from eventwalk.sim.scene import compile_scene

    m = compile_scene(RobotParams(), (Box((1.0, -0.5, 0.0), (2.0, 0.5, 0.05), yaw_deg=30.0),))
    g = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "terrain_0")
    half = np.radians(15.0)
    assert np.allclose(m.geom_quat[g], [np.cos(half), 0.0, 0.0, np.sin(half)], atol=1e-7)
    assert np.allclose(m.geom_pos[g], [1.5, 0.0, 0.025])
