"""``eventwalk sweep`` and ``eventwalk reproduce``: flag errors, the JSON, reruns.

Runs here are fake (a run function patched in, ``--workers 1`` so it runs in-process);
the real-run sweeps are in ``tests/experiments/test_sweep_real.py``.
"""

from __future__ import annotations

import io
import json
import sqlite3
from functools import partial
from pathlib import Path
from typing import Any

import pytest

from eventwalk import cli
from eventwalk.experiments import scenarios
from eventwalk.experiments.progress import SweepProgressPrinter
from eventwalk.experiments.sweep import SweepProgress


def run_cli(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    code = cli.main(argv)
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["--mode", "fast"], "--mode 'fast' is not one of normal, impact, impact+glide, all"),
        (["--start", "-0.01"], "--start -0.01 is out of range [0, 0.3]"),
        (["--start", "nan"], "--start nan is out of range [0, 0.3]"),
        (["--stop", "0.5"], "--stop 0.5 is out of range [0, 0.3]"),
        (["--increment", "0"], "--increment 0.0 is out of range [0.0001, 0.3]"),
        (["--increment", "1"], "--increment 1.0 is out of range [0.0001, 0.3]"),
        (["--start", "0.1", "--stop", "0.05"], "--stop 0.05 is below --start 0.1"),
        (["--workers", "0"], "--workers 0 is out of range [1, 256]"),
        (["--workers", "x"], "argument --workers: invalid int value: 'x'"),
        (["--executor", "slurm"], "--executor 'slurm' is not one of local, ray"),
        (["--address", "10.0.0.1:6379"], "--address applies to --executor ray only"),
        (["--seed", "-1"], "--seed -1 is out of range"),
        (["--json", "/nonexistent/dir/x.json"], "--json /nonexistent/dir/x.json: folder"),
        (["--bogus"], "unrecognized arguments: --bogus"),
    ],
)
def test_sweep_bad_flags_are_one_line_errors(
    argv: list[str], needle: str, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    code, out, err = run_cli(["sweep", "--out", str(tmp_path), *argv], capsys)
    assert code == 2
    assert out == ""
    assert err.count("\n") == 1 and err.startswith("eventwalk: error: ")
    assert needle in err
    assert not (tmp_path / "sweeps.sqlite").exists()


def test_db_that_is_a_folder(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    code, _, err = run_cli(["sweep", "--db", str(tmp_path)], capsys)
    assert code == 2 and "--db" in err and "is a folder" in err and err.count("\n") == 1


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        ([], "the following arguments are required: --out"),
        (["--out", "o", "--workers", "0"], "--workers 0 is out of range [1, 256]"),
        (["--out", "o", "--quick", "--steps", "3"], "unrecognized arguments: --steps 3"),
    ],
)
def test_reproduce_bad_flags(
    argv: list[str], needle: str, capsys: pytest.CaptureFixture[str]
) -> None:
    code, out, err = run_cli(["reproduce", *argv], capsys)
    assert code == 2 and out == "" and err.count("\n") == 1 and needle in err


