"""Watching a simulation live (``--view``): MuJoCo's native viewer or its browser viewer.

Two viewers of MuJoCo 4.x are supported:

* ``native``: :func:`mujoco.viewer.launch_passive`, a desktop window (needs a display:
  ``DISPLAY`` or ``WAYLAND_DISPLAY`` on Linux).
* ``web``: MuJoCo Studio's ``WebViewer`` (:mod:`mujoco.studio.launch_web`), headless on this
  machine; it serves the scene over HTTP (first free port from 8080, printed on start) and
  the browser renders it. It listens on every network interface (MuJoCo Studio's choice)
  and has no authentication: use it on a trusted network or a firewalled machine through
  ``ssh -L 8080:localhost:8080``.

After the walk :meth:`SimViewer.hold` keeps the view on the last state until the user
closes the window (web: stops with Ctrl-C).

``auto`` picks ``native`` when a display exists and otherwise raises
:class:`ViewerUnavailable` with a one-line hint (``web`` mode, or an MP4 via
:class:`eventwalk.sim.render.VideoRecorder`).

Usage in a loop::

    with LiveView(sim.model, sim.data, mode="auto", speed=1.0) as view:
        while view.sync():       # paces to `speed` x real time, False once closed
            ...one control cycle...

or, as a per-cycle callback that opens the view at its first call (``--view [MODE]``)::

    viewer = open_viewer(mode)   # raises ViewerUnavailable at once if there is no display
    ...
    viewer(sim)                  # every control cycle; False once the window is closed
    viewer.hold()                # after the walk: show its last state until closed
    viewer.close()
"""

from __future__ import annotations

import os
import sys
import time
from typing import TYPE_CHECKING, Any

import mujoco

from eventwalk.closing import Closing

if TYPE_CHECKING:
    from eventwalk.sim.simulator import Simulator

VIEW_MODES = ("auto", "native", "web")
SYNC_HZ = 60.0


class ViewerUnavailable(RuntimeError):
    """No viewer can be opened here (one-line message with the alternatives)."""


def has_display() -> bool:
    """Whether a desktop window can be opened (on Linux: DISPLAY or WAYLAND_DISPLAY set)."""
    if sys.platform.startswith("linux"):
        return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))
    return True


def _launch_native(model: mujoco.MjModel, data: mujoco.MjData) -> Any:
    import mujoco.viewer

    try:
        return mujoco.viewer.launch_passive(model, data)
    except Exception as e:
        msg = " ".join(str(e).split())[:200]
        raise ViewerUnavailable(
            f"the native viewer failed ({type(e).__name__}: {msg}); try the browser viewer "
            "(web mode) or record a video"
        ) from None


def _launch_web(port: int, title: str) -> Any:
    try:
        from mujoco.studio import launch_web, viewer_protocol
    except Exception as e:
        raise ViewerUnavailable(
            f"MuJoCo Studio's web viewer is not installed ({type(e).__name__}: {e}); "
            "install the mujoco-studio package or record a video"
        ) from None
    config = viewer_protocol.ViewerConfig(title=title, gfx="web", http_port=port)
    return launch_web.launch(config)


