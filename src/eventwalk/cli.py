"""The ``eventwalk`` command line.

Exit status: 0 done; 2 bad input (a flag, a config field, a terrain file, a path, a results
store: one line naming it and its allowed range, never a traceback); 3 the simulation
diverged or a sweep failed (one line); 130 Ctrl-C (SIGINT), 143 SIGTERM. Every path is
checked before any work (:mod:`eventwalk.paths`); an interrupted or failed sweep keeps its
finished runs in the store.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import os
import signal
import sys
import threading
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, NoReturn, TypeVar

from eventwalk.cli_paths import (
    check_model_paths,
    check_reproduce_paths,
    check_sweep_paths,
    check_walk_paths,
)
from eventwalk.config import MODES, ConfigError, GaitConfig, RunConfig
from eventwalk.config_command import add_config_command, cmd_config
from eventwalk.config_file import add_config_argument, config_of_args

T = TypeVar("T")

# config field -> the flag that sets it, so errors name what the user typed
FLAG_OF_FIELD = {
    "gait.n_steps": "--steps",
    "gait.step_length": "--step-length",
    "gait.step_time": "--step-time",
}


EXIT_OK = 0
EXIT_BAD_INPUT = 2
EXIT_FAILED = 3
"""The simulation diverged, a run raised or a sweep failed."""
EXIT_SIGINT = 130
EXIT_SIGTERM = 143
MAX_SEED = 2**63



class UsageError(Exception):
    """A one-line user error (exit status 2; so is a :class:`ConfigError`, a bad path
    among them)."""


class RunFailed(Exception):
    """A one-line failure of the work itself (exit status 3)."""


class Terminated(KeyboardInterrupt):
    """SIGTERM, handled like Ctrl-C (the same cleanup), exit status 143."""


def _on_sigterm(signum: int, frame: object) -> None:
    raise Terminated


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:
        raise UsageError(message)


def _path_arg(text: str) -> Path:
    """A path flag's value (not empty: ``Path('')`` would be the current folder)."""
    if not text.strip():
        raise argparse.ArgumentTypeError("empty path")
    return Path(text)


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
    p.add_argument("--rerun", type=_path_arg, default=None, metavar="PATH.rrd",
                   help="write a Rerun recording (3-D robot and the log's series) here; "
                   "needs pip install 'eventwalk[rerun]'")
    p.add_argument("--rerun-spawn", action="store_true",
                   help="stream the recording to a Rerun viewer started for it (needs a display)")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="eventwalk", description=__doc__.splitlines()[0] if __doc__ else None)
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    walk = sub.add_parser("walk", help="simulate one walk")
    _add_walk_flags(walk)
    walk.add_argument("--json", type=_path_arg, help="write the result object here")
    walk.add_argument("--log", type=_path_arg, help="write the per-cycle time series (CSV) here")
    walk.add_argument("--plot", type=_path_arg, help="write a PNG of the walk here")
    walk.add_argument("--video", type=_path_arg, help="write an MP4 (off-screen rendering) here")
    _add_view_flags(walk)
    _add_paper_flag(walk)

    model = sub.add_parser("model", help="write the generated MuJoCo model (MJCF)")
    model.add_argument("--out", type=_path_arg, required=True, help="the MJCF file to write")
    add_config_argument(model)  # its [robot] tables

    sweep = sub.add_parser("sweep", help="the platform-height sweep of a mode (Table 1)")
    sweep.add_argument("--mode", default="all", help=f"{', '.join(MODES)} or all")
    sweep.add_argument("--start", type=float, default=0.0, help="first height [m], 0..0.3")
    sweep.add_argument("--increment", type=float, default=0.001,
                       help="height step [m], 0.0001..0.3")
    sweep.add_argument("--stop", type=float, default=0.15, help="last height [m], start..0.3")
    _add_pool_flags(sweep)
    sweep.add_argument("--out", type=_path_arg, default=Path("out"),
                       help="output folder (default out/)")
    sweep.add_argument("--db", type=_path_arg, default=None,
                       help="results store (default <out>/sweeps.sqlite)")
    sweep.add_argument("--json", type=_path_arg, help="write the sweep result here")
    sweep.add_argument("--seed", type=int, default=0, help="seed of the sensor noise, 0..2**63-1")
    add_config_argument(sweep)
    _add_paper_flag(sweep)
    _add_bench_parser(sub)

    rep = sub.add_parser("reproduce", help="the paper's Table 1, Figs 8-11 and a video")
    rep.add_argument("--out", type=_path_arg, required=True, help="output folder (report.md)")
    rep.add_argument("--quick", action="store_true",
                     help="0.5 cm increments up to 20 cm (a few minutes)")
    _add_pool_flags(rep)
    add_config_argument(rep)
    add_config_command(sub)
    return parser


