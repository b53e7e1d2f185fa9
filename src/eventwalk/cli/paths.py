"""The paths of each ``eventwalk`` command, checked before any work (:mod:`eventwalk.paths`).

Each ``check_*_paths`` lists what its command reads and writes and raises a one-line
:class:`~eventwalk.paths.PathError` (exit status 2) for the first problem.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from pathlib import Path

from eventwalk.paths import Input, Output, check_paths

# what each output flag writes: the file extensions accepted
OUTPUT_SUFFIXES = {
    "--json": (".json",),
    "--log": (".csv",),
    "--plot": (".png", ".pdf", ".svg"),
    "--video": (".mp4",),
    "--rerun": (".rrd",),
    "model --out": (".xml", ".mjcf"),
}


def _file_outputs(args: argparse.Namespace, flags: Sequence[str]) -> list[Output]:
    outs = []
    for flag in flags:
        path = getattr(args, flag.lstrip("-"))
        if path is not None:
            outs.append(Output(flag, path, OUTPUT_SUFFIXES[flag]))
    return outs


def _config_input(args: argparse.Namespace) -> list[Input]:
    config = getattr(args, "config", None)
    return [] if config is None else [Input("--config", config)]


def check_walk_paths(args: argparse.Namespace) -> None:
    """``walk``: ``--json/--log/--plot/--video/--rerun`` writable files of their kind,
    distinct from each other and from a ``--terrain`` or ``--config`` file (regular files
    of at most 1 MB)."""
    inputs = _config_input(args)
    if args.terrain.strip().lower().endswith(".toml"):
        inputs.append(Input("--terrain", Path(args.terrain.strip())))
    check_paths(_file_outputs(args, ("--json", "--log", "--plot", "--video", "--rerun")), inputs)


def check_sweep_paths(args: argparse.Namespace, db: Path) -> None:
    """``sweep``: ``--db`` a file (or none yet) in a writable folder, ``--json`` a writable
    ``.json`` file that is not the store, ``--out`` a folder (when it holds the store)."""
    if args.db is None:
        check_paths([Output("--out", args.out, folder=True)])
    else:
        check_paths([Output("--db", db.parent, folder=True)])
    check_paths(_file_outputs(args, ("--json",)),
             [Input("--db", db, max_bytes=None, must_exist=False), *_config_input(args)])


def check_reproduce_paths(args: argparse.Namespace, out: Path) -> None:
    """``reproduce``: ``--out`` a folder (made if missing) whose report files, where they
    exist already, are files (they are replaced) and whose store is a file."""
    from eventwalk.experiments.reproduce import REPORT_FILES, STORE_FILE

    check_paths([Output("--out", out, folder=True)], _config_input(args))
    if out.is_dir():
        check_paths([Output(f"--out {out}:", out / name) for name in REPORT_FILES],
                 [Input("--out", out / STORE_FILE, max_bytes=None, must_exist=False)])


def check_model_paths(args: argparse.Namespace) -> None:
    """``model``: ``--out`` a writable ``.xml``/``.mjcf`` file, not the ``--config`` file."""
    check_paths([Output("--out", args.out, OUTPUT_SUFFIXES["model --out"])], _config_input(args))
