"""The reproduction's pieces on tiny fake inputs (no simulation).

Table 1 and the report from fake sweep results, the figures from synthetic logs, and the
whole :func:`reproduce` pipeline with the walks replaced by fakes. The real-run sweeps are
in ``test_sweep_real.py``.
"""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from eventwalk.config import MODES
from eventwalk.experiments import figure_walks, scenarios
from eventwalk.experiments import reproduce as rep
from eventwalk.experiments.executors import SerialExecutor
from eventwalk.experiments.figures import (
    plot_glide_topview,
    plot_pitch_modes,
    plot_sweep_pitch,
    ssp_end_time,
    touchdown,
)
from eventwalk.experiments.report import (
    ReportDoc,
    ReportPiece,
    ratio,
    render_report,
    table1,
    table1_markdown,
)
from eventwalk.experiments.scenarios import (
    PLATFORM_CONFIG,
    LoggedRun,
    RunSpec,
    code_version,
    fmt_cm,
    planned_footholds,
)
from eventwalk.experiments.store import RunStore
from eventwalk.experiments.sweep import SweepResult
from eventwalk.experiments.walk import LOG_COLUMNS, PHASES, WalkLog

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
COL = {c: i for i, c in enumerate(LOG_COLUMNS)}


def fake_sweep(mode: str, max_h: float | None, inc: float = 0.001,
               failure: str = "fall", joint: str | None = None) -> SweepResult:
    top = 0.0 if max_h is None else max_h
    n = round(top / inc) + (0 if max_h is None else 1)
    hs = [round(i * inc, 6) for i in range(n + (0 if failure == "stop" else 1))]
    runs = [{"height_m": h, "fell": failure == "fall" and i == len(hs) - 1,
             "joint_limit": failure == "joint_limit" and i == len(hs) - 1,
             "max_abs_pitch_deg": 10 * h} for i, h in enumerate(hs)]
    if failure == "stop":
        for r in runs:
            r["fell"] = False
    return SweepResult(mode, max_h, failure, joint, runs,
                       None if failure == "stop" else hs[-1], len(runs), 0)


# -- Table 1 and the report ----------------------------------------------------------------


def test_table1_against_the_paper() -> None:
    sweeps = {"normal": fake_sweep("normal", 0.034), "impact": fake_sweep("impact", 0.077),
              "impact+glide": fake_sweep("impact+glide", 0.087, failure="joint_limit",
                                         joint="r_knee"),
              "impact+glide+height": fake_sweep("impact+glide+height", 0.14)}
    t = table1(sweeps, increment_m=0.001, stop_m=0.15)
    assert list(t["modes"]) == list(MODES)
    assert t["modes"]["normal"]["max_height_m"] == 0.034
    assert t["modes"]["normal"]["paper_max_height_m"] == pytest.approx(0.034)
    assert t["modes"]["impact+glide"]["failure_joint"] == "r_knee"
    assert t["modes"]["impact"]["failure_height_m"] == 0.078
    assert t["ratios"]["impact/normal"]["ours"] == pytest.approx(0.077 / 0.034)
    assert t["ratios"]["impact/normal"]["paper"] == pytest.approx(7.7 / 3.4)
    assert t["ratios"]["impact+glide/impact"]["paper"] == pytest.approx(8.7 / 7.7)
    assert not t["ratios"]["impact/normal"]["lower_bound"]
    md = table1_markdown(t)
    assert "| normal | 3.4 | 3.4 | fall at 3.5 cm | 36 (36 / 0) |" in md
    assert "| impact+glide | 8.7 | 8.7 | joint limit (r_knee) at 8.8 cm |" in md
    assert "| impact/normal | 2.26 | 2.26 |" in md
    assert "| impact+glide/impact | 1.13 | 1.13 |" in md
    # the fourth mode (beyond the paper): no paper value, its ratio to impact+glide
    assert t["modes"]["impact+glide+height"]["paper_max_height_m"] is None
    assert "| impact+glide+height | 14 | - | fall at 14.1 cm |" in md
    assert "| impact+glide+height/impact+glide | 1.61 | - |" in md
    json.dumps(t)  # serialisable


