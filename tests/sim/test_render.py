"""Off-screen MP4 video (skipped where no off-screen GL is available)."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pytest
from conftest import make_sim

from eventwalk.sim import render
from eventwalk.sim.render import INSTALL_HINT, RenderUnavailable, VideoRecorder
from eventwalk.sim.simulator import Simulator


def _recorder(tmp_path: Path, **kw: int) -> tuple[VideoRecorder, Simulator]:
    sim = make_sim()
    try:
        rec = VideoRecorder(sim.model, tmp_path / "out" / "run.mp4", **kw)
    except RenderUnavailable as e:
        pytest.skip(str(e))
    return rec, sim


def test_video_has_one_frame_per_period(tmp_path: Path) -> None:
    rec, sim = _recorder(tmp_path, fps=30, width=320, height=240)
    with rec:
        for _ in range(190):  # 0.19 s
            sim.step()
            rec.capture(sim.data)
    assert rec.frames == 6  # at the first cycle (1 ms), then at 1/30 ... 5/30 s
    import imageio.v2 as imageio

    reader = imageio.get_reader(str(tmp_path / "out" / "run.mp4"))
    frames = [reader.get_data(i) for i in range(6)]
    with pytest.raises(IndexError):
        reader.get_data(6)  # no more frames
    assert len(frames) == 6
    assert frames[0].shape == (240, 320, 3)
    assert frames[-1].std() > 10.0  # a picture, not a blank frame
    with pytest.raises(RuntimeError, match="after close"):
        rec.capture(sim.data)


def test_forced_capture_and_camera(tmp_path: Path) -> None:
    rec, sim = _recorder(tmp_path, width=160, height=120)
    with rec:
        assert rec.capture(sim.data, force=True)
        assert rec.capture(sim.data, force=True)
        assert not rec.capture(sim.data)
    assert rec.frames == 2
    assert rec.camera.type == mujoco.mjtCamera.mjCAMERA_TRACKING
    assert rec.camera.trackbodyid == sim.model.body("upper_body").id


def test_render_unavailable_is_one_clear_line(monkeypatch: pytest.MonkeyPatch) -> None:
    def broken(*args: object, **kw: object) -> None:
        raise RuntimeError("eglInitialize failed\nsecond line")

    monkeypatch.setattr(mujoco, "Renderer", broken)
    sim = make_sim()
    with pytest.raises(RenderUnavailable) as info:
        render.make_renderer(sim.model, 64, 48)
    msg = str(info.value)
    assert "\n" not in msg and INSTALL_HINT in msg and "eglInitialize failed" in msg
    assert "libegl1 libegl-mesa0 libgl1-mesa-dri" in msg


def test_bad_arguments(tmp_path: Path) -> None:
    sim = make_sim()
    with pytest.raises(ValueError, match="positive"):
        VideoRecorder(sim.model, tmp_path / "x.mp4", fps=0)
    assert np.isfinite(sim.time)


def test_an_interrupted_walk_leaves_a_playable_video(tmp_path: Path) -> None:
    from eventwalk.config import RunConfig
    from eventwalk.experiments.walk import run_walk
    from eventwalk.sim.terrain import flat

    cycles = []

    def interrupt(sim: Simulator) -> None:
        cycles.append(sim.time)
        if len(cycles) == 200:
            raise KeyboardInterrupt

    path = tmp_path / "walk.mp4"
    try:
        with pytest.raises(KeyboardInterrupt):
            run_walk(RunConfig(), flat(), video_path=path, observers=[interrupt])
    except RenderUnavailable as e:
        pytest.skip(str(e))
    import imageio.v2 as imageio

    reader = imageio.get_reader(str(path))
    assert reader.count_frames() == 7  # 0.2 s at 30 fps: the first cycle, then 6 more
