"""Off-screen MP4 video of a run (MuJoCo's classic renderer, EGL, imageio-ffmpeg).

:class:`VideoRecorder` renders the scene with a camera that tracks the robot's centre of
mass from the front-right diagonal and writes H.264 MP4. Call :meth:`VideoRecorder.capture`
every control cycle: it renders only when the next frame is due (``fps`` in simulated time).

The file is finished by :meth:`VideoRecorder.close` (or leaving its ``with`` block), which
:func:`~eventwalk.experiments.walk.run_walk` calls in a ``finally``: a walk that ends in an
exception or Ctrl-C still leaves a playable MP4 of what was simulated.

Rendering is headless: ``MUJOCO_GL`` defaults to ``egl`` (set here if the user did not set
it; if ``mujoco`` was imported before with the default GLFW backend, the EGL context class is
used for this renderer). Without the EGL libraries :class:`RenderUnavailable` says what to
install.
"""

from __future__ import annotations

import os

_USER_GL = os.environ.get("MUJOCO_GL")
os.environ.setdefault("MUJOCO_GL", "egl")  # effective only if mujoco is not imported yet

from pathlib import Path  # noqa: E402
from typing import Any  # noqa: E402

import mujoco  # noqa: E402

from eventwalk.closing import Closing  # noqa: E402

INSTALL_HINT = "install Debian's libegl1 libegl-mesa0 libgl1-mesa-dri"


class RenderUnavailable(RuntimeError):
    """Off-screen rendering is impossible here (one-line message with the fix)."""


def _use_egl_if_default() -> None:
    """Use EGL unless the user chose a backend, also when mujoco chose GLFW at import."""
    if _USER_GL:
        return
    from mujoco.rendering.classic import gl_context

    if getattr(gl_context, "_MUJOCO_GL", "egl") == "egl":
        return
    try:
        from mujoco.egl import GLContext
    except Exception as e:  # ImportError, OSError (no libEGL), AttributeError
        raise RenderUnavailable(
            f"off-screen rendering unavailable (EGL: {type(e).__name__}: "
            f"{str(e).splitlines()[0] if str(e) else ''}); {INSTALL_HINT}"
        ) from None
    gl_context.GLContext = GLContext


def make_renderer(model: mujoco.MjModel, width: int, height: int) -> mujoco.Renderer:
    """A :class:`mujoco.Renderer`, or :class:`RenderUnavailable` with the fix."""
    _use_egl_if_default()
    try:
        return mujoco.Renderer(model, height=height, width=width)
    except ValueError:
        raise
    except Exception as e:
        msg = " ".join(str(e).split())[:200]
        raise RenderUnavailable(
            f"off-screen rendering unavailable ({type(e).__name__}: {msg}); {INSTALL_HINT}"
        ) from None


def tracking_camera(
    model: mujoco.MjModel,
    body: str = "upper_body",
    distance: float = 3.2,
    azimuth: float = 120.0,
    elevation: float = -12.0,
) -> mujoco.MjvCamera:
    """A camera following ``body``'s subtree centre of mass.

    MuJoCo's ``azimuth`` is the camera's viewing direction in the ground plane: 90 deg looks
    along +y, from the robot's right side (it walks to the right of the image), 120 deg from
    the front-right diagonal; ``elevation`` < 0 looks down.
    """
    cam = mujoco.MjvCamera()
    cam.type = mujoco.mjtCamera.mjCAMERA_TRACKING
    cam.trackbodyid = model.body(body).id
    cam.distance = distance
    cam.azimuth = azimuth
    cam.elevation = elevation
    return cam


class VideoRecorder(Closing):
    """Writes an MP4 of the simulation, one frame per ``1/fps`` of simulated time.

    Args:
        model: the simulator's model.
        path: output ``.mp4`` path (parent directories are created).
        fps: frames per second of simulated time (and of the video).
        width, height: frame size in pixels (at most 1920 x 1080).
        camera: a :class:`mujoco.MjvCamera`; default :func:`tracking_camera`.
        shadows: render shadows (slow in software GL: about 90 instead of 40 ms a frame
            at 640 x 480 on a CPU).
        skybox: render the sky gradient (off: black sky, about 25 ms a frame).
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        path: str | Path,
        fps: int = 30,
        width: int = 640,
        height: int = 480,
        camera: mujoco.MjvCamera | None = None,
        shadows: bool = False,
        skybox: bool = True,
    ) -> None:
        if fps <= 0 or width <= 0 or height <= 0:
            raise ValueError("VideoRecorder: fps, width and height must be positive")
        self.model = model
        self.path = Path(path)
        self.fps = int(fps)
        self.frames = 0
        self._next_t = 0.0
        self._renderer = make_renderer(model, width, height)
        self.camera = camera if camera is not None else tracking_camera(model)
        self._flags = {
            mujoco.mjtRndFlag.mjRND_SHADOW: shadows,
            mujoco.mjtRndFlag.mjRND_SKYBOX: skybox,
            mujoco.mjtRndFlag.mjRND_REFLECTION: False,
        }
        import imageio.v2 as imageio

        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._writer: Any = imageio.get_writer(
                str(self.path),
                format="FFMPEG",
                fps=self.fps,
                codec="libx264",
                quality=7,
                pixelformat="yuv420p",
                macro_block_size=8,
                ffmpeg_log_level="error",
            )
        except BaseException:
            self._renderer.close()  # no writer: free the GL context before raising
            raise
        self._closed = False

    def capture(self, data: mujoco.MjData, force: bool = False) -> bool:
        """Render a frame if one is due at ``data.time`` (or ``force``); True if it did."""
        if self._closed:
            raise RuntimeError("VideoRecorder.capture after close()")
        t = float(data.time)
        if not force and t + 1e-9 < self._next_t:
            return False
        self._renderer.update_scene(data, camera=self.camera)
        flags = self._renderer.scene.flags
        for flag, on in self._flags.items():
            flags[flag] = on
        frame = self._renderer.render()
        self._writer.append_data(frame)
        self.frames += 1
        step = 1.0 / self.fps
        self._next_t = max(self._next_t + step, t + 0.5 * step)
        return True

    def close(self) -> None:
        """Finish the MP4 and free the GL context (idempotent)."""
        if self._closed:
            return
        self._closed = True
        try:
            self._writer.close()
        finally:
            self._renderer.close()
