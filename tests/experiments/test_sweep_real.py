"""Real-run sweeps: :func:`sweep_heights` with :func:`platform_run` and a short walk.

The short walk (3 steps, the drop step at x = 1.05 is the last full one, 0.2 s standing)
keeps each run around 2 s of CPU. Heights 0, 5 and 10 cm.
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path
from typing import Any

import pytest
from sweep_fakes import stored_rows, wait_for_a_row

import eventwalk
from eventwalk.config import RunConfig
from eventwalk.experiments import scenarios
from eventwalk.experiments.executors import make_executor
from eventwalk.experiments.scenarios import (
    MIN_GROUND_STEPS,
    MIN_STAND_TIME,
    PLATFORM_CONFIG,
    SOURCE_DIGEST,
    RunSpec,
    drop_step,
    ground_steps_after_drop,
    logged_run,
    planned_footholds,
    platform_key,
    platform_key_fn,
    platform_run_fn,
    sweep_result,
)
from eventwalk.experiments.store import RunStore
from eventwalk.experiments.sweep import SweepResult, sweep_heights
from eventwalk.experiments.walk import LOG_COLUMNS
from eventwalk.sim.terrain import DEFAULT_EDGE, SOLE_BACK, SOLE_FRONT, platform

SRC = Path(__file__).resolve().parents[2] / "src"
GRID = (0.0, 0.05, 0.1)  # start, increment, stop
SHORT_SRC = (
    "PLATFORM_CONFIG.replace(gait=dataclasses.replace(PLATFORM_CONFIG.gait, n_steps=3, "
    "stand_time=0.2))"
)
SHORT: RunConfig = eval(SHORT_SRC)  # the same expression runs in the subprocess below

# -- the protocol (no simulation) -----------------------------------------------------------


def test_protocol_walks_six_steps_at_ground_level_and_stands() -> None:
    fh = planned_footholds(PLATFORM_CONFIG)
    k = drop_step(PLATFORM_CONFIG)
    assert k == 3
    x = [float(f.pos[0]) for f in fh]
    assert x[:5] == pytest.approx([0.15, 0.45, 0.75, 1.05, 1.35])
    assert x[k - 1] + SOLE_FRONT < DEFAULT_EDGE < x[k] - SOLE_BACK  # a clean drop
    assert ground_steps_after_drop(PLATFORM_CONFIG) >= MIN_GROUND_STEPS
    assert all(xi > DEFAULT_EDGE + SOLE_BACK for xi in x[k:])
    assert PLATFORM_CONFIG.gait.stand_time >= MIN_STAND_TIME
    assert ground_steps_after_drop(SHORT) == 0


def test_key_names_everything_that_determines_a_run(monkeypatch: pytest.MonkeyPatch) -> None:
    k = platform_key("impact", 0.034)
    assert "mode=impact" in k and "height_m=0.034000" in k
    assert f"terrain={platform(0.034).digest()}" in k
    assert f"config={PLATFORM_CONFIG.replace(mode='impact').digest()}" in k
    assert "seed=0" in k and f"eventwalk={eventwalk.__version__}+src.{SOURCE_DIGEST}|" in k
    others = {
        platform_key("normal", 0.034), platform_key("impact", 0.035),
        platform_key("impact", 0.034, seed=1), platform_key("impact", 0.034, base=SHORT),
    }
    assert k not in others and len(others) == 4
    monkeypatch.setattr(eventwalk, "__version__", "9.9.9")
    assert platform_key("impact", 0.034) != k
    monkeypatch.undo()
    monkeypatch.setattr(scenarios, "SOURCE_DIGEST", "0" * 12)  # an edited controller
    assert platform_key("impact", 0.034) != k
    assert platform_key_fn(SHORT, 2)("normal", 0.01) == platform_key(
        "normal", 0.01, base=SHORT, seed=2)


# -- real runs ------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def reference(tmp_path_factory: pytest.TempPathFactory) -> tuple[SweepResult, Path]:
    """The short sweep, in-process, into a fresh store."""
    db = tmp_path_factory.mktemp("ref") / "ref.sqlite"
    with RunStore(db) as store:
        res = sweep_heights(platform_run_fn(SHORT), "normal", *GRID, store=store,
                            key_fn=platform_key_fn(SHORT))
    return res, db


def test_real_sweep(reference: tuple[SweepResult, Path]) -> None:
    res, db = reference
    hs = [r["height_m"] for r in res.runs]
    assert hs == [0.0, 0.05, 0.1][: len(hs)] and len(hs) >= 2
    assert res.n_computed == len(hs)
    first = res.runs[0]
    assert first["fell"] is False and first["joint_limit"] is False  # flat ground
    # the height reaches the terrain: a drop tilts the robot more than flat walking
    assert res.runs[-1]["max_abs_pitch_deg"] > first["max_abs_pitch_deg"] + 0.5
    fails = [i for i, r in enumerate(res.runs) if r["fell"] or r["joint_limit"]]
    if fails:  # the protocol: the answer is the height before the first failure
        assert fails == [len(hs) - 1]
        assert res.max_height_m == (hs[-2] if len(hs) > 1 else None)
        assert res.failure == ("fall" if res.runs[-1]["fell"] else "joint_limit")
    else:
        assert res.failure == "stop" and res.max_height_m == 0.1
    with RunStore(db) as store:
        stored = store.get(platform_key("normal", hs[-1], base=SHORT))
        assert stored is not None
        assert stored["height_m"] == hs[-1] and stored["mode"] == "normal"
        assert stored["failure"] in (None, "fall", "joint_limit")
        assert "failure_detail" in stored and stored["terrain"] in ("flat", "platform")
        again = sweep_heights(platform_run_fn(SHORT), "normal", *GRID, store=store,
                              key_fn=platform_key_fn(SHORT))
    assert again.n_computed == 0 and again.runs == res.runs


def test_a_logged_walk_gives_the_stored_result(reference: tuple[SweepResult, Path]) -> None:
    """The figure walks seed the store: their results must be the sweep's for that walk."""
    _, db = reference
    run = logged_run(RunSpec("platform", "normal", 0.05), base=SHORT)
    assert run.ok and run.log is not None and run.result is not None
    assert run.log.shape[1] == len(LOG_COLUMNS) and run.log.shape[0] > 1000
    assert math.isfinite(run.result["zmp_rms_x_m"])
    with RunStore(db) as store:
        stored = store.get(platform_key("normal", 0.05, base=SHORT))
    assert stored is not None
    timing = ("wall_time_s", "realtime_factor")
    mine = json.loads(json.dumps(sweep_result(run.result)))  # as the store keeps it
    assert set(mine) == set(stored)
    assert _same_with_nan(mine, stored, timing)
    assert math.isnan(stored["zmp_rms_x_m"])  # platform_run keeps no log