def test_table1_stop_first_failure_and_errors() -> None:
    sweeps = {"normal": fake_sweep("normal", None),
              "impact": fake_sweep("impact", 0.1, inc=0.005, failure="stop")}
    t = table1(sweeps, {"impact+glide": "KeyError: 'glide'"}, increment_m=0.005, stop_m=0.1)
    md = table1_markdown(t)
    assert "| normal | none (failed at 0 cm) |" in md
    assert "| impact | >= 10 (no failure up to 10 cm) |" in md
    assert "| impact+glide | not measured | 8.7 | error: KeyError: 'glide' | 0 (0 / 0) |" in md
    assert t["ratios"]["impact/normal"]["ours"] is None  # normal survived nothing
    assert t["ratios"]["impact+glide/impact"]["ours"] is None
    assert t["ratios"]["impact/normal"]["lower_bound"]


def test_ratio_and_fmt() -> None:
    assert ratio(None, 1.0) is None and ratio(1.0, 0.0) is None and ratio(3.0, 2.0) == 1.5
    assert fmt_cm(0.034) == "3.4" and fmt_cm(0.0) == "0" and fmt_cm(0.1) == "10"
    assert fmt_cm(0.0875) == "8.75" and fmt_cm(None) == "-"


def test_render_report_has_every_piece_and_command() -> None:
    doc = ReportDoc("T", "eventwalk reproduce --out o --quick", [("wall time", "12.0 s")], [
        ReportPiece("Table 1", "| a |\n", "eventwalk reproduce --out o --quick",
                    images=["sweep_pitch.png"], files=["table1.json"],
                    alone=["eventwalk sweep --mode all"], wall_time_s=3.0),
        ReportPiece("Video", "Not made: rendering is unavailable.", "cmd2"),
    ])
    md = render_report(doc)
    assert md.startswith("# T\n")
    assert "- **wall time**: 12.0 s" in md
    assert "Made by `eventwalk reproduce --out o --quick` (this part: 3.0 s wall time)." in md
    assert "![Table 1](sweep_pitch.png)" in md and "[table1.json](table1.json)" in md
    assert "```\neventwalk sweep --mode all\n```" in md
    assert "## Video" in md and "Made by `cmd2`." in md


# -- synthetic logs and the figures ----------------------------------------------------------


def synthetic_log(t_end: float = 6.0, glide: tuple[float, float] | None = (4.0, 4.15),
                  ssp3: tuple[float, float] = (3.36, 4.0), pitch_amp: float = 2.0) -> np.ndarray:
    """A 1 ms log: DSP, the SSP of step 3 over ``ssp3``, optionally glide, DSP after."""
    t = np.arange(0.0, t_end, 0.001)
    data = np.zeros((len(t), len(LOG_COLUMNS)))
    data[:, COL["t"]] = t
    phase = np.full(len(t), PHASES.index("DSP"), dtype=float)
    step = np.full(len(t), 2.0)
    in_ssp = (t >= ssp3[0]) & (t < ssp3[1])
    phase[in_ssp] = PHASES.index("SSP")
    step[t >= ssp3[0]] = 3.0
    if glide is not None:
        phase[(t >= glide[0]) & (t < glide[1])] = PHASES.index("glide")
    data[:, COL["phase"]] = phase
    data[:, COL["step"]] = step
    data[:, COL["pitch_deg"]] = pitch_amp * np.sin(t)
    data[:, COL["zmp_x"]] = data[:, COL["zmp_ref_x"]] = 0.75 + 0.01 * (t - 4)
    data[:, COL["cog_x"]] = data[:, COL["cog_ref_x"]] = 0.8 + 0.05 * (t - 4)
    data[:, COL["zmp_y"]] = data[:, COL["cog_y"]] = 0.08
    data[:, COL["foot_left_x"]] = 0.75
    data[:, COL["foot_left_y"]] = 0.095
    data[:, COL["foot_right_x"]] = 0.9
    data[:, COL["foot_right_y"]] = -0.095
    data[:, COL["left_contact"]] = 1.0
    return data


