"""Time of the benchmark courses: CPU seconds per run and the full benchmark extrapolated.

Run: ``.venv/bin/python benchmarks/bench_courses.py [--courses 2] [--seed 0]
[--workers 2]``: ``eventwalk bench``'s runs for ``--courses`` courses of every family in
every mode, on a fresh temporary store, with ``--workers`` processes. It prints the wall
time, the CPU time of the pool and per family the mean CPU seconds per run (the walks'
own ``wall_time_s``, each on one core), and extrapolates the full benchmark (8 families x
40 courses x 3 modes) to 2 cores from the CPU seconds: ``T = sum(cpu per run) / 2``.
Target: ``T < 30 min`` (1800 s). Under other load on the machine each run's wall time
grows; the CPU time of the pool is the steadier figure. It prints, it does not assert.
"""

from __future__ import annotations

import argparse
import resource
import statistics
import tempfile
import time
from pathlib import Path

from eventwalk.config import MODES
from eventwalk.courses import FAMILIES
from eventwalk.experiments.bench import run_bench
from eventwalk.experiments.executors import make_executor
from eventwalk.experiments.store import RunStore

FULL_COURSES = 40
TARGET_S = 1800.0


def _cpu_s() -> float:
    me = resource.getrusage(resource.RUSAGE_SELF)
    kids = resource.getrusage(resource.RUSAGE_CHILDREN)
    return me.ru_utime + me.ru_stime + kids.ru_utime + kids.ru_stime


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--courses", type=int, default=2)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--workers", type=int, default=2)
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        executor = make_executor("local", a.workers)
        cpu0, t0 = _cpu_s(), time.perf_counter()
        try:
            with RunStore(Path(tmp) / "b.sqlite") as store:
                runs = run_bench(list(FAMILIES), a.courses, list(MODES), a.seed,
                                 executor=executor, store=store)
        finally:
            executor.close()  # reaps the workers: their CPU time counts
        wall, cpu = time.perf_counter() - t0, _cpu_s() - cpu0
    n = len(runs.results)
    print(f"{n} runs, {a.workers} workers: wall {wall:.1f} s, CPU {cpu:.1f} s "
          f"({cpu / n:.2f} s per run)")
    full = 0.0
    for f in FAMILIES:
        rs = [r for r in runs.results if r["family"] == f]
        per_run = statistics.mean(float(r["wall_time_s"]) for r in rs)
        sim = statistics.mean(float(r["sim_time_s"]) for r in rs)
        full += per_run * FULL_COURSES * len(MODES)
        print(f"  {f:<14} {per_run:5.2f} s per run (sim {sim:4.1f} s, "
              f"{sim / per_run:4.1f}x real time)")
    est = full / 2
    print(f"full benchmark (8 x {FULL_COURSES} x {len(MODES)} runs) on 2 cores, from the runs' "
          f"times: {est / 60:.1f} min; target {TARGET_S / 60:.0f} min: "
          f"ratio {est / TARGET_S:.2f}")
    est_cpu = cpu / n * 8 * FULL_COURSES * len(MODES) / 2
    print(f"  from the pool's CPU time: {est_cpu / 60:.1f} min (ratio {est_cpu / TARGET_S:.2f})")


if __name__ == "__main__":
    main()
