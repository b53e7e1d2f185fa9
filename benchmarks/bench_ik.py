"""Timing of the 1 kHz kinematics: IK of both legs, closed-form FK, the state estimator.

Run: ``.venv/bin/python benchmarks/bench_ik.py [--n 20000]``. Prints median and 99th
percentile per call in microseconds. Target: IK (both legs) < 40 us.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable

import numpy as np

from eventwalk.control import ik, leg_fk
from eventwalk.control.estimation import StateEstimator
from eventwalk.control.kinematics import matrix_to_quat, rot_y, rpy_to_matrix
from eventwalk.records import SensorRecord, Wrench
from eventwalk.robot.params import RobotParams


def _time(fn: Callable[[], object], n: int) -> tuple[float, float]:
    for _ in range(min(n, 1000)):
        fn()
    ts = np.empty(n)
    clock = time.perf_counter
    for i in range(n):
        t0 = clock()
        fn()
        ts[i] = clock() - t0
    return float(np.median(ts)) * 1e6, float(np.percentile(ts, 99)) * 1e6


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--n", type=int, default=20000, help="calls per measurement")
    n = ap.parse_args().n
    p = RobotParams()
    hs = p.hip_spacing / 2
    body_pos, body_rot = np.array([0.1, 0.02, 1.0]), rot_y(0.03)
    lf, lr = np.array([0.2, hs, 0.12]), rpy_to_matrix(0.0, -0.1, 0.02)
    rf, rr = np.array([0.0, -hs, 0.09]), np.eye(3)
    res = ik.solve(p, body_pos, body_rot, lf, lr, rf, rr)
    assert res.reachable and not res.limited, res
    q = res.q

    w = Wrench(np.array([5.0, -2.0, 300.0]), np.array([1.0, -3.0, 0.1]))
    rec = SensorRecord(0.0, q, np.zeros(24), matrix_to_quat(body_rot), np.zeros(3),
                       np.zeros(3), w, w, np.zeros(2), np.zeros(2))  # fmt: skip
    est = StateEstimator(p)
    anchors = {"l": lf, "r": rf}

    rows = [
        ("ik.solve (both legs)", lambda: ik.solve(p, body_pos, body_rot, lf, lr, rf, rr)),
        ("leg_fk.forward_feet", lambda: leg_fk.forward_feet(p, q, body_pos, body_rot)),
        ("StateEstimator.update", lambda: est.update(rec, "both", anchors)),
        ("StateEstimator.com (MuJoCo)", lambda: est.com(q, body_pos, rec.imu_quat)),
    ]
    print(f"{'call':32s} {'median us':>10s} {'p99 us':>10s}")
    for name, fn in rows:
        med, p99 = _time(fn, n)
        print(f"{name:32s} {med:10.1f} {p99:10.1f}")


if __name__ == "__main__":
    main()
