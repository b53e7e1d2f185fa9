"""``eventwalk bench``: flag errors, --export, the JSON file, and ``walk`` on a course file.

Runs here are fake (``bench_run`` patched, ``--workers 1`` so it runs in-process); real
runs are in ``tests/experiments/test_bench_real.py``.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from eventwalk import cli
from eventwalk.courses import generate
from eventwalk.experiments import bench
from eventwalk.experiments.bench import BenchItem
from eventwalk.sim.terrain_file import load_toml


def run_cli(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    code = cli.main(argv)
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["--family", "stairs"], "--family 'stairs' is not one of drop, step-up"),
        (["--mode", "fast"], "--mode 'fast' is not one of normal, impact, impact+glide"),
        (["--family", "drop", "drop"], "--family and --mode take each value once"),
        (["--courses", "0"], "--courses 0 is out of range [1, 10000]"),
        (["--courses", "10001"], "--courses 10001 is out of range [1, 10000]"),
        (["--seed", "-1"], "--seed -1 is out of range [0, 1000000000]"),
        (["--workers", "0"], "--workers 0 is out of range [1, 256]"),
        (["--executor", "slurm"], "--executor 'slurm' is not one of local, ray"),
        (["--address", "x:1"], "--address applies to --executor ray only"),
        (["--courses", "x"], "argument --courses: invalid int value: 'x'"),
        (["--export", "drop", "x", "a.toml"], "--export SEED must be an integer >= 0"),
        (["--export", "drop", "-3", "a.toml"], "--export SEED -3 is out of range"),
        (["--export", "drop", str(2**63), "a.toml"], "is out of range [0, 2**63)"),
        (["--export", "ramp", "1", "a.toml"], "--export FAMILY 'ramp' is not one of drop"),
        (["--export", "drop", "1", "a.txt"], "--export PATH a.txt must end in .toml"),
        (["--export", "drop", "1", "/no/such/dir/a.toml"], "folder /no/such/dir does not exist"),
    ],
)
def test_bad_flags_are_one_line_errors(
    argv: list[str], needle: str, capsys: pytest.CaptureFixture[str]
) -> None:
    code, out, err = run_cli(["bench", *argv], capsys)
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and needle in err, err


def test_out_or_db_of_the_wrong_kind(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    f = tmp_path / "file"
    f.write_text("x")
    code, _, err = run_cli(["bench", "--out", str(f)], capsys)
    assert code == 2 and "--out" in err and "is a file, expected a folder" in err
    code, _, err = run_cli(["bench", "--db", str(tmp_path)], capsys)
    assert code == 2 and "is a folder, expected a file" in err
    j = tmp_path / "b.json"
    j.write_text("{}")
    code, _, err = run_cli(["bench", "--db", str(j), "--json", str(j)], capsys)
    assert code == 2 and "--json" in err and "--db" in err and err.count("\n") == 1
    assert j.read_text() == "{}"  # never overwritten


def test_export_writes_the_course_and_never_overwrites(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    path = tmp_path / "c.toml"
    code, out, _ = run_cli(["bench", "--export", "split", "17", str(path)], capsys)
    assert code == 0 and f"eventwalk walk --terrain {path} --mode MODE" in out
    assert load_toml(path) == generate("split", 17)
    text = path.read_text()
    code, _, err = run_cli(["bench", "--export", "drop", "1", str(path)], capsys)
    assert code == 2 and "exists (never overwritten)" in err
    assert path.read_text() == text


def test_walk_rejects_gait_flags_with_a_course_file(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    path = tmp_path / "c.toml"
    run_cli(["bench", "--export", "drop", "2", str(path)], capsys)
    for flag, value in (("--seed", "4"), ("--steps", "3"), ("--step-length", "0.25")):
        code, _, err = run_cli(["walk", "--terrain", str(path), flag, value], capsys)
        assert code == 2 and f"{flag} does not apply to {path}" in err


def _fake_run(item: BenchItem, paper: bool = False) -> dict[str, Any]:
    t = generate(item.family, item.course_seed)
    assert t.course is not None
    ok = item.mode != "normal"
    return {"family": item.family, "course_seed": item.course_seed, "mode": item.mode,
            "difficulty_m": t.course.difficulty_m, "height_m": t.course.difficulty_m,
            "fell": not ok, "joint_limit": False, "success": ok, "failure": None,
            "steps_completed": 3, "planned_steps": 3, "max_abs_pitch_deg": 2.0,
            "max_abs_roll_deg": 1.0, "failure_detail": None, "failure_joint": None}


def test_json_file_and_rerun_from_the_store(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    monkeypatch.setattr(bench, "bench_run", _fake_run)
    js = tmp_path / "b.json"
    argv = ["bench", "--family", "drop", "rough", "--courses", "3", "--mode", "normal",
            "impact", "--workers", "1", "--out", str(tmp_path / "o"), "--json", str(js),
            "--paper"]
    code, out, _ = run_cli(argv, capsys)
    assert code == 0 and "12 runs computed, 0 from the store" in out
    doc = json.loads(js.read_text())
    assert list(doc) == ["seed", "courses", "wall_time_s", "paper", "families"]
    assert doc["paper"] is True and doc["courses"] == 3
    assert doc["families"]["rough"]["impact"]["succeeded"] == 3
    assert doc["families"]["drop"]["normal"]["falls"] == 3
    assert json.loads((tmp_path / "o" / "bench.json").read_text()) == doc
    assert (tmp_path / "o" / "bench.sqlite").exists()
    code, out, _ = run_cli(argv, capsys)
    assert code == 0 and "0 runs computed, 12 from the store" in out


def test_paper_flag_of_sweep_and_walk_turns_the_listed_switches_off(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    from eventwalk import paper
    from eventwalk.experiments import scenarios

    monkeypatch.setattr(paper, "BEYOND_PAPER", ("events.glide_lateral",))
    bases: list[Any] = []

    def run_fn_factory(base: Any = None, seed: int = 0) -> Any:
        bases.append(base)
        return lambda mode, height: {"fell": True, "joint_limit": False, "height_m": height,
                                     "failure_joint": None, "max_abs_pitch_deg": 1.0}

    monkeypatch.setattr(scenarios, "platform_run_fn", run_fn_factory)
    argv = ["sweep", "--mode", "normal", "--stop", "0.01", "--workers", "1", "--out",
            str(tmp_path)]
    assert run_cli(argv, capsys)[0] == 0
    assert run_cli([*argv, "--paper"], capsys)[0] == 0
    assert bases[0].events.glide_lateral is True and bases[1].events.glide_lateral is False

    from eventwalk.experiments import walk as walk_module

    class Stop(Exception):
        pass

    seen: list[Any] = []

    def fake_run_walk(cfg: Any, *a: Any, **kw: Any) -> Any:
        seen.append(cfg)
        raise Stop

    monkeypatch.setattr(walk_module, "run_walk", fake_run_walk)
    for extra in ([], ["--paper"]):
        assert cli.main(["walk", *extra]) == 3  # the walk "failed": Stop
    capsys.readouterr()
    assert seen[0].events.glide_lateral is True and seen[1].events.glide_lateral is False