def test_reproduce_out_is_a_file(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    f = tmp_path / "f"
    f.write_text("")
    code, _, err = run_cli(["reproduce", "--out", str(f)], capsys)
    assert code == 2 and "--out" in err and "is a file" in err


# -- a fake run function through the real CLI --------------------------------------------


def fake_platform_run(mode: str, height: float, *, limit: dict[str, float]) -> dict[str, Any]:
    fell = height > limit[mode] + 1e-9
    return {"fell": fell, "joint_limit": False, "failure_joint": None,
            "max_abs_pitch_deg": 10 * height, "height_m": height}


LIMITS = {"normal": 0.034, "impact": 0.077, "impact+glide": 0.0871}


@pytest.fixture
def fake_runs(monkeypatch: pytest.MonkeyPatch) -> list[tuple[str, float]]:
    calls: list[tuple[str, float]] = []

    def run_fn_factory(base: Any = None, seed: int = 0) -> Any:
        def run(mode: str, height: float) -> dict[str, Any]:
            calls.append((mode, height))
            return fake_platform_run(mode, height, limit=LIMITS)

        return run

    monkeypatch.setattr(scenarios, "platform_run_fn", run_fn_factory)
    return calls


def test_sweep_json_one_mode_and_rerun_reuses_the_store(
    fake_runs: list[tuple[str, float]], capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    j = tmp_path / "s.json"
    argv = ["sweep", "--mode", "normal", "--increment", "0.005", "--stop", "0.05",
            "--workers", "1", "--out", str(tmp_path), "--json", str(j)]
    code, out, err = run_cli(argv, capsys)
    assert code == 0, err
    doc = json.loads(j.read_text())
    assert doc["mode"] == "normal"
    assert doc["max_height_m"] == 0.03
    assert doc["failure"] == "fall" and doc["failure_joint"] is None
    assert [r["height_m"] for r in doc["runs"]] == [0.0, 0.005, 0.01, 0.015, 0.02, 0.025,
                                                    0.03, 0.035]
    assert set(doc["runs"][0]) == {"height_m", "fell", "joint_limit", "max_abs_pitch_deg"}
    assert doc["runs"][-1]["fell"] is True
    # not a terminal: one plain line per finished run
    lines = [ln for ln in err.splitlines() if ln.startswith("sweep normal")]
    assert len(lines) == 8 and "(computed)" in lines[0]
    assert "normal: max height 3 cm" in out
    n_calls = len(fake_runs)
    assert n_calls == 8
    rows = sqlite3.connect(tmp_path / "sweeps.sqlite").execute(
        "SELECT COUNT(*) FROM runs").fetchone()[0]
    assert rows == 8
    code, out, err = run_cli(argv, capsys)
    assert code == 0
    assert len(fake_runs) == n_calls  # all from the store
    assert json.loads(j.read_text())["n_cached"] == 8
    assert "(stored)" in err


def test_sweep_json_all_modes(
    fake_runs: list[tuple[str, float]], capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    j = tmp_path / "all.json"
    db = tmp_path / "x" / "runs.sqlite"
    code, out, err = run_cli(
        ["sweep", "--mode", "all", "--increment", "0.001", "--stop", "0.1", "--workers", "1",
         "--db", str(db), "--json", str(j)], capsys)
    assert code == 0, err
    doc = json.loads(j.read_text())
    assert list(doc) == ["modes"]
    got = {m: doc["modes"][m]["max_height_m"] for m in doc["modes"]}
    assert got == {"normal": 0.034, "impact": 0.077, "impact+glide": 0.087}
    assert db.exists() and not (tmp_path / "out").exists()


def test_sweep_run_error_is_one_line(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    def factory(base: Any = None, seed: int = 0) -> Any:
        def run(mode: str, height: float) -> dict[str, Any]:
            if height > 0.0015:
                raise KeyError("impact")
            return fake_platform_run(mode, height, limit=LIMITS)

        return run

    monkeypatch.setattr(scenarios, "platform_run_fn", factory)
    code, out, err = run_cli(["sweep", "--mode", "impact", "--workers", "1", "--out",
                              str(tmp_path)], capsys)
    assert code == 3  # a sweep failed
    last = err.strip().splitlines()[-1]
    assert "a run failed: KeyError: 'impact'" in last and "a rerun resumes" in last
    rows = sqlite3.connect(tmp_path / "sweeps.sqlite").execute(
        "SELECT COUNT(*) FROM runs").fetchone()[0]
    assert rows == 2  # 0 and 1 mm were stored before the error


# -- the progress display --------------------------------------------------------------------


def _progress(done: int, cached: bool, fell: bool = False) -> SweepProgress:
    r = {"fell": fell, "joint_limit": False, "max_abs_pitch_deg": 1.5, "wall_time_s": 4.2}
    return SweepProgress("impact", 0.001 * done, r, cached, fell, done, 10)


def test_progress_plain_lines() -> None:
    s = io.StringIO()
    p = SweepProgressPrinter(s, tty=False)
    p(_progress(1, False))
    p(_progress(2, True, fell=True))
    p.finish()
    lines = s.getvalue().splitlines()
    assert lines[0] == ("sweep impact h=0.0010 m: walked max|pitch|=1.50 deg 4.2 s (computed) "
                        "[1/10]")
    assert lines[1].startswith("sweep impact h=0.0020 m: fell") and "(stored)" in lines[1]
    assert "\r" not in s.getvalue()


def test_progress_bar_on_a_terminal() -> None:
    s = io.StringIO()
    p = SweepProgressPrinter(s, tty=True, width=10)
    for k in range(1, 6):
        p(_progress(k, k <= 2))
    p.finish()
    text = s.getvalue()
    assert text.count("\r") == 5 and text.endswith("\n") and text.count("\n") == 1
    last = text.split("\r")[-1]
    assert "[#####.....] 5/10" in last and "(3 computed, 2 stored)" in last


def test_cli_uses_a_picklable_run_function() -> None:
    import pickle

    from eventwalk.experiments.scenarios import platform_key_fn, platform_run_fn

    fn = pickle.loads(pickle.dumps(platform_run_fn(seed=3)))
    assert isinstance(fn, partial) and fn.keywords["seed"] == 3
    key = pickle.loads(pickle.dumps(platform_key_fn(seed=3)))
    assert key("normal", 0.01) == platform_key_fn(seed=3)("normal", 0.01)
