"""Table 1 and the reproduction report (``report.md``), from sweep results and figure notes.

Pure functions of their inputs (no simulation here), so they can be tested on small fake
results: :func:`table1` builds the JSON object of Table 1 beside the paper's values,
:func:`table1_markdown` its Markdown, :func:`render_report` the whole report.
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from eventwalk.config import MODES
from eventwalk.experiments.scenarios import fmt_cm
from eventwalk.experiments.sweep import SweepResult

PAPER_TABLE1_CM: dict[str, float] = {"normal": 3.4, "impact": 7.7, "impact+glide": 8.7}
"""Paper, Table 1: the largest platform height each mode survives [cm]."""
RATIOS = (
    ("impact", "normal"), ("impact+glide", "impact"), ("impact+glide+height", "impact+glide")
)
"""The ratios of Table 1's heights reported: impact/normal, impact+glide/impact (the
paper's) and impact+glide+height/impact+glide (beyond the paper, issue 10)."""


def ratio(num: float | None, den: float | None) -> float | None:
    """``num / den``, ``None`` if either is missing or ``den`` is 0."""
    if num is None or den is None or den == 0:
        return None
    return num / den


def table1(
    sweeps: Mapping[str, SweepResult],
    errors: Mapping[str, str] | None = None,
    *,
    increment_m: float,
    stop_m: float,
) -> dict[str, Any]:
    """The JSON object of Table 1: per mode the sweep's answer and the paper's, and ratios.

    ``errors`` names the modes whose sweep could not run (the message). A mode that survived
    every height up to ``stop_m`` has ``failure == 'stop'``: its true limit is higher.
    """
    errors = dict(errors or {})
    modes: dict[str, Any] = {}
    known = set(sweeps) | set(errors)
    order = [m for m in MODES if m in known] + sorted(known - set(MODES))
    for mode in order:
        paper = PAPER_TABLE1_CM.get(mode)
        sw = sweeps.get(mode)
        if sw is None:
            modes[mode] = {
                "max_height_m": None, "failure": None, "failure_joint": None,
                "failure_height_m": None, "n_runs": 0, "n_computed": 0, "n_cached": 0,
                "paper_max_height_m": None if paper is None else paper / 100,
                "error": errors.get(mode, "not run"),
            }
            continue
        modes[mode] = {
            "max_height_m": sw.max_height_m,
            "failure": sw.failure,
            "failure_joint": sw.failure_joint,
            "failure_height_m": sw.failure_height_m,
            "n_runs": len(sw.runs),
            "n_computed": sw.n_computed,
            "n_cached": sw.n_cached,
            "paper_max_height_m": None if paper is None else paper / 100,
            "error": None,
        }
    ratios: dict[str, Any] = {}
    for num, den in RATIOS:
        a, b = modes.get(num, {}), modes.get(den, {})
        pa, pb = PAPER_TABLE1_CM.get(num), PAPER_TABLE1_CM.get(den)
        ratios[f"{num}/{den}"] = {
            "ours": ratio(a.get("max_height_m"), b.get("max_height_m")),
            "paper": ratio(pa, pb),
            "lower_bound": a.get("failure") == "stop" or b.get("failure") == "stop",
        }
    return {"increment_m": increment_m, "stop_m": stop_m, "modes": modes, "ratios": ratios}


def _height_cell(row: Mapping[str, Any], stop_m: float) -> str:
    if row.get("error"):
        return "not measured"
    h = row["max_height_m"]
    if row["failure"] == "stop":
        return f">= {fmt_cm(h)} (no failure up to {fmt_cm(stop_m)} cm)"
    if h is None:
        return f"none (failed at {fmt_cm(row['failure_height_m'])} cm)"
    return fmt_cm(h)


def _failure_cell(row: Mapping[str, Any]) -> str:
    if row.get("error"):
        return f"error: {row['error']}"
    f = row["failure"]
    if f == "stop":
        return "none up to the stop"
    at = f" at {fmt_cm(row['failure_height_m'])} cm"
    if f == "joint_limit":
        return f"joint limit ({row['failure_joint'] or '?'}){at}"
    return f"fall{at}"


def _fmt_ratio(r: Mapping[str, Any]) -> str:
    v = r["ours"]
    if v is None:
        return "-"
    return f"{v:.2f}" + (" (bound)" if r["lower_bound"] else "")


def table1_markdown(table: Mapping[str, Any]) -> str:
    """Table 1 in Markdown: ours beside the paper's, what ended each sweep, the ratios."""
    stop = float(table["stop_m"])
    lines = [
        "| control mode | max platform height, ours [cm] | paper [cm] | what ended the sweep "
        "| runs up to the first failure (computed now / reused from the store) |",
        "| --- | --- | --- | --- | --- |",
    ]
    for mode, row in table["modes"].items():
        paper = row["paper_max_height_m"]
        lines.append(
            f"| {mode} | {_height_cell(row, stop)} | {fmt_cm(paper)} | {_failure_cell(row)} "
            f"| {row['n_runs']} ({row['n_computed']} / {row['n_cached']}) |"
        )
    lines += ["", "| ratio | ours | paper |", "| --- | --- | --- |"]
    for name, r in table["ratios"].items():
        p = r["paper"]
        lines.append(f"| {name} | {_fmt_ratio(r)} | {'-' if p is None else f'{p:.2f}'} |")
    lines.append("")
    lines.append(
        f"Heights raised from 0 in steps of {fmt_cm(table['increment_m'])} cm up to "
        f"{fmt_cm(stop)} cm; a mode's height is the largest one before its first fall or "
        "joint limit."
    )
    return "\n".join(lines) + "\n"


def table1_json(table: Mapping[str, Any]) -> str:
    return json.dumps(table, indent=2) + "\n"


@dataclass
class ReportPiece:
    """One section of the report: a result, the command that made it, its files."""

    title: str
    body: str
    """Markdown text (findings, tables)."""
    command: str
    """The exact command that made this piece."""
    images: list[str] = field(default_factory=list)
    """Image files (relative to the report) to show."""
    files: list[str] = field(default_factory=list)
    """Other files (relative to the report) to link."""
    alone: list[str] = field(default_factory=list)
    """Commands that make the same runs alone (optional)."""
    wall_time_s: float | None = None


@dataclass
class ReportDoc:
    """The whole report."""

    title: str
    command: str
    facts: list[tuple[str, str]]
    """``(name, value)`` lines at the top: version, wall time, settings."""
    pieces: Sequence[ReportPiece]


def render_report(doc: ReportDoc) -> str:
    """``report.md``: the facts, then every piece with its command, images and files."""
    out = [f"# {doc.title}", "", f"Made by `{doc.command}`.", ""]
    for name, value in doc.facts:
        out.append(f"- **{name}**: {value}")
    out.append("")
    for piece in doc.pieces:
        out += [f"## {piece.title}", ""]
        meta = f"Made by `{piece.command}`"
        if piece.wall_time_s is not None:
            meta += f" (this part: {piece.wall_time_s:.1f} s wall time)"
        out += [meta + ".", ""]
        if piece.alone:
            out.append("The same runs alone:")
            out.append("")
            out.append("```")
            out += piece.alone
            out.append("```")
            out.append("")
        out += [piece.body.rstrip(), ""]
        for img in piece.images:
            out += [f"![{piece.title}]({img})", ""]
        if piece.files:
            out.append("Files: " + ", ".join(f"[{f}]({f})" for f in piece.files))
            out.append("")
    return "\n".join(out).rstrip() + "\n"
