"""The acceptance figures of the flat-ground and event-walking issues, measured in one run.

Flat ground, 20 steps, default gait (0.3 m, 0.8 s) and fast gait (0.4 m, 0.6 s), each mode:
fall, joint limit, max |pitch|, max |roll|, ZMP RMS (x, y), share of cycles with the measured
ZMP outside the support polygon. Then the platform drops the event issue names and the
obstacle scenario at platforms 3 to 7 cm in 0.5 cm steps. Prints Markdown tables. Run:
``python scripts/acceptance.py [--workers 2] [--paper]`` (``--paper``: every switch beyond
the paper off, :func:`eventwalk.paper.paper_config`).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
from concurrent.futures import ProcessPoolExecutor
from typing import Any

from eventwalk.config import MODES, GaitConfig, RunConfig
from eventwalk.experiments.scenarios import PLATFORM_CONFIG
from eventwalk.experiments.walk import run_walk
from eventwalk.paper import paper_config
from eventwalk.sim.terrain import flat, obstacle, platform

GAITS = {"default": (0.3, 0.8), "fast": (0.4, 0.6)}
OBSTACLE_SCAN = (0.03, 0.035, 0.04, 0.045, 0.05, 0.055, 0.06, 0.065, 0.07)
"""Platform heights of the obstacle scenario that are run (the reproduction uses
:data:`~eventwalk.experiments.scenarios.OBSTACLE_PLATFORM_HEIGHT`)."""


def flat_run(mode: str, gait: str, steps: int, paper: bool = False) -> dict[str, Any]:
    length, period = GAITS[gait]
    g = dataclasses.replace(GaitConfig(), n_steps=steps, step_length=length, step_time=period)
    cfg = RunConfig(mode=mode, gait=g)
    r, _ = run_walk(paper_config(cfg) if paper else cfg, flat())
    return {"mode": mode, "gait": gait, **r.to_dict()}


def drop_run(mode: str, terrain: str, height: float, paper: bool = False) -> dict[str, Any]:
    """The reproduction's walk (:data:`PLATFORM_CONFIG`, 9 steps) on a drop or the obstacle."""
    t = platform(height) if terrain == "platform" else obstacle(height)
    cfg = dataclasses.replace(PLATFORM_CONFIG, mode=mode)
    cfg = paper_config(cfg) if paper else cfg
    r, _ = run_walk(cfg, t, keep_log=False)
    return {"mode": mode, "terrain": terrain, "height": height, **r.to_dict()}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--steps", type=int, default=20)
    ap.add_argument("--json", default=None)
    ap.add_argument("--paper", action="store_true")
    args = ap.parse_args()
    flat_jobs = [(m, g, args.steps, args.paper) for g in GAITS for m in MODES]
    drop_jobs = [(m, "platform", h, args.paper) for h in (0.02, 0.08) for m in MODES]
    drop_jobs += [(m, "obstacle", h, args.paper) for h in OBSTACLE_SCAN for m in MODES]
    with ProcessPoolExecutor(args.workers) as ex:
        flats = list(ex.map(flat_run, *zip(*flat_jobs, strict=True)))
        drops = list(ex.map(drop_run, *zip(*drop_jobs, strict=True)))
    print("| gait | mode | fell | joint limit | max abs pitch | max abs roll | ZMP RMS x | "
          "ZMP RMS y | ZMP outside | RTF |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in flats:
        print(f"| {r['gait']} | {r['mode']} | {r['fell']} | {r['joint_limit']} | "
              f"{r['max_abs_pitch_deg']:.2f} deg | {r['max_abs_roll_deg']:.2f} deg | "
              f"{r['zmp_rms_x_m'] * 100:.2f} cm | {r['zmp_rms_y_m'] * 100:.2f} cm | "
              f"{r['zmp_outside_share'] * 100:.1f} % | {r['realtime_factor']:.1f} |")
    print()
    print("| terrain | height | mode | fell | joint limit | max abs pitch | late events "
          "(glide s) |")
    print("|---|---|---|---|---|---|---|")
    for r in drops:
        late = [f"{e['step']}:{e['glide_s']:.3f}" for e in r["events"] if e["kind"] == "late"]
        print(f"| {r['terrain']} | {r['height'] * 100:.1f} cm | {r['mode']} | {r['fell']} | "
              f"{r['joint_limit']} {r['limited_joints'] or ''} | "
              f"{r['max_abs_pitch_deg']:.2f} deg | {', '.join(late)} |")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"flat": flats, "drops": drops}, f, indent=1)


if __name__ == "__main__":
    main()
