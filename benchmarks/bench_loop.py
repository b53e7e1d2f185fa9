"""Closed-loop speed, measured in one run (issue: real-time factor >= 10 on one core,
replanning the three-step horizon < 1 ms median).

Prints, for a flat-ground walk of the default gait:

* the closed-loop real-time factor (simulated time over wall time, controller + MuJoCo),
* the controller's time per 1 ms cycle (median, p95) and the simulator's,
* the time of one horizon replan (median, p95), and its ratio to the 1 ms target.

Run: ``python benchmarks/bench_loop.py [--steps N]``. Timings, not assertions.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import time

import numpy as np

from eventwalk.config import GaitConfig, RunConfig
from eventwalk.control.controller import WalkingController
from eventwalk.sim.simulator import Simulator
from eventwalk.sim.terrain import flat


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=8)
    args = ap.parse_args()
    try:
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})  # one core
    except (AttributeError, OSError):
        pass
    cfg = RunConfig(gait=dataclasses.replace(GaitConfig(), n_steps=args.steps))
    terrain = flat()
    sim = Simulator(cfg.robot, cfg.sim, terrain.boxes)
    ctl = WalkingController(cfg)
    sim.reset(*ctl.initial_pose())
    n = int(round(ctl.done_time / cfg.sim.control_dt))
    t_ctl = np.empty(n)
    t_sim = np.empty(n)
    clock = time.perf_counter
    wall0 = clock()
    for i in range(n):
        a = clock()
        s = sim.read_sensors()
        cmd = ctl.step(s)
        b = clock()
        sim.apply(cmd)
        sim.step()
        failure = sim.check()
        t_ctl[i] = b - a
        t_sim[i] = clock() - b
        if failure is not None:
            raise SystemExit(f"the benchmark walk failed: {failure}")
    wall = clock() - wall0
    sim_time = n * cfg.sim.control_dt

    # replanning the horizon (what the controller does once per step), mid-walk states
    pattern = ctl.pattern
    plan = pattern.plan
    assert plan is not None
    ts = np.linspace(2.0, ctl.done_time - 3.0, 60)
    t_rep = []
    for t in ts:
        p, v, acc = plan.state(float(t))
        a = clock()
        pattern.replan(float(t), p, v, acc)
        t_rep.append(clock() - a)
    rep = np.array(t_rep)

    us = 1e6
    print(f"closed loop: {sim_time:.1f} s simulated in {wall:.2f} s wall, one core")
    print(f"  real-time factor           {sim_time / wall:6.2f}   (target >= 10: "
          f"ratio {sim_time / wall / 10:.2f})")
    print(f"  controller per 1 ms cycle  median {np.median(t_ctl) * us:6.1f} us, "
          f"p95 {np.percentile(t_ctl, 95) * us:6.1f} us")
    print(f"  simulator per 1 ms cycle   median {np.median(t_sim) * us:6.1f} us, "
          f"p95 {np.percentile(t_sim, 95) * us:6.1f} us")
    print(f"  horizon replan (3 steps)   median {np.median(rep) * 1e3:6.3f} ms, "
          f"p95 {np.percentile(rep, 95) * 1e3:6.3f} ms   (target < 1 ms: ratio "
          f"{np.median(rep) / 1e-3:.2f})")


if __name__ == "__main__":
    main()
