"""Debounced contact detection."""

import numpy as np

from eventwalk.config import EventConfig
from eventwalk.control.contact import ContactDetector, FootContact
from eventwalk.control.foot_inertia import FootInertia
from eventwalk.records import SensorRecord, Wrench
from eventwalk.types import LEFT, RIGHT, FloatArray


def test_contact_needs_the_debounce_cycles():
    fc = FootContact(EventConfig(contact_debounce=3), initial=False)
    assert [fc.update(100.0, 0.0, 0.0) for _ in range(4)] == [False, False, True, True]


def test_a_bounce_shorter_than_the_debounce_is_ignored():
    fc = FootContact(EventConfig(contact_debounce=3), initial=True)
    seq = [0.0, 0.0, 500.0, 0.0, 0.0, 500.0]
    assert all(fc.update(f, 0.0, 0.0) for f in seq)


def test_sole_switch_alone_counts():
    cfg = EventConfig(contact_debounce=1, contact_touch=20.0, contact_force=60.0)
    fc = FootContact(cfg, initial=False)
    assert fc.update(0.0, 0.0, 25.0) is True
    assert fc.update(0.0, 5.0, 5.0) is False


def test_touching_is_the_undebounced_signal_of_the_last_cycle():
    fc = FootContact(EventConfig(contact_debounce=3), initial=False)
    fc.update(100.0, 0.0, 0.0)
    assert fc.touching is True and fc.state is False
    fc.update(0.0, 0.0, 0.0)
    assert fc.touching is False


class _Accelerating(FootInertia):
    """A right foot the servos accelerate downwards at 7 g: eq. F1 takes 137 N away."""

    def __init__(self) -> None:
        pass

    def update(self, q: FloatArray, imu_accel: FloatArray) -> tuple[float, float]:
        return 0.0, -137.0


def _record(fz_right: float) -> SensorRecord:
    z3 = np.zeros(3)
    return SensorRecord(
        0.0, np.zeros(24), np.zeros(24), np.array([1.0, 0.0, 0.0, 0.0]), z3,
        np.array([0.0, 0.0, 9.81]), Wrench(np.array([0.0, 0.0, 400.0]), z3),
        Wrench(np.array([0.0, 0.0, fz_right]), z3), np.zeros(2), np.zeros(2),
    )  # fmt: skip


def test_the_inertial_force_of_a_swing_foot_is_no_contact() -> None:
    """137 N at the F/T sensor with no sole switch closed: a contact for the bare test, not
    once the foot's own inertial force (eq. F1) is taken out."""
    cfg = EventConfig(contact_debounce=1)
    bare, compensated = ContactDetector(cfg), ContactDetector(cfg, _Accelerating())
    for d in (bare, compensated):
        d.right.state = False
    assert bare.update(_record(137.0)).state[RIGHT] is True
    assert compensated.update(_record(137.0)).state[RIGHT] is False
    assert compensated.update(_record(137.0)).state[LEFT] is True