MAX_WORKERS = 256
SWEEP_MAX_HEIGHT = 0.3
SWEEP_MIN_INCREMENT = 0.0001


def _add_pool_flags(p: argparse.ArgumentParser) -> None:
    p.add_argument("--workers", type=int, default=None,
                   help=f"parallel runs, 1..{MAX_WORKERS} (default: the CPUs of this machine, "
                        "or of the Ray cluster)")
    p.add_argument("--executor", default="local", help="local (process pool) or ray")
    p.add_argument("--address", default=None, help="ray cluster address (--executor ray)")


def _pool(args: argparse.Namespace) -> tuple[str, int | None]:
    """The executor name and worker count the pool flags ask for (``None``: the Ray
    cluster's CPUs, known once it is reached)."""
    from eventwalk.experiments.executors import EXECUTORS

    if args.executor not in EXECUTORS:
        raise UsageError(f"--executor {args.executor!r} is not one of {', '.join(EXECUTORS)}")
    if args.address is not None and args.executor != "ray":
        raise UsageError("--address applies to --executor ray only")
    if args.workers is None:
        return args.executor, (None if args.executor == "ray" else (os.cpu_count() or 1))
    if not 1 <= args.workers <= MAX_WORKERS:
        raise UsageError(f"--workers {args.workers} is out of range [1, {MAX_WORKERS}]")
    return args.executor, int(args.workers)


def _check_seed(value: int) -> int:
    if not 0 <= value < MAX_SEED:
        raise UsageError(f"--seed {value} is out of range [0, 2**63)")
    return value


def _check_height_flag(flag: str, value: float, lo: float, hi: float) -> None:
    if not (math.isfinite(value) and lo <= value <= hi):
        raise UsageError(f"{flag} {value!r} is out of range [{lo:g}, {hi:g}] (metres)")


def config_from_args(args: argparse.Namespace) -> RunConfig:
    """The run configuration of ``walk``: the ``--config`` file (or the defaults) with the
    flags given on the command line over it (validated)."""
    if args.mode is not None and args.mode not in MODES:
        raise UsageError(f"--mode {args.mode!r} is not one of {', '.join(MODES)}")
    _check_seed(args.seed)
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


def _open_store(flag: str, db: Path, warn: Callable[[str], None]) -> Any:
    from eventwalk.experiments.store import RunStore, StoreError

    try:
        return RunStore(db, on_warning=warn)
    except StoreError as e:
        raise UsageError(f"{flag} {e}") from None


def _run_on_store(
    db: Path,
    pool: tuple[str, int | None],
    address: str | None,
    progress: Any,
    work: Callable[[Any, Any], T],
) -> tuple[T, int] | int:
    """``work(executor, store)`` on the ``--db`` store and a new executor, the way every
    stored command runs: ``(its result, the executor's worker count)``, or the exit code
    after Ctrl-C or SIGTERM (the finished runs stay in the store). A run that raises is
    :class:`RunFailed`, a bad setting :class:`UsageError`."""
    from eventwalk.experiments.executors import make_executor

    store = _open_store("--db", db, progress.warn)
    try:
        executor = make_executor(pool[0], pool[1], address)
    except ConfigError as e:
        store.close()
        raise UsageError(str(e)) from None
    try:
        with store:
            return work(executor, store), executor.workers
    except KeyboardInterrupt as e:
        progress.finish()
        what = "terminated (SIGTERM)" if isinstance(e, Terminated) else "interrupted"
        print(f"eventwalk: {what}; the finished runs are stored in {db} (a rerun "
              "resumes)", file=sys.stderr)
        return EXIT_SIGTERM if isinstance(e, Terminated) else EXIT_SIGINT
    except ConfigError as e:
        progress.finish()
        raise UsageError(str(e)) from None
    except Exception as e:
        progress.finish()
        from eventwalk.experiments.scenarios import one_line

        raise RunFailed(f"a run failed: {one_line(e)} (finished runs are stored in {db}; a "
                        "rerun resumes)") from None
    finally:
        executor.close()


# -- commands ------------------------------------------------------------------------------


