"""The ``eventwalk`` command line.

Bad input never gives a traceback: every problem is one line naming the flag (or the
config field, or the terrain file entry) and its allowed range, exit status 2. A diverging
simulation stops with a one-line message and exit status 3.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any, NoReturn

from eventwalk.config import MODES, ConfigError, GaitConfig, RunConfig

# config field -> the flag that sets it, so errors name what the user typed
FLAG_OF_FIELD = {
    "gait.n_steps": "--steps",
    "gait.step_length": "--step-length",
    "gait.step_time": "--step-time",
}


class UsageError(Exception):
    """A one-line user error."""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:
        raise UsageError(message)


def _add_walk_flags(p: argparse.ArgumentParser) -> None:
    p.add_argument("--mode", default="normal", help=f"control mode: {', '.join(MODES)}")
    p.add_argument(
        "--terrain", default="flat", help="flat, platform, obstacle or a PATH.toml of boxes"
    )
    p.add_argument("--height", type=float, default=None, help="platform height [m], 0..0.3")
    p.add_argument("--steps", type=int, default=GaitConfig.n_steps, help="walking steps, 1..500")
    p.add_argument(
        "--step-length", type=float, default=GaitConfig.step_length, help="[m], -0.3..0.6"
    )
    p.add_argument(
        "--step-time", type=float, default=GaitConfig.step_time, help="DSP + SSP [s], 0.3..3"
    )
    p.add_argument("--seed", type=int, default=0, help="seed of the sensor noise, >= 0")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="eventwalk", description=__doc__.splitlines()[0] if __doc__ else None)
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    walk = sub.add_parser("walk", help="simulate one walk")
    _add_walk_flags(walk)
    walk.add_argument("--json", type=Path, help="write the result object here")
    walk.add_argument("--log", type=Path, help="write the per-cycle time series (CSV) here")
    walk.add_argument("--plot", type=Path, help="write a PNG of the walk here")
    walk.add_argument("--video", type=Path, help="write an MP4 (off-screen rendering) here")
    walk.add_argument("--view", action="store_true", help="MuJoCo's interactive viewer")

    model = sub.add_parser("model", help="write the generated MuJoCo model (MJCF)")
    model.add_argument("--out", type=Path, required=True, help="the MJCF file to write")
    return parser


def config_from_args(args: argparse.Namespace) -> RunConfig:
    """The run configuration the walk flags ask for (validated)."""
    if args.mode not in MODES:
        raise UsageError(f"--mode {args.mode!r} is not one of {', '.join(MODES)}")
    if args.seed < 0:
        raise UsageError(f"--seed {args.seed} is out of range [0, 2**63)")
    gait = dataclasses.replace(
        GaitConfig(), n_steps=args.steps, step_length=args.step_length, step_time=args.step_time
    )
    cfg = RunConfig(mode=args.mode, gait=gait)
    try:
        cfg.validate()
    except ConfigError as e:
        msg = str(e)
        for fieldname, flag in FLAG_OF_FIELD.items():
            msg = msg.replace(fieldname + " ", flag + " ")
        raise UsageError(msg) from None
    return cfg


def _check_writable(flag: str, path: Path | None) -> None:
    if path is not None and not path.parent.exists():
        raise UsageError(f"{flag} {path}: folder {path.parent} does not exist")


def cmd_walk(args: argparse.Namespace) -> int:
    from eventwalk.sim.terrain import TerrainError, parse_terrain

    cfg = config_from_args(args)
    try:
        terrain = parse_terrain(args.terrain, args.height)
    except (TerrainError, ConfigError) as e:
        raise UsageError(str(e)) from None
    for flag in ("json", "log", "plot", "video"):
        _check_writable(f"--{flag}", getattr(args, flag))

    from eventwalk.experiments.walk import run_walk

    viewer = None
    if args.view:
        from eventwalk.sim.viewer import open_viewer

        viewer = open_viewer()
    need_log = args.log is not None or args.plot is not None
    result, log = run_walk(
        cfg,
        terrain,
        seed=args.seed,
        keep_log=need_log or True,
        video_path=args.video,
        viewer=viewer,
        height_m=args.height or 0.0,
    )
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
        if result.failure.startswith("diverged"):
            return 3
    return 0


def cmd_model(args: argparse.Namespace) -> int:
    from eventwalk.robot.model import build_mjcf, compile_model, describe
    from eventwalk.robot.params import RobotParams

    _check_writable("--out", args.out)
    params = RobotParams()
    args.out.write_text(build_mjcf(params))
    info = describe(compile_model(params))
    print(f"wrote {args.out}")
    print(f"mass {info['total_mass_kg']:.1f} kg, height {info['height_m']:.2f} m, "
          f"{len(info['joints'])} joints:")
    for j in info["joints"]:
        print(f"  {j['name']:<18} [{j['range_deg'][0]:7.1f}, {j['range_deg'][1]:7.1f}] deg")
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
        if args.command == "walk":
            return cmd_walk(args)
        if args.command == "model":
            return cmd_model(args)
        raise UsageError(f"unknown command {args.command}")
    except UsageError as e:
        print(f"eventwalk: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("eventwalk: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