def _same_with_nan(a: dict[str, Any], b: dict[str, Any], skip: tuple[str, ...]) -> bool:
    keys = (set(a) | set(b)) - set(skip)
    for k in keys:
        x, y = a.get(k), b.get(k)
        if isinstance(x, float) and isinstance(y, float) and math.isnan(x) and math.isnan(y):
            continue
        if x != y:
            return False
    return True


SCRIPT = """
import dataclasses, json, sys
sys.path.insert(0, {src!r})
from eventwalk.experiments.scenarios import PLATFORM_CONFIG, platform_key_fn, platform_run_fn
from eventwalk.experiments.store import RunStore
from eventwalk.experiments.sweep import sweep_heights
base = {short}
with RunStore({db!r}) as store:
    res = sweep_heights(platform_run_fn(base), "normal", *{grid!r}, store=store,
                        key_fn=platform_key_fn(base))
print(json.dumps(res.to_dict()))
"""




def test_killed_real_sweep_resumes(reference: tuple[SweepResult, Path], tmp_path: Path) -> None:
    ref, _ = reference
    db = tmp_path / "s.sqlite"
    script = tmp_path / "sweep.py"
    script.write_text(textwrap.dedent(SCRIPT).format(src=str(SRC), short=SHORT_SRC,
                                                     db=str(db), grid=GRID))
    proc = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE,
                            start_new_session=True)
    try:
        wait_for_a_row(proc, db, 60, 0.02)
        os.killpg(proc.pid, signal.SIGKILL)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
    assert proc.returncode == -signal.SIGKILL
    killed_at, _ = stored_rows(db)
    assert 1 <= killed_at < len(ref.runs)  # midway
    done = subprocess.run([sys.executable, str(script)], capture_output=True, text=True,
                          timeout=120, check=True)
    res: dict[str, Any] = json.loads(done.stdout)
    assert res["max_height_m"] == ref.max_height_m
    assert res["failure"] == ref.failure and res["failure_joint"] == ref.failure_joint
    assert res["runs"] == ref.runs  # bit-identical: runs are deterministic
    assert res["n_cached"] == killed_at
    assert res["n_computed"] == len(ref.runs) - killed_at
    assert stored_rows(db) == (len(ref.runs), len(ref.runs))  # no duplicates