def fit_max_time(cfg: RunConfig) -> RunConfig:
    """``cfg`` with ``sim.max_time`` raised to cover the planned walk (the CLI's walks
    are never cut short; the library refuses a walk longer than ``sim.max_time``)."""
    from eventwalk.walking.controller import WalkingController

    need = WalkingController(cfg).done_time
    if need <= cfg.sim.max_time:
        return cfg
    sim = dataclasses.replace(cfg.sim, max_time=float(math.ceil(need + 1.0)))
    return cfg.replace(sim=sim).validate()


def cmd_walk(args: argparse.Namespace) -> int:
    from eventwalk.sim.terrain import TerrainError, parse_terrain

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


def cmd_model(args: argparse.Namespace) -> int:
    from eventwalk.robot.model import compile_model, describe
    from eventwalk.sim.scene import build_scene

    check_model_paths(args)
    cfg = config_of_args(args, RunConfig())
    params = cfg.robot
    # the robot on the ground plane, as a viewer loads it, standing
    args.out.write_text(with_stand_keyframe(build_scene(params), cfg))
    info = describe(compile_model(params))
    print(f"wrote {args.out}")
    print(f"mass {info['total_mass_kg']:.1f} kg, height {info['height_m']:.2f} m, "
          f"{len(info['joints'])} joints:")
    for j in info["joints"]:
        print(f"  {j['name']:<18} [{j['range_deg'][0]:7.1f}, {j['range_deg'][1]:7.1f}] deg")
    return EXIT_OK


def with_stand_keyframe(xml: str, cfg: RunConfig | None = None) -> str:
    """The MJCF ``xml`` with a keyframe ``stand``: the walk's start pose (base, joints, the
    servos' commands and motor states holding it), so a viewer opens the robot standing
    (MuJoCo's simulate/viewer: load key 0)."""
    import xml.etree.ElementTree as ET

    from eventwalk.sim.simulator import Simulator
    from eventwalk.walking.controller import WalkingController

    cfg = cfg or RunConfig()
    sim = Simulator(cfg.robot, cfg.sim)
    sim.reset(*WalkingController(cfg).initial_pose())
    d = sim.data

    def text(values: Any) -> str:
        return " ".join(f"{float(v):.9g}" for v in values)

    root = ET.fromstring(xml)
    key = ET.SubElement(ET.SubElement(root, "keyframe"), "key", name="stand")
    key.set("qpos", text(d.qpos))
    key.set("ctrl", text(d.ctrl))
    if len(d.act):
        key.set("act", text(d.act))
    ET.indent(root)
    return ET.tostring(root, encoding="unicode")


def cmd_sweep(args: argparse.Namespace) -> int:
    modes = list(MODES) if args.mode == "all" else [args.mode]
    if args.mode != "all" and args.mode not in MODES:
        raise UsageError(f"--mode {args.mode!r} is not one of {', '.join(MODES)}, all")
    _check_height_flag("--start", args.start, 0.0, SWEEP_MAX_HEIGHT)
    _check_height_flag("--increment", args.increment, SWEEP_MIN_INCREMENT, SWEEP_MAX_HEIGHT)
    _check_height_flag("--stop", args.stop, 0.0, SWEEP_MAX_HEIGHT)
    if args.stop < args.start:
        raise UsageError(f"--stop {args.stop!r} is below --start {args.start!r}")
    executor_name, workers = _pool(args)
    _check_seed(args.seed)
    db = args.db if args.db is not None else args.out / "sweeps.sqlite"
    check_sweep_paths(args, db)

    from eventwalk.experiments.progress import SweepProgressPrinter, sweep_summary
    from eventwalk.experiments.scenarios import PLATFORM_CONFIG, platform_jobs
    from eventwalk.experiments.sweep import sweep_modes
    from eventwalk.paper import paper_config

    base = config_of_args(args, PLATFORM_CONFIG)
    if args.paper:
        base = paper_config(base)
    base = fit_max_time(base)
    progress = SweepProgressPrinter(sys.stderr)
    run_fn, key_fn = platform_jobs(base, args.seed)
    got = _run_on_store(db, (executor_name, workers), args.address, progress,
                        lambda executor, store: sweep_modes(
                            modes, args.start, args.increment, args.stop, run_fn=run_fn,
                            key_fn=key_fn, executor=executor, store=store, progress=progress,
                        )[0])
    if isinstance(got, int):
        return got
    results, _ = got
    if args.json is not None:
        out = (results[modes[0]].to_dict() if args.mode != "all"
               else {"modes": {m: r.to_dict() for m, r in results.items()}})
        args.json.write_text(json.dumps(out, indent=2) + "\n")
    for m in modes:
        print(sweep_summary(results[m]))
    return EXIT_OK


