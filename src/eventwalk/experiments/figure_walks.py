"""The reproduction's logged walks: the figure walks, run on the executor (each platform
walk's result stored as it finishes), and the video walks, in threads of this process beside
the sweeps. Each walk is :func:`eventwalk.experiments.scenarios.logged_run`."""

from __future__ import annotations

import threading
import time
from collections.abc import Mapping, Sequence
from functools import partial
from pathlib import Path

from eventwalk.config import RunConfig
from eventwalk.experiments import report_sections as sections
from eventwalk.experiments import scenarios
from eventwalk.experiments.executors import Executor
from eventwalk.experiments.scenarios import (
    LoggedRun,
    RunSpec,
    fmt_cm,
    one_line,
    platform_key,
    sweep_result,
)
from eventwalk.experiments.store import RunStore
from eventwalk.experiments.sweep import ModeProgress, SweepResult


def run_figure_walks(
    specs: Sequence[RunSpec],
    executor: Executor,
    base: RunConfig,
    progress: ModeProgress | None,
    store: RunStore,
) -> tuple[dict[RunSpec, LoggedRun], int]:
    """The figure walks; each platform walk's result goes into ``store`` as it finishes
    (returned: the runs and how many rows they added)."""
    out: dict[RunSpec, LoggedRun] = {}
    fn = partial(scenarios.logged_run, base=base)
    added = 0
    try:
        for spec, run in executor.map_unordered(fn, list(specs)):
            out[spec] = run
            if spec.scenario == "platform" and run.ok and run.result is not None:
                key = platform_key(spec.mode, spec.height_m, base=base, seed=spec.seed)
                added += int(store.put(key, sweep_result(run.result)))
            _note_walk(progress, spec, run)
    except Exception as e:  # a worker died (logged_run itself never raises)
        for spec in specs:
            if spec not in out:
                out[spec] = LoggedRun(spec, None, None, error=one_line(e))
                _note_walk(progress, spec, out[spec])
    return out, added


def _note_walk(progress: ModeProgress | None, spec: RunSpec, run: LoggedRun) -> None:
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


def video_file(mode: str) -> str:
    """The video's file name of ``mode``: ``video_impact_glide_height.mp4``."""
    return "video_" + mode.replace("+", "_") + ".mp4"


class VideoJob(threading.Thread):
    """The video walk of ``mode`` at its largest height in ``sweeps`` (none if not
    ``enabled`` or its sweep failed, in ``errors``), in a thread of this process.

    It runs while the other modes' sweeps keep the workers busy (the main thread only waits
    for their results), so rendering costs little extra wall time. Never raises: what went
    wrong is in :attr:`text`.
    """

    def __init__(
        self,
        mode: str,
        enabled: bool,
        seed: int,
        out: Path,
        base: RunConfig,
        sweeps: Mapping[str, SweepResult],
        errors: Mapping[str, str],
        progress: ModeProgress | None,
    ) -> None:
        super().__init__(name=f"eventwalk-video-{mode}", daemon=True)
        self.mode, self.out, self.base, self.progress = mode, out, base, progress
        self.enabled, self.seed = enabled, seed
        self.height = sweeps[mode].max_height_m if mode in sweeps else None
        self.error = errors.get(mode)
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
        out, vh, mode = self.out, self.height, self.mode
        if not self.enabled:
            self.text = "Not made (video disabled)."
            return
        if self.error is not None:
            self.text = f"Not made: the {mode} sweep failed ({self.error})."
            return
        if vh is None:
            self.text = f"Not made: {mode} survives no height of the sweep."
            return
        vpath = out / video_file(mode)
        vspec = RunSpec("platform", mode, vh, self.seed, str(vpath))
        wc = sections.walk_command(vspec, self.base, vpath, "--video")
        if wc is not None:
            self.alone.append(wc)
        if self.progress is not None:
            self.progress.note(f"video: {vspec.label} -> {vpath} (beside the other sweeps)")
        vrun = scenarios.logged_run(vspec, self.base)
        if vrun.error is not None:
            self.text = f"Not made: the walk failed ({vrun.error})."
        elif vrun.video_error is not None:
            self.text = (f"Not made: rendering is unavailable here ({vrun.video_error}). "
                         f"The walk itself: {sections.run_line(vrun)}.")
        else:
            self.files.append(vpath.name)
            self.text = (f"{mode} at {fmt_cm(vh)} cm, the largest height it survives in "
                         f"this sweep: {sections.run_line(vrun)}.")
