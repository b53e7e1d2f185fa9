"""The paper's figures made from real runs (matplotlib ``Figure`` objects, no pyplot: the
global backend is never switched).

* :func:`plot_pitch_modes` (Fig. 9, Fig. 11): upper-body pitch against time, one curve per
  control mode; a mode that falls (or whose run failed) is left out and named in the figure;
  the end of the SSP of the step over the platform edge is marked per mode, taken from the
  controller's log (its ``phase`` and ``step`` columns), and the touchdown events of that
  step (and of the obstacle step) from the controller's event list.
* :func:`plot_glide_topview` (Fig. 8-like): top view of ZMP and CoG in the glide phase
  against the support polygon and the planned footholds; without glide cycles the figure
  says so.
* :func:`plot_sweep_pitch`: the largest upper-body pitch of every run of the height sweeps.

Every function returns what it showed and left out (for the report); none needs a display.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import Rectangle

from eventwalk.experiments.plots import save
from eventwalk.experiments.scenarios import LoggedRun, fmt_cm
from eventwalk.experiments.sweep import SweepResult
from eventwalk.experiments.walk import PHASES, WalkLog
from eventwalk.planning.footsteps import Footstep
from eventwalk.robot.params import RobotParams

MODE_COLORS = {"normal": "tab:red", "impact": "tab:blue", "impact+glide": "tab:green"}
MODE_STYLES = {"normal": (2.2, "-"), "impact": (1.3, "--"), "impact+glide": (1.0, "-")}
"""Line width and style per mode: identical curves (modes that behave alike) stay visible."""
_SSP = PHASES.index("SSP")
_GLIDE = PHASES.index("glide")


def mode_color(mode: str) -> str:
    return MODE_COLORS.get(mode, "0.3")


def ssp_end_time(log: WalkLog, step: int) -> float | None:
    """When the SSP of ``step`` ended in the log (its last SSP cycle's time plus one cycle).

    ``None`` if the log has no SSP of that step, or the walk ended within it.
    """
    t = log.column("t")
    idx = np.flatnonzero((log.column("phase") == _SSP) & (log.column("step") == step))
    if len(idx) == 0:
        return None
    last = int(idx[-1])
    if last + 1 >= len(t):
        return None
    return float(t[last + 1])


def touchdown(result: Mapping[str, Any], step: int) -> tuple[float, str, float] | None:
    """``(t, kind, glide_s)`` of the touchdown event of ``step``, or ``None``."""
    for e in result.get("events", []):
        if int(e.get("step", -1)) == step:
            return float(e["t_s"]), str(e["kind"]), float(e.get("glide_s", 0.0))
    return None


def _why_left_out(run: LoggedRun) -> str | None:
    if run.error is not None:
        return f"run failed ({run.error})"
    if run.result is None or run.log is None:
        return "no log"
    if run.result.get("fell"):
        detail = str(run.result.get("failure_detail") or "")
        t_end = float(run.result.get("sim_time_s", float("nan")))
        why = detail.split(":", 1)[-1].split(" at t=")[0].strip() if ":" in detail else ""
        return f"fell at t = {t_end:.2f} s" + (f" ({why})" if why else "")
    return None


@dataclass
class PitchFigure:
    """What :func:`plot_pitch_modes` drew."""

    path: Path
    shown: list[str] = field(default_factory=list)
    omitted: dict[str, str] = field(default_factory=dict)
    """Mode -> why it is not drawn (it fell, or its run failed)."""
    ssp_end: dict[str, float | None] = field(default_factory=dict)
    """Mode -> end of the SSP at the edge [s] (from the log)."""
    touchdowns: dict[str, list[tuple[int, float, str]]] = field(default_factory=dict)
    """Mode -> ``(step, t, kind)`` of the marked steps' touchdown events."""


def _pitch_panel(
    ax: Axes,
    runs: Sequence[LoggedRun],
    edge_step: int | None,
    event_steps: Sequence[int],
    info: PitchFigure,
    heading: str,
) -> None:
    notes: list[str] = []
    shown_here = 0
    for run in runs:
        mode = run.spec.mode
        label = f"{mode} @ {fmt_cm(run.spec.height_m)} cm"
        why = _why_left_out(run)
        if why is not None:
            info.omitted[label] = why
            notes.append(f"{mode} not shown: {why}")
            continue
        assert run.log is not None and run.result is not None
        log = WalkLog(run.log)
        color = mode_color(mode)
        t = log.column("t")
        pitch = log.column("pitch_deg")
        extra = " (joint limit)" if run.result.get("joint_limit") else ""
        width, style = MODE_STYLES.get(mode, (1.0, "-"))
        ax.plot(t, pitch, color=color, lw=width, ls=style, label=f"{mode}{extra}")
        info.shown.append(label)
        shown_here += 1
        if edge_step is not None:
            t_end = ssp_end_time(log, edge_step)
            info.ssp_end[label] = t_end
            if t_end is not None:
                ax.axvline(t_end, color=color, ls="--", lw=0.9, alpha=0.8)
        marks: list[tuple[int, float, str]] = []
        for k in event_steps:
            td = touchdown(run.result, k)
            if td is None:
                continue
            t_td, kind, _ = td
            marks.append((k, t_td, kind))
            y = float(np.interp(t_td, t, pitch))
            ax.plot([t_td], [y], marker="v" if kind == "late" else "^", color=color, ms=7,
                    mec="k", mew=0.5, ls="none")
        info.touchdowns[label] = marks
    ax.axhline(0.0, color="0.6", lw=0.6)
    ax.set_ylabel("upper-body pitch about y [deg]")
    ax.grid(alpha=0.3)
    ax.set_title(heading, fontsize=10)
    if ax.lines:
        handles, labels = ax.get_legend_handles_labels()
        if handles:
            ax.legend(handles, labels, loc="upper left", fontsize=8)
    text = "\n".join(notes) if notes else ""
    if not shown_here:
        text = (text + "\n" if text else "") + "no mode to show"
    if text:
        ax.text(0.99, 0.02, text, transform=ax.transAxes, ha="right", va="bottom", fontsize=8,
                color="0.25", bbox={"facecolor": "white", "alpha": 0.8, "lw": 0})


def plot_pitch_modes(
    panels: Sequence[tuple[str, Sequence[LoggedRun]]],
    path: str | Path,
    *,
    edge_step: int | None,
    event_steps: Sequence[int] = (),
    title: str,
) -> PitchFigure:
    """Upper-body pitch against time, one panel per ``(heading, runs)``, a curve per run.

    ``edge_step`` is the step over the platform edge: the end of its SSP (from each run's
    log) is a dashed line in the mode's colour. Touchdowns of ``event_steps`` are triangles
    (down: late contact, up: early or nominal).
    """
    info = PitchFigure(Path(path))
    fig = Figure(figsize=(10, 3.6 * len(panels) + 0.6))
    axes = fig.subplots(len(panels), 1, squeeze=False)
    for ax, (heading, runs) in zip(axes[:, 0], panels, strict=True):
        _pitch_panel(ax, runs, edge_step, event_steps, info, heading)
    axes[-1, 0].set_xlabel(
        "t [s]   (dashed: end of the SSP at the platform edge; triangles: touchdown events, "
        "down = late, up = early/nominal)"
    )
    fig.suptitle(title, fontsize=11)
    save(fig, path)
    return info


@dataclass
class GlideFigure:
    """What :func:`plot_glide_topview` drew."""

    path: Path
    glide_cycles: int
    note: str
    window_s: tuple[float, float] | None = None


def _sole(ax: Axes, x: float, y: float, robot: RobotParams, **kw: Any) -> None:
    ax.add_patch(Rectangle((x - robot.heel_back, y - 0.5 * robot.sole_width),
                           robot.sole_length, robot.sole_width, **kw))


def _glide_window(run: LoggedRun, step: int) -> tuple[float, float] | None:
    """From the end of ``step``'s SSP to its touchdown (or the glide's end)."""
    assert run.log is not None and run.result is not None
    log = WalkLog(run.log)
    t0 = ssp_end_time(log, step)
    if t0 is None:
        return None
    td = touchdown(run.result, step)
    t1 = td[0] if td is not None and td[0] > t0 else t0 + 0.1
    return t0, t1


def _topview_panel(
    ax: Axes,
    run: LoggedRun,
    step: int,
    footholds: Sequence[Footstep],
    robot: RobotParams,
    window: tuple[float, float] | None,
    heading: str,
) -> int:
    assert run.log is not None
    log = WalkLog(run.log)
    for fs in footholds:
        if abs(fs.index - step) <= 2:
            _sole(ax, float(fs.pos[0]), float(fs.pos[1]), robot, fill=False, ec="tab:orange",
                  lw=1.0, ls="--")
    t = log.column("t")
    if window is not None:
        in_window = (t >= window[0]) & (t <= window[1])
    else:
        in_window = np.zeros(len(t), dtype=bool)
    glide = (log.column("phase") == _GLIDE) & in_window
    n_glide = int(np.count_nonzero(glide))
    sel = glide if n_glide else in_window
    xs: list[float] = [float(fs.pos[0]) for fs in footholds if abs(fs.index - step) <= 1]
    if sel.any():
        for side, color in (("left", "tab:blue"), ("right", "tab:red")):
            c = log.column(f"{side}_contact")[sel] > 0.5
            if c.mean() > 0.5:
                x = float(np.mean(log.column(f"foot_{side}_x")[sel][c]))
                y = float(np.mean(log.column(f"foot_{side}_y")[sel][c]))
                _sole(ax, x, y, robot, fill=True, fc=color, alpha=0.15, ec=color, lw=1.5)
                ax.plot([], [], color=color, lw=6, alpha=0.3,
                        label=f"support polygon ({side} sole in contact)")
        ax.plot(log.column("zmp_x")[sel], log.column("zmp_y")[sel], ".", color="tab:red",
                ms=2, label="ZMP measured")
        ax.plot(log.column("zmp_ref_x")[sel], log.column("zmp_ref_y")[sel], "-", color="k",
                lw=1.5, label="ZMP reference")
        ax.plot(log.column("cog_x")[sel], log.column("cog_y")[sel], "-", color="tab:green",
                lw=1.5, label="CoG estimate")
        ax.plot(log.column("cog_ref_x")[sel], log.column("cog_ref_y")[sel], ":",
                color="tab:olive", lw=1.5, label="CoG reference")
        for name, color in (("zmp", "tab:red"), ("cog", "tab:green")):
            px, py = log.column(f"{name}_x")[sel], log.column(f"{name}_y")[sel]
            ax.plot(px[:1], py[:1], "o", color=color, ms=6, mec="k", mew=0.5)
            ax.plot(px[-1:], py[-1:], "s", color=color, ms=6, mec="k", mew=0.5)
        xs += [float(v) for v in log.column("cog_x")[sel] if np.isfinite(v)]
    ax.plot([], [], color="tab:orange", ls="--", label="planned footholds (soles)")
    ax.plot([], [], "ko", ms=5, mfc="none", label="first cycle")
    ax.plot([], [], "ks", ms=5, mfc="none", label="last cycle")
    if xs:
        ax.set_xlim(min(xs) - robot.heel_back - 0.05, max(xs) + robot.sole_length + 0.05)
    ax.set_ylim(-0.22, 0.22)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.grid(alpha=0.3)
    ax.set_title(heading, fontsize=10)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.18), fontsize=7, ncol=3)
    return n_glide


