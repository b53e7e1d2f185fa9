"""Timing of the pattern generator: one CoG replan and one ``sample()``.

Run: ``.venv/bin/python benchmarks/bench_replan.py [--n 300] [--samples 20000]``. Prints the
median and 95th percentile per call in microseconds, for the default configuration (Lola's
masses lumped by :meth:`ThreeMassParams.from_robot`, three-step horizon, x and y in one
factorization), replanning at a step's DSP start in mid-walk like the controller does.
Targets: replan < 1 ms median, sample < 30 us.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable

import numpy as np

from eventwalk.config import CollocationConfig, GaitConfig
from eventwalk.planning.footsteps import plan_straight
from eventwalk.planning.pattern import PatternGenerator
from eventwalk.planning.three_mass import ThreeMassParams
from eventwalk.robot.params import RobotParams


def _time(fn: Callable[[int], object], n: int, warmup: int) -> tuple[float, float]:
    for i in range(warmup):
        fn(i)
    ts = np.empty(n)
    clock = time.perf_counter
    for i in range(n):
        t0 = clock()
        fn(i)
        ts[i] = clock() - t0
    return float(np.median(ts)) * 1e6, float(np.percentile(ts, 95)) * 1e6


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--n", type=int, default=300, help="replans to time")
    ap.add_argument("--samples", type=int, default=20000, help="sample() calls to time")
    args = ap.parse_args()

    gait, col = GaitConfig(), CollocationConfig()
    robot = RobotParams()
    half = 0.5 * gait.step_width
    left0, right0 = np.array([0.0, half, 0.0]), np.array([0.0, -half, 0.0])
    pg = PatternGenerator(
        gait,
        col,
        ThreeMassParams.from_robot(robot),
        plan_straight(gait, left0, right0),
        left0=left0,
        right0=right0,
    )
    pg.start()
    t_now = pg.timeline.step_start(5)
    s = pg.sample(t_now)
    pos, vel, acc = s.cog_pos[:2].copy(), s.cog_vel[:2].copy(), s.cog_acc[:2].copy()
    plan = pg.replan(t_now, pos, vel, acc)
    grid_info = (
        f"{plan.n_intervals} intervals x {col.points_per_interval} points, h = {plan.h:.4f} s"
    )

    rep_med, rep_p95 = _time(lambda i: pg.replan(t_now, pos, vel, acc), args.n, 20)
    # a replan at an arbitrary time (the glide phase replans every cycle): shifted knots
    t_mid = t_now + 0.4567
    sm = pg.sample(t_mid)
    mp, mv, ma = sm.cog_pos[:2].copy(), sm.cog_vel[:2].copy(), sm.cog_acc[:2].copy()
    mid_med, mid_p95 = _time(lambda i: pg.replan(t_mid, mp, mv, ma), args.n, 20)
    pg.replan(t_now, pos, vel, acc)
    ts = np.linspace(t_now, t_now + 2 * gait.step_time, args.samples)
    smp_med, smp_p95 = _time(lambda i: pg.sample(float(ts[i])), args.samples, 1000)

    print(f"horizon {plan.t1 - plan.t0:.2f} s ({gait.horizon_steps} steps), {grid_info}")
    print(f"{'call':32s} {'median us':>10s} {'p95 us':>10s}")
    print(f"{'replan (x and y)':32s} {rep_med:10.1f} {rep_p95:10.1f}")
    print(f"{'replan mid-SSP (shifted knots)':32s} {mid_med:10.1f} {mid_p95:10.1f}")
    print(f"{'sample':32s} {smp_med:10.1f} {smp_p95:10.1f}")


if __name__ == "__main__":
    main()
