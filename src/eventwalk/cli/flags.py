"""The flags more than one command takes, and their checks: path values, the seed, the
worker pool (``--workers``, ``--executor``, ``--address``) and ``--paper``."""

from __future__ import annotations

import argparse
import os
from pathlib import Path
from typing import NoReturn

from eventwalk.cli.errors import UsageError

MAX_SEED = 2**63
MAX_WORKERS = 256


class Parser(argparse.ArgumentParser):
    """An argument parser whose errors are a :class:`UsageError` (one line, exit status 2)."""

    def error(self, message: str) -> NoReturn:
        raise UsageError(message)


def path_arg(text: str) -> Path:
    """A path flag's value (not empty: ``Path('')`` would be the current folder)."""
    if not text.strip():
        raise argparse.ArgumentTypeError("empty path")
    return Path(text)


def check_seed(value: int) -> int:
    if not 0 <= value < MAX_SEED:
        raise UsageError(f"--seed {value} is out of range [0, 2**63)")
    return value


def add_paper_flag(p: argparse.ArgumentParser) -> None:
    p.add_argument("--paper", action="store_true",
                   help="the paper's controller: every response beyond it off "
                   "(eventwalk.paper.BEYOND_PAPER)")


def add_pool_flags(p: argparse.ArgumentParser) -> None:
    p.add_argument("--workers", type=int, default=None,
                   help=f"parallel runs, 1..{MAX_WORKERS} (default: the CPUs of this machine, "
                        "or of the Ray cluster)")
    p.add_argument("--executor", default="local", help="local (process pool) or ray")
    p.add_argument("--address", default=None, help="ray cluster address (--executor ray)")


def pool(args: argparse.Namespace) -> tuple[str, int | None]:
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
