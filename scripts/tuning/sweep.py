# ruff: noqa: E501
"""Stabilizer tuning sweep: run the default and the fast gait for each candidate.

Usage::

    .venv/bin/python scripts/tuning/sweep.py NAME 'c.torque_gain=0.004 r.contact_timeconst=0.015' ...

Each argument after the first is one candidate: space-separated ``key=value`` overrides,
``g.`` GaitConfig, ``c.`` ControlConfig, ``k.`` CollocationConfig, ``r.`` RobotParams
(scalars), ``kpm``/``kvm`` multiply the leg/pelvis servo gains. Both gaits (0.3 m/0.8 s and
0.4 m/0.6 s, 20 steps, flat, normal) are run, two processes at a time. Results are appended
to ``/tmp/tuning/NAME.jsonl`` and printed as a table.
"""

from __future__ import annotations

import dataclasses
import json
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))

GAITS = {"def": {"step_length": 0.3, "step_time": 0.8}, "fast": {"step_length": 0.4, "step_time": 0.6}}


def build_cfg(spec: str, gait_name: str) -> Any:
    from eventwalk.config import CollocationConfig, ControlConfig, GaitConfig, RunConfig
    from eventwalk.robot.params import RobotParams

    args = dict(a.split("=", 1) for a in spec.split())
    g0 = dataclasses.replace(GaitConfig(), **GAITS[gait_name])

    def conv(obj: Any, k: str, v: str) -> Any:
        return type(getattr(obj, k))(v)

    gait = dataclasses.replace(g0, **{k[2:]: conv(g0, k[2:], v) for k, v in args.items() if k.startswith("g.")})
    c0 = ControlConfig()
    ctrl = dataclasses.replace(c0, **{k[2:]: conv(c0, k[2:], v) for k, v in args.items() if k.startswith("c.")})
    k0 = CollocationConfig()
    col = dataclasses.replace(k0, **{k[2:]: conv(k0, k[2:], v) for k, v in args.items() if k.startswith("k.")})
    rp = RobotParams()
    kpm = float(args.get("kpm", 1.0))
    kvm = float(args.get("kvm", 1.0))
    rob: dict[str, Any] = {}
    for nm in ("servo_hip", "servo_knee", "servo_ankle", "servo_pelvis"):
        sv = getattr(rp, nm)
        rob[nm] = dataclasses.replace(sv, kp=sv.kp * kpm, kv=sv.kv * kvm)
    rob.update({k[2:]: float(v) for k, v in args.items() if k.startswith("r.")})
    rp = dataclasses.replace(rp, **rob)
    return RunConfig(robot=rp, gait=gait, control=ctrl, collocation=col,
                     mode=args.get("mode", "normal"))


def apply_patches(spec: str) -> None:
    """Experimental overrides of controller.py module constants (``vf=``, ``ccg=``); these are
    for evaluating recommended controller changes only, never defaults."""
    import eventwalk.control.controller as ctl

    args = dict(a.split("=", 1) for a in spec.split())
    if "vf" in args:
        ctl.VELOCITY_FILTER = float(args["vf"])
    if "ccg" in args:
        ctl.COM_CORRECTION_GAIN = float(args["ccg"])
    import patched

    patched.install(spec)


