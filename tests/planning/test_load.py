"""Load distribution between the feet."""

from __future__ import annotations

import numpy as np
import pytest

from eventwalk.planning.load import load_share_left, support_share_left


def test_single_support_is_all_or_nothing() -> None:
    assert load_share_left("SSP", 0.3, "l") == 1.0
    assert load_share_left("SSP", 0.3, "r") == 0.0
    np.testing.assert_array_equal(load_share_left("SSP", np.array([0.0, 0.5]), "r"), [0.0, 0.0])


def test_double_support_is_linear_between_the_feet() -> None:
    assert load_share_left("DSP", 0.0, "l", "r") == pytest.approx(0.0)
    assert load_share_left("DSP", 0.25, "l", "r") == pytest.approx(0.25)
    assert load_share_left("DSP", 1.0, "l", "r") == pytest.approx(1.0)
    assert load_share_left("DSP", 0.5, "r", "l") == pytest.approx(0.5)
    # from standing on both feet to the first stance foot, and back at the end
    assert load_share_left("DSP", 0.5, "l", "both") == pytest.approx(0.75)
    assert load_share_left("DSP", 1.0, "both", "r") == pytest.approx(0.5)
    s = np.linspace(-0.5, 1.5, 9)
    out = load_share_left("DSP", s, "r", "l")
    np.testing.assert_allclose(out, 1.0 - np.clip(s, 0.0, 1.0))


def test_invalid_arguments() -> None:
    assert support_share_left("both") == 0.5
    with pytest.raises(ValueError):
        support_share_left("x")
    with pytest.raises(ValueError):
        load_share_left("glide", 0.0, "l")
