from __future__ import annotations

import json
import math

import numpy as np
import pytest

from eventwalk.experiments.result_json import decode_result, encode_result


def test_roundtrip_with_numpy_and_non_finite_values() -> None:
    result = {"fell": np.bool_(False), "joint_limit": False, "x": np.float64("nan"),
              "v": np.array([1.0, np.inf]), "e": [{"g": -math.inf}]}
    text, places = encode_result(result)
    assert "NaN" not in text and "Infinity" not in text
    assert json.loads(text)["x"] is None and places is not None
    back = decode_result(text, places)
    assert back["fell"] is False and math.isnan(back["x"])
    assert back["v"] == [1.0, math.inf] and back["e"][0]["g"] == -math.inf
    assert encode_result({"fell": True, "joint_limit": False})[1] is None


@pytest.mark.parametrize("text", ['{"fell": null, "joint_limit": false}', '{"fell": true}',
                                  "[1]", '{"fell": 1, "joint_limit": false}'])
def test_a_result_without_bool_fell_and_joint_limit_is_refused(text: str) -> None:
    with pytest.raises(ValueError):
        decode_result(text, None)