def summarize(res: Any, log: Any) -> dict[str, Any]:
    d = res.to_dict()
    d.pop("events")
    t = log.column("t")
    ok = np.isfinite(t)
    t = t[ok]
    ph = np.array(log.phases)[: t.size] if ok.all() else np.array([log.phases[i] for i in np.flatnonzero(ok)])
    ex = (log.column("zmp_x") - log.column("zmp_ref_x"))[ok]
    ey = (log.column("zmp_y") - log.column("zmp_ref_y"))[ok]
    out = {k: d[k] for k in ("fell", "joint_limit", "steps_completed", "max_abs_pitch_deg",
                             "max_abs_roll_deg", "zmp_rms_x_m", "zmp_rms_y_m",
                             "zmp_outside_share", "zmp_max_outside_m", "failure")}
    fin = np.isfinite(ex) & np.isfinite(ey)
    walk = (t >= 1.0) & (t < t[-1] - 2.5)
    for name in ("DSP", "SSP"):
        sel = (ph == name) & fin & walk
        if sel.any():
            out[f"{name}_rx"] = float(np.sqrt(np.mean(ex[sel] ** 2)))
            out[f"{name}_ry"] = float(np.sqrt(np.mean(ey[sel] ** 2)))
            out[f"{name}_mx"] = float(np.mean(ex[sel]))
    tw0, tw1 = 1.0, t[-1] - 2.5
    for name, sel in (("start", t < tw0), ("walk", (t >= tw0) & (t < tw1)), ("end", t >= tw1)):
        sel = sel & fin
        if sel.any():
            out[f"{name}_rx"] = float(np.sqrt(np.mean(ex[sel] ** 2)))
            out[f"{name}_ry"] = float(np.sqrt(np.mean(ey[sel] ** 2)))
    fz = np.maximum(log.column("left_fz")[ok], log.column("right_fz")[ok])
    out["fz_max"] = float(np.nanmax(fz))
    dcx = (log.column("true_com_x") - log.column("cog_ref_x"))[ok]
    dcy = (log.column("true_com_y") - log.column("cog_ref_y"))[ok]
    out["com_err_x"] = float(np.nanmax(np.abs(dcx)))
    out["com_err_y"] = float(np.nanmax(np.abs(dcy)))
    out["true_pitch"] = float(np.nanmax(np.abs(log.column("true_pitch_deg")[ok])))
    out["true_roll"] = float(np.nanmax(np.abs(log.column("true_roll_deg")[ok])))
    return out


def run_one(job: tuple[str, str]) -> dict[str, Any]:
    spec, gait_name = job
    from eventwalk.experiments.walk import run_walk
    from eventwalk.sim.terrain import flat

    cfg = build_cfg(spec, gait_name)
    apply_patches(spec)
    args = dict(a.split("=", 1) for a in spec.split())
    seed = int(args.get("seed", 0))
    terrain = flat()
    if "platform" in args:
        from eventwalk.sim.terrain import platform

        terrain = platform(float(args["platform"]))
        cfg = cfg.replace(gait=dataclasses.replace(cfg.gait, n_steps=10))
    res, log = run_walk(cfg, terrain, seed=seed)
    out = summarize(res, log)
    out.update(spec=spec, gait=gait_name)
    return out


def passes(r: dict[str, Any]) -> bool:
    return (not r["fell"] and not r["joint_limit"] and r["max_abs_pitch_deg"] < 2
            and r["max_abs_roll_deg"] < 2 and r["zmp_outside_share"] == 0
            and r["zmp_rms_x_m"] < 0.015 and r["zmp_rms_y_m"] < 0.015)


def fmt(r: dict[str, Any]) -> str:
    return (f"{r['gait']:4s} {'OK ' if passes(r) else '   '}{'F' if r['fell'] else '.'}"
            f"{'J' if r['joint_limit'] else '.'} rms {100*r['zmp_rms_x_m']:5.2f} {100*r['zmp_rms_y_m']:5.2f}"
            f" | dsp {100*r.get('DSP_rx', np.nan):5.2f} {100*r.get('DSP_mx', np.nan):+5.2f}"
            f" ssp {100*r.get('SSP_rx', np.nan):5.2f} {100*r.get('SSP_ry', np.nan):5.2f}"
            f" | p {r['max_abs_pitch_deg']:4.2f} r {r['max_abs_roll_deg']:4.2f}"
            f" out {r['zmp_outside_share']:.3f}/{100*r['zmp_max_outside_m']:4.1f}"
            f" fz {r['fz_max']:5.0f} | st {100*r.get('start_rx', np.nan):4.2f} {100*r.get('start_ry', np.nan):4.2f}"
            f" wk {100*r.get('walk_rx', np.nan):4.2f} {100*r.get('walk_ry', np.nan):4.2f}"
            f" en {100*r.get('end_rx', np.nan):4.2f} {100*r.get('end_ry', np.nan):4.2f}"
            f"  {r['spec']}")


def main() -> None:
    name = sys.argv[1]
    specs = sys.argv[2:] or [""]
    gaits = [g for g in GAITS] if "platform" not in " ".join(specs) else ["def"]
    jobs = [(s, g) for s in specs for g in gaits]
    Path("/tmp/tuning").mkdir(exist_ok=True)
    with ProcessPoolExecutor(max_workers=2, max_tasks_per_child=1) as ex, open(f"/tmp/tuning/{name}.jsonl", "a") as f:
        for r in ex.map(run_one, jobs):
            f.write(json.dumps(r) + "\n")
            f.flush()
            print(fmt(r), flush=True)


if __name__ == "__main__":
    main()
