"""``eventwalk reproduce``: the paper's Table 1, Figs 8-11 and a video, as a report."""

from __future__ import annotations

import argparse
from typing import Any

from eventwalk.cli.errors import EXIT_OK, RunFailed, UsageError
from eventwalk.cli.flags import add_pool_flags, path_arg, pool
from eventwalk.cli.paths import check_reproduce_paths
from eventwalk.cli.walk import fit_max_time
from eventwalk.config import ConfigError
from eventwalk.config_file import add_config_argument, config_of_args


def add_reproduce_command(sub: Any) -> None:
    """Add the ``reproduce`` subcommand to an argparse subparsers object."""
    rep = sub.add_parser("reproduce", help="the paper's Table 1, Figs 8-11 and a video")
    rep.add_argument("--out", type=path_arg, required=True, help="output folder (report.md)")
    rep.add_argument("--quick", action="store_true",
                     help="0.5 cm increments up to 20 cm (a few minutes)")
    add_pool_flags(rep)
    add_config_argument(rep)


def cmd_reproduce(args: argparse.Namespace) -> int:
    executor_name, workers = pool(args)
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
