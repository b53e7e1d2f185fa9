"""The Markdown of the reproduction report's sections, from the runs and figures.

Pure text from the results :func:`~eventwalk.experiments.reproduce.reproduce` gathered (no
simulation here): the Table 1 section, the pitch tables of Figs. 9 and 10-11, the glide
note of Fig. 8, the phase counts, and the ``eventwalk`` command lines that make the same
runs alone. :mod:`eventwalk.experiments.report` assembles them into ``report.md``.
"""

from __future__ import annotations

import shlex
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

from eventwalk.config import MODES, RunConfig
from eventwalk.experiments.report import table1_markdown
from eventwalk.experiments.scenarios import LoggedRun, RunSpec, fmt_cm, mode_config
from eventwalk.paper import paper_config
from eventwalk.sim.terrain import DEFAULT_OBSTACLE_HEIGHT

Runs = Mapping[RunSpec, LoggedRun]


def walk_command(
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
    paper = cli != wanted and paper_config(cli) == wanted  # reproduce: the paper's controller
    if cli != wanted and not paper:
        return None
    return (
        f"eventwalk walk --mode {spec.mode} --terrain {spec.scenario} "
        f"--height {spec.height_m:g} --steps {g.n_steps} --step-length {g.step_length:g} "
        f"--step-time {g.step_time:g} --seed {spec.seed}{' --paper' * paper} {flag} "
        f"{shlex.quote(str(path))}"
    )


def sweep_command(
    inc: float, stop: float, workers: int, executor: str, address: str | None, seed: int,
    db_path: Path, json_path: Path,
) -> str:
    """The ``eventwalk sweep`` line that makes the same sweeps alone."""
    return (
        f"eventwalk sweep --mode all --start 0 --increment {inc:g} --stop {stop:g} "
        f"--workers {workers} --executor {executor}"
        + (f" --address {address}" if address else "")
        + f" --seed {seed} --db {shlex.quote(str(db_path))}"
        f" --json {shlex.quote(str(json_path))}"
    )


def phase_counts(run: LoggedRun) -> dict[str, int]:
    """Control cycles per phase in the run's log (empty without a log)."""
    from eventwalk.experiments.walk import PHASES, WalkLog

    if run.log is None:
        return {}
    code = WalkLog(run.log).column("phase").astype(int)
    return {p: int((code == i).sum()) for i, p in enumerate(PHASES)}


def touchdowns_text(run: LoggedRun, steps: Iterable[int]) -> str:
    """``step k: <kind> at t s[, glide g s]`` for each of ``steps``, joined by ``; ``."""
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


def run_line(run: LoggedRun) -> str:
    """The outcome of a walk in a few words (or why it did not run)."""
    if run.error is not None:
        return f"run failed: {run.error}"
    assert run.result is not None
    r = run.result
    status = "fell" if r["fell"] else ("joint limit" if r["joint_limit"] else "walked")
    return (
        f"{status}, {r['steps_completed']} steps, {r['distance_m']:.2f} m, "
        f"max abs pitch {r['max_abs_pitch_deg']:.2f} deg"
    )


def table_section(
    table: Mapping[str, Any], n_rows: int, seeded: int, errors: Mapping[str, str]
) -> str:
    """Table 1 with the store's row count and the modes whose sweep could not run."""
    table_body = table1_markdown(table)
    table_body += (
        f"\n{n_rows} runs are in the store; {seeded} of them were added by this reproduction's "
        "figure walks (the same walks, so the sweeps reuse them).\n"
    )
    if errors:
        table_body += "\nModes whose sweep could not run: " + "; ".join(
            f"{m}: {e}" for m, e in errors.items()) + "\n"
    return table_body


def pitch_section(
    fig: Any, runs: Runs, scenario: str, hs: Sequence[float], seed: int,
    td_steps: Sequence[int], edge_step: int | None,
) -> str:
    """The table under a pitch figure (Fig. 9, Fig. 10-11): per run its outcome, the
    touchdowns of ``td_steps``, the end of the SSP at the edge and the event cycles."""
    lines = ["| run | result | touchdowns | end of SSP at the edge [s] | impact / glide "
             "cycles |", "| --- | --- | --- | --- | --- |"]
    for h in hs:
        for m in MODES:
            run = runs[RunSpec(scenario, m, h, seed)]
            label = f"{m} @ {fmt_cm(h)} cm"
            t_end = fig.ssp_end.get(label)
            pc = phase_counts(run)
            lines.append(
                f"| {label} | {run_line(run)} | {touchdowns_text(run, td_steps)} | "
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


def obstacle_section(
    fig11: Any, runs: Runs, obstacle_height: float, seed: int, td_steps: Sequence[int],
    edge_step: int | None, obstacle_step: int | None,
) -> tuple[str, list[str]]:
    """The Fig. 10-11 section and the modes that walk through the obstacle scenario."""
    survivors = [
        m for m in MODES
        if (r := runs[RunSpec("obstacle", m, obstacle_height, seed)]).ok and not r.fell
    ]
    obstacle_body = (
        f"Terrain `obstacle`: the platform ({fmt_cm(obstacle_height)} cm, above the paper's "
        "3.4 cm limit of the normal control), then a "
        f"{fmt_cm(DEFAULT_OBSTACLE_HEIGHT)} cm box on the ground under step "
        f"{obstacle_step}'s foothold: a late contact at step {edge_step}, then an early one "
        f"at step {obstacle_step}.\n\n"
    ) + pitch_section(fig11, runs, "obstacle", [obstacle_height], seed, td_steps,
                      edge_step) + (
        f"\nModes that survive the obstacle scenario: {', '.join(survivors) or 'none'} "
        "(paper: only impact+glide).\n"
    )
    return obstacle_body, survivors


def glide_section(fig8_height: float, fig8: Any) -> str:
    """The Fig. 8 section: which walks the top view shows, and its note."""
    return (
        f"impact+glide at {fmt_cm(fig8_height)} cm, normal beside it for the same time window. "
        f"{fig8.note}.\n"
    )


def phase_section(runs: Runs, fig8_height: float, seed: int) -> str:
    """The control cycles each mode spent in each phase at the Fig. 8 height."""
    all_cycles = {m: phase_counts(runs[RunSpec("platform", m, fig8_height, seed)])
                  for m in MODES}
    phase_lines = [f"| mode (platform {fmt_cm(fig8_height)} cm) | DSP | SSP | impact | glide |",
                   "| --- | --- | --- | --- | --- |"]
    for m, pc in all_cycles.items():
        phase_lines.append(f"| {m} | {pc.get('DSP', 0)} | {pc.get('SSP', 0)} | "
                           f"{pc.get('impact', 0)} | {pc.get('glide', 0)} |")
    return (
        "Control cycles spent in each phase of the controller's log. Modes with no impact or "
        "glide cycles behave like `normal` (the event phases did not run).\n\n"
        + "\n".join(phase_lines) + "\n"
    )
