"""Load distribution (method.md §4): the share of the weight on the left foot.

``lambda_l = 1`` on the left foot alone, ``0`` on the right foot alone, ``1/2`` standing on
both. In an SSP it is constant (the stance foot's); in a DSP it moves linearly, with the DSP's
phase ``s in [0, 1]``, from the foot that is unloaded to the foot that takes the load:

    lambda_l(s) = lambda(previous) + s (lambda(stance) - lambda(previous)).

The right foot's share is ``1 - lambda_l``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from eventwalk.types import LEFT, RIGHT, FloatArray

_SHARE = {LEFT: 1.0, RIGHT: 0.0, "both": 0.5}


def support_share_left(support: str) -> float:
    """Left share when the weight rests on ``support``: 'l' -> 1, 'r' -> 0, 'both' -> 0.5."""
    try:
        return _SHARE[support]
    except KeyError:
        raise ValueError(f"support must be 'l', 'r' or 'both', got {support!r}") from None


def load_share_left(
    phase: str, s: ArrayLike, stance: str, previous: str = "both"
) -> float | FloatArray:
    """Left foot's load share.

    Args:
        phase: ``"SSP"`` (the share of ``stance``) or ``"DSP"`` (linear in ``s``).
        s: the phase's progress in [0, 1] (clipped); scalar or array.
        stance: SSP: the stance foot; DSP: the foot that takes the load ('l', 'r' or 'both'
            for the final standing).
        previous: DSP only: the foot that is unloaded ('l', 'r' or 'both' from standing).
    """
    end = support_share_left(stance)
    if phase == "SSP":
        if np.ndim(s) == 0:
            return end
        return np.full(np.shape(s), end)
    if phase != "DSP":
        raise ValueError(f"phase must be 'DSP' or 'SSP', got {phase!r}")
    start = support_share_left(previous)
    if np.ndim(s) == 0:
        sc = min(max(float(np.asarray(s)), 0.0), 1.0)
        return start + sc * (end - start)
    sa = np.clip(np.asarray(s, dtype=np.float64), 0.0, 1.0)
    out: FloatArray = start + sa * (end - start)
    return out