def fake_logged(mode: str, height: float, *, fell: bool = False, error: str | None = None,
                glide: bool = True, scenario: str = "platform") -> LoggedRun:
    spec = RunSpec(scenario, mode, height)
    if error is not None:
        return LoggedRun(spec, None, None, error=error)
    log = synthetic_log(t_end=4.5 if fell else 6.0, glide=(4.0, 4.15) if glide else None)
    glide_s = 0.15 if glide else 0.0
    result = {"mode": mode, "fell": fell, "joint_limit": False, "failure_joint": None,
              "max_abs_pitch_deg": 2.0, "steps_completed": 5, "distance_m": 1.2,
              "sim_time_s": float(log[-1, 0]), "wall_time_s": 0.1, "height_m": height,
              "failure_detail": "fell: upper body tilt" if fell else None,
              "events": [{"step": 3, "kind": "late", "t_s": 4.0 + (glide_s or 0.05),
                          "glide_s": glide_s}]}
    return LoggedRun(spec, result, log)


def test_ssp_end_and_touchdown_from_the_log() -> None:
    log = WalkLog(synthetic_log())
    assert ssp_end_time(log, 3) == pytest.approx(4.0)
    assert ssp_end_time(log, 7) is None
    r = fake_logged("impact+glide", 0.03)
    assert r.result is not None
    assert touchdown(r.result, 3) == (pytest.approx(4.15), "late", pytest.approx(0.15))
    assert touchdown(r.result, 4) is None


def test_pitch_figure_omits_a_fallen_mode_and_says_so(tmp_path: Path) -> None:
    runs = [fake_logged("normal", 0.07, fell=True), fake_logged("impact", 0.07),
            fake_logged("impact+glide", 0.07, error="KeyError: 'glide'")]
    fig = plot_pitch_modes([("7 cm", runs)], tmp_path / "f.png", edge_step=3,
                           event_steps=(3,), title="t")
    assert (tmp_path / "f.png").read_bytes()[:8] == PNG_MAGIC
    assert fig.shown == ["impact @ 7 cm"]
    assert fig.omitted["normal @ 7 cm"].startswith("fell at t = 4.50 s")
    assert "KeyError" in fig.omitted["impact+glide @ 7 cm"]
    assert fig.ssp_end["impact @ 7 cm"] == pytest.approx(4.0)
    assert fig.touchdowns["impact @ 7 cm"] == [(3, pytest.approx(4.15), "late")]


def test_glide_topview_with_and_without_glide(tmp_path: Path) -> None:
    fh = planned_footholds(PLATFORM_CONFIG)
    robot = PLATFORM_CONFIG.robot
    g = plot_glide_topview(fake_logged("impact+glide", 0.03), tmp_path / "g.png", step=3,
                           footholds=fh, robot=robot, compare=fake_logged("normal", 0.03))
    assert g.glide_cycles == 150 and "150 glide cycles" in g.note
    assert (tmp_path / "g.png").read_bytes()[:8] == PNG_MAGIC
    n = plot_glide_topview(fake_logged("impact+glide", 0.03, glide=False), tmp_path / "n.png",
                           step=3, footholds=fh, robot=robot)
    assert n.glide_cycles == 0 and n.note.startswith("no glide cycles")
    assert n.window_s == (pytest.approx(4.0), pytest.approx(4.05))
    e = plot_glide_topview(fake_logged("impact+glide", 0.03, error="boom"), tmp_path / "e.png",
                           step=3, footholds=fh, robot=robot)
    assert e.glide_cycles == 0 and "boom" in e.note and (tmp_path / "e.png").exists()


def test_sweep_pitch_plot(tmp_path: Path) -> None:
    plot_sweep_pitch({"normal": fake_sweep("normal", 0.003)}, tmp_path / "s.png")
    assert (tmp_path / "s.png").read_bytes()[:8] == PNG_MAGIC


# -- the whole pipeline with fake walks -----------------------------------------------------

FAKE_LIMIT = {"normal": 0.01, "impact": 0.02, "impact+glide": 0.025,
              "impact+glide+height": 0.03}


