"""Fake run functions for the sweep and executor tests (top-level, so they pickle), and a
probe of a store another process writes.

Imported by module name (``sweep_fakes``) in spawned worker processes: pytest puts this
directory on ``sys.path`` and ``spawn`` passes ``sys.path`` to its children.
"""

from __future__ import annotations

import os
import sqlite3
import subprocess
import time
from pathlib import Path
from typing import Any

THRESHOLD = 0.0345
"""The fake robot falls above this height (so the answer is 0.034 m)."""


def log_call(calls: str | None, mode: str, height: float) -> None:
    """Append one line ``mode height pid`` to ``calls`` (atomic with O_APPEND)."""
    if calls is None:
        return
    fd = os.open(calls, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)
    try:
        os.write(fd, f"{mode} {height:.6f} {os.getpid()}\n".encode())
    finally:
        os.close(fd)


def read_calls(calls: str | Path) -> list[float]:
    """The heights logged by :func:`log_call`, in call order."""
    p = Path(calls)
    if not p.exists():
        return []
    return [float(line.split()[1]) for line in p.read_text().splitlines() if line.strip()]


def fake_run(
    mode: str,
    height: float,
    *,
    threshold: float = THRESHOLD,
    joint_above: float | None = None,
    fail_at: tuple[float, ...] = (),
    calls: str | None = None,
    delay: float = 0.0,
    slow_at: tuple[float, ...] = (),
    interrupt_at: float | None = None,
) -> dict[str, Any]:
    """A fake run: falls above ``threshold``, hits a joint limit above ``joint_above``.

    ``fail_at`` lists extra failing heights (non-monotonic failures). ``slow_at`` makes those
    heights take 0.4 s longer, so a higher height can finish first in a pool.
    ``interrupt_at`` raises :class:`KeyboardInterrupt` at that height.
    """
    if interrupt_at is not None and abs(height - interrupt_at) < 1e-9:
        raise KeyboardInterrupt
    log_call(calls, mode, height)
    if delay:
        time.sleep(delay)
    if any(abs(height - s) < 1e-9 for s in slow_at):
        time.sleep(0.4)
    joint = joint_above is not None and height > joint_above
    fell = (height > threshold or any(abs(height - f) < 1e-9 for f in fail_at)) and not joint
    return {
        "fell": fell,
        "joint_limit": joint,
        "failure_joint": "r_knee" if joint else None,
        "max_abs_pitch_deg": 100.0 * height,
        "mode": mode,
    }


def sequential_answer(
    run: Any, mode: str, heights: list[float]
) -> tuple[float | None, str, str | None, int]:
    """The paper's protocol, one height after the other: (max height, failure, joint, n)."""
    last: float | None = None
    for n, h in enumerate(heights, start=1):
        r = run(mode, h)
        if r["fell"]:
            return last, "fall", None, n
        if r["joint_limit"]:
            return last, "joint_limit", r["failure_joint"], n
        last = h
    return last, "stop", None, len(heights)


def square(x: int) -> int:
    return x * x


def sleepy(x: float) -> float:
    time.sleep(x)
    return x


def pid_of(_: object) -> int:
    return os.getpid()


def boom(x: int) -> int:
    if x == 3:
        raise ValueError("boom at 3")
    time.sleep(0.05)
    return x


def fake_logged_run(spec: Any, base: Any = None) -> Any:
    """The figure walks of ``test_reproduce`` (fake logs), picklable by this module's name."""
    from test_reproduce import _fake_logged_run

    return _fake_logged_run(spec, base)


def drive_cli(argv: list[str]) -> int:
    """``eventwalk argv`` with fake runs, for tests that run the CLI in a subprocess.

    The sweeps' runs are :func:`fake_run` (``FAKE_DELAY`` seconds each, logged to the file
    ``FAKE_CALLS``), the figure walks :func:`fake_logged_run`.
    """
    from functools import partial

    from eventwalk import cli
    from eventwalk.experiments import scenarios

    calls = os.environ.get("FAKE_CALLS")
    delay = float(os.environ.get("FAKE_DELAY", "0"))

    def run_fn(base: Any = None, seed: int = 0) -> Any:
        return partial(fake_run, calls=calls, delay=delay)

    scenarios.platform_run_fn = run_fn  # type: ignore[assignment]
    scenarios.logged_run = fake_logged_run  # type: ignore[assignment]
    return cli.main(argv)


def stored_rows(db: Path) -> tuple[int, int]:
    """``(rows, distinct keys)`` of a results store another process is writing (0, 0 before
    it exists or has its table)."""
    if not db.exists():
        return 0, 0
    con = sqlite3.connect(f"file:{db}?mode=ro", uri=True, timeout=5)
    try:
        return con.execute("SELECT COUNT(*), COUNT(DISTINCT key) FROM runs").fetchone()
    except sqlite3.OperationalError:  # table not created yet
        return 0, 0
    finally:
        con.close()


def wait_for_a_row(proc: subprocess.Popen[Any], db: Path, seconds: float, poll: float) -> None:
    """Wait until ``proc`` has stored its first run in ``db``; fail if it ends before or
    stores none within ``seconds``."""
    deadline = time.monotonic() + seconds
    while stored_rows(db)[0] < 1:
        assert proc.poll() is None, f"the process ended before it stored a run: {proc.args}"
        assert time.monotonic() < deadline, f"no run stored within {seconds:g} s"
        time.sleep(poll)
