"""Debounced contact detection."""

from eventwalk.config import EventConfig
from eventwalk.control.contact import FootContact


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
