"""Behaviour regression of the closed loop, for performance work.

Records a 4-step walk's :class:`~eventwalk.experiments.walk.WalkResult` (and the per-cycle
log) for each mode on ``flat()`` and on ``platform(0.05)``, or compares a new run with a
recording. Timings (wall time, real-time factor) are left out.

Run: ``python benchmarks/regress_walk.py record OUT.npz`` before a change and
``python benchmarks/regress_walk.py compare OUT.npz`` after it. ``--paper`` runs the paper's
controller (:func:`eventwalk.paper.paper_config`: every switch of ``BEYOND_PAPER`` off),
which must stay bit-identical to a recording of the code before the switches existed.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import sys
from typing import Any

import numpy as np

from eventwalk.config import MODES, GaitConfig, RunConfig
from eventwalk.experiments.walk import run_walk
from eventwalk.paper import paper_config
from eventwalk.sim.terrain import Terrain, flat, platform

TIMING = ("wall_time_s", "realtime_factor")


def cases() -> list[tuple[str, str, Terrain]]:
    return [(m, name, t) for name, t in (("flat", flat()), ("platform5", platform(0.05)))
            for m in MODES]


def run_all(paper: bool = False) -> dict[str, tuple[dict[str, Any], np.ndarray]]:
    g = dataclasses.replace(GaitConfig(), n_steps=4)
    out = {}
    for mode, name, terrain in cases():
        cfg = RunConfig(mode=mode, gait=g)
        r, log = run_walk(paper_config(cfg) if paper else cfg, terrain)
        assert log is not None
        d = {k: v for k, v in r.to_dict().items() if k not in TIMING}
        out[f"{mode}|{name}"] = (d, log.data)
    return out


def _diff(a: Any, b: Any, path: str, tol: float, bad: list[str]) -> None:
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            if k not in a or k not in b:
                bad.append(f"{path}.{k}: missing")
            else:
                _diff(a[k], b[k], f"{path}.{k}", tol, bad)
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            bad.append(f"{path}: length {len(a)} != {len(b)}")
        for i, (x, y) in enumerate(zip(a, b, strict=False)):
            _diff(x, y, f"{path}[{i}]", tol, bad)
    elif isinstance(a, float) and isinstance(b, float):
        if not ((math.isnan(a) and math.isnan(b)) or abs(a - b) <= tol):
            bad.append(f"{path}: {a!r} != {b!r} (diff {abs(a - b):.3g})")
    elif a != b:
        bad.append(f"{path}: {a!r} != {b!r}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("action", choices=("record", "compare"))
    ap.add_argument("file")
    ap.add_argument("--tol", type=float, default=1e-6, help="on the result's floats")
    ap.add_argument("--paper", action="store_true", help="the paper's controller (switches off)")
    args = ap.parse_args()
    res = run_all(args.paper)
    if args.action == "record":
        np.savez_compressed(
            args.file,
            results=json.dumps({k: v[0] for k, v in res.items()}),
            **{f"log:{k}": v[1] for k, v in res.items()},
        )
        for k, (d, _) in res.items():
            print(k, d["fell"], d["steps_completed"], f"{d['zmp_rms_x_m']:.6g}",
                  f"{d['zmp_rms_y_m']:.6g}")
        return
    ref = np.load(args.file)
    ref_res = json.loads(str(ref["results"]))
    ok = True
    for k, (d, log) in res.items():
        if k not in ref_res:  # a mode added after the recording: nothing to compare
            print(f"{k:28s} fell={d['fell']!s:5s} steps={d['steps_completed']}  "
                  "not in the recording (new)")
            continue
        bad: list[str] = []
        _diff(ref_res[k], d, k, args.tol, bad)
        old = ref[f"log:{k}"]
        if old.ndim == 2 and log.ndim == 2 and old.shape[1] < log.shape[1]:
            log = log[:, : old.shape[1]]  # a recording from before the log gained columns
        if old.shape != log.shape:
            bad.append(f"{k}: log shape {old.shape} != {log.shape}")
            dmax = math.inf
        else:
            with np.errstate(invalid="ignore"):
                e = np.abs(old - log)
            same_nan = np.isnan(old) == np.isnan(log)
            if not same_nan.all():
                bad.append(f"{k}: NaN pattern of the log differs")
            dmax = float(np.nanmax(e)) if np.isfinite(e).any() else 0.0
        print(f"{k:28s} fell={d['fell']!s:5s} steps={d['steps_completed']} "
              f"zmp_rms=({d['zmp_rms_x_m']:.6g}, {d['zmp_rms_y_m']:.6g}) "
              f"log max |diff| {dmax:.3g}  {'OK' if not bad else 'DIFFERS'}")
        for b in bad[:10]:
            print("   ", b)
        ok = ok and not bad
    print("all equal" if ok else "REGRESSION")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
