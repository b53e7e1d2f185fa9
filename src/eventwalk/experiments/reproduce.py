"""``eventwalk reproduce``: the paper's results (Table 1, Figs 8-11, videos) from real runs.

:func:`reproduce` runs, on one executor (local process pool or Ray):

1. the figure walks with their logs: the platform drop at 3 and 7 cm and the obstacle
   scenario, each in the three control modes (their platform results go into the store as
   each finishes, so the sweeps, and a rerun after an interrupt, reuse them);
2. the height sweep of every mode (:func:`~eventwalk.experiments.sweep.sweep_modes`,
   results store ``DIR/sweeps.sqlite``: a rerun, or an interrupted run started again,
   computes only what is missing);
3. a video of ``impact+glide`` and of ``impact+glide+height`` at the largest height each
   survives;

and writes Table 1 (Markdown and JSON), the figures and ``DIR/report.md`` with the command
that made each piece, the version and the wall time. A mode whose runs raise (a controller
under construction) is reported as such (:attr:`ReproduceResult.errors`,
:attr:`ReproduceResult.walk_errors`); the rest of the report is still made.
"""

from __future__ import annotations

import json
import os
import platform as _platform
import shlex
import subprocess
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from eventwalk.config import MODES, RunConfig
from eventwalk.experiments import report_sections as sections
from eventwalk.experiments.executors import Executor, make_executor
from eventwalk.experiments.figure_walks import VideoJob, run_figure_walks
from eventwalk.experiments.report import (
    ReportDoc,
    ReportPiece,
    render_report,
    table1,
    table1_json,
    table1_markdown,
)
from eventwalk.experiments.scenarios import (
    MIN_STAND_TIME,
    OBSTACLE_PLATFORM_HEIGHT,
    PLATFORM_CONFIG,
    LoggedRun,
    RunSpec,
    code_version,
    drop_step,
    fmt_cm,
    ground_steps_after_drop,
    planned_footholds,
    platform_jobs,
)
from eventwalk.experiments.store import RunStore
from eventwalk.experiments.sweep import ModeProgress, SweepResult, sweep_modes
from eventwalk.paper import paper_config
from eventwalk.sim.terrain import DEFAULT_EDGE, DEFAULT_OBSTACLE_HEIGHT, DEFAULT_OBSTACLE_X

QUICK_INCREMENT = 0.005
"""``--quick``: heights in steps of 0.5 cm."""
QUICK_STOP = 0.20
"""``--quick``: the sweeps stop at 20 cm (the paper's largest height is 8.7 cm; the paper's
modes fall long before, ``impact+glide+height`` goes further)."""
FULL_INCREMENT = 0.001
"""The paper's protocol: steps of 0.1 cm."""
FULL_STOP = 0.20
"""The full protocol's sweeps stop at 20 cm (issue 10's goal for ``impact+glide+height``)."""
FIG9_HEIGHTS = (0.03, 0.07)
FIG8_HEIGHT = 0.03
VIDEO_MODES = ("impact+glide", "impact+glide+height")
"""A video of each of these modes at the largest height it survives (the paper's deepest mode,
and issue 10's)."""
STORE_FILE = "sweeps.sqlite"
REPORT_FILES = (
    "table1.md", "table1.json", "sweep_pitch.png", "sweeps.json", "fig9_pitch_platform.png",
    "fig11_pitch_obstacle.png", "fig8_glide_topview.png", "report.md", "summary.json",
    "video_impact_glide.mp4", "video_impact_glide_height.mp4",
)
"""The files :func:`reproduce` writes into its folder (besides :data:`STORE_FILE`)."""


