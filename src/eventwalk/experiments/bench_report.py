"""What ``eventwalk bench`` writes: the table, its JSON, the per-run CSV and the figure.

Per family and mode (:func:`bench_stats`): courses, successes, the success rate with its
95 % Wilson interval, falls and joint limits (a fall counts first, as in the sweep), the
median over the courses of each walk's largest |pitch| and |roll|. The figure
(:func:`plot_bench`) is built on :class:`matplotlib.figure.Figure` alone (no pyplot, the
global backend is left as it is): success rate against difficulty, one panel per family,
one line per mode, the difficulty range of each family cut into :data:`N_BINS` bins.
"""

from __future__ import annotations

import csv
import json
import statistics
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from eventwalk.courses import FAMILIES
from eventwalk.experiments.bench import BenchRuns, wilson_interval

N_BINS = 4
MODE_COLORS = {"normal": "tab:red", "impact": "tab:blue", "impact+glide": "tab:green",
               "impact+glide+height": "tab:purple"}
MODE_LINES = {"normal": ("o-", 2.2), "impact": ("s--", 1.4), "impact+glide": ("^-", 1.0),
              "impact+glide+height": ("v:", 1.0)}
"""Marker, line style and width per mode: modes with equal rates stay visible."""
CSV_COLUMNS = ("family", "course_seed", "mode", "difficulty_m", "success", "failure",
               "steps_completed", "planned_steps", "max_abs_pitch_deg", "max_abs_roll_deg",
               "failure_detail", "failure_joint")


def _select(runs: BenchRuns, family: str, mode: str) -> list[dict[str, Any]]:
    return [r for r in runs.results if r["family"] == family and r["mode"] == mode]


