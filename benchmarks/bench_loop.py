"""Closed-loop speed, measured in one run (issue: real-time factor >= 10 on one core,
replanning the three-step horizon < 1 ms median).

Prints, for a flat-ground walk of the default gait:

* the closed-loop real-time factor (simulated time over wall time, controller + MuJoCo),
* the controller's time per 1 ms cycle (median, p95) and the simulator's,
* the time of one horizon replan (median, p95), and its ratio to the 1 ms target.

``--stages`` instead prints where a cycle's time goes: the wall time of each stage of
``WalkingController.step`` and of each part of the simulator's cycle (a timer around each
call, about 0.1 us each; the median call times the calls per cycle).

``--against SRC`` also times another source tree (e.g. the commit before a change, checked
out elsewhere: ``--against /work/wt-base/src``): each round runs one walk of this tree and
one of that tree, each in a fresh subprocess pinned to one core, interleaved, and prints
both side by side with the ratio of their median real-time factors.

Run: ``python benchmarks/bench_loop.py [--steps N] [--against SRC] [--rounds K]``. Timings,
not assertions.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

US = 1e6


def _one_core() -> None:
    try:
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})
    except (AttributeError, OSError):
        pass


def measure(steps: int, replans: bool) -> dict[str, float]:
    """One closed-loop walk of the default gait on flat ground (the API both trees share)."""
    from eventwalk.config import GaitConfig, RunConfig
    try:
        from eventwalk.walking.controller import WalkingController
    except ImportError:  # a tree before the walking/ package
        from eventwalk.control.controller import WalkingController  # type: ignore[no-redef]
    from eventwalk.sim.simulator import Simulator
    from eventwalk.sim.terrain import flat

    cfg = RunConfig(gait=dataclasses.replace(GaitConfig(), n_steps=steps))
    sim = Simulator(cfg.robot, cfg.sim, flat().boxes)
    ctl = WalkingController(cfg)
    sim.reset(*ctl.initial_pose())
    n = int(round(ctl.done_time / cfg.sim.control_dt))
    t_ctl = np.empty(n)
    t_sim = np.empty(n)
    clock = time.perf_counter
    wall0 = clock()
    for i in range(n):
        a = clock()
        cmd = ctl.step(sim.read_sensors())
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
    out = {
        "sim_time": sim_time,
        "wall": wall,
        "rtf": sim_time / wall,
        "ctl_med": float(np.median(t_ctl)) * US,
        "ctl_p95": float(np.percentile(t_ctl, 95)) * US,
        "sim_med": float(np.median(t_sim)) * US,
        "sim_p95": float(np.percentile(t_sim, 95)) * US,
    }
    if replans:  # replanning the horizon (once per step in a walk), mid-walk states
        pattern = ctl.pattern
        plan = pattern.plan
        assert plan is not None
        t_rep = []
        for t in np.linspace(2.0, ctl.done_time - 3.0, 60):
            p, v, acc = plan.state(float(t))
            a = clock()
            pattern.replan(float(t), p, v, acc)
            t_rep.append(clock() - a)
        out["rep_med"] = float(np.median(t_rep)) * 1e3
        out["rep_p95"] = float(np.percentile(t_rep, 95)) * 1e3
    return out


_CONTROLLER_STAGES = (
    # (label, the called object's attribute of the controller ("": itself, "module": the
    # controller's module, for a stage function it calls), method, nested in the row above)
    ("contact", "contacts", "update", False),
    ("phase machine", "machine", "update", False),
    ("pattern sample", "pattern", "sample", True),
    ("estimation", "", "_estimate", False),
    ("model CoM (x2: estimate, CoM match)", "estimator", "com", True),
    ("glide lowering", "", "_lower_swing", False),
    ("stabilizer", "", "_stabilize", False),
    ("foot heights", "", "_foot_heights", False),
    ("body lowering", "", "_lower_body", False),
    ("leg targets (the pattern's)", "", "_leg_targets", False),
    ("offset targets", "module", "offset_targets", False),
    ("leg IK (2 calls, 1 in feedforward)", "", "_solve_legs", False),
    ("CoM match", "", "_match_com", False),
    ("feedforward (its IK too)", "", "_feedforward", False),
    ("phase feedback", "module", "phase_feedback", False),
    ("telemetry", "module", "telemetry", False),
)
_SIMULATOR_PARTS = ("read_sensors", "apply", "step", "check")


def stages(steps: int) -> None:
    """Print each stage's median wall time per cycle (module docstring)."""
    from eventwalk.config import GaitConfig, RunConfig
    from eventwalk.sim.simulator import Simulator
    from eventwalk.sim.terrain import flat
    from eventwalk.walking.controller import WalkingController

    cfg = RunConfig(gait=dataclasses.replace(GaitConfig(), n_steps=steps))
    sim = Simulator(cfg.robot, cfg.sim, flat().boxes)
    ctl = WalkingController(cfg)
    sim.reset(*ctl.initial_pose())
    calls: dict[str, list[float]] = {}
    clock = time.perf_counter

    def timed(obj: object, name: str, label: str) -> None:
        f = getattr(obj, name)
        out = calls.setdefault(label, [])

        def wrapper(*a: object, **k: object) -> object:
            t0 = clock()
            r = f(*a, **k)
            out.append(clock() - t0)
            return r

        setattr(obj, name, wrapper)

    module = sys.modules[type(ctl).__module__]
    for label, path, name, _ in _CONTROLLER_STAGES:
        timed(module if path == "module" else getattr(ctl, path) if path else ctl, name, label)
    timed(ctl, "step", "controller step")
    for name in _SIMULATOR_PARTS:
        timed(sim, name, f"simulator {name}")
    n = int(round(ctl.done_time / cfg.sim.control_dt))
    total = np.empty(n)
    for i in range(n):
        t0 = clock()
        sim.apply(ctl.step(sim.read_sensors()))
        sim.step()
        failure = sim.check()
        total[i] = clock() - t0
        if failure is not None:
            raise SystemExit(f"the benchmark walk failed: {failure}")
    per_cycle = {k: float(np.median(v)) * US * len(v) / n for k, v in calls.items()}
    whole = per_cycle["controller step"]
    print(f"where a cycle's time goes ({steps}-step walk, one core, median per call x calls "
          f"per cycle; a whole cycle: median {float(np.median(total)) * US:.1f} us)")
    for label, _, _, nested in _CONTROLLER_STAGES:
        share = 100.0 * per_cycle[label] / whole
        print(f"  {'  ' if nested else ''}{label:38s} {per_cycle[label]:6.1f} us  {share:4.0f} %")
    print(f"  {'controller, the whole step':38s} {whole:6.1f} us   (shares above: of this)")
    for name in _SIMULATOR_PARTS:
        print(f"  {'simulator ' + name:38s} {per_cycle['simulator ' + name]:6.1f} us")