@dataclass
class ReproduceSettings:
    """What :func:`reproduce` does (defaults: the full protocol, local pool, all cores)."""

    out: Path
    quick: bool = False
    workers: int | None = field(default_factory=lambda: os.cpu_count() or 1)
    """Parallel runs (``None`` with ``executor='ray'``: the cluster's CPUs)."""
    executor: str = "local"
    address: str | None = None
    seed: int = 0
    base: RunConfig = PLATFORM_CONFIG
    increment: float | None = None
    """Sweep increment [m] (``None``: 0.5 cm with ``quick``, else 0.1 cm)."""
    stop: float | None = None
    """Sweep stop [m] (``None``: :data:`QUICK_STOP` with ``quick``, else :data:`FULL_STOP`)."""
    fig9_heights: tuple[float, ...] = FIG9_HEIGHTS
    fig8_height: float = FIG8_HEIGHT
    obstacle_height: float = OBSTACLE_PLATFORM_HEIGHT
    video: bool = True
    command: str = ""
    """The command line that asked for this (for the report)."""

    @property
    def sweep_increment(self) -> float:
        if self.increment is not None:
            return self.increment
        return QUICK_INCREMENT if self.quick else FULL_INCREMENT

    @property
    def sweep_stop(self) -> float:
        if self.stop is not None:
            return self.stop
        return QUICK_STOP if self.quick else FULL_STOP


@dataclass
class ReproduceResult:
    """The files :func:`reproduce` wrote and its main numbers."""

    out: Path
    report: Path
    table: dict[str, Any]
    sweeps: dict[str, SweepResult]
    errors: dict[str, str]
    """The modes whose sweep failed: the one-line error."""
    wall_time_s: float
    files: list[Path] = field(default_factory=list)
    walk_errors: dict[str, str] = field(default_factory=dict)
    """The figure walks that failed (by label): the one-line error."""


def _git_state(cwd: Path) -> str:
    try:
        head = subprocess.run(
            ["git", "rev-parse", "--short", "HEAD"], cwd=cwd, capture_output=True, text=True,
            timeout=10, check=True,
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=no"], cwd=cwd,
            capture_output=True, text=True, timeout=10, check=True,
        ).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return "unknown (not a git checkout)"
    return f"{head}{' with uncommitted changes' if dirty else ''}"


def _mujoco_version() -> str:
    try:
        import mujoco

        return str(mujoco.__version__)
    except Exception:
        return "unknown"