def mode_stats(results: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """The JSON object of one family and mode (keys: the issue's, in its order)."""
    n = len(results)
    k = sum(1 for r in results if r["success"])
    lo, hi = wilson_interval(k, n)
    falls = sum(1 for r in results if r["fell"])
    limits = sum(1 for r in results if r["joint_limit"] and not r["fell"])
    pitch = [float(r["max_abs_pitch_deg"]) for r in results]
    return {
        "courses": n,
        "succeeded": k,
        "rate": k / n if n else 0.0,
        "ci95": [lo, hi],
        "falls": falls,
        "joint_limits": limits,
        "median_max_pitch_deg": statistics.median(pitch) if pitch else None,
    }


def median_roll(results: Sequence[dict[str, Any]]) -> float | None:
    roll = [float(r["max_abs_roll_deg"]) for r in results]
    return statistics.median(roll) if roll else None


def bench_stats(runs: BenchRuns) -> dict[str, dict[str, dict[str, Any]]]:
    return {f: {m: mode_stats(_select(runs, f, m)) for m in runs.modes} for f in runs.families}


def bench_json(runs: BenchRuns, wall_time_s: float) -> dict[str, Any]:
    """The ``--json`` object: exactly ``seed``, ``courses``, ``wall_time_s``, ``paper``,
    ``families``."""
    return {
        "seed": runs.seed,
        "courses": runs.n_courses,
        "wall_time_s": wall_time_s,
        "paper": runs.paper,
        "families": bench_stats(runs),
    }


def write_csv(runs: BenchRuns, path: Path) -> None:
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(CSV_COLUMNS)
        for r in runs.results:
            w.writerow(["" if r.get(c) is None else r.get(c) for c in CSV_COLUMNS])


def _pct(x: float) -> str:
    return f"{100 * x:.0f}"


def _cpu_line(runs: BenchRuns) -> list[str]:
    """The runs' own CPU time (the cost on idle cores; wall time counts any other load)."""
    cpu = [float(r["cpu_time_s"]) for r in runs.results if r.get("cpu_time_s") is not None]
    if not cpu:
        return []
    return [f"CPU time of the runs (of {len(cpu)} that record it): {sum(cpu):.0f} s, "
            f"{sum(cpu) / len(cpu):.2f} s per run; on 2 idle cores the {len(runs.results)} "
            f"runs take about {sum(cpu) / len(cpu) * len(runs.results) / 2 / 60:.1f} min.", ""]


def failure_label(run: Mapping[str, Any]) -> str:
    """How a failed run ended, for the list of failed courses: ``fall`` (``fall
    sideways`` when its largest roll exceeds its largest pitch), ``joint_limit``, or
    ``steps`` (cut short with neither)."""
    failure = run["failure"] or "steps"
    if failure == "fall" and run["max_abs_roll_deg"] > run["max_abs_pitch_deg"]:
        return "fall sideways"
    return str(failure)


def bench_markdown(runs: BenchRuns, wall_time_s: float, command: str, figure: str) -> str:
    """``bench.md``: the table per family and mode, and the failed courses to replay."""
    stats = bench_stats(runs)
    lines = [
        "# eventwalk bench", "",
        f"`{command}`: {runs.n_courses} courses per family, seed {runs.seed}, "
        f"{'the paper controller (--paper)' if runs.paper else 'the default controller'}; "
        f"{runs.n_computed} runs computed, {runs.n_cached} from the store, "
        f"{wall_time_s:.0f} s.", "",
        *_cpu_line(runs),
        "Success: no fall, no joint limit, every planned step taken. The interval is the "
        "95 % Wilson score interval; max |pitch| and |roll| are medians over the courses of "
        "each walk's largest value.", "",
        "| family | mode | success | 95 % CI | falls | joint limits | max pitch [deg] "
        "| max roll [deg] |",
        "| --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for f in runs.families:
        for m in runs.modes:
            s = stats[f][m]
            lo, hi = s["ci95"]
            roll = median_roll(_select(runs, f, m))
            pitch = s["median_max_pitch_deg"]
            lines.append(
                f"| {f} | {m} | {s['succeeded']}/{s['courses']} ({_pct(s['rate'])} %) "
                f"| {_pct(lo)}-{_pct(hi)} % | {s['falls']} | {s['joint_limits']} "
                f"| {'' if pitch is None else f'{pitch:.2f}'} "
                f"| {'' if roll is None else f'{roll:.2f}'} |"
            )
    lines += ["", f"![success against difficulty]({figure})", "", "## Failed courses", "",
              "Replay one: `eventwalk bench --export FAMILY SEED course.toml` then "
              "`eventwalk walk --terrain course.toml --mode MODE --json walk.json`. A fall "
              "is sideways when the walk's largest roll exceeds its largest pitch.", ""]
    for f in runs.families:
        for m in runs.modes:
            bad = [r for r in _select(runs, f, m) if not r["success"]]
            if bad:
                txt = ", ".join(f"{r['course_seed']} ({100 * r['difficulty_m']:.1f} cm, "
                                f"{failure_label(r)})" for r in bad)
                lines.append(f"- {f}, {m}: {txt}")
    return "\n".join(lines) + "\n"


def plot_bench(runs: BenchRuns, path: Path) -> None:
    """Success rate against difficulty: one panel per family, one line per mode."""
    from matplotlib.figure import Figure

    n = len(runs.families)
    cols = min(4, n)
    rows = (n + cols - 1) // cols
    fig = Figure(figsize=(3.6 * cols, 3.0 * rows))
    axes = fig.subplots(rows, cols, squeeze=False)
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    for ax, f in zip(axes.flat, runs.families, strict=False):
        lo, hi = FAMILIES[f].difficulty_range
        width = (hi - lo) / N_BINS
        centres = [100 * (lo + (b + 0.5) * width) for b in range(N_BINS)]
        for m in runs.modes:
            rates: list[float] = []
            for b in range(N_BINS):
                res = [r for r in _select(runs, f, m)
                       if min(N_BINS - 1, int((r["difficulty_m"] - lo) / width)) == b]
                rates.append(sum(r["success"] for r in res) / len(res) if res
                             else float("nan"))
            style, lw = MODE_LINES.get(m, ("o-", 1.2))
            ax.plot(centres, rates, style, color=MODE_COLORS.get(m, "0.3"), label=m, lw=lw,
                    ms=4)
        ax.set_title(f, fontsize=10)
        ax.set_xlim(100 * lo, 100 * hi)
        ax.set_ylim(-0.05, 1.05)
        ax.set_xlabel("difficulty [cm] (bins of a quarter of the range)", fontsize=8)
        ax.set_ylabel("success rate", fontsize=8)
        ax.grid(alpha=0.3)
    axes.flat[0].legend(fontsize=7)
    fig.suptitle(f"eventwalk bench: seed {runs.seed}, {runs.n_courses} courses per family"
                 f"{' (--paper)' if runs.paper else ''}", fontsize=11)
    fig.tight_layout()
    fig.savefig(path, dpi=100)


def write_outputs(
    runs: BenchRuns, out: Path, wall_time_s: float, command: str
) -> dict[str, Any]:
    """``bench.md``, ``bench.json``, ``bench_runs.csv`` and ``bench.png`` in ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    doc = bench_json(runs, wall_time_s)
    (out / "bench.json").write_text(json.dumps(doc, indent=2) + "\n")
    write_csv(runs, out / "bench_runs.csv")
    plot_bench(runs, out / "bench.png")
    (out / "bench.md").write_text(bench_markdown(runs, wall_time_s, command, "bench.png"))
    return doc
