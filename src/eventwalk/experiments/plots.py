"""Plots of walks (matplotlib :class:`~matplotlib.figure.Figure` objects, saved without
pyplot: the global backend is never switched, no display is needed)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from eventwalk.experiments.walk import PHASES, WalkLog, WalkResult

PHASE_COLORS = {"DSP": "#dde8f5", "SSP": "#ffffff", "impact": "#f9d7a6", "glide": "#c8ecc0"}


def phase_bands(ax: Axes, log: WalkLog) -> None:
    """Shade the phases (DSP, SSP, impact, glide) as vertical bands."""
    t = log.column("t")
    code = log.column("phase").astype(int)
    if len(t) == 0:
        return
    change = np.flatnonzero(np.diff(code)) + 1
    starts = np.concatenate([[0], change])
    ends = np.concatenate([change, [len(t) - 1]])
    for s, e in zip(starts, ends, strict=True):
        name = PHASES[code[s]]
        if name != "SSP":
            ax.axvspan(t[s], t[e], color=PHASE_COLORS[name], lw=0, zorder=0)


def plot_walk(log: WalkLog, result: WalkResult, path: str | Path, title: str | None = None) -> None:
    """CoG, ZMP (reference and measured) and feet against time, and the inclination."""
    t = log.column("t")
    fig = Figure(figsize=(11, 11))
    axes = fig.subplots(4, 1, sharex=True)
    for ax, axis in zip(axes[:2], ("x", "y"), strict=True):
        phase_bands(ax, log)
        ax.plot(t, log.column(f"foot_left_{axis}"), color="tab:blue", lw=0.8, alpha=0.6,
                label="left foot")
        ax.plot(t, log.column(f"foot_right_{axis}"), color="tab:red", lw=0.8, alpha=0.6,
                label="right foot")
        ax.plot(t, log.column(f"zmp_{axis}"), color="0.55", lw=0.6, label="ZMP measured")
        ax.plot(t, log.column(f"zmp_ref_{axis}"), color="k", lw=1.2, label="ZMP reference")
        ax.plot(t, log.column(f"cog_ref_{axis}"), color="tab:green", lw=1.5, label="CoG reference")
        ax.plot(t, log.column(f"cog_{axis}"), color="tab:olive", lw=1.0, ls="--",
                label="CoG estimate")
        ax.set_ylabel(f"{axis} [m]")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper left", fontsize=8, ncol=3)
    ax = axes[2]
    phase_bands(ax, log)
    ax.plot(t, log.column("pitch_deg"), label="pitch (about y)", color="tab:purple")
    ax.plot(t, log.column("roll_deg"), label="roll (about x)", color="tab:orange")
    ax.set_ylabel("upper body [deg]")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", fontsize=8)
    ax = axes[3]
    phase_bands(ax, log)
    ax.plot(t, log.column("left_fz"), color="tab:blue", label="left F/T Fz")
    ax.plot(t, log.column("right_fz"), color="tab:red", label="right F/T Fz")
    ax.set_ylabel("normal force [N]")
    ax.set_xlabel("t [s]  (bands: blue DSP, orange impact, green glide; white SSP)")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", fontsize=8)
    status = "fell" if result.fell else "walked"
    fig.suptitle(
        title
        or (
            f"eventwalk: mode {result.mode}, terrain {result.terrain}: {status}, "
            f"{result.steps_completed} steps, {result.distance_m:.2f} m, "
            f"max |pitch| {result.max_abs_pitch_deg:.2f} deg"
        )
    )
    save(fig, path)


def save(fig: Figure, path: str | Path) -> None:
    """Lay out and write ``fig`` (the format from the file name's extension)."""
    fig.tight_layout()
    fig.savefig(path, dpi=110)
