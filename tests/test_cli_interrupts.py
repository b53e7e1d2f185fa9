"""``eventwalk sweep --workers 2`` and ``eventwalk reproduce`` killed (SIGKILL), interrupted
(SIGINT to the process group, as Ctrl-C does) and terminated (SIGTERM): they lose at most
the runs in flight, leave no worker behind, and a rerun computes only what is missing. Two
sweeps on one store compute each run once.

The CLI runs in a subprocess with fake runs (``sweep_fakes.drive_cli``: each run sleeps
``FAKE_DELAY`` and logs its height to ``FAKE_CALLS`` when it starts).
"""

from __future__ import annotations

import os
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent / "experiments"
WORKERS = 2


def start(argv: list[str], calls: Path, delay: float) -> subprocess.Popen[str]:
    code = (f"import sys; sys.path.insert(0, {str(HERE)!r}); import sweep_fakes; "
            "sys.exit(sweep_fakes.drive_cli(sys.argv[1:]))")
    env = {**os.environ, "FAKE_CALLS": str(calls), "FAKE_DELAY": str(delay)}
    return subprocess.Popen([sys.executable, "-c", code, *argv], env=env, text=True,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            start_new_session=True)


def calls_of(path: Path) -> list[tuple[str, float, int]]:
    if not path.exists():
        return []
    out = []
    for line in path.read_text().splitlines():
        mode, h, pid = line.split()
        out.append((mode, round(float(h), 6), int(pid)))
    return out


def wait_for_calls(path: Path, n: int, proc: subprocess.Popen[str], timeout: float = 60) -> None:
    t0 = time.monotonic()
    while len(calls_of(path)) < n:
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() - t0 < timeout, "the runs did not start"
        time.sleep(0.05)


def stored(db: Path) -> int:
    with sqlite3.connect(db) as con:
        return int(con.execute("SELECT COUNT(*) FROM runs").fetchone()[0])


def alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    # a zombie (not reaped yet) counts as gone
    try:
        return Path(f"/proc/{pid}/stat").read_text().split()[2] != "Z"
    except OSError:
        return False


def send(proc: subprocess.Popen[str], how: str) -> None:
    if how == "SIGINT":  # Ctrl-C: the whole foreground process group
        os.killpg(proc.pid, signal.SIGINT)
    else:
        os.kill(proc.pid, signal.SIGKILL if how == "SIGKILL" else signal.SIGTERM)


EXPECTED_CODE = {"SIGINT": 130, "SIGTERM": 143, "SIGKILL": -signal.SIGKILL}
SWEEP = ["sweep", "--mode", "normal", "--start", "0", "--increment", "0.001", "--stop",
         "0.024", "--workers", str(WORKERS)]
N_HEIGHTS = 25


@pytest.mark.parametrize("how", ["SIGKILL", "SIGINT", "SIGTERM"])
def test_sweep_stopped_loses_at_most_the_runs_in_flight(how: str, tmp_path: Path) -> None:
    calls, db = tmp_path / "calls", tmp_path / "s.sqlite"
    argv = [*SWEEP, "--db", str(db)]
    proc = start(argv, calls, delay=0.25)
    wait_for_calls(calls, 6, proc)
    send(proc, how)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == EXPECTED_CODE[how], err
    if how != "SIGKILL":
        assert "Traceback" not in err
        assert "the finished runs are stored" in err.strip().splitlines()[-1]
    started = calls_of(calls)
    n_stored = stored(db)
    assert n_stored >= len(started) - WORKERS  # at most the runs in flight are lost
    workers = {pid for _, _, pid in started}
    t0 = time.monotonic()
    while any(alive(p) for p in workers) and time.monotonic() - t0 < 5:
        time.sleep(0.1)
    assert not any(alive(p) for p in workers), "a worker outlived its sweep"
    # a rerun computes exactly what is missing and gives the whole sweep's answer
    calls.unlink()
    again = start(argv, calls, delay=0.0)
    out, err = again.communicate(timeout=120)
    assert again.returncode == 0, err
    assert len(calls_of(calls)) == N_HEIGHTS - n_stored
    assert "normal: max height 2.4 cm (no failure up to 2.4 cm)" in out
    assert stored(db) == N_HEIGHTS


def test_two_sweeps_on_one_store_compute_each_run_once(tmp_path: Path) -> None:
    calls, db = tmp_path / "calls", tmp_path / "s.sqlite"
    argv = [*SWEEP, "--db", str(db)]
    a = start(argv, calls, delay=0.15)
    b = start(argv, calls, delay=0.15)
    out_a, err_a = a.communicate(timeout=120)
    out_b, err_b = b.communicate(timeout=120)
    assert a.returncode == 0 and b.returncode == 0, (err_a, err_b)
    heights = [h for _, h, _ in calls_of(calls)]
    assert sorted(heights) == sorted(set(heights)) and len(heights) == N_HEIGHTS
    pids = {pid for _, _, pid in calls_of(calls)}
    assert len(pids) > WORKERS  # both sweeps computed some of them
    summary = "normal: max height 2.4 cm (no failure up to 2.4 cm)"
    assert summary in out_a and summary in out_b
    assert stored(db) == N_HEIGHTS


@pytest.mark.parametrize(("how", "workers"), [("SIGKILL", 2), ("SIGINT", 1), ("SIGTERM", 1)])
def test_reproduce_stopped_keeps_its_finished_walks(how: str, workers: int,
                                                    tmp_path: Path) -> None:
    calls, out = tmp_path / "calls", tmp_path / "o"
    argv = ["reproduce", "--out", str(out), "--quick", "--workers", str(workers)]
    proc = start(argv, calls, delay=0.3)
    wait_for_calls(calls, 3, proc)  # the figure walks are done, the first sweep runs
    send(proc, how)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == EXPECTED_CODE[how], err
    if how != "SIGKILL":
        assert "Traceback" not in err
    db = out / "sweeps.sqlite"
    figure_walks = 6  # the platform walks at 3 and 7 cm in the three modes
    n_stored = stored(db)
    assert n_stored >= figure_walks + len(calls_of(calls)) - workers
    if how != "SIGINT":
        return
    # the rerun reuses them: no height is computed twice but those in flight
    first = calls_of(calls)
    again = start(argv, calls, delay=0.0)
    _, err = again.communicate(timeout=180)
    assert again.returncode == 3, err  # the fake obstacle walk of impact fails: exit 3
    assert "1 of the reproduction's sweeps and figure walks failed" in err
    assert (out / "report.md").exists()
    every = [(m, h) for m, h, _ in calls_of(calls)]
    assert len(every) - len(set(every)) <= workers
    assert len(calls_of(calls)) - len(first) == stored(db) - n_stored