def reproduce(
    settings: ReproduceSettings,
    progress: ModeProgress | None = None,
    *,
    make_exec: Callable[[str, int | None, str | None], Executor] = make_executor,
) -> ReproduceResult:
    """Run everything and write the report into ``settings.out`` (see the module doc)."""
    from eventwalk.experiments.figures import (
        plot_glide_topview,
        plot_pitch_modes,
        plot_sweep_pitch,
    )

    t_start = time.perf_counter()
    s = settings
    out = Path(s.out)
    base = paper_config(s.base)  # Table 1 is the paper's experiment: every switch off
    executor = make_exec(s.executor, s.workers, s.address)
    out.mkdir(parents=True, exist_ok=True)
    workers = executor.workers
    cmd = s.command or f"eventwalk reproduce --out {shlex.quote(str(out))}" + (
        " --quick" if s.quick else "") + f" --workers {workers}"
    edge_step = drop_step(base)
    obstacle_step = next(
        (fs.index for fs in planned_footholds(base)
         if DEFAULT_OBSTACLE_X[0] < float(fs.pos[0]) < DEFAULT_OBSTACLE_X[1]),
        None,
    )
    files: list[Path] = []
    db_path = out / STORE_FILE

    # 1. the figure walks (logged); 2. the sweeps; 3. the video
    fig_heights = tuple(dict.fromkeys((*s.fig9_heights, s.fig8_height)))
    specs = [RunSpec("platform", m, h, s.seed) for h in fig_heights for m in MODES]
    specs += [RunSpec("obstacle", m, s.obstacle_height, s.seed) for m in MODES]
    run_fn, key_fn = platform_jobs(base, s.seed)
    warn = None if progress is None else progress.note
    try:
        with RunStore(db_path, on_warning=warn) as store:
            t0 = time.perf_counter()
            runs, seeded = run_figure_walks(specs, executor, base, progress, store)
            t_fig_runs = time.perf_counter() - t0
            t0 = time.perf_counter()
            # the video modes first: their largest heights are the videos', and the video
            # walks then run in threads of this process beside the other sweeps
            first = [m for m in VIDEO_MODES if m in MODES]
            sweeps, errors = sweep_modes(
                first, 0.0, s.sweep_increment, s.sweep_stop, run_fn=run_fn, key_fn=key_fn,
                executor=executor, store=store, progress=progress, keep_going=True,
            )
            videos = [VideoJob(m, s.video, s.seed, out, base, sweeps, errors, progress)
                      for m in first]
            for v in videos:
                v.start()
            more, more_errors = sweep_modes(
                [m for m in MODES if m not in first], 0.0, s.sweep_increment, s.sweep_stop,
                run_fn=run_fn, key_fn=key_fn, executor=executor, store=store,
                progress=progress, keep_going=True,
            )
            sweeps.update(more)
            errors.update(more_errors)
            t_sweeps = time.perf_counter() - t0
            n_rows = len(store)
            for v in videos:
                v.join()
    finally:
        executor.close()
    sweeps = {m: sweeps[m] for m in MODES if m in sweeps}
    errors = {m: errors[m] for m in MODES if m in errors}

    # Table 1
    table = table1(sweeps, errors, increment_m=s.sweep_increment, stop_m=s.sweep_stop)
    (out / "table1.md").write_text(table1_markdown(table))
    (out / "table1.json").write_text(table1_json(table))
    plot_sweep_pitch(sweeps, out / "sweep_pitch.png")
    sweep_json = {m: r.to_dict() for m, r in sweeps.items()}
    (out / "sweeps.json").write_text(json.dumps({"modes": sweep_json}, indent=2) + "\n")
    files += [out / "table1.md", out / "table1.json", out / "sweep_pitch.png",
              out / "sweeps.json", db_path]

    video_text = "\n\n".join(v.text for v in videos)
    video_files = [f for v in videos for f in v.files]
    video_alone = [c for v in videos for c in v.alone]
    t_video = max((v.wall_time_s for v in videos), default=0.0)
    files += [out / f for f in video_files]

    # the figures
    t0 = time.perf_counter()

    def pick(scenario: str, h: float) -> list[LoggedRun]:
        return [runs[RunSpec(scenario, m, h, s.seed)] for m in MODES]

    fig9 = plot_pitch_modes(
        [(f"platform drop {fmt_cm(h)} cm", pick("platform", h)) for h in s.fig9_heights],
        out / "fig9_pitch_platform.png",
        edge_step=edge_step,
        event_steps=() if edge_step is None else (edge_step, edge_step + 1),
        title="Upper-body pitch, late contact after the platform edge (paper Fig. 9)",
    )
    edge_steps = () if edge_step is None else (edge_step,)
    obst_steps = tuple(k for k in (edge_step, obstacle_step) if k is not None)
    fig11 = plot_pitch_modes(
        [(f"platform {fmt_cm(s.obstacle_height)} cm, then a "
          f"{fmt_cm(DEFAULT_OBSTACLE_HEIGHT)} cm obstacle",
          pick("obstacle", s.obstacle_height))],
        out / "fig11_pitch_obstacle.png",
        edge_step=edge_step,
        event_steps=obst_steps,
        title="Upper-body pitch, late contact then an obstacle (paper Fig. 10-11)",
    )
    g_run = runs[RunSpec("platform", "impact+glide", s.fig8_height, s.seed)]
    g_cmp = runs[RunSpec("platform", "normal", s.fig8_height, s.seed)]
    fig8 = plot_glide_topview(
        g_run, out / "fig8_glide_topview.png", step=edge_step if edge_step is not None else 0,
        footholds=[fs.with_pos((fs.pos[0], fs.pos[1], s.fig8_height))
                   for fs in planned_footholds(base)],
        robot=base.robot, compare=g_cmp,
    )
    files += [fig9.path, fig11.path, fig8.path]
    t_figs = time.perf_counter() - t0

    # the report
    inc, stop = s.sweep_increment, s.sweep_stop
    sweep_cmd = sections.sweep_command(inc, stop, workers, s.executor, s.address, s.seed,
                                       db_path, out / "sweeps.json")
    table_body = sections.table_section(table, n_rows, seeded, errors)
    walks_alone: dict[str, list[str]] = {}
    for spec in specs:
        name = f"walk_{spec.scenario}_{fmt_cm(spec.height_m)}cm_{spec.mode}.png"
        wc = sections.walk_command(spec, base, out / name)
        if wc is not None:
            walks_alone.setdefault(spec.scenario, []).append(wc)
    fig9_body = sections.pitch_section(fig9, runs, "platform", s.fig9_heights, s.seed,
                                       edge_steps, edge_step)
    obstacle_body, survivors = sections.obstacle_section(
        fig11, runs, s.obstacle_height, s.seed, obst_steps, edge_step, obstacle_step)
    glide_body = sections.glide_section(s.fig8_height, fig8)
    phase_body = sections.phase_section(runs, s.fig8_height, s.seed)
    wall = time.perf_counter() - t_start
    g = base.gait
    facts = [
        ("eventwalk", f"{code_version()} (store-key version: package version + digest of "
                      f"the run code), git {_git_state(Path(__file__).parent)}"),
        ("MuJoCo", _mujoco_version()),
        ("Python", f"{_platform.python_version()} on {_platform.machine()}, "
                   f"{os.cpu_count()} CPUs"),
        ("date", time.strftime("%Y-%m-%d %H:%M:%S %Z")),
        ("wall time", f"{wall:.1f} s (figure walks {t_fig_runs:.1f} s, sweeps {t_sweeps:.1f} s, "
                      f"video {t_video:.1f} s, figures {t_figs:.1f} s)"),
        ("executor", f"{s.executor}, {workers} workers"),
        ("protocol", f"{'quick' if s.quick else 'full'}: heights 0 to {fmt_cm(stop)} cm in "
                     f"steps of {fmt_cm(inc)} cm; walk of {g.n_steps} steps "
                     f"(+ start and stop step), step {g.step_length:g} m / {g.step_time:g} s, "
                     f"platform edge at x = {DEFAULT_EDGE:g} m, drop step {edge_step}, "
                     f"{ground_steps_after_drop(base)} full steps at ground level after it, "
                     f"{g.stand_time:g} s standing (>= {MIN_STAND_TIME:g}); seed {s.seed}"),
    ]
    pieces = [
        ReportPiece(
            "Table 1: largest platform height per mode", table_body, cmd,
            images=["sweep_pitch.png"],
            files=["table1.md", "table1.json", "sweeps.json", "sweeps.sqlite"],
            alone=[sweep_cmd], wall_time_s=t_sweeps,
        ),
        ReportPiece(
            "Fig. 9: upper-body pitch, 3 cm and 7 cm drop",
            fig9_body, cmd,
            images=[fig9.path.name], alone=walks_alone.get("platform", []),
        ),
        ReportPiece(
            "Fig. 10-11: the obstacle after the platform", obstacle_body, cmd,
            images=[fig11.path.name], alone=walks_alone.get("obstacle", []),
        ),
        ReportPiece(
            "Fig. 8: ZMP and CoG in the glide phase (top view)", glide_body, cmd,
            images=[fig8.path.name],
        ),
        ReportPiece("Video", video_text + "\n", cmd, files=video_files, alone=video_alone,
                    wall_time_s=t_video),
        ReportPiece("Which phases ran", phase_body, cmd),
    ]
    doc = ReportDoc(
        "eventwalk: Wahrmann et al., Table 1 and Figs 8-11 reproduced", cmd, facts, pieces
    )
    report = out / "report.md"
    report.write_text(render_report(doc))
    files.append(report)
    (out / "summary.json").write_text(json.dumps({
        "version": code_version(), "command": cmd, "quick": s.quick,
        "wall_time_s": wall, "table1": table, "errors": errors,
        "video": video_files[0] if video_files else None, "videos": video_files,
        "video_note": video_text,
        "glide_cycles_fig8": fig8.glide_cycles,
        "obstacle_survivors": survivors,
    }, indent=2) + "\n")
    files.append(out / "summary.json")
    walk_errors = {run.spec.label: run.error for run in runs.values() if run.error is not None}
    return ReproduceResult(out, report, table, sweeps, errors, wall, files, walk_errors)
