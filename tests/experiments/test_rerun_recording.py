"""A walk's Rerun recording: written by ``walk --rerun``, read back with Rerun's own reader
(skipped where the ``rerun`` extra is not installed)."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest

from eventwalk.experiments.rerun_layout import series_entity, series_groups
from eventwalk.experiments.walk_log import LOG_COLUMNS
from eventwalk.robot.params import JOINT_NAMES


def test_every_log_column_has_one_series() -> None:
    groups = series_groups()
    flat = [c for cols in groups.values() for c in cols]
    assert sorted(flat) == sorted(LOG_COLUMNS[1:])
    assert series_entity("q_des_l_knee") == series_entity("q_l_knee") == "series/joints/l_knee"
    assert series_entity("tau_r_toe") == "series/torque"
    assert series_entity("zmp_ref_x") == "series/zmp" and series_entity("event") == "series/state"


@pytest.fixture(scope="module")
def recording(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    pytest.importorskip("rerun")
    from eventwalk.cli import main

    d = tmp_path_factory.mktemp("rerun")
    rrd, log = d / "walk.rrd", d / "walk.csv"
    argv = ["walk", "--steps", "1", "--terrain", "platform", "--height", "0.02",
            "--mode", "impact+glide", "--rerun", str(rrd), "--log", str(log)]
    assert main(argv) == 0
    return rrd, log


def _chunks(rrd: Path) -> dict[str, list]:
    from rerun.chunk import RrdReader

    reader = RrdReader(rrd)
    assert [r.application_id for r in reader.recordings()] == ["eventwalk"]
    out: dict[str, list] = {}
    for c in reader.stream().to_chunks():
        out.setdefault(c.entity_path, []).append(c.to_record_batch())
    return out


def test_recording_reads_back_with_the_robot_and_the_series(
    recording: tuple[Path, Path],
) -> None:
    rrd, log_path = recording
    from rerun.chunk import RrdReader

    chunks = _chunks(rrd)
    kinds = set(RrdReader(rrd).store().schema().archetypes())
    for a in ("Boxes3D", "Capsules3D", "Cylinders3D", "Ellipsoids3D", "Transform3D",
              "Points3D", "LineStrips3D", "Scalars", "TextLog"):
        assert f"rerun.archetypes.{a}" in kinds, a
    paths = set(chunks)
    for body in ("upper_body", "l_thigh", "r_shank", "l_foot", "head"):
        assert f"/world/robot/{body}" in paths
    for p in ("/world/terrain/ground", "/world/terrain/terrain_0", "/world/footholds/planned",
              "/world/footholds/touchdown", "/world/zmp/reference/now", "/world/zmp/measured/path",
              "/world/cog/reference/now", "/world/cog/estimate/path", "/series/zmp",
              "/series/torque", "/events/touchdown", "/series/joints/l_knee"):
        assert p in paths, p
    with open(log_path, newline="") as f:
        rows = list(csv.DictReader(f))
    # the body poses at 50 Hz over the walk, on the sim_time timeline
    poses = sum(b.num_rows for b in chunks["/world/robot/upper_body"]
                if "sim_time" in b.schema.names)
    t_end = float(rows[-1]["t"])
    assert abs(poses - t_end * 50) <= 2
    # the ZMP series holds the log's numbers, cycle by cycle
    zmp = [b for b in chunks["/series/zmp"] if "Scalars:scalars" in b.schema.names]
    values = np.array([v for b in zmp for v in b.column("Scalars:scalars").to_pylist()])
    assert values.shape == (len(rows), 4)
    zx = np.array([float(r["zmp_ref_x"]) for r in rows])
    assert np.allclose(values[:, 0], zx, rtol=1e-5, atol=1e-6)
    joints = next(b for b in chunks["/series/joints/l_knee"] if "Scalars:scalars" in b.schema.names)
    assert len(joints.column("Scalars:scalars")[0]) == 2  # q_des and q
    torques = next(b for b in chunks["/series/torque"] if "Scalars:scalars" in b.schema.names)
    assert len(torques.column("Scalars:scalars")[0]) == len(JOINT_NAMES)


def test_recording_file_is_complete(recording: tuple[Path, Path]) -> None:
    from rerun.chunk import RrdReader

    rrd, _ = recording
    store = RrdReader(rrd).store()  # reads the footer's manifest: a complete, closed file
    assert "/world/robot/upper_body" in store.summary()


def test_spawn_streams_to_a_viewer_and_the_file(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    rr = pytest.importorskip("rerun")
    from eventwalk.config import RunConfig
    from eventwalk.experiments.rerun_recording import RerunRecorder
    from eventwalk.robot.model import compile_model

    calls: dict[str, object] = {}
    monkeypatch.setattr(rr.RecordingStream, "spawn",
                        lambda self, **kw: calls.setdefault("spawn", kw))
    monkeypatch.setattr(rr.RecordingStream, "set_sinks",
                        lambda self, *sinks, **kw: calls.setdefault("sinks", sinks))
    cfg = RunConfig()
    with RerunRecorder(compile_model(cfg.robot), cfg.robot, path=tmp_path / "x.rrd",
                       spawn=True):
        pass
    assert calls["spawn"] == {"connect": False}
    kinds = sorted(type(s).__name__ for s in calls["sinks"])  # type: ignore[attr-defined]
    assert kinds == ["FileSink", "GrpcSink"]
    with pytest.raises(ValueError, match="path, spawn"):
        RerunRecorder(compile_model(cfg.robot), cfg.robot)
