"""The benchmark's outputs from made-up runs: the JSON schema, the table, the figure."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import matplotlib
import pytest

from eventwalk.experiments.bench import BenchRuns
from eventwalk.experiments.bench_report import (
    bench_json,
    bench_markdown,
    failure_label,
    write_outputs,
)

MODE_KEYS = ["courses", "succeeded", "rate", "ci95", "falls", "joint_limits",
             "median_max_pitch_deg"]


def _run(family: str, seed: int, mode: str, fell: bool = False, limit: bool = False,
         short: bool = False, pitch: float = 1.0, roll: float | None = None
         ) -> dict[str, Any]:
    return {"family": family, "course_seed": seed, "mode": mode, "difficulty_m": 0.01 * seed,
            "fell": fell, "joint_limit": limit, "success": not (fell or limit or short),
            "failure": "fall" if fell else "joint_limit" if limit else None,
            "steps_completed": 5 if short else 8, "planned_steps": 8,
            "max_abs_pitch_deg": pitch,
            "max_abs_roll_deg": pitch / 2 if roll is None else roll,
            "failure_detail": None, "failure_joint": None}


RUNS = BenchRuns(
    seed=0, n_courses=4, families=("drop", "rough"), modes=("normal", "impact"), paper=False,
    results=(
        _run("drop", 1, "normal", fell=True, pitch=45.0), _run("drop", 1, "impact"),
        _run("drop", 2, "normal", limit=True, fell=True, pitch=44.0), _run("drop", 2, "impact"),
        _run("drop", 3, "normal", limit=True, pitch=3.0), _run("drop", 3, "impact", pitch=2.0),
        _run("drop", 4, "normal", pitch=2.0), _run("drop", 4, "impact", short=True),
        *[_run("rough", s, m) for s in (1, 2, 3, 4) for m in ("normal", "impact")],
    ),
    n_computed=16, n_cached=0,
)


def test_json_schema_and_counts() -> None:
    doc = bench_json(RUNS, 12.5)
    assert list(doc) == ["seed", "courses", "wall_time_s", "paper", "families"]
    assert (doc["seed"], doc["courses"], doc["wall_time_s"], doc["paper"]) == (0, 4, 12.5, False)
    assert list(doc["families"]) == ["drop", "rough"]
    for by_mode in doc["families"].values():
        assert list(by_mode) == ["normal", "impact"]
        for s in by_mode.values():
            assert list(s) == MODE_KEYS
    n = doc["families"]["drop"]["normal"]
    # 1 success of 4; 2 falls (one also at a joint limit: a fall counts first), 1 limit
    assert (n["courses"], n["succeeded"], n["rate"], n["falls"], n["joint_limits"]) == (
        4, 1, 0.25, 2, 1)
    assert n["ci95"] == pytest.approx([0.0456, 0.6994], abs=1e-4)
    assert n["median_max_pitch_deg"] == pytest.approx(23.5)
    i = doc["families"]["drop"]["impact"]
    assert (i["succeeded"], i["falls"], i["joint_limits"]) == (3, 0, 0)  # one cut short
    assert doc["families"]["rough"]["impact"]["rate"] == 1.0
    json.dumps(doc)  # serialisable


def test_markdown_table_and_failed_courses() -> None:
    md = bench_markdown(RUNS, 12.5, "eventwalk bench --courses 4", "bench.png")
    assert "| drop | normal | 1/4 (25 %) | 5-70 % | 2 | 1 | 23.50 | 11.75 |" in md
    assert "- drop, normal: 1 (1.0 cm, fall), 2 (2.0 cm, fall), 3 (3.0 cm, joint_limit)" in md
    assert "- drop, impact: 4 (4.0 cm, steps)" in md
    assert "rough, normal:" not in md
    assert "CPU time" not in md  # no run records it
    timed = BenchRuns(**{**RUNS.__dict__, "results": tuple(dict(r, cpu_time_s=3.0)
                                                         for r in RUNS.results)})
    assert ("CPU time of the runs (of 16 that record it): 48 s, 3.00 s per run; on 2 idle "
            "cores the 16 runs take about 0.4 min.") in bench_markdown(timed, 1.0, "c", "b.png")


def test_a_fall_is_sideways_when_its_roll_exceeds_its_pitch() -> None:
    assert failure_label(_run("drop", 1, "normal", fell=True, pitch=45.0, roll=12.0)) == "fall"
    assert failure_label(_run("drop", 1, "normal", fell=True, pitch=12.0, roll=45.0)) == (
        "fall sideways")
    assert failure_label(_run("drop", 1, "normal", fell=True, pitch=20.0, roll=20.0)) == "fall"
    assert failure_label(_run("drop", 1, "normal", limit=True, pitch=1.0, roll=9.0)) == (
        "joint_limit")  # only a fall has a direction
    assert failure_label(_run("drop", 1, "normal", short=True)) == "steps"
    sideways = BenchRuns(**{**RUNS.__dict__, "results": (
        _run("drop", 1, "normal", fell=True, pitch=10.0, roll=44.0), *RUNS.results[1:])})
    md = bench_markdown(sideways, 1.0, "c", "b.png")
    assert "- drop, normal: 1 (1.0 cm, fall sideways), 2 (2.0 cm, fall)," in md


def test_outputs_and_the_backend_is_left_alone(tmp_path: Path) -> None:
    backend = matplotlib.get_backend()
    doc = write_outputs(RUNS, tmp_path / "out", 3.0, "cmd")
    assert matplotlib.get_backend() == backend
    out = tmp_path / "out"
    assert json.loads((out / "bench.json").read_text()) == doc
    assert (out / "bench.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    rows = (out / "bench_runs.csv").read_text().splitlines()
    assert len(rows) == 17 and rows[0].startswith("family,course_seed,mode,difficulty_m")
