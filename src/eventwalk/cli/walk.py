"""``eventwalk walk``: one closed-loop walk on flat ground, a platform, an obstacle or a
terrain file (a benchmark course's file sets its own gait and nuisances), with its result,
log, plot, video, live view and Rerun recording."""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import sys
from pathlib import Path
from typing import Any

from eventwalk.cli.errors import EXIT_FAILED, EXIT_OK, RunFailed, UsageError
from eventwalk.cli.flags import add_paper_flag, check_seed, path_arg
from eventwalk.cli.paths import check_walk_paths
from eventwalk.config import MODES, ConfigError, GaitConfig, RunConfig
from eventwalk.config_file import add_config_argument, config_of_args

# config field -> the flag that sets it, so errors name what the user typed
FLAG_OF_FIELD = {
    "gait.n_steps": "--steps",
    "gait.step_length": "--step-length",
    "gait.step_time": "--step-time",
}


def add_walk_command(sub: Any) -> None:
    """Add the ``walk`` subcommand to an argparse subparsers object."""
    walk = sub.add_parser("walk", help="simulate one walk")
    _add_walk_flags(walk)
    walk.add_argument("--json", type=path_arg, help="write the result object here")
    walk.add_argument("--log", type=path_arg, help="write the per-cycle time series (CSV) here")
    walk.add_argument("--plot", type=path_arg, help="write a PNG of the walk here")
    walk.add_argument("--video", type=path_arg, help="write an MP4 (off-screen rendering) here")
    _add_view_flags(walk)
    add_paper_flag(walk)


def _add_walk_flags(p: argparse.ArgumentParser) -> None:
    # the config flags default to None: unset, the --config file's value (or the default)
    p.add_argument("--mode", default=None,
                   help=f"control mode: {', '.join(MODES)} (default {RunConfig.mode})")
    p.add_argument(
        "--terrain", default="flat", help="flat, platform, obstacle or a PATH.toml of boxes"
    )
    p.add_argument("--height", type=float, default=None, help="platform height [m], 0..0.3")
    p.add_argument("--steps", type=int, default=None,
                   help=f"walking steps, 1..500 (default {GaitConfig.n_steps})")
    p.add_argument("--step-length", type=float, default=None,
                   help=f"[m], -0.3..0.6 (default {GaitConfig.step_length:g})")
    p.add_argument("--step-time", type=float, default=None,
                   help=f"DSP + SSP [s], 0.3..3 (default {GaitConfig.step_time:g})")
    p.add_argument("--seed", type=int, default=0, help="seed of the sensor noise, 0..2**63-1")
    add_config_argument(p)


def _add_view_flags(p: argparse.ArgumentParser) -> None:
    """``--view [native|web|auto]``, ``--rerun PATH.rrd``, ``--rerun-spawn``."""
    p.add_argument(
        "--view", nargs="?", const="auto", default=None, metavar="MODE",
        help="watch the walk live: native (a window), web (MuJoCo's browser viewer: open the "
        "printed URL) or auto (native where there is a display; the default of a bare "
        "--view); the view stays open after the walk until closed",
    )  # fmt: skip
    p.add_argument("--rerun", type=path_arg, default=None, metavar="PATH.rrd",
                   help="write a Rerun recording (3-D robot and the log's series) here; "
                   "needs pip install 'eventwalk[rerun]'")
    p.add_argument("--rerun-spawn", action="store_true",
                   help="stream the recording to a Rerun viewer started for it (needs a display)")


def config_from_args(args: argparse.Namespace) -> RunConfig:
    """The run configuration of ``walk``: the ``--config`` file (or the defaults) with the
    flags given on the command line over it (validated)."""
    if args.mode is not None and args.mode not in MODES:
        raise UsageError(f"--mode {args.mode!r} is not one of {', '.join(MODES)}")
    check_seed(args.seed)
    base = config_of_args(args, RunConfig())  # a bad file: ConfigError naming it
    flags = {"n_steps": args.steps, "step_length": args.step_length,
             "step_time": args.step_time}
    gait = dataclasses.replace(base.gait, **{k: v for k, v in flags.items() if v is not None})
    cfg = base.replace(mode=args.mode or base.mode, gait=gait)
    try:
        cfg.validate()
    except ConfigError as e:
        msg = str(e)
        for fieldname, flag in FLAG_OF_FIELD.items():
            if flags[fieldname.split(".")[1]] is not None:
                msg = msg.replace(fieldname + " ", flag + " ")
        raise UsageError(msg) from None
    return cfg


def fit_max_time(cfg: RunConfig) -> RunConfig:
    """``cfg`` with ``sim.max_time`` raised to cover the planned walk (the CLI's walks
    are never cut short; the library refuses a walk longer than ``sim.max_time``)."""
    from eventwalk.walking.controller import WalkingController

    need = WalkingController(cfg).done_time
    if need <= cfg.sim.max_time:
        return cfg
    sim = dataclasses.replace(cfg.sim, max_time=float(math.ceil(need + 1.0)))
    return cfg.replace(sim=sim).validate()