def cmd_reproduce(args: argparse.Namespace) -> int:
    executor_name, workers = _pool(args)
    check_reproduce_paths(args, args.out)
    from eventwalk.experiments.progress import stderr_progress, sweep_summary
    from eventwalk.experiments.reproduce import ReproduceSettings, reproduce
    from eventwalk.experiments.scenarios import PLATFORM_CONFIG
    from eventwalk.experiments.store import StoreError

    command = "eventwalk reproduce --out " + str(args.out) + (" --quick" if args.quick else "")
    if workers is not None:
        command += f" --workers {workers}"
    if executor_name != "local":
        command += f" --executor {executor_name}"
    if args.address is not None:
        command += f" --address {args.address}"
    if args.config is not None:
        command += f" --config {args.config}"
    base = fit_max_time(config_of_args(args, PLATFORM_CONFIG))
    settings = ReproduceSettings(out=args.out, quick=args.quick, workers=workers,
                                 executor=executor_name, address=args.address, command=command,
                                 base=base)
    try:
        res = reproduce(settings, stderr_progress())
    except StoreError as e:
        raise UsageError(f"--out: {e}") from None
    except ConfigError as e:
        raise UsageError(str(e)) from None
    for mode in res.sweeps:
        print(sweep_summary(res.sweeps[mode]))
    for mode, err in res.errors.items():
        print(f"{mode}: sweep failed: {err}")
    for label, err in res.walk_errors.items():
        print(f"walk {label}: failed: {err}")
    print(f"wrote {res.report} ({res.wall_time_s:.1f} s)")
    if res.errors or res.walk_errors:
        n = len(res.errors) + len(res.walk_errors)
        raise RunFailed(f"{n} of the reproduction's sweeps and figure walks failed (see "
                        f"{res.report})")
    return EXIT_OK


COMMANDS = {"walk": cmd_walk, "model": cmd_model, "sweep": cmd_sweep,
            "reproduce": cmd_reproduce, "config": cmd_config}


# -- bench ------------------------------------------------------------------------------------


def _add_paper_flag(p: argparse.ArgumentParser) -> None:
    p.add_argument("--paper", action="store_true",
                   help="the paper's controller: every response beyond it off "
                   "(eventwalk.paper.BEYOND_PAPER)")


def _add_bench_parser(sub: Any) -> None:
    from eventwalk.courses import FAMILIES
    from eventwalk.experiments.bench import MAX_COURSES, MAX_SEED

    b = sub.add_parser("bench", help="success rates on seeded blind courses (issue 9)")
    b.add_argument("--family", nargs="+", default=None, metavar="F",
                   help=f"course families (default all): {', '.join(FAMILIES)}")
    b.add_argument("--courses", type=int, default=40,
                   help=f"courses per family, 1..{MAX_COURSES} (default 40)")
    b.add_argument("--mode", nargs="+", default=None, metavar="M",
                   help=f"control modes (default all): {', '.join(MODES)}")
    b.add_argument("--seed", type=int, default=0, help=f"benchmark seed, 0..{MAX_SEED}")
    _add_pool_flags(b)
    b.add_argument("--db", type=Path, default=None,
                   help="results store (default <out>/bench.sqlite)")
    b.add_argument("--out", type=Path, default=Path("out/bench"),
                   help="output folder: bench.md, bench.json, bench.png (default out/bench)")
    b.add_argument("--json", type=Path, help="write the summary object here too")
    _add_paper_flag(b)
    b.add_argument("--export", nargs=3, metavar=("FAMILY", "SEED", "PATH.toml"),
                   help="write course SEED of FAMILY as a terrain file and exit")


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