class LiveView(Closing):
    """A live view of a running simulation, paced to ``speed`` times real time.

    Args:
        model, data: the simulator's model and data (read only by the viewer).
        mode: ``auto``, ``native`` or ``web`` (module docstring).
        speed: simulated seconds per wall-clock second (0 or less: no pacing).
        port: HTTP port of the web viewer (0: first free port from 8080).
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        mode: str = "auto",
        speed: float = 1.0,
        port: int = 0,
        title: str = "eventwalk",
    ) -> None:
        if mode not in VIEW_MODES:
            raise ValueError(f"view mode {mode!r} is not one of {', '.join(VIEW_MODES)}")
        if mode == "auto":
            if not has_display():
                raise ViewerUnavailable(
                    "no display (DISPLAY/WAYLAND_DISPLAY unset): use the browser viewer "
                    "(view mode 'web', then open the printed URL) or record an MP4 video"
                )
            mode = "native"
        if mode == "native" and not has_display():
            raise ViewerUnavailable(
                "the native viewer needs a display (DISPLAY/WAYLAND_DISPLAY unset); "
                "use view mode 'web' or record an MP4 video"
            )
        self.mode = mode
        self.model = model
        self.data = data
        self.speed = speed
        self._handle = _launch_native(model, data) if mode == "native" else _launch_web(port, title)
        self._running = True
        self._wall0 = time.perf_counter()
        self._t0 = float(data.time)
        self._last_sync = -1.0
        self._sync_now()

    def _sync_now(self) -> None:
        if self.mode == "native":
            self._handle.sync()
            self._running = bool(self._handle.is_running())
        else:
            model, data = self._handle.sync(self.model, self.data)
            self._running = bool(self._handle.is_running())
            if model is not self.model:
                # the viewer loaded another model: stop following this simulation
                self._running = False
            del data
        self._last_sync = time.perf_counter()

    def sync(self) -> bool:
        """Pace to real time and refresh the view (at most 60 Hz); False once it is closed."""
        if not self._running:
            return False
        now = time.perf_counter()
        if self.speed > 0.0:
            due = self._wall0 + (float(self.data.time) - self._t0) / self.speed
            if due > now:
                time.sleep(due - now)
                now = time.perf_counter()
        if now - self._last_sync >= 1.0 / SYNC_HZ:
            self._sync_now()
        return self._running

    @property
    def running(self) -> bool:
        return self._running

    def wait_closed(self) -> None:
        """Keep showing the current state (no pacing, at most 60 Hz) until the window is
        closed or the web viewer stops; Ctrl-C ends the wait too."""
        try:
            while self._running:
                time.sleep(1.0 / SYNC_HZ)
                self._sync_now()
        except KeyboardInterrupt:
            pass

    def close(self) -> None:
        """Close the window or stop the web server (idempotent)."""
        if self._handle is not None:
            handle, self._handle = self._handle, None
            self._running = False
            handle.close()


class SimViewer:
    """A per-cycle viewer callback: ``viewer(sim)`` shows ``sim`` (opened at the first call).

    Once the window is closed (or the web viewer stops) the calls do nothing and return
    False; the simulation goes on.
    """

    def __init__(self, mode: str = "auto", speed: float = 1.0, port: int = 0) -> None:
        if mode not in VIEW_MODES:
            raise ValueError(f"view mode {mode!r} is not one of {', '.join(VIEW_MODES)}")
        if mode in ("auto", "native") and not has_display():
            raise ViewerUnavailable(
                "no display (DISPLAY/WAYLAND_DISPLAY unset): use the browser viewer "
                "(view mode 'web', --view web, then open the printed URL) or record a video"
            )
        self.mode = mode
        self.speed = speed
        self.port = port
        self._view: LiveView | None = None
        self._closed = False

    def __call__(self, sim: Simulator) -> bool:
        if self._closed:
            return False
        if self._view is None or self._view.data is not sim.data:
            if self._view is not None:
                self._view.close()
            self._view = LiveView(sim.model, sim.data, self.mode, self.speed, self.port)
        if not self._view.sync():
            self.close()
            return False
        return True

    @property
    def is_open(self) -> bool:
        """A view was opened and the user has not closed it."""
        return not self._closed and self._view is not None and self._view.running

    def hold(self) -> None:
        """After the walk: keep the view open on its last state until the user closes it
        (returns at once if it was never opened or is already closed)."""
        if self._view is not None and not self._closed:
            self._view.wait_closed()

    def close(self) -> None:
        """Close the view (idempotent)."""
        self._closed = True
        if self._view is not None:
            self._view.close()
            self._view = None


def open_viewer(mode: str = "auto", speed: float = 1.0, port: int = 0) -> SimViewer:
    """The ``--view`` callback (see :class:`SimViewer`); :class:`ViewerUnavailable` at once
    when ``mode`` is ``auto`` or ``native`` and there is no display."""
    return SimViewer(mode, speed, port)