def plot_glide_topview(
    run: LoggedRun,
    path: str | Path,
    *,
    step: int,
    footholds: Sequence[Footstep],
    robot: RobotParams,
    compare: LoggedRun | None = None,
) -> GlideFigure:
    """Top view of ZMP and CoG during the glide phase of ``run`` (paper Fig. 8).

    The support polygon is the sole of the foot in contact during the glide, the planned
    footholds around ``step`` are dashed. Without glide cycles the cycles from the end of
    ``step``'s SSP to its touchdown are drawn and the figure says that no glide phase ran.
    ``compare`` (e.g. the normal mode at the same height) gets a panel with the same window.
    """
    path = Path(path)
    ok = [r for r in (run, compare) if r is not None and r.ok and r.log is not None]
    fig = Figure(figsize=(6.5 * max(1, len(ok)), 4.3))
    axes = fig.subplots(1, max(1, len(ok)), squeeze=False)
    if not run.ok or run.log is None:
        note = f"no figure: {run.spec.label}: {run.error or 'no log'}"
        axes[0, 0].text(0.5, 0.5, note, ha="center", va="center", wrap=True,
                        transform=axes[0, 0].transAxes)
        axes[0, 0].set_axis_off()
        fig.savefig(path, dpi=110)
        return GlideFigure(path, 0, note)
    window = _glide_window(run, step)
    n_glide = _topview_panel(axes[0, 0], run, step, footholds, robot, window,
                             f"{run.spec.mode}, {fmt_cm(run.spec.height_m)} cm")
    wlog = WalkLog(run.log)
    n_all = int(np.count_nonzero(wlog.column("phase") == _GLIDE))
    if n_glide:
        assert window is not None
        note = (f"{n_glide} glide cycles after the SSP at the edge (t = {window[0]:.3f} to "
                f"{window[1]:.3f} s, until the touchdown); {n_all} in the whole walk")
    elif n_all:
        note = (f"no glide cycles after the SSP at the edge ({n_all} elsewhere in the walk); "
                "drawn are the cycles from the end of that SSP to the touchdown")
    else:
        note = ("no glide cycles in this run: the controller ran no glide phase; drawn are "
                "the cycles from the end of the SSP at the edge to the touchdown")
    axes[0, 0].text(0.01, 0.99, note, transform=axes[0, 0].transAxes, fontsize=7,
                    va="top", wrap=True, color="0.2" if n_glide else "tab:red",
                    bbox={"facecolor": "white", "alpha": 0.8, "lw": 0})
    if len(ok) > 1 and compare is not None:
        cw = _glide_window(compare, step) if window is None else window
        _topview_panel(axes[0, 1], compare, step, footholds, robot, cw,
                       f"{compare.spec.mode}, {fmt_cm(compare.spec.height_m)} cm, same window")
    fig.suptitle("ZMP and CoG before the late touchdown, top view (paper Fig. 8)", fontsize=11)
    save(fig, path)
    return GlideFigure(path, n_glide, note, window)


def plot_sweep_pitch(sweeps: Mapping[str, SweepResult], path: str | Path) -> None:
    """Largest |upper-body pitch| of each run against the platform height, per mode."""
    fig = Figure(figsize=(8, 4.2))
    ax = fig.subplots()
    for mode, sw in sweeps.items():
        h = [100 * r["height_m"] for r in sw.runs]
        p = [np.nan if r["max_abs_pitch_deg"] is None else r["max_abs_pitch_deg"]
             for r in sw.runs]
        color = mode_color(mode)
        ax.plot(h, p, "o-", color=color, ms=3, lw=1, label=f"{mode}: {sw.failure}")
        bad = [i for i, r in enumerate(sw.runs) if r["fell"] or r["joint_limit"]]
        if bad:
            ax.plot([h[i] for i in bad], [p[i] for i in bad], "x", color=color, ms=10, mew=2)
    ax.set_xlabel("platform height [cm]  (x: the first failing height)")
    ax.set_ylabel("max |pitch| [deg]")
    ax.grid(alpha=0.3)
    if sweeps:
        ax.legend(fontsize=8)
    ax.set_title("Height sweeps: largest upper-body pitch per run")
    save(fig, path)
