"""The live viewer helper: mode selection and the message without a display."""

from __future__ import annotations

import pytest
from conftest import make_sim

from eventwalk.sim import viewer
from eventwalk.sim.viewer import LiveView, ViewerUnavailable


def test_no_display_gives_a_clear_message(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.setattr(viewer.sys, "platform", "linux")
    assert not viewer.has_display()
    sim = make_sim()
    with pytest.raises(ViewerUnavailable, match="no display.*'web'"):
        LiveView(sim.model, sim.data, mode="auto")
    with pytest.raises(ViewerUnavailable, match="needs a display"):
        LiveView(sim.model, sim.data, mode="native")
    with pytest.raises(ViewerUnavailable, match="no display.*'web'"):
        viewer.open_viewer()


def test_display_detection(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(viewer.sys, "platform", "linux")
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.setenv("DISPLAY", ":0")
    assert viewer.has_display()


def test_unknown_mode() -> None:
    sim = make_sim()
    with pytest.raises(ValueError, match="not one of auto, native, web"):
        LiveView(sim.model, sim.data, mode="vr")
    with pytest.raises(ValueError, match="not one of auto, native, web"):
        viewer.open_viewer("vr")


class _FakeView:
    """Stands in for LiveView: counts syncs, closes after three."""

    def __init__(self, model: object, data: object, *args: object) -> None:
        self.data = data
        self.syncs = 0
        self.closed = False

    def sync(self) -> bool:
        self.syncs += 1
        return self.syncs < 3

    def close(self) -> None:
        self.closed = True


def test_callback_opens_lazily_and_stops_when_closed(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(viewer, "LiveView", _FakeView)
    cb = viewer.open_viewer("web")
    sim = make_sim()
    assert cb._view is None  # nothing opened before the first cycle
    assert cb(sim) and cb(sim)
    view = cb._view
    assert isinstance(view, _FakeView)
    assert not cb(sim)  # the window was closed
    assert view.closed and not cb(sim) and view.syncs == 3


class _FakeHandle:
    """Stands in for the native viewer's handle: the user closes it after ``open_for`` syncs."""

    def __init__(self, open_for: int) -> None:
        self.syncs = 0
        self.open_for = open_for
        self.closed = False

    def sync(self) -> None:
        self.syncs += 1

    def is_running(self) -> bool:
        return self.syncs < self.open_for

    def close(self) -> None:
        self.closed = True


def test_hold_keeps_the_window_until_the_user_closes_it(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(viewer, "has_display", lambda: True)
    handle = _FakeHandle(open_for=5)
    monkeypatch.setattr(viewer, "_launch_native", lambda model, data: handle)
    monkeypatch.setattr(viewer, "SYNC_HZ", 1000.0)
    cb = viewer.open_viewer("native", speed=0.0)
    sim = make_sim()
    assert cb(sim) and cb.is_open
    cb.hold()  # returns once the (fake) user closed the window
    assert handle.syncs == 5 and not cb.is_open
    cb.close()
    assert handle.closed


def test_hold_without_an_open_view_returns_at_once() -> None:
    cb = viewer.open_viewer("web")
    cb.hold()  # never opened: nothing to wait for
    cb.close()
    cb.hold()
