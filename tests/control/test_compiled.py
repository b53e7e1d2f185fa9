"""The compiled kernels (``eventwalk.jit.jit``) compute bit for bit what the same code
computes interpreted: numba compiles without fast-math, so compiling changed no number of
the closed loop. The interpreted run is a subprocess with ``NUMBA_DISABLE_JIT=1`` (its
:func:`~eventwalk.jit.fma` the exact sum rounded once)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from typing import Any

import numpy as np

from eventwalk.config import ControlConfig
from eventwalk.control import ik, leg_fk
from eventwalk.control.estimation import StateEstimator
from eventwalk.control.kinematics import matrix_to_quat, rpy_to_matrix
from eventwalk.control.stabilizer import FootTask, Inclination, Stabilizer
from eventwalk.planning.bspline import SplineTrajectory
from eventwalk.planning.swing_foot import stop_trajectory, swing_trajectory
from eventwalk.records import SensorRecord, Wrench
from eventwalk.robot.params import RobotParams


def outputs() -> list[Any]:
    """Every kernel's answer on fixed pseudo-random inputs (floats as their ``repr``)."""
    p = RobotParams()
    rng = np.random.default_rng(7)
    est = StateEstimator(p)
    stab = Stabilizer(ControlConfig(), 60.0, 0.001)
    out: list[Any] = []
    hs = 0.5 * p.hip_spacing
    for _ in range(20):
        body = (0.1, 0.02, 0.9) + rng.normal(scale=0.02, size=3)
        rot = rpy_to_matrix(*rng.normal(scale=0.1, size=3))
        feet = [np.array([rng.normal(scale=0.1), s * hs, 0.1]) for s in (1.0, -1.0)]
        res = ik.solve(p, body, rot, feet[0], np.eye(3), feet[1], rpy_to_matrix(0.0, 0.2, 0.0))
        out.append([res.q.tolist(), res.limited_joints, res.reachable])
        out.append(leg_fk.forward_feet(p, res.q, body, rot))
        w = [Wrench(rng.normal(size=3) + [0, 0, 300], rng.normal(size=3)) for _ in range(2)]
        rec = SensorRecord(0.0, res.q, np.zeros(24), matrix_to_quat(rot), np.zeros(3),
                           np.zeros(3), w[0], w[1], np.zeros(2), np.zeros(2))  # fmt: skip
        e = est.update(rec, "both", {"l": tuple(feet[0]), "r": tuple(feet[1])})
        out.append([list(e.com), list(e.zmp), e.fz_left, e.fz_right, list(e.cop_left)])
        foot = [
            FootTask(True, True, 0.5, (float(f[0]), float(f[1])), (0.0, 0.0), e.fz_left,
                     e.cop_left, (300.0, 300.0))
            for f in feet
        ]  # fmt: skip
        off = stab.update(Inclination(*rng.normal(scale=0.02, size=4).tolist()), *foot)
        out.append([list(off.left), list(off.right)])
        spline = SplineTrajectory(rng.normal(), 0.05, rng.normal(size=(12, 2)))
        swing = swing_trajectory(rng.normal(size=3), rng.normal(size=3), 0.8, 0.1)
        stop = stop_trajectory(rng.normal(size=3), rng.normal(size=3), rng.normal(size=3), 0.1)
        for u in rng.uniform(-0.1, 1.1, size=3).tolist():
            out.append(spline.state_rows(spline.t0 + u * (spline.t1 - spline.t0)).tolist())
            out.append([x.tolist() for x in swing.eval(u * 0.8)])
            out.append([x.tolist() for x in stop.eval(u * 0.1)])
    return json.loads(json.dumps(out, default=repr))


def test_compiled_kernels_equal_the_interpreted_code_bit_for_bit() -> None:
    env = {**os.environ, "NUMBA_DISABLE_JIT": "1"}
    code = "import json, tests.control.test_compiled as t; print(json.dumps(t.outputs()))"
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    run = subprocess.run([sys.executable, "-c", code], env=env, cwd=root, capture_output=True,
                         text=True, check=True)  # fmt: skip
    interpreted = json.loads(run.stdout.strip().splitlines()[-1])
    assert outputs() == interpreted