def _course_walk(
    args: argparse.Namespace, terrain: Any, cfg: RunConfig
) -> tuple[RunConfig, Any, int]:
    """``walk --terrain COURSE.toml``: ``cfg`` (``--mode``, ``--config``) with the gait, the
    plant and the noise seed of the file's [course] table."""
    from eventwalk.experiments.bench import course_setup

    given = {"steps": args.steps, "step_length": args.step_length,
             "step_time": args.step_time, "seed": args.seed or None}
    for name, value in given.items():
        if value is not None:
            raise UsageError(
                f"--{name.replace('_', '-')} does not apply to {args.terrain}: its [course] "
                "table sets the gait and the noise seed"
            )
    try:
        return course_setup(terrain, cfg.mode, args.paper, base=cfg)
    except ConfigError as e:
        raise UsageError(f"{args.terrain}: {e}") from None


def cmd_walk(args: argparse.Namespace) -> int:
    from eventwalk.sim.terrain import TerrainError
    from eventwalk.sim.terrain_file import parse_terrain

    cfg = config_from_args(args)
    check_walk_paths(args)
    try:
        terrain = parse_terrain(args.terrain, args.height)
        plant = None
        if terrain.course is not None:  # a benchmark course: its gait and nuisances
            cfg, plant, args.seed = _course_walk(args, terrain, cfg)
        elif args.paper:
            from eventwalk.paper import paper_config

            cfg = paper_config(cfg)
        cfg = fit_max_time(cfg)
    except (TerrainError, ConfigError) as e:
        raise UsageError(str(e)) from None

    from eventwalk.experiments.walk import run_walk

    viewer = open_view(args.view)
    recording = open_rerun(args.rerun, args.rerun_spawn, cfg, terrain)
    from eventwalk.sim.render import RenderUnavailable

    try:
        result, log = run_walk(
            cfg,
            terrain,
            seed=args.seed,
            keep_log=True,  # the ZMP metrics of the result need it
            video_path=args.video,
            viewer=viewer,
            height_m=args.height or 0.0,
            plant=plant,
            observers=[recording] if recording is not None else [],
        )
        if recording is not None and log is not None:
            recording.finish(log, result.events)
    except RenderUnavailable as e:
        raise UsageError(f"--video: {e}") from None
    except ConfigError as e:
        raise UsageError(str(e)) from None
    except (KeyboardInterrupt, MemoryError):
        raise
    except Exception as e:  # the simulation or the controller broke down
        from eventwalk.experiments.scenarios import one_line

        raise RunFailed(f"the walk failed: {one_line(e)}") from None
    finally:
        if recording is not None:
            recording.close()
    out: dict[str, Any] = result.to_dict()
    if args.json is not None:
        args.json.write_text(json.dumps(out, indent=2) + "\n")
    if args.log is not None and log is not None:
        log.write_csv(args.log)
    if args.plot is not None and log is not None:
        from eventwalk.experiments.plots import plot_walk

        plot_walk(log, result, args.plot)
    status = "fell" if result.fell else "walked"
    print(
        f"{status}: mode={result.mode} terrain={result.terrain} steps={result.steps_completed} "
        f"distance={result.distance_m:.2f} m max|pitch|={result.max_abs_pitch_deg:.2f} deg "
        f"max|roll|={result.max_abs_roll_deg:.2f} deg zmp_rms=({result.zmp_rms_x_m * 100:.2f}, "
        f"{result.zmp_rms_y_m * 100:.2f}) cm joint_limit={result.joint_limit} "
        f"rtf={result.realtime_factor:.1f}"
    )
    if result.failure is not None:
        print(result.failure)
    if viewer is not None:
        if viewer.is_open:
            print("eventwalk: the walk is over; close the viewer (or Ctrl-C) to exit",
                  file=sys.stderr)
        viewer.hold()
        viewer.close()
    if result.failure is not None and result.failure.startswith("diverged"):
        print(f"eventwalk: error: the simulation {result.failure}", file=sys.stderr)
        return EXIT_FAILED
    return EXIT_OK


def open_view(mode: str | None) -> Any:
    """The ``--view`` callback (:class:`~eventwalk.sim.viewer.SimViewer`), or None."""
    if mode is None:
        return None
    from eventwalk.sim.viewer import VIEW_MODES, ViewerUnavailable, open_viewer

    if mode not in VIEW_MODES:
        raise UsageError(f"--view {mode!r} is not one of {', '.join(VIEW_MODES)}")
    try:
        return open_viewer(mode)
    except ViewerUnavailable as e:
        raise UsageError(f"--view {mode}: {e}") from None


def open_rerun(path: Path | None, spawn: bool, cfg: RunConfig, terrain: Any) -> Any:
    """The ``--rerun``/``--rerun-spawn`` recorder
    (:class:`~eventwalk.experiments.rerun_recording.RerunRecorder`), or None."""
    if path is None and not spawn:
        return None
    flag = "--rerun" if path is not None else "--rerun-spawn"  # the path: check_walk_paths
    from eventwalk.experiments.rerun_recording import (
        RerunRecorder,
        RerunUnavailable,
        import_rerun,
        planned_footholds,
    )
    from eventwalk.sim.scene import compile_scene
    from eventwalk.sim.viewer import has_display

    try:
        import_rerun()
    except RerunUnavailable as e:
        raise UsageError(f"{flag}: {e}") from None
    if spawn and not has_display():
        raise UsageError("--rerun-spawn: no display (DISPLAY/WAYLAND_DISPLAY unset); write "
                         "the recording with --rerun PATH.rrd and open it where there is one")
    model = compile_scene(cfg.robot, terrain.boxes, cfg.sim.physics_dt)
    footholds = planned_footholds(cfg.gait, terrain.start_height)
    return RerunRecorder(model, cfg.robot, footholds, path=path, spawn=spawn)