def _bench_export(args: argparse.Namespace) -> int:
    from eventwalk.courses import FAMILIES, generate
    from eventwalk.sim.terrain import to_toml

    family, seed_text, path_text = args.export
    if family not in FAMILIES:
        raise UsageError(f"--export FAMILY {family!r} is not one of {', '.join(FAMILIES)}")
    try:
        seed = int(seed_text)
    except ValueError:
        raise UsageError(f"--export SEED must be an integer >= 0, got {seed_text!r}") from None
    if not 0 <= seed < 2**63:
        raise UsageError(f"--export SEED {seed} is out of range [0, 2**63)")
    path = Path(path_text)
    if path.suffix.lower() != ".toml":
        raise UsageError(f"--export PATH {path} must end in .toml")
    if path.exists():
        raise UsageError(f"--export PATH {path} exists (never overwritten): choose another")
    if not path.parent.is_dir():
        raise UsageError(f"--export PATH {path}: folder {path.parent} does not exist")
    path.write_text(to_toml(generate(family, seed)))
    print(f"wrote {path}; replay: eventwalk walk --terrain {path} --mode MODE "
          f"(the [course] table sets the gait, the noise seed, friction and mass error)")
    return 0


def cmd_bench(args: argparse.Namespace) -> int:
    if args.export is not None:
        return _bench_export(args)
    import time

    from eventwalk.courses import FAMILIES
    from eventwalk.experiments.bench import MAX_COURSES, MAX_SEED, run_bench

    families = list(args.family) if args.family else list(FAMILIES)
    for f in families:
        if f not in FAMILIES:
            raise UsageError(f"--family {f!r} is not one of {', '.join(FAMILIES)}")
    modes = list(args.mode) if args.mode else list(MODES)
    for m in modes:
        if m not in MODES:
            raise UsageError(f"--mode {m!r} is not one of {', '.join(MODES)}")
    if len(set(families)) < len(families) or len(set(modes)) < len(modes):
        raise UsageError("--family and --mode take each value once")
    if not 1 <= args.courses <= MAX_COURSES:
        raise UsageError(f"--courses {args.courses} is out of range [1, {MAX_COURSES}]")
    if not 0 <= args.seed <= MAX_SEED:
        raise UsageError(f"--seed {args.seed} is out of range [0, {MAX_SEED}]")
    executor_name, workers = _pool(args)
    db = args.db if args.db is not None else args.out / "bench.sqlite"
    check_sweep_paths(args, db)  # the same --out, --db and --json as the sweep's

    from eventwalk.experiments.progress import SweepProgressPrinter

    progress = SweepProgressPrinter(sys.stderr)
    t0 = time.perf_counter()
    got = _run_on_store(db, (executor_name, workers), args.address, progress,
                        lambda executor, store: run_bench(
                            families, args.courses, modes, args.seed, paper=args.paper,
                            executor=executor, store=store, progress=progress))
    if isinstance(got, int):
        return got
    runs, n_workers = got
    progress.finish()
    wall = time.perf_counter() - t0
    from eventwalk.experiments.bench_report import write_outputs

    command = " ".join(["eventwalk", "bench", "--family", *families, "--courses",
                        str(args.courses), "--mode", *modes, "--seed", str(args.seed),
                        "--workers", str(n_workers)] + (["--paper"] if args.paper else []))
    doc = write_outputs(runs, args.out, wall, command)
    if args.json is not None:
        args.json.write_text(json.dumps(doc, indent=2) + "\n")
    for f, by_mode in doc["families"].items():
        rates = "  ".join(f"{m} {s['succeeded']}/{s['courses']}" for m, s in by_mode.items())
        print(f"{f:<14} {rates}")
    print(f"wrote {args.out / 'bench.md'} ({wall:.1f} s; {runs.n_computed} runs computed, "
          f"{runs.n_cached} from the store)")
    return EXIT_OK


COMMANDS["bench"] = cmd_bench


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    in_main = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGTERM, _on_sigterm) if in_main else None
    try:
        args = parser.parse_args(argv)
        command = COMMANDS.get(args.command)
        if command is None:
            raise UsageError(f"unknown command {args.command}")
        return command(args)
    except (UsageError, ConfigError) as e:  # ConfigError: a --config file, named in it
        print(f"eventwalk: error: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except RunFailed as e:
        print(f"eventwalk: error: {e}", file=sys.stderr)
        return EXIT_FAILED
    except Terminated:
        print("eventwalk: terminated (SIGTERM)", file=sys.stderr)
        return EXIT_SIGTERM
    except KeyboardInterrupt:
        print("eventwalk: interrupted", file=sys.stderr)
        return EXIT_SIGINT
    except BrokenPipeError:  # output piped into e.g. head
        return EXIT_OK
    finally:
        if in_main:
            signal.signal(signal.SIGTERM, previous)


if __name__ == "__main__":
    sys.exit(main())
