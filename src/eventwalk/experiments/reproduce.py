"""``eventwalk reproduce``: the paper's results (Table 1, Figs 8-11, a video) from real runs.

:func:`reproduce` runs, on one executor (local process pool or Ray):

1. the figure walks with their logs: the platform drop at 3 and 7 cm and the obstacle
   scenario, each in the three control modes (their platform results go into the store,
   so the sweeps reuse them);
2. the height sweep of every mode (:func:`sweep_modes`, results store ``DIR/sweeps.sqlite``:
   a rerun, or an interrupted run started again, computes only what is missing);
3. a video of ``impact+glide`` at the largest height it survives;

and writes Table 1 (Markdown and JSON), the figures and ``DIR/report.md`` with the command
that made each piece, the version and the wall time. A mode whose runs raise (a controller
under construction) is reported as such; the rest of the report is still made.

:class:`SweepProgressPrinter` is the progress display of ``eventwalk sweep`` and of this.
"""

from __future__ import annotations

import json
import os
import platform as _platform
import shlex
import subprocess
import sys
import threading
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from functools import partial
from pathlib import Path
from typing import Any, TextIO

from eventwalk.config import MODES, RunConfig
from eventwalk.experiments.executors import Executor, make_executor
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
    logged_run,
    mode_config,
    one_line,
    planned_footholds,
    platform_key,
    platform_key_fn,
    platform_run_fn,
    sweep_result,
)
from eventwalk.experiments.store import RunStore
from eventwalk.experiments.sweep import SweepProgress, SweepResult, sweep_heights
from eventwalk.paper import paper_config
from eventwalk.sim.terrain import DEFAULT_EDGE, DEFAULT_OBSTACLE_HEIGHT, DEFAULT_OBSTACLE_X

QUICK_INCREMENT = 0.005
"""``--quick``: heights in steps of 0.5 cm."""
QUICK_STOP = 0.10
"""``--quick``: the sweeps stop at 10 cm (the paper's largest height is 8.7 cm)."""
FULL_INCREMENT = 0.001
"""The paper's protocol: steps of 0.1 cm."""
FULL_STOP = 0.15
"""The full protocol's sweeps stop at 15 cm."""
FIG9_HEIGHTS = (0.03, 0.07)
FIG8_HEIGHT = 0.03
VIDEO_MODE = "impact+glide"


# -- progress ------------------------------------------------------------------------------


class SweepProgressPrinter:
    """A progress bar on a terminal, a plain line per finished run otherwise.

    Call it with each :class:`~eventwalk.experiments.sweep.SweepProgress`; call
    :meth:`finish` after each sweep (ends the bar's line).
    """

    def __init__(self, stream: TextIO, tty: bool | None = None, width: int = 28) -> None:
        self.stream = stream
        self.tty = stream.isatty() if tty is None else tty
        self.width = width
        self._open = False
        self._computed = 0
        self._cached = 0

    @staticmethod
    def _status(r: Mapping[str, Any]) -> str:
        if r.get("fell"):
            return "fell"
        if r.get("joint_limit"):
            return f"joint limit ({r.get('failure_joint') or '?'})"
        return "walked"

    def __call__(self, p: SweepProgress) -> None:
        if p.cached:
            self._cached += 1
        else:
            self._computed += 1
        status = self._status(p.result)
        if self.tty:
            filled = min(self.width, round(self.width * p.done / max(1, p.n_heights)))
            bar = "#" * filled + "." * (self.width - filled)
            line = (
                f"\r{p.mode:<12} [{bar}] {p.done}/{p.n_heights}  h={fmt_cm(p.height_m)} cm "
                f"{status}  ({self._computed} computed, {self._cached} stored)"
            )
            self.stream.write(line.ljust(110))
            self._open = True
        else:
            pitch = p.result.get("max_abs_pitch_deg")
            ptxt = "" if pitch is None else f" max|pitch|={float(pitch):.2f} deg"
            wall = p.result.get("wall_time_s")
            wtxt = "" if wall is None or p.cached else f" {float(wall):.1f} s"
            src = "stored" if p.cached else "computed"
            self.stream.write(
                f"sweep {p.mode} h={p.height_m:.4f} m: {status}{ptxt}{wtxt} ({src}) "
                f"[{p.done}/{p.n_heights}]\n"
            )
        self.stream.flush()

    def note(self, text: str) -> None:
        """A line of its own (ends an open bar first)."""
        self.finish()
        self.stream.write(text + "\n")
        self.stream.flush()

    def finish(self) -> None:
        if self._open:
            self.stream.write("\n")
            self.stream.flush()
        self._open = False
        self._computed = self._cached = 0


