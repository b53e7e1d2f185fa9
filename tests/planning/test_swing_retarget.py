"""Re-aiming a swing foot in flight (planning/swing_retarget.py)."""

from __future__ import annotations

import numpy as np
import pytest

from eventwalk.planning.swing_foot import swing_trajectory
from eventwalk.planning.swing_retarget import retarget_swing

SWING = swing_trajectory([0.0, 0.1, 0.0], [0.3, 0.1, 0.02], 0.6, 0.05)


@pytest.mark.parametrize("tau0", [0.05, 0.2, 0.3, 0.45, 0.59])
def test_the_state_is_continuous_where_it_is_re_aimed(tau0: float) -> None:
    new = retarget_swing(SWING, tau0, [0.42, 0.03])
    for a, b in zip(SWING.eval(tau0), new.eval(0.0), strict=True):
        np.testing.assert_allclose(b, a, atol=1e-12)


@pytest.mark.parametrize("tau0", [0.1, 0.3, 0.5])
def test_it_ends_at_rest_at_the_new_point_and_keeps_the_height_profile(tau0: float) -> None:
    new = retarget_swing(SWING, tau0, [0.42, 0.03])
    p, v, a = new.end_state()
    np.testing.assert_allclose(p, [0.42, 0.03, 0.02], atol=1e-12)
    np.testing.assert_allclose(v, 0.0, atol=1e-12)
    np.testing.assert_allclose(a, 0.0, atol=1e-9)
    assert new.duration == pytest.approx(0.6 - tau0)
    s = np.linspace(0.0, 0.6 - tau0, 41)
    np.testing.assert_allclose(new.eval(s)[0][:, 2], SWING.eval(tau0 + s)[0][:, 2], atol=1e-12)


def test_the_horizontal_motion_is_one_quintic_to_the_new_end() -> None:
    # the x, y of the re-aimed swing are a quintic from (p, v, a) at tau0 to rest at the end:
    # by hand for a swing at rest in x (re-aimed at its start), the rest-to-rest quintic
    # x(s) = x0 + D (10 u^3 - 15 u^4 + 6 u^5), u = s / T, at u = 1/2: x0 + D/2
    new = retarget_swing(SWING, 0.0, [0.5, 0.1])
    assert new.eval(0.3)[0][0] == pytest.approx(0.25)


def test_too_little_swing_left_is_refused() -> None:
    with pytest.raises(ValueError, match="left to re-aim"):
        retarget_swing(SWING, 0.5999, [0.4, 0.1])
