"""``eventwalk`` exit codes and the checks that come before any work (the bad-input cases
are in ``test_bad_inputs.py``, the interrupts in ``test_cli_interrupts.py``)."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path
from typing import Any

import pytest

from eventwalk import cli
from eventwalk.cli.walk import fit_max_time
from eventwalk.config import GaitConfig, RunConfig
from eventwalk.experiments import scenarios, walk


def test_a_walk_longer_than_max_time_gets_the_time_it_needs() -> None:
    long = RunConfig(gait=dataclasses.replace(GaitConfig(), n_steps=100))
    fitted = fit_max_time(long)
    assert fitted.sim.max_time > long.sim.max_time  # 100 steps need about 85 s, not 60
    from eventwalk.walking.controller import WalkingController

    assert WalkingController(fitted).done_time <= fitted.sim.max_time
    short = RunConfig()
    assert fit_max_time(short) is short


def _diverging_walk(*a: Any, **kw: Any) -> Any:
    raise FloatingPointError("overflow in the collocation")


def test_a_walk_that_raises_is_exit_3_in_one_line(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    monkeypatch.setattr(walk, "run_walk", _diverging_walk)
    code = cli.main(["walk", "--json", str(tmp_path / "r.json")])
    _, err = capsys.readouterr()
    assert code == 3
    assert err == "eventwalk: error: the walk failed: FloatingPointError: overflow in the " \
                  "collocation\n"
    assert not (tmp_path / "r.json").exists()


def test_a_diverged_simulation_is_exit_3_with_its_result(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    real = walk.run_walk

    def diverging(*a: Any, **kw: Any) -> Any:
        result, log = real(*a, **kw)
        result.failure, result.fell = "diverged: |qvel| = 1e+09 at t=0.0040", True
        return result, log

    monkeypatch.setattr(walk, "run_walk", diverging)
    j = tmp_path / "r.json"
    code = cli.main(["walk", "--steps", "1", "--json", str(j)])
    _, err = capsys.readouterr()
    assert code == 3
    assert err.strip().splitlines() == [
        "eventwalk: error: the simulation diverged: |qvel| = 1e+09 at t=0.0040"]
    assert json.loads(j.read_text())["failure"].startswith("diverged")


LIMIT = {"normal": 0.002, "impact": 0.004, "impact+glide": 0.004, "impact+glide+height": 0.006}


def _fake_platform_run_fn(base: Any = None, seed: int = 0) -> Any:
    def run(mode: str, height: float) -> dict[str, Any]:
        if mode == "impact":
            raise KeyError("impact")
        return {"fell": height > LIMIT[mode] + 1e-9, "joint_limit": False,
                "max_abs_pitch_deg": 1.0}

    return run


def test_reproduce_with_a_failed_sweep_is_exit_3(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:

    monkeypatch.syspath_prepend(str(Path(__file__).parent / "experiments"))
    from sweep_fakes import fake_logged_run

    monkeypatch.setattr(scenarios, "logged_run", fake_logged_run)
    monkeypatch.setattr(scenarios, "platform_run_fn", _fake_platform_run_fn)
    code = cli.main(["reproduce", "--out", str(tmp_path / "o"), "--quick", "--workers", "1"])
    out, err = capsys.readouterr()
    assert code == 3, err
    assert "impact: sweep failed: KeyError: 'impact'" in out
    last = err.strip().splitlines()[-1]  # the sweep of impact and its obstacle walk
    assert last.startswith("eventwalk: error: 2 of the reproduction's sweeps and figure walks")
    assert (tmp_path / "o" / "report.md").exists()


def test_a_sweep_of_a_long_walk_gets_the_time_too(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    bases: list[RunConfig] = []

    def factory(base: RunConfig, seed: int = 0) -> Any:
        bases.append(base)
        return lambda mode, h: {"fell": True, "joint_limit": False, "max_abs_pitch_deg": 1.0}

    monkeypatch.setattr(scenarios, "platform_run_fn", factory)
    c = tmp_path / "c.toml"
    c.write_text("[gait]\nn_steps = 100\n")
    code = cli.main(["sweep", "--mode", "normal", "--stop", "0", "--workers", "1",
                     "--db", str(tmp_path / "s.sqlite"), "--config", str(c)])
    assert code == 0, capsys.readouterr().err
    assert bases[0].gait.n_steps == 100 and bases[0].sim.max_time > 60.0
