"""``eventwalk config``: write every tunable as TOML (``--dump``) or check a file
(``--check``).

``eventwalk config --dump [--out PATH [--force]] [--for walk|sweep|reproduce]`` writes the
defaults of that command (``sweep`` and ``reproduce``: the platform protocol's, a 9-step
walk) with each key's description, range, unit and default; ``--out`` never replaces a file
without ``--force``. ``eventwalk config --check PATH`` validates a file and lists the keys
that differ from the defaults. A bad argument or file is a one-line
:class:`~eventwalk.checks.ConfigError` (the command line's exit status 2).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from eventwalk.checks import ConfigError, differing_fields
from eventwalk.config import RunConfig
from eventwalk.config_file import dump_config, load_config

CONFIG_BASES = ("walk", "sweep", "reproduce")
"""The commands whose defaults ``--for`` dumps."""


def add_config_command(sub: Any) -> None:
    """Add the ``config`` subcommand to an argparse subparsers object."""
    cfg = sub.add_parser("config", help="write or check a run configuration file (TOML)")
    what = cfg.add_mutually_exclusive_group(required=True)
    what.add_argument("--dump", action="store_true",
                      help="write every tunable with its default, unit and range")
    what.add_argument("--check", type=Path, metavar="PATH.toml",
                      help="validate a configuration file and say what it changes")
    cfg.add_argument("--out", type=Path, default=None, help="write the dump here (default: stdout)")
    cfg.add_argument("--force", action="store_true", help="overwrite an existing --out file")
    cfg.add_argument("--for", dest="base", default="walk", metavar="COMMAND",
                     help=f"the defaults of {', '.join(CONFIG_BASES)} (sweep and reproduce walk "
                          "the platform protocol's 9 steps)")


def command_defaults(name: str) -> RunConfig:
    """The configuration a command starts from before its ``--config`` file."""
    if name not in CONFIG_BASES:
        raise ConfigError(f"--for {name!r} is not one of {', '.join(CONFIG_BASES)}")
    if name == "walk":
        return RunConfig()
    from eventwalk.experiments.scenarios import PLATFORM_CONFIG

    return PLATFORM_CONFIG


def _check_out(path: Path, force: bool) -> None:
    if path.is_dir():
        raise ConfigError(f"--out {path} is a folder, expected a file")
    if path.exists() and not force:
        raise ConfigError(f"--out {path} exists (--force overwrites it)")
    if not path.parent.is_dir():
        raise ConfigError(f"--out {path}: folder {path.parent} does not exist")


def cmd_config(args: argparse.Namespace) -> int:
    """Run ``eventwalk config``; exit status 0 (errors raise :class:`ConfigError`)."""
    base = command_defaults(args.base)
    if args.check is not None:
        if args.out is not None or args.force:
            raise ConfigError("--out and --force apply to --dump only")
        changed = differing_fields(base, load_config(args.check, base))
        print(f"{args.check}: valid; {len(changed)} value(s) differ from the {args.base} "
              f"defaults{': ' + ', '.join(changed) if changed else ''}")
        return 0
    text = dump_config(base, base)
    if args.out is None:
        sys.stdout.write(text)
        return 0
    _check_out(args.out, args.force)
    args.out.write_text(text)
    print(f"wrote {args.out}")
    return 0