def _subprocess(src: str, steps: int) -> dict[str, float]:
    env = {**os.environ, "PYTHONPATH": src}
    cmd = [sys.executable, __file__, "--worker", "--steps", str(steps)]
    out = subprocess.run(cmd, env=env, capture_output=True, text=True, check=False)
    if out.returncode != 0:
        raise SystemExit(f"benchmark of {src} failed:\n{out.stderr.strip()}")
    result: dict[str, float] = json.loads(out.stdout.strip().splitlines()[-1])
    return result


def _print_one(r: dict[str, float]) -> None:
    print(f"closed loop: {r['sim_time']:.1f} s simulated in {r['wall']:.2f} s wall, one core")
    print(f"  real-time factor           {r['rtf']:6.2f}   (target >= 10: "
          f"ratio {r['rtf'] / 10:.2f})")
    print(f"  controller per 1 ms cycle  median {r['ctl_med']:6.1f} us, "
          f"p95 {r['ctl_p95']:6.1f} us")
    print(f"  simulator per 1 ms cycle   median {r['sim_med']:6.1f} us, "
          f"p95 {r['sim_p95']:6.1f} us")
    if "rep_med" in r:
        print(f"  horizon replan (3 steps)   median {r['rep_med']:6.3f} ms, "
              f"p95 {r['rep_p95']:6.3f} ms   (target < 1 ms: ratio {r['rep_med']:.2f})")


def _compare(against: str, steps: int, rounds: int) -> None:
    here = str(Path(__file__).resolve().parents[1] / "src")
    runs: dict[str, list[dict[str, float]]] = {here: [], against: []}
    for k in range(rounds):
        for src in (here, against) if k % 2 == 0 else (against, here):
            runs[src].append(_subprocess(src, steps))
    med = {src: {key: statistics.median(r[key] for r in rs) for key in rs[0]}
           for src, rs in runs.items()}  # fmt: skip
    a, b = med[here], med[against]
    print(f"{rounds} interleaved rounds, {steps}-step walks, medians over the rounds, one core")
    print(f"  {'':28s} {'this tree':>12s} {'against':>12s} {'ratio':>8s}")
    for key, label in (("rtf", "real-time factor"), ("ctl_med", "controller us/cycle (med)"),
                       ("sim_med", "simulator us/cycle (med)")):
        ratio = a[key] / b[key] if key == "rtf" else b[key] / a[key]
        print(f"  {label:28s} {a[key]:12.2f} {b[key]:12.2f} {ratio:8.2f}")
    print(f"  this tree: {here}\n  against:   {against}")
    print(f"  real-time factor {a['rtf']:.2f} (target >= 10), ratio to the other tree "
          f"{a['rtf'] / b['rtf']:.2f} (target >= 2.0)")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=8)
    ap.add_argument("--against", metavar="SRC", help="another source tree to time alongside")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--stages", action="store_true", help="where a cycle's time goes")
    ap.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.stages:
        _one_core()
        stages(args.steps)
        return
    if args.worker:
        _one_core()
        print(json.dumps(measure(args.steps, replans=False)))
        return
    if args.against:
        _compare(args.against, args.steps, args.rounds)
        return
    _one_core()
    _print_one(measure(args.steps, replans=True))


if __name__ == "__main__":
    main()
