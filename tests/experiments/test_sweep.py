from __future__ import annotations

import json
import os
import signal
import sqlite3
import subprocess
import sys
import textwrap
import time
from functools import partial
from pathlib import Path
from typing import Any

import pytest
from sweep_fakes import THRESHOLD, fake_run, read_calls, sequential_answer

from eventwalk.config import ConfigError
from eventwalk.experiments.executors import LocalExecutor, SerialExecutor
from eventwalk.experiments.store import RunStore, run_key
from eventwalk.experiments.sweep import SweepProgress, sweep_grid, sweep_heights

HERE = Path(__file__).resolve().parent
SRC = HERE.parents[1] / "src"


def key_fn(mode: str, height: float) -> str:
    return run_key(mode, height, "terrain0", "config0")


def check_against_sequential(res: Any, run: Any, mode: str, heights: list[float]) -> None:
    max_h, failure, joint, n = sequential_answer(run, mode, heights)
    assert res.max_height_m == max_h
    assert res.failure == failure
    assert res.failure_joint == joint
    assert [r["height_m"] for r in res.runs] == heights[:n]


@pytest.fixture(scope="module")
def pool() -> Any:
    with LocalExecutor(2) as ex:
        yield ex


# -- the grid ---------------------------------------------------------------------------


def test_grid_has_no_float_drift() -> None:
    g = sweep_grid(0.0, 0.001, 0.15)
    assert len(g) == 151
    assert g[0] == 0.0 and g[-1] == 0.15
    assert g[34] == 0.034 and g[87] == 0.087
    assert all(round(h, 6) == h for h in g)


@pytest.mark.parametrize(
    ("args", "msg"),
    [
        ((0.0, 0.0, 0.1), "increment"),
        ((0.0, -0.001, 0.1), "increment"),
        ((0.1, 0.001, 0.05), "below start"),
        ((-0.1, 0.001, 0.05), "start"),
        ((0.0, float("nan"), 0.1), "increment"),
    ],
)
def test_grid_rejects_bad_input(args: tuple[float, float, float], msg: str) -> None:
    with pytest.raises(ConfigError, match=msg):
        sweep_grid(*args)


# -- the answer equals the sequential protocol ------------------------------------------


@pytest.mark.parametrize(
    ("kwargs", "max_h", "failure"),
    [
        ({}, 0.034, "fall"),
        ({"threshold": -1.0}, None, "fall"),
        ({"threshold": 1.0}, 0.05, "stop"),
        ({"joint_above": 0.0205}, 0.02, "joint_limit"),
        ({"fail_at": (0.013, 0.011)}, 0.010, "fall"),
    ],
)
def test_serial_sweep_equals_sequential(kwargs: dict[str, Any], max_h: Any, failure: str) -> None:
    run = partial(fake_run, **kwargs)
    res = sweep_heights(run, "normal", 0.0, 0.001, 0.05, executor=SerialExecutor())
    check_against_sequential(res, run, "normal", sweep_grid(0.0, 0.001, 0.05))
    assert res.max_height_m == max_h
    assert res.failure == failure
    if failure == "joint_limit":
        assert res.failure_joint == "r_knee"


@pytest.mark.parametrize("batch", [1, 3, 7])
def test_batched_serial_sweep_equals_sequential(batch: int) -> None:
    run = partial(fake_run, fail_at=(0.009, 0.007))
    res = sweep_heights(run, "impact", 0.0, 0.001, 0.05, batch=batch)
    assert res.max_height_m == 0.006
    check_against_sequential(res, run, "impact", sweep_grid(0.0, 0.001, 0.05))


def test_local_sweep_equals_sequential(pool: LocalExecutor, tmp_path: Path) -> None:
    calls = str(tmp_path / "calls.txt")
    run = partial(fake_run, calls=calls)
    res = sweep_heights(run, "impact+glide", 0.0, 0.001, 0.05, executor=pool)
    check_against_sequential(res, partial(fake_run), "impact+glide", sweep_grid(0, 0.001, 0.05))
    assert res.max_height_m == 0.034
    done = read_calls(calls)
    # batches of 2 consecutive heights: 0.034/0.035 is the last batch launched
    assert sorted(done) == sweep_grid(0.0, 0.001, 0.035)
    # ran in the worker processes, not here
    pids = {int(line.split()[2]) for line in Path(calls).read_text().splitlines()}
    assert os.getpid() not in pids


