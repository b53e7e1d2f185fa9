"""Wall time of one small real sweep with 1 worker and with N workers, and the speedup.

Run: ``.venv/bin/python benchmarks/bench_sweep.py [--mode impact] [--stop 0.075]
[--increment 0.005] [--workers 2]``: by default 16 heights the mode walks through (walks of
equal length, so no batch waits on a long walk beside a short fall). Each sweep uses a
fresh temporary results store, so every run is computed; the walk is the protocol's
(:data:`~eventwalk.experiments.scenarios.PLATFORM_CONFIG`). The parallel time includes
starting the process pool. Target: a speedup of at least 1.7 with 2 workers on 2 idle
cores (an even number of heights, so no batch runs a single height). It prints, it does
not assert.
"""

from __future__ import annotations

import argparse
import os
import resource
import tempfile
import time
from pathlib import Path

from eventwalk.experiments.executors import make_executor
from eventwalk.experiments.scenarios import platform_key_fn, platform_run_fn
from eventwalk.experiments.store import RunStore
from eventwalk.experiments.sweep import SweepResult, sweep_heights


def _cpu_s() -> float:
    """CPU seconds of this process and of its reaped children (the pool's workers)."""
    me = resource.getrusage(resource.RUSAGE_SELF)
    kids = resource.getrusage(resource.RUSAGE_CHILDREN)
    return me.ru_utime + me.ru_stime + kids.ru_utime + kids.ru_stime


def timed_sweep(
    mode: str, start: float, increment: float, stop: float, workers: int
) -> tuple[float, float, SweepResult]:
    """Wall time [s], CPU time [s] and result of one sweep on a fresh store."""
    with tempfile.TemporaryDirectory() as tmp:
        executor = make_executor("local", workers)
        c0 = _cpu_s()
        t0 = time.perf_counter()
        try:
            with RunStore(Path(tmp) / "bench.sqlite") as store:
                res = sweep_heights(
                    platform_run_fn(), mode, start, increment, stop, executor=executor,
                    store=store, key_fn=platform_key_fn(),
                )
        finally:
            executor.close()  # joins the workers, so their CPU time is counted
        return time.perf_counter() - t0, _cpu_s() - c0, res


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mode", default="impact")
    ap.add_argument("--start", type=float, default=0.0)
    ap.add_argument("--increment", type=float, default=0.005)
    ap.add_argument("--stop", type=float, default=0.075)
    ap.add_argument("--workers", type=int, default=2, help="workers of the parallel sweep")
    args = ap.parse_args()

    load0 = os.getloadavg()[0]
    print(f"sweep {args.mode}: {args.start:g} to {args.stop:g} m in steps of "
          f"{args.increment:g} m; {os.cpu_count()} CPUs, load average "
          f"{', '.join(f'{v:.2f}' for v in os.getloadavg())}")
    rows = []
    for w in (1, args.workers):
        t, c, r = timed_sweep(args.mode, args.start, args.increment, args.stop, w)
        rows.append((t, r))
        print(f"{w} worker{'s' if w > 1 else ' '}: {t:7.1f} s wall, {c:7.1f} s CPU "
              f"({c / t:.2f} cores busy; {len(r.runs)} runs, {r.n_computed} computed, "
              f"max height {r.max_height_m} m, {r.failure})")
    (t1, r1), (tn, rn) = rows
    same = r1.runs == rn.runs and r1.max_height_m == rn.max_height_m
    print(f"speedup  : {t1 / tn:7.2f}x  (target >= 1.7 with 2 workers); same answer: {same}")
    if load0 > 1.0:
        print(f"note: load average {load0:.2f} before the runs: other processes share the "
              "CPUs, so the ratio says little about the pool (see 'cores busy')")


if __name__ == "__main__":
    main()
