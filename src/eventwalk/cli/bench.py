"""``eventwalk bench``: success rates on seeded blind courses (issue 9), on a results
store; ``--export`` writes one course as a terrain file."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from eventwalk.cli.errors import EXIT_OK, UsageError
from eventwalk.cli.flags import add_paper_flag, add_pool_flags, pool
from eventwalk.cli.paths import check_sweep_paths
from eventwalk.cli.stored_runs import run_on_store
from eventwalk.config import MODES


def add_bench_command(sub: Any) -> None:
    """Add the ``bench`` subcommand to an argparse subparsers object."""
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
    add_pool_flags(b)
    b.add_argument("--db", type=Path, default=None,
                   help="results store (default <out>/bench.sqlite)")
    b.add_argument("--out", type=Path, default=Path("out/bench"),
                   help="output folder: bench.md, bench.json, bench.png (default out/bench)")
    b.add_argument("--json", type=Path, help="write the summary object here too")
    add_paper_flag(b)
    b.add_argument("--export", nargs=3, metavar=("FAMILY", "SEED", "PATH.toml"),
                   help="write course SEED of FAMILY as a terrain file and exit")


def _bench_export(args: argparse.Namespace) -> int:
    from eventwalk.courses import FAMILIES, generate
    from eventwalk.sim.terrain_file import to_toml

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
    executor_name, workers = pool(args)
    db = args.db if args.db is not None else args.out / "bench.sqlite"
    check_sweep_paths(args, db)  # the same --out, --db and --json as the sweep's

    from eventwalk.experiments.progress import SweepProgressPrinter

    progress = SweepProgressPrinter(sys.stderr)
    t0 = time.perf_counter()
    got = run_on_store(db, (executor_name, workers), args.address, progress,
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
