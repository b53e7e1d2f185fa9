"""``eventwalk sweep``: the platform-height sweep of one mode or all (Table 1), on a
results store that a rerun resumes."""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import Any

from eventwalk.cli.errors import EXIT_OK, UsageError
from eventwalk.cli.flags import add_paper_flag, add_pool_flags, check_seed, path_arg, pool
from eventwalk.cli.paths import check_sweep_paths
from eventwalk.cli.stored_runs import run_on_store
from eventwalk.cli.walk import fit_max_time
from eventwalk.config import MODES
from eventwalk.config_file import add_config_argument, config_of_args

SWEEP_MAX_HEIGHT = 0.3
SWEEP_MIN_INCREMENT = 0.0001


def add_sweep_command(sub: Any) -> None:
    """Add the ``sweep`` subcommand to an argparse subparsers object."""
    sweep = sub.add_parser("sweep", help="the platform-height sweep of a mode (Table 1)")
    sweep.add_argument("--mode", default="all", help=f"{', '.join(MODES)} or all")
    sweep.add_argument("--start", type=float, default=0.0, help="first height [m], 0..0.3")
    sweep.add_argument("--increment", type=float, default=0.001,
                       help="height step [m], 0.0001..0.3")
    sweep.add_argument("--stop", type=float, default=0.15, help="last height [m], start..0.3")
    add_pool_flags(sweep)
    sweep.add_argument("--out", type=path_arg, default=Path("out"),
                       help="output folder (default out/)")
    sweep.add_argument("--db", type=path_arg, default=None,
                       help="results store (default <out>/sweeps.sqlite)")
    sweep.add_argument("--json", type=path_arg, help="write the sweep result here")
    sweep.add_argument("--seed", type=int, default=0, help="seed of the sensor noise, 0..2**63-1")
    add_config_argument(sweep)
    add_paper_flag(sweep)


def _check_height_flag(flag: str, value: float, lo: float, hi: float) -> None:
    if not (math.isfinite(value) and lo <= value <= hi):
        raise UsageError(f"{flag} {value!r} is out of range [{lo:g}, {hi:g}] (metres)")


def cmd_sweep(args: argparse.Namespace) -> int:
    modes = list(MODES) if args.mode == "all" else [args.mode]
    if args.mode != "all" and args.mode not in MODES:
        raise UsageError(f"--mode {args.mode!r} is not one of {', '.join(MODES)}, all")
    _check_height_flag("--start", args.start, 0.0, SWEEP_MAX_HEIGHT)
    _check_height_flag("--increment", args.increment, SWEEP_MIN_INCREMENT, SWEEP_MAX_HEIGHT)
    _check_height_flag("--stop", args.stop, 0.0, SWEEP_MAX_HEIGHT)
    if args.stop < args.start:
        raise UsageError(f"--stop {args.stop!r} is below --start {args.start!r}")
    executor_name, workers = pool(args)
    check_seed(args.seed)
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
    got = run_on_store(db, (executor_name, workers), args.address, progress,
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
