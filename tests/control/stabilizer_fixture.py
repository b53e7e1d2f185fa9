"""The stabilizer's records for the control tests that drive it one cycle at a time."""

from __future__ import annotations

import math

from eventwalk.control.stabilizer import XY, Conform, FootOffsets, FootTask, Inclination, Stabilizer
from eventwalk.types import Side

L, R = Side.LEFT, Side.RIGHT
NAN2 = (math.nan, math.nan)
LEVEL = Inclination(0.0, 0.0, 0.0, 0.0)
SOLE = (300.0, 300.0)
"""Sole switch forces (heel, toe) of a foot flat on the ground [N]."""
OPEN = (0.0, 0.0)


def update(
    st: Stabilizer,
    *,
    feet: dict[Side, XY],
    meas: dict[Side, tuple[float, XY]],
    cop_ref: dict[Side, XY],
    load_left: float,
    contact: dict[Side, bool],
    force: dict[Side, bool],
) -> FootOffsets:
    """One cycle with level inclination; ``meas``: each foot's (fz, cop)."""
    shares = {L: load_left, R: 1.0 - load_left}
    tasks = [
        FootTask(force[s], contact[s], shares[s], feet[s], cop_ref[s], meas[s][0], meas[s][1],
                 SOLE)
        for s in (L, R)
    ]
    return st.update(LEVEL, tasks[0], tasks[1])


CONFORM = Conform(tau=2.0, gain_roll=0.006, cop_error=0.02, load=0.3, share=0.95)
"""(tau_s, K_T,s, e_c, lambda_c, s_c) of eqs. (A1, A2): the defaults of EventConfig."""