# -- sweeps ----------------------------------------------------------------------------------


def sweep_modes(
    modes: Sequence[str],
    start: float,
    increment: float,
    stop: float,
    *,
    executor: Executor,
    store: RunStore,
    base: RunConfig = PLATFORM_CONFIG,
    seed: int = 0,
    progress: SweepProgressPrinter | None = None,
    keep_going: bool = False,
) -> tuple[dict[str, SweepResult], dict[str, str]]:
    """The platform-drop sweep of each mode, one after the other, on ``executor``.

    Returns the results and, with ``keep_going``, the one-line errors of the modes whose
    runs raised (without it the first error propagates). Every finished run is in ``store``.
    """
    results: dict[str, SweepResult] = {}
    errors: dict[str, str] = {}
    run_fn = platform_run_fn(base, seed)
    key_fn = platform_key_fn(base, seed)
    for mode in modes:
        try:
            results[mode] = sweep_heights(
                run_fn, mode, start, increment, stop, executor=executor, store=store,
                key_fn=key_fn, progress=progress,
            )
        except Exception as e:
            if progress is not None:
                progress.finish()
            if not keep_going:
                raise
            errors[mode] = one_line(e)
            if progress is not None:
                progress.note(f"sweep {mode}: a run failed: {errors[mode]}")
            continue
        if progress is not None:
            progress.finish()
    return results, errors


def sweep_summary(res: SweepResult) -> str:
    """One line: the answer of a sweep and how many runs it computed."""
    if res.failure == "stop":
        what = f"no failure up to {fmt_cm(res.runs[-1]['height_m'] if res.runs else None)} cm"
    else:
        kind = "fall" if res.failure == "fall" else f"joint limit ({res.failure_joint})"
        what = f"{kind} at {fmt_cm(res.failure_height_m)} cm"
    return (
        f"{res.mode}: max height {fmt_cm(res.max_height_m)} cm ({what}); {len(res.runs)} runs, "
        f"{res.n_computed} computed, {res.n_cached} from the store"
    )


# -- reproduce -------------------------------------------------------------------------------


@dataclass
class ReproduceSettings:
    """What :func:`reproduce` does (defaults: the full protocol, local pool, all cores)."""

    out: Path
    quick: bool = False
    workers: int = field(default_factory=lambda: os.cpu_count() or 1)
    executor: str = "local"
    address: str | None = None
    seed: int = 0
    base: RunConfig = PLATFORM_CONFIG
    increment: float | None = None
    """Sweep increment [m] (``None``: 0.5 cm with ``quick``, else 0.1 cm)."""
    stop: float | None = None
    """Sweep stop [m] (``None``: 10 cm with ``quick``, else 15 cm)."""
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
    wall_time_s: float
    files: list[Path] = field(default_factory=list)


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


def _walk_command(
    spec: RunSpec, base: RunConfig, path: Path, flag: str = "--plot"
) -> str | None:
    """The ``eventwalk walk`` line that runs the same walk (writing ``flag path``), if the
    CLI's flags can express ``base``."""
    from eventwalk.config import GaitConfig

    g = base.gait
    cli = RunConfig(
        mode=spec.mode,
        gait=GaitConfig(n_steps=g.n_steps, step_length=g.step_length, step_time=g.step_time),
    )
    wanted = mode_config(spec.mode, base)
    paper = cli != wanted and paper_config(cli) == wanted
    if cli != wanted and not paper:
        return None
    return (
        f"eventwalk walk --mode {spec.mode} --terrain {spec.scenario} "
        f"--height {spec.height_m:g} --steps {g.n_steps} --step-length {g.step_length:g} "
        f"--step-time {g.step_time:g} --seed {spec.seed}{' --paper' * paper} {flag} "
        f"{shlex.quote(str(path))}"
    )


