# ruff: noqa: E501
"""Joint tracking errors (q - q_des) over a walk: which joints lag the IK output.

Usage: .venv/bin/python scripts/tuning/track.py def|fast 'overrides' t0,t1
"""

from __future__ import annotations

import sys

import numpy as np

sys.path.insert(0, "scripts/tuning")
import patched  # noqa: E402
from sweep import apply_patches, build_cfg  # noqa: E402

from eventwalk.control.controller import WalkingController  # noqa: E402
from eventwalk.robot.params import JOINT_NAMES  # noqa: E402
from eventwalk.sim.simulator import Simulator  # noqa: E402
from eventwalk.sim.terrain import flat  # noqa: E402

gait, spec = sys.argv[1], sys.argv[2]
t0, t1 = map(float, sys.argv[3].split(","))
cfg = build_cfg(spec, gait)
apply_patches(spec)
sim = Simulator(cfg.robot, cfg.sim, flat().boxes, seed=0)
ctl = (patched.SplitFFController if 'ff=split' in spec else WalkingController)(cfg)
sim.reset(*ctl.initial_pose())
qs, qd, qdd, ts, act = [], [], [], [], []
while True:
    s = sim.read_sensors()
    if s.t > t1:
        break
    c = ctl.step(s)
    sim.apply(c)
    sim.step()
    if s.t >= t0:
        ts.append(s.t)
        qs.append(np.array(s.q))
        qd.append(c.q_des.copy())
        qdd.append(c.qd_des.copy())
        act.append(sim.data.qfrc_actuator[6:].copy())
q = np.array(qs)
qc = np.array(qd)
e = q - qc
print("rms / max |q - q_des| [mrad] per leg joint; and |q - act| (motor lag part)")
for i, n in enumerate(JOINT_NAMES):
    if n[:2] in ("l_", "r_") and "shoulder" not in n and "elbow" not in n:
        lim = cfg.robot.servo(n).torque_limit
        tq = np.abs(np.array(act)[:, i])
        print(f"{n:16s} rms {1000*np.sqrt(np.mean(e[:, i]**2)):6.1f} max {1000*np.max(np.abs(e[:, i])):6.1f}"
              f"  |tau| max {tq.max():6.1f} / {lim:.0f}  at limit {np.mean(tq > 0.99 * lim):.3f}")
np.savez("/tmp/track.npz", t=np.array(ts), q=q, qc=qc, qdc=np.array(qdd), act=np.array(act))
