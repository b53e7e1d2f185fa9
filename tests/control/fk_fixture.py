"""The leg FK as arrays, for the control tests that build targets or check poses with it."""

from __future__ import annotations

import numpy as np

from eventwalk.control import leg_fk
from eventwalk.robot.params import RobotParams

P = RobotParams()


def forward_feet(
    q: np.ndarray, body_pos: np.ndarray, body_rot: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """:func:`leg_fk.forward_feet` of the default robot as arrays ``(p_left, R_left, p_right,
    R_right)``."""
    pl, rl, pr, rr = leg_fk.forward_feet(P, q, body_pos, body_rot)
    return np.array(pl), np.reshape(rl, (3, 3)), np.array(pr), np.reshape(rr, (3, 3))