def _run_logged(
    specs: Sequence[RunSpec],
    executor: Executor,
    base: RunConfig,
    progress: SweepProgressPrinter | None,
) -> dict[RunSpec, LoggedRun]:
    out: dict[RunSpec, LoggedRun] = {}
    fn = partial(logged_run, base=base)
    try:
        for spec, run in executor.map_unordered(fn, list(specs)):
            out[spec] = run
            _note_walk(progress, spec, run)
    except Exception as e:  # a worker died (logged_run itself never raises)
        for spec in specs:
            if spec not in out:
                out[spec] = LoggedRun(spec, None, None, error=one_line(e))
                _note_walk(progress, spec, out[spec])
    return out


def _note_walk(progress: SweepProgressPrinter | None, spec: RunSpec, run: LoggedRun) -> None:
    """One progress line for a finished figure walk."""
    if progress is None:
        return
    if run.error is not None:
        what = f"error: {run.error}"
    else:
        assert run.result is not None
        r = run.result
        what = (
            f"{'fell' if r['fell'] else 'walked'}, max|pitch|="
            f"{r['max_abs_pitch_deg']:.2f} deg, {r['wall_time_s']:.1f} s"
        )
    progress.note(f"walk {spec.label}: {what}")


def _phase_counts(run: LoggedRun) -> dict[str, int]:
    from eventwalk.experiments.walk import PHASES, WalkLog

    if run.log is None:
        return {}
    code = WalkLog(run.log).column("phase").astype(int)
    return {p: int((code == i).sum()) for i, p in enumerate(PHASES)}


def _touchdowns_text(run: LoggedRun, steps: Iterable[int]) -> str:
    from eventwalk.experiments.figures import touchdown

    if run.result is None:
        return "-"
    parts = []
    for k in steps:
        td = touchdown(run.result, k)
        if td is None:
            parts.append(f"step {k}: no touchdown")
        else:
            t, kind, glide = td
            g = f", glide {glide:.3f} s" if glide > 0 else ""
            parts.append(f"step {k}: {kind} at {t:.3f} s{g}")
    return "; ".join(parts)


def _run_line(run: LoggedRun) -> str:
    if run.error is not None:
        return f"run failed: {run.error}"
    assert run.result is not None
    r = run.result
    status = "fell" if r["fell"] else ("joint limit" if r["joint_limit"] else "walked")
    return (
        f"{status}, {r['steps_completed']} steps, {r['distance_m']:.2f} m, "
        f"max abs pitch {r['max_abs_pitch_deg']:.2f} deg"
    )


class _VideoJob(threading.Thread):
    """The video walk of ``impact+glide`` at its largest height, in a thread of this process.

    It runs while the other modes' sweeps keep the workers busy (the main thread only waits
    for their results), so rendering costs little extra wall time. Never raises: what went
    wrong is in :attr:`text`.
    """

    def __init__(
        self,
        s: ReproduceSettings,
        out: Path,
        base: RunConfig,
        sweeps: Mapping[str, SweepResult],
        errors: Mapping[str, str],
        progress: SweepProgressPrinter | None,
    ) -> None:
        super().__init__(name="eventwalk-video", daemon=True)
        self.s, self.out, self.base, self.progress = s, out, base, progress
        self.height = sweeps[VIDEO_MODE].max_height_m if VIDEO_MODE in sweeps else None
        self.error = errors.get(VIDEO_MODE)
        self.text = "Not made."
        self.files: list[str] = []
        self.alone: list[str] = []
        self.wall_time_s = 0.0

    def run(self) -> None:
        t0 = time.perf_counter()
        try:
            self._make()
        except Exception as e:  # report, never fail the reproduction for the video
            self.text = f"Not made: {one_line(e)}."
        self.wall_time_s = time.perf_counter() - t0

    def _make(self) -> None:
        s, out, vh = self.s, self.out, self.height
        if not s.video:
            self.text = "Not made (video disabled)."
            return
        if self.error is not None:
            self.text = f"Not made: the {VIDEO_MODE} sweep failed ({self.error})."
            return
        if vh is None:
            self.text = f"Not made: {VIDEO_MODE} survives no height of the sweep."
            return
        vpath = out / "video_impact_glide.mp4"
        vspec = RunSpec("platform", VIDEO_MODE, vh, s.seed, str(vpath))
        wc = _walk_command(vspec, self.base, vpath, "--video")
        if wc is not None:
            self.alone.append(wc)
        if self.progress is not None:
            self.progress.note(f"video: {vspec.label} -> {vpath} (beside the other sweeps)")
        vrun = logged_run(vspec, self.base)
        if vrun.error is not None:
            self.text = f"Not made: the walk failed ({vrun.error})."
        elif vrun.video_error is not None:
            self.text = (f"Not made: rendering is unavailable here ({vrun.video_error}). "
                         f"The walk itself: {_run_line(vrun)}.")
        else:
            self.files.append(vpath.name)
            self.text = (f"{VIDEO_MODE} at {fmt_cm(vh)} cm, the largest height it survives in "
                         f"this sweep: {_run_line(vrun)}.")


