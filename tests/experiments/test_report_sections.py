"""The report's section texts (pure functions of the runs; the whole report is checked with
fake walks in ``test_reproduce.py``)."""

from __future__ import annotations

import dataclasses
from pathlib import Path

from eventwalk.experiments.report import table1
from eventwalk.experiments.report_sections import (
    run_line,
    sweep_command,
    table_section,
    walk_command,
)
from eventwalk.experiments.scenarios import PLATFORM_CONFIG, LoggedRun, RunSpec


def test_walk_command_only_when_the_flags_express_the_config() -> None:
    spec = RunSpec("platform", "impact", 0.03, 2)
    line = walk_command(spec, PLATFORM_CONFIG, Path("o/w.png"))
    assert line == ("eventwalk walk --mode impact --terrain platform --height 0.03 --steps 9 "
                    "--step-length 0.3 --step-time 0.8 --seed 2 --plot o/w.png")
    other = PLATFORM_CONFIG.replace(sim=dataclasses.replace(PLATFORM_CONFIG.sim, ft_noise=2.0))
    assert walk_command(spec, other, Path("w.png")) is None


def test_sweep_command_and_run_line() -> None:
    cmd = sweep_command(0.005, 0.1, 2, "ray", "10.0.0.1:6379", 0, Path("o/s.sqlite"),
                        Path("o/s.json"))
    assert "--executor ray --address 10.0.0.1:6379" in cmd and "--db o/s.sqlite" in cmd
    failed = LoggedRun(RunSpec("platform", "normal", 0.0), None, None, error="KeyError: x")
    assert run_line(failed) == "run failed: KeyError: x"


def test_table_section_names_the_failed_modes() -> None:
    t = table1({}, {"impact": "KeyError: x"}, increment_m=0.005, stop_m=0.1)
    text = table_section(t, 12, 3, {"impact": "KeyError: x"})
    assert "12 runs are in the store; 3 of them" in text
    assert "Modes whose sweep could not run: impact: KeyError: x" in text
