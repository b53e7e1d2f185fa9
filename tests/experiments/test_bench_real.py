"""Real benchmark runs: export and replay give the bench's own result; a kill resumes.

Two ``step-up`` courses in ``normal`` mode (both fall within a few seconds of walking),
in-process, are the reference.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
from sweep_fakes import stored_rows, wait_for_a_row

from eventwalk import cli
from eventwalk.experiments.bench import BenchItem, BenchRuns, bench_run, run_bench
from eventwalk.experiments.store import RunStore

FAMILY, COURSES, MODE = "step-up", 2, "normal"
TIMING = ("wall_time_s", "realtime_factor", "cpu_time_s")


@pytest.fixture(scope="module")
def reference(tmp_path_factory: pytest.TempPathFactory) -> BenchRuns:
    db = tmp_path_factory.mktemp("bench") / "ref.sqlite"
    with RunStore(db) as store:
        return run_bench([FAMILY], COURSES, [MODE], 0, store=store)


def _untimed(r: dict[str, Any]) -> str:
    """The result without its timing, as canonical JSON (NaN compares equal to NaN)."""
    return json.dumps({k: v for k, v in r.items() if k not in TIMING}, sort_keys=True)


def test_reference_runs(reference: BenchRuns) -> None:
    assert reference.n_computed == COURSES
    for r in reference.results:
        assert r["family"] == FAMILY and r["mode"] == MODE
        assert r["success"] == (not r["fell"] and not r["joint_limit"]
                                and r["steps_completed"] == r["planned_steps"])
    # the same item twice: the same walk
    again = bench_run(BenchItem(FAMILY, 1, MODE))
    assert _untimed(again) == _untimed(reference.results[1])


def test_export_and_walk_replay_the_course(
    reference: BenchRuns, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "course.toml"
    assert cli.main(["bench", "--export", FAMILY, "0", str(path)]) == 0
    js = tmp_path / "walk.json"
    assert cli.main(["walk", "--terrain", str(path), "--mode", MODE, "--json", str(js)]) == 0
    capsys.readouterr()
    walk = json.loads(js.read_text())
    ref = reference.results[0]
    for k in ("fell", "joint_limit", "steps_completed", "max_abs_pitch_deg",
              "max_abs_roll_deg", "distance_m", "sim_time_s", "events", "seed", "terrain"):
        assert walk[k] == ref[k], k




def test_killed_bench_resumes(reference: BenchRuns, tmp_path: Path) -> None:
    db, js = tmp_path / "b.sqlite", tmp_path / "b.json"
    argv = [sys.executable, "-m", "eventwalk.cli", "bench", "--family", FAMILY, "--courses",
            str(COURSES), "--mode", MODE, "--workers", "1", "--db", str(db), "--out",
            str(tmp_path / "out"), "--json", str(js)]
    proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            start_new_session=True)
    try:
        wait_for_a_row(proc, db, 90, 0.02)
        os.killpg(proc.pid, signal.SIGKILL)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
    assert proc.returncode == -signal.SIGKILL and stored_rows(db)[0] == 1
    done = subprocess.run(argv, capture_output=True, text=True, timeout=120, check=True)
    assert "1 runs computed, 1 from the store" in done.stdout
    assert stored_rows(db) == (COURSES, COURSES)
    doc = json.loads(js.read_text())
    s = doc["families"][FAMILY][MODE]
    ok = sum(r["success"] for r in reference.results)
    assert (s["courses"], s["succeeded"]) == (COURSES, ok)
    assert s["falls"] == sum(r["fell"] for r in reference.results)
    with RunStore(db) as store:
        resumed = run_bench([FAMILY], COURSES, [MODE], 0, store=store)
    assert resumed.n_computed == 0
    assert [_untimed(r) for r in resumed.results] == [_untimed(r) for r in reference.results]