def _fake_logged_run(spec: RunSpec, base: Any = None) -> LoggedRun:
    if spec.mode == "impact" and spec.scenario == "obstacle":
        return fake_logged(spec.mode, spec.height_m, error="RuntimeError: boom",
                           scenario=spec.scenario)
    fell = spec.height_m > FAKE_LIMIT[spec.mode] + 1e-9 or (
        spec.scenario == "obstacle" and spec.mode != "impact+glide")
    run = fake_logged(spec.mode, spec.height_m, fell=fell, scenario=spec.scenario,
                      glide=spec.mode == "impact+glide")
    run.spec = spec
    if spec.video_path is not None:
        run.video_error = "off-screen rendering unavailable (EGL: none); install libegl1"
    return run


def _fake_run_fn(base: Any = None, seed: int = 0) -> Any:
    def run(mode: str, height: float) -> dict[str, Any]:
        r = _fake_logged_run(RunSpec("platform", mode, height, seed))
        assert r.result is not None
        return r.result

    return run


def test_reproduce_pipeline_with_fake_walks(monkeypatch: pytest.MonkeyPatch,
                                            tmp_path: Path) -> None:
    monkeypatch.setattr(scenarios, "logged_run", _fake_logged_run)
    monkeypatch.setattr(scenarios, "platform_run_fn", _fake_run_fn)
    settings = rep.ReproduceSettings(out=tmp_path / "o", quick=True, workers=1,
                                     increment=0.005, stop=0.03, fig9_heights=(0.01, 0.03),
                                     fig8_height=0.01, obstacle_height=0.02,
                                     command="eventwalk reproduce --out o --quick")
    res = rep.reproduce(settings, make_exec=lambda name, w, a: SerialExecutor())
    out = tmp_path / "o"
    t = json.loads((out / "table1.json").read_text())
    assert {m: t["modes"][m]["max_height_m"] for m in MODES} == {
        "normal": 0.01, "impact": 0.02, "impact+glide": 0.025, "impact+glide+height": 0.03}
    assert res.errors == {}
    md = (out / "report.md").read_text()
    for piece in ("## Table 1", "## Fig. 9", "## Fig. 10-11", "## Fig. 8", "## Video"):
        assert piece in md
    assert md.count("Made by `eventwalk reproduce --out o --quick`") >= 6
    assert "eventwalk sweep --mode all --start 0 --increment 0.005 --stop 0.03" in md
    assert "eventwalk walk --mode normal --terrain platform --height 0.03 --steps 9" in md
    assert re.search(r"\*\*wall time\*\*: \d+\.\d s", md)
    assert f"- **eventwalk**: {code_version()} " in md
    assert "rendering is unavailable" in md
    assert "Modes that survive the obstacle scenario: impact+glide" in md
    assert "impact @ 2 cm: run failed (RuntimeError: boom)" in md
    for f in ("fig9_pitch_platform.png", "fig11_pitch_obstacle.png", "fig8_glide_topview.png",
              "sweep_pitch.png"):
        assert (out / f).read_bytes()[:8] == PNG_MAGIC, f
    assert "150 glide cycles" in md
    # the figure walks' platform results were stored and reused by the sweeps
    t_cached = sum(t["modes"][m]["n_cached"] for m in MODES)
    assert t_cached >= 3
    assert not (out / "video_impact_glide.mp4").exists()


class _DyingExecutor(SerialExecutor):
    """Yields one result, then fails like a pool whose worker died."""

    def map_unordered(self, fn: Any, items: Any) -> Any:
        items = list(items)
        yield items[0], fn(items[0])
        raise RuntimeError("A process in the process pool was terminated abruptly")


def test_figure_walks_survive_a_dead_worker(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(scenarios, "logged_run", _fake_logged_run)
    specs = [RunSpec("platform", m, 0.01) for m in MODES]
    with RunStore(":memory:") as store:
        got, added = figure_walks.run_figure_walks(
            specs, _DyingExecutor(), PLATFORM_CONFIG, None, store
        )
        assert added == 1 and len(store) == 1  # the finished walk is stored at once
    assert set(got) == set(specs)
    assert got[specs[0]].ok
    assert [got[s].error for s in specs[1:]] == [
        "RuntimeError: A process in the process pool was terminated abruptly"] * (len(specs) - 1)
