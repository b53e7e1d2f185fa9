"""The small vocabulary every layer shares: array type, sides, phase names, gravity."""

from __future__ import annotations

from enum import StrEnum

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]
"""A float64 array (vectors in the world frame unless named otherwise)."""

GRAVITY = 9.81
"""Standard gravity [m/s^2] (the simulator's ``opt.gravity`` is ``(0, 0, -GRAVITY)``)."""


class Side(StrEnum):
    """A foot (or leg). The values are the prefixes of the joint and body names."""

    LEFT = "l"
    RIGHT = "r"

    @property
    def other(self) -> Side:
        """The other foot."""
        return RIGHT if self is LEFT else LEFT

    @property
    def sign(self) -> float:
        """``+1`` for the left foot, ``-1`` for the right (the side's ``y`` direction)."""
        return 1.0 if self is LEFT else -1.0


LEFT, RIGHT = Side.LEFT, Side.RIGHT
"""The feet as module constants (an enum member's attribute lookup costs a 1 kHz loop)."""
SIDES = (LEFT, RIGHT)
"""Both feet, left first (the order of every left/right pair)."""


class PhaseName(StrEnum):
    """The walking phases of the state machine (paper Figs. 3-5)."""

    DSP = "DSP"
    SSP = "SSP"
    IMPACT = "impact"
    GLIDE = "glide"


class Touchdown(StrEnum):
    """How a step's touchdown came, against its planned time (the step's record)."""

    NOMINAL = "nominal"
    """Within ``EventConfig.nominal_window`` of the planned end of the SSP."""
    EARLY = "early"
    """Before it: the impact phase (eq. 2), or a clock-timed mode's early contact."""
    LATE = "late"
    """After it: the glide phase (eqs. 3-10), or a clock-timed mode's late contact."""
