"""Contact detection from the sole switches and the foot F/T sensors (method.md §5).

A foot is *touching* when its F/T normal force exceeds ``contact_force`` or one of its sole
areas (heel, toe) reports more than ``contact_touch``. The raw signal is debounced: a
change of state counts only after it has persisted ``contact_debounce`` cycles, so the
bounce of an impact does not toggle the state. It is the only way the controller learns
where the ground is. With ``events.ft_inertia`` (beyond the paper) the normal force is
first rid of the foot's own inertial force (eq. F1, :mod:`~eventwalk.control.foot_inertia`).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from eventwalk.config import EventConfig
from eventwalk.control.foot_inertia import FootInertia
from eventwalk.records import SensorRecord
from eventwalk.types import LEFT, RIGHT, FloatArray, Side


class Contact(NamedTuple):
    """Both feet's contact this cycle: debounced (``state``) and raw (``touching``)."""

    state: dict[Side, bool]
    touching: dict[Side, bool]


class FootContact:
    """Debounced contact state of one foot."""

    def __init__(self, cfg: EventConfig, initial: bool = True) -> None:
        self.cfg = cfg
        self.state = initial
        self.touching = initial
        """The undebounced signal of the last cycle."""
        self._count = 0

    def raw(self, fz: float, heel: float, toe: float) -> bool:
        """The undebounced contact signal."""
        c = self.cfg
        return fz > c.contact_force or heel > c.contact_touch or toe > c.contact_touch

    def update(self, fz: float, heel: float, toe: float) -> bool:
        """Feed one cycle's readings; returns the debounced state."""
        r = self.raw(fz, heel, toe)
        self.touching = r
        if r == self.state:
            self._count = 0
        else:
            self._count += 1
            if self._count >= self.cfg.contact_debounce:
                self.state = r
                self._count = 0
        return self.state


class ContactDetector:
    """Debounced contact state of both feet from a :class:`SensorRecord`; with ``inertia``
    the F/T normal forces as the feet at rest would read them (eq. F1)."""

    def __init__(self, cfg: EventConfig, inertia: FootInertia | None = None) -> None:
        self.left = FootContact(cfg)
        self.right = FootContact(cfg)
        self.inertia = inertia

    def update(self, s: SensorRecord) -> Contact:
        hl, tl = sole_forces(s.sole_left)
        hr, tr = sole_forces(s.sole_right)
        fl, fr = float(s.ft_left.force[2]), float(s.ft_right.force[2])
        if self.inertia is not None:
            dl, dr = self.inertia.update(s.q, s.imu_accel)
            fl, fr = fl + dl, fr + dr
        left = self.left.update(fl, hl, tl)
        right = self.right.update(fr, hr, tr)
        return Contact(
            {LEFT: left, RIGHT: right},
            {LEFT: self.left.touching, RIGHT: self.right.touching},
        )


def sole_forces(a: FloatArray) -> tuple[float, float]:
    """A sole switch reading ``(heel, toe)`` [N] as plain floats."""
    if type(a) is np.ndarray:
        h, t = a.tolist()
        return float(h), float(t)
    h, t = map(float, a)
    return h, t