def test_local_sweep_first_failure_wins_when_a_higher_one_finishes_first(
    pool: LocalExecutor,
) -> None:
    # 0.004 and 0.005 both fail, in one batch of 2; 0.004 finishes 0.4 s after 0.005
    fails = (0.004, 0.005)
    run = partial(fake_run, fail_at=fails, slow_at=(0.004,))
    order: list[float] = []
    res = sweep_heights(
        run, "normal", 0.0, 0.001, 0.02, executor=pool, progress=lambda p: order.append(p.height_m)
    )
    assert order[-2:] == [0.005, 0.004]  # computed out of order...
    assert res.max_height_m == 0.003  # ...but the first failing height decides
    assert res.failure_height_m == 0.004
    grid = sweep_grid(0, 0.001, 0.02)
    check_against_sequential(res, partial(fake_run, fail_at=fails), "normal", grid)


def test_local_sweep_joint_limit(pool: LocalExecutor) -> None:
    run = partial(fake_run, joint_above=0.0155)
    res = sweep_heights(run, "normal", 0.0, 0.001, 0.03, executor=pool, batch=5)
    assert (res.max_height_m, res.failure, res.failure_joint) == (0.015, "joint_limit", "r_knee")


def test_runs_and_json() -> None:
    res = sweep_heights(fake_run, "normal", 0.03, 0.001, 0.05)
    assert [r["height_m"] for r in res.runs] == [0.03, 0.031, 0.032, 0.033, 0.034, 0.035]
    assert [r["fell"] for r in res.runs] == [False] * 5 + [True]
    assert set(res.runs[0]) == {"height_m", "fell", "joint_limit", "max_abs_pitch_deg"}
    assert res.runs[0]["max_abs_pitch_deg"] == pytest.approx(3.0)
    d = json.loads(res.to_json())
    assert d["mode"] == "normal" and d["max_height_m"] == 0.034 and d["failure"] == "fall"
    assert d["failure_joint"] is None and len(d["runs"]) == 6


def test_progress_reports_every_run(tmp_path: Path) -> None:
    seen: list[SweepProgress] = []
    with RunStore(tmp_path / "s.sqlite") as store:
        sweep_heights(fake_run, "normal", 0.0, 0.001, 0.01, store=store, key_fn=key_fn)
        sweep_heights(
            fake_run,
            "normal",
            0.0,
            0.001,
            0.012,
            store=store,
            key_fn=key_fn,
            progress=seen.append,
        )
    assert [p.height_m for p in seen] == sweep_grid(0, 0.001, 0.012)
    assert [p.cached for p in seen] == [True] * 11 + [False, False]
    assert [p.done for p in seen] == list(range(1, 14))
    assert all(p.n_heights == 13 and not p.failed for p in seen)


def test_store_without_key_fn_is_an_error(tmp_path: Path) -> None:
    with RunStore(tmp_path / "s.sqlite") as store, pytest.raises(ConfigError, match="key_fn"):
        sweep_heights(fake_run, "normal", store=store)


def test_bad_result_is_an_error_and_not_stored(tmp_path: Path) -> None:
    with RunStore(tmp_path / "s.sqlite") as store:
        with pytest.raises(ValueError, match="lacks joint_limit"):
            sweep_heights(_no_joint_limit, "normal", store=store, key_fn=key_fn)
        assert len(store) == 0


def _no_joint_limit(mode: str, height: float) -> dict[str, Any]:
    return {"fell": False}


# -- the store: reuse, resume -------------------------------------------------------------


def test_second_sweep_computes_nothing(pool: LocalExecutor, tmp_path: Path) -> None:
    calls = tmp_path / "calls.txt"
    run = partial(fake_run, calls=str(calls))
    with RunStore(tmp_path / "s.sqlite") as store:
        first = sweep_heights(run, "normal", executor=pool, store=store, key_fn=key_fn)
        n_first = len(read_calls(calls))
        assert n_first == len(store) >= 36
        second = sweep_heights(run, "normal", executor=pool, store=store, key_fn=key_fn)
    assert len(read_calls(calls)) == n_first
    assert second.n_computed == 0 and second.n_cached == 36
    assert first.n_computed == n_first
    assert (second.max_height_m, second.failure, second.runs) == (
        first.max_height_m,
        first.failure,
        first.runs,
    )
    assert second.max_height_m == 0.034


def test_other_mode_or_key_is_not_reused(tmp_path: Path) -> None:
    calls = tmp_path / "calls.txt"
    run = partial(fake_run, calls=str(calls))
    with RunStore(tmp_path / "s.sqlite") as store:
        sweep_heights(run, "normal", 0.0, 0.001, 0.01, store=store, key_fn=key_fn)
        sweep_heights(run, "impact", 0.0, 0.001, 0.01, store=store, key_fn=key_fn)
        assert len(read_calls(calls)) == 22
        assert len(store) == 22