def test_ray_equals_local(reference: tuple[SweepResult, Path]) -> None:
    pytest.importorskip("ray")
    ref, _ = reference
    short = dataclasses.replace(SHORT)
    ex = make_executor("ray", 2)
    try:
        res = sweep_heights(platform_run_fn(short), "normal", *GRID, executor=ex)
    finally:
        ex.close()
    assert res.runs == ref.runs
    assert (res.max_height_m, res.failure, res.failure_joint) == (
        ref.max_height_m, ref.failure, ref.failure_joint)


def test_ctrl_c_of_the_cli_keeps_the_finished_runs(tmp_path: Path) -> None:
    """``eventwalk sweep`` with a 2-process pool, SIGINT (Ctrl-C) once a run is stored."""
    db = tmp_path / "c.sqlite"
    argv = [sys.executable, "-m", "eventwalk.cli", "sweep", "--mode", "normal", "--stop", "0.03",
            "--increment", "0.005", "--workers", "2", "--db", str(db)]
    proc = subprocess.Popen(
        argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        start_new_session=True,  # a process group like a terminal's, workers included
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    try:
        deadline = time.monotonic() + 90
        while stored_rows(db)[0] < 1:
            assert proc.poll() is None, proc.communicate()[1]
            assert time.monotonic() < deadline, "no run stored within 90 s"
            time.sleep(0.05)
        os.killpg(proc.pid, signal.SIGINT)
        _, err = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    assert proc.returncode == 130, err
    assert err.strip().splitlines()[-1].startswith("eventwalk: interrupted; the finished runs")
    rows, distinct = stored_rows(db)
    assert 1 <= rows == distinct < 7
    for _ in range(100):  # the pool's workers are gone too
        try:
            os.killpg(proc.pid, 0)
        except ProcessLookupError:
            break
        time.sleep(0.05)
    else:
        os.killpg(proc.pid, signal.SIGKILL)
        pytest.fail("worker processes outlived the interrupted sweep")


def test_the_source_digest_covers_the_controller_and_the_simulation() -> None:
    """Every eventwalk module the controller, the simulator and the terrain import is in the
    digest of the store keys (an edit in any of them must not reuse stored results), but the
    validation of the configuration (it rejects values, it computes none)."""
    code = ("import sys, eventwalk.walking.controller, eventwalk.sim.simulator, "
            "eventwalk.sim.terrain; "
            "print(' '.join(m for m in sys.modules if m.startswith('eventwalk.')))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.split()
    root = Path(scenarios.__file__).resolve().parents[1]
    covered = {(root / e).resolve() for e in scenarios._RUN_CODE}
    for name in set(out) - {"eventwalk.checks", "eventwalk.cross_checks"}:
        path = root.joinpath(*name.split(".")[1:])
        f = (path / "__init__.py") if path.is_dir() else path.with_suffix(".py")
        assert any(f == c or c in f.parents for c in covered), name
