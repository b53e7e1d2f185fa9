"""The viewing flags of ``walk`` (--view, --rerun, --rerun-spawn) and ``model``'s keyframe."""

from __future__ import annotations

import math
from pathlib import Path

import mujoco
import numpy as np
import pytest

from eventwalk.cli import main
from eventwalk.sim import viewer


@pytest.fixture
def headless(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.setattr(viewer.sys, "platform", "linux")


@pytest.mark.parametrize(
    "argv, needle",
    [
        (["walk", "--view", "native"], "--view native: no display"),
        (["walk", "--view"], "--view auto: no display"),
        (["walk", "--view", "vr"], "--view 'vr' is not one of auto, native, web"),
        (["walk", "--rerun", "x.txt"], "--rerun x.txt: unknown extension '.txt', expected .rrd"),
        (["walk", "--rerun-spawn"], "--rerun-spawn: "),
        (["walk", "--rerun", "/no/such/folder/x.rrd"], "--rerun /no/such/folder/x.rrd"),
    ],
)
def test_view_flags_fail_in_one_line(
    argv: list[str], needle: str, headless: None, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert needle in err and err.count("\n") == 1 and "Traceback" not in err


class _Viewer:
    """Records what the command does with the view."""

    def __init__(self) -> None:
        self.cycles = 0
        self.held = self.closed = False

    def __call__(self, sim: object) -> bool:
        self.cycles += 1
        return True

    @property
    def is_open(self) -> bool:
        return True

    def hold(self) -> None:
        self.held = True

    def close(self) -> None:
        self.closed = True


def test_view_stays_open_after_the_walk(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    fake = _Viewer()
    monkeypatch.setattr(viewer, "open_viewer", lambda mode: fake)
    out = tmp_path / "r.json"
    assert main(["walk", "--steps", "1", "--view", "web", "--json", str(out)]) == 0
    assert fake.cycles > 1000 and fake.held and fake.closed
    assert out.exists()  # the result is written before the view is held
    assert "close the viewer" in capsys.readouterr().err


def test_model_opens_standing(tmp_path: Path) -> None:
    path = tmp_path / "lola.xml"
    assert main(["model", "--out", str(path)]) == 0
    m = mujoco.MjModel.from_xml_path(str(path))
    d = mujoco.MjData(m)
    key = m.key("stand").id
    mujoco.mj_resetDataKeyframe(m, d, key)
    mujoco.mj_forward(m, d)
    z0 = float(d.qpos[2])
    feet = [m.body(f"{s}_foot").id for s in "lr"]
    assert all(abs(d.xpos[f][2] - 0.09) < 0.005 for f in feet)  # ankles over the floor
    for _ in range(int(0.5 / m.opt.timestep)):  # the servos hold the pose for 0.5 s
        mujoco.mj_step(m, d)
    assert abs(float(d.qpos[2]) - z0) < 0.005
    up = d.xmat[m.body("upper_body").id].reshape(3, 3)[:, 2]
    assert math.degrees(math.acos(min(1.0, float(up[2])))) < 1.0
    assert np.isfinite(d.qpos).all()