def test_only_missing_heights_are_computed(tmp_path: Path) -> None:
    calls = tmp_path / "calls.txt"
    with RunStore(tmp_path / "s.sqlite") as store:
        for h in (0.0, 0.002, 0.003, 0.007):
            store.put(key_fn("normal", h), fake_run("normal", h))
        res = sweep_heights(
            partial(fake_run, calls=str(calls)),
            "normal",
            0.0,
            0.001,
            0.01,
            store=store,
            key_fn=key_fn,
            batch=3,
        )
    assert read_calls(calls) == [0.001, 0.004, 0.005, 0.006, 0.008, 0.009, 0.01]
    assert res.n_cached == 4 and res.n_computed == 7 and res.failure == "stop"


def test_stored_failure_ends_the_sweep(tmp_path: Path) -> None:
    calls = tmp_path / "calls.txt"
    with RunStore(tmp_path / "s.sqlite") as store:
        store.put(key_fn("normal", 0.005), fake_run("normal", 0.005, threshold=0.0))
        res = sweep_heights(
            partial(fake_run, calls=str(calls)),
            "normal",
            0.0,
            0.001,
            0.05,
            store=store,
            key_fn=key_fn,
            batch=100,
        )
    assert read_calls(calls) == [0.0, 0.001, 0.002, 0.003, 0.004]
    assert (res.max_height_m, res.failure, res.failure_height_m) == (0.004, "fall", 0.005)


def test_keyboard_interrupt_keeps_finished_runs(tmp_path: Path) -> None:
    db = tmp_path / "s.sqlite"
    with RunStore(db) as store, pytest.raises(KeyboardInterrupt):
        sweep_heights(partial(fake_run, interrupt_at=0.02), "normal", store=store, key_fn=key_fn)
    calls = tmp_path / "calls.txt"
    with RunStore(db) as store:
        assert len(store) == 20  # 0.000 ... 0.019
        res = sweep_heights(
            partial(fake_run, calls=str(calls)), "normal", store=store, key_fn=key_fn
        )
    assert read_calls(calls) == sweep_grid(0.02, 0.001, 0.035)
    assert res.max_height_m == 0.034 and res.n_cached == 20


KILL_SCRIPT = """
import sys
from functools import partial
sys.path[:0] = [{here!r}, {src!r}]
from sweep_fakes import fake_run
from eventwalk.experiments.store import RunStore, run_key
from eventwalk.experiments.sweep import sweep_heights

def key_fn(mode, height):
    return run_key(mode, height, "terrain0", "config0")

if __name__ == "__main__":
    with RunStore({db!r}) as store:
        sweep_heights(partial(fake_run, calls={calls!r}, delay=0.05), "normal",
                      store=store, key_fn=key_fn)
    print("finished")
"""


def test_killed_sweep_resumes_without_duplicates(tmp_path: Path) -> None:
    db, calls1, calls2 = tmp_path / "s.sqlite", tmp_path / "c1.txt", tmp_path / "c2.txt"
    script = tmp_path / "kill_me.py"
    script.write_text(
        textwrap.dedent(
            KILL_SCRIPT.format(here=str(HERE), src=str(SRC), db=str(db), calls=str(calls1))
        )
    )
    proc = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE)
    try:
        deadline = time.monotonic() + 20.0
        n = 0
        while time.monotonic() < deadline:
            if db.exists():
                with sqlite3.connect(db, timeout=5.0) as con:
                    try:
                        n = con.execute("SELECT COUNT(*) FROM runs").fetchone()[0]
                    except sqlite3.OperationalError:
                        n = 0
            if n >= 8:
                break
            time.sleep(0.02)
        assert n >= 8, "the sweep script stored too few runs"
        os.kill(proc.pid, signal.SIGKILL)
    finally:
        proc.wait(timeout=10)
    assert proc.returncode == -signal.SIGKILL
    assert b"finished" not in (proc.stdout.read() if proc.stdout else b"")

    with RunStore(db) as store:
        before = {store.get(k)["height_m"] for k in store.keys()}  # type: ignore[index]
        assert 8 <= len(before) < 36
        # every stored run was logged by the killed process
        assert before <= set(read_calls(calls1))
        res = sweep_heights(
            partial(fake_run, calls=str(calls2)), "normal", store=store, key_fn=key_fn
        )
        keys = store.keys()
    again = read_calls(calls2)
    assert not before & set(again), "a stored height was computed again"
    assert sorted(before | set(again)) == sweep_grid(0.0, 0.001, 0.035)
    assert len(again) == len(set(again))
    assert len(keys) == len(set(keys)) == 36
    with sqlite3.connect(db) as con:
        assert con.execute("SELECT COUNT(*), COUNT(DISTINCT key) FROM runs").fetchone() == (36, 36)
    assert (res.max_height_m, res.failure) == (0.034, "fall")
    assert res.n_cached == len(before)
    assert THRESHOLD == 0.0345