def reproduce(
    settings: ReproduceSettings,
    progress: SweepProgressPrinter | None = None,
    *,
    make_exec: Callable[[str, int, str | None], Executor] = make_executor,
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
    out.mkdir(parents=True, exist_ok=True)
    base = paper_config(s.base)  # Table 1 is the paper's experiment: every switch off
    cmd = s.command or f"eventwalk reproduce --out {shlex.quote(str(out))}" + (
        " --quick" if s.quick else "") + f" --workers {s.workers}"
    edge_step = drop_step(base)
    obstacle_step = next(
        (fs.index for fs in planned_footholds(base)
         if DEFAULT_OBSTACLE_X[0] < float(fs.pos[0]) < DEFAULT_OBSTACLE_X[1]),
        None,
    )
    files: list[Path] = []
    db_path = out / "sweeps.sqlite"

    # 1. the figure walks (logged); 2. the sweeps; 3. the video
    fig_heights = tuple(dict.fromkeys((*s.fig9_heights, s.fig8_height)))
    specs = [RunSpec("platform", m, h, s.seed) for h in fig_heights for m in MODES]
    specs += [RunSpec("obstacle", m, s.obstacle_height, s.seed) for m in MODES]
    executor = make_exec(s.executor, s.workers, s.address)
    try:
        with RunStore(db_path) as store:
            t0 = time.perf_counter()
            runs = _run_logged(specs, executor, base, progress)
            t_fig_runs = time.perf_counter() - t0
            seeded = 0
            for spec, run in runs.items():
                if spec.scenario == "platform" and run.ok and run.result is not None:
                    key = platform_key(spec.mode, spec.height_m, base=base, seed=s.seed)
                    seeded += int(store.put(key, sweep_result(run.result)))
            t0 = time.perf_counter()
            # impact+glide first: its largest height is the video's, and the video walk
            # then runs in a thread of this process beside the other two sweeps
            order = [VIDEO_MODE] + [m for m in MODES if m != VIDEO_MODE]
            sweeps, errors = sweep_modes(
                order[:1], 0.0, s.sweep_increment, s.sweep_stop, executor=executor,
                store=store, base=base, seed=s.seed, progress=progress, keep_going=True,
            )
            video = _VideoJob(s, out, base, sweeps, errors, progress)
            video.start()
            more, more_errors = sweep_modes(
                order[1:], 0.0, s.sweep_increment, s.sweep_stop, executor=executor,
                store=store, base=base, seed=s.seed, progress=progress, keep_going=True,
            )
            sweeps.update(more)
            errors.update(more_errors)
            t_sweeps = time.perf_counter() - t0
            n_rows = len(store)
            video.join()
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

    video_text, video_files, video_alone, t_video = (
        video.text, video.files, video.alone, video.wall_time_s)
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
    sweep_cmd = (
        f"eventwalk sweep --mode all --start 0 --increment {inc:g} --stop {stop:g} "
        f"--workers {s.workers} --executor {s.executor}"
        + (f" --address {s.address}" if s.address else "")
        + f" --seed {s.seed} --db {shlex.quote(str(db_path))}"
        f" --json {shlex.quote(str(out / 'sweeps.json'))}"
    )
    table_body = table1_markdown(table)
    table_body += (
        f"\n{n_rows} runs are in the store; {seeded} of them were added by this reproduction's "
        "figure walks (the same walks, so the sweeps reuse them).\n"
    )
    if errors:
        table_body += "\nModes whose sweep could not run: " + "; ".join(
            f"{m}: {e}" for m, e in errors.items()) + "\n"
    walks_alone: dict[str, list[str]] = {}
    for spec in specs:
        name = f"walk_{spec.scenario}_{fmt_cm(spec.height_m)}cm_{spec.mode}.png"
        wc = _walk_command(spec, base, out / name)
        if wc is not None:
            walks_alone.setdefault(spec.scenario, []).append(wc)

    def pitch_body(fig: Any, scenario: str, hs: Sequence[float]) -> str:
        lines = ["| run | result | touchdowns | end of SSP at the edge [s] | impact / glide "
                 "cycles |", "| --- | --- | --- | --- | --- |"]
        td_steps = obst_steps if scenario == "obstacle" else edge_steps
        for h in hs:
            for m in MODES:
                run = runs[RunSpec(scenario, m, h, s.seed)]
                label = f"{m} @ {fmt_cm(h)} cm"
                t_end = fig.ssp_end.get(label)
                pc = _phase_counts(run)
                lines.append(
                    f"| {label} | {_run_line(run)} | {_touchdowns_text(run, td_steps)} | "
                    f"{'-' if t_end is None else f'{t_end:.3f}'} | "
                    f"{pc.get('impact', 0)} / {pc.get('glide', 0)} |"
                )
        shown = ", ".join(fig.shown) or "none"
        omitted = "; ".join(f"{k}: {v}" for k, v in fig.omitted.items()) or "none"
        return (
            "Pitch is the controller's IMU estimate (log column `pitch_deg`); the end of the "
            f"SSP of step {edge_step} (the step over the edge) is taken from the log's `phase` "
            "and `step` columns, touchdowns from the controller's events.\n\n"
            + "\n".join(lines) + f"\n\nDrawn: {shown}. Left out: {omitted}.\n"
        )

    survivors = [
        m for m in MODES
        if (r := runs[RunSpec("obstacle", m, s.obstacle_height, s.seed)]).ok and not r.fell
    ]
    obstacle_body = (
        f"Terrain `obstacle`: the platform ({fmt_cm(s.obstacle_height)} cm, above the paper's "
        "3.4 cm limit of the normal control), then a "
        f"{fmt_cm(DEFAULT_OBSTACLE_HEIGHT)} cm box on the ground under step "
        f"{obstacle_step}'s foothold: a late contact at step {edge_step}, then an early one "
        f"at step {obstacle_step}.\n\n"
    ) + pitch_body(fig11, "obstacle", [s.obstacle_height]) + (
        f"\nModes that survive the obstacle scenario: {', '.join(survivors) or 'none'} "
        "(paper: only impact+glide).\n"
    )
    glide_body = (
        f"impact+glide at {fmt_cm(s.fig8_height)} cm, normal beside it for the same time window. "
        f"{fig8.note}.\n"
    )
    all_cycles = {m: _phase_counts(runs[RunSpec("platform", m, s.fig8_height, s.seed)])
                  for m in MODES}
    phase_lines = [f"| mode (platform {fmt_cm(s.fig8_height)} cm) | DSP | SSP | impact | glide |",
                   "| --- | --- | --- | --- | --- |"]
    for m, pc in all_cycles.items():
        phase_lines.append(f"| {m} | {pc.get('DSP', 0)} | {pc.get('SSP', 0)} | "
                           f"{pc.get('impact', 0)} | {pc.get('glide', 0)} |")
    phase_body = (
        "Control cycles spent in each phase of the controller's log. Modes with no impact or "
        "glide cycles behave like `normal` (the event phases did not run).\n\n"
        + "\n".join(phase_lines) + "\n"
    )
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
        ("executor", f"{s.executor}, {s.workers} workers"),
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
            pitch_body(fig9, "platform", s.fig9_heights), cmd,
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
        "video": video_files[0] if video_files else None, "video_note": video_text,
        "glide_cycles_fig8": fig8.glide_cycles,
        "obstacle_survivors": survivors,
    }, indent=2) + "\n")
    files.append(out / "summary.json")
    return ReproduceResult(out, report, table, sweeps, errors, wall, files)


def stderr_progress() -> SweepProgressPrinter:
    """The progress display on ``sys.stderr`` (a bar on a terminal)."""
    return SweepProgressPrinter(sys.stderr)
