# ruff: noqa: E501
"""Diagnostic walk: the run_walk loop with extra columns (true feet, yaw, stabilizer state).

Usage: .venv/bin/python scripts/tuning/diag.py def|fast 'overrides' [t0,t1] [out.npz]
Prints per-step drift of the true CoM relative to the true stance foot vs the plan.
"""

from __future__ import annotations

import sys

import mujoco
import numpy as np

sys.path.insert(0, "scripts/tuning")
import patched  # noqa: E402
from sweep import apply_patches, build_cfg  # noqa: E402

from eventwalk.control.controller import WalkingController  # noqa: E402
from eventwalk.control.ik import feet_scalar  # noqa: E402

_I = (1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0)
from eventwalk.sim.simulator import Simulator  # noqa: E402
from eventwalk.sim.terrain import flat  # noqa: E402

_F6 = np.zeros(6)


def _contact_zmp(sim: Simulator) -> tuple[float, float]:
    """Exact CoP of all ground contacts (simulator truth, for the diagnosis only)."""
    m, d = sim.model, sim.data
    sx = sy = fz = 0.0
    for i in range(d.ncon):
        c = d.contact[i]
        mujoco.mj_contactForce(m, d, i, _F6)
        f_world = c.frame.reshape(3, 3).T @ _F6[:3]
        n = abs(f_world[2])
        sx += n * c.pos[0]
        sy += n * c.pos[1]
        fz += n
    return (sx / fz, sy / fz) if fz > 1.0 else (np.nan, np.nan)


def run(gait: str, spec: str) -> dict[str, np.ndarray]:
    cfg = build_cfg(spec, gait)
    cfg.validate()
    terr = flat()
    sim = Simulator(cfg.robot, cfg.sim, terr.boxes, seed=0)
    apply_patches(spec)
    ctl = (patched.SplitFFController if 'ff=split' in spec else WalkingController)(cfg, ground_z=terr.start_height)
    bp, bq, q0 = ctl.initial_pose()
    sim.reset(bp, bq, q0)
    n = int(round(ctl.done_time / cfg.sim.control_dt))
    rows = []
    for _ in range(n):
        s = sim.read_sensors()
        cmd = ctl.step(s)
        sim.apply(cmd)
        sim.step()
        tel = ctl.telemetry
        est = ctl.estimate
        tr = sim.truth()
        st = ctl.stabilizer
        rows.append([
            tel.t, {"DSP": 0, "SSP": 1}.get(tel.phase, 2), tel.step,
            tel.zmp_ref[0], tel.zmp_ref[1], tel.zmp[0], tel.zmp[1],
            tel.cog_ref[0], tel.cog_ref[1], tr.com[0], tr.com[1],
            tr.foot_left[0], tr.foot_left[1], tr.foot_left[2], tr.foot_right[0], tr.foot_right[1], tr.foot_right[2],
            est.ankle_left[0], est.ankle_left[1], est.ankle_right[0], est.ankle_right[1],
            tel.fz_left, tel.fz_right, tr.base_rpy[2], tel.pitch_deg, tel.roll_deg,
            st.rot["l"][0], st.rot["l"][1], st.rot["r"][0], st.rot["r"][1], st.dz,
            st.dz_swing["l"], st.dz_swing["r"], est.com[0], est.com[1],
            est.base_pos[0], est.base_pos[1], est.base_pos[2], tr.base_pos[0], tr.base_pos[1], tr.base_pos[2],
        ])
        al_c, _, ar_c, _ = feet_scalar(cfg.robot, cmd.q_des.tolist(), (0.0, 0.0, 0.0), _I)
        al_m, _, ar_m, _ = feet_scalar(cfg.robot, list(s.q), (0.0, 0.0, 0.0), _I)
        rows[-1] += [al_c[0] - ar_c[0], al_c[2] - ar_c[2], al_m[0] - ar_m[0], al_m[2] - ar_m[2]]
        ub = sim._ub
        mujoco.mj_subtreeVel(sim.model, sim.data)
        am = sim.data.subtree_angmom[ub]
        rows[-1] += [tr.com[2], am[0], am[1], *_contact_zmp(sim)]
        if sim.check() is not None:
            break
    names = ("t ph step zrx zry zx zy crx cry tcx tcy tlx tly tlz trx try_ trz elx ely erx ery "
             "fl fr yaw pitch roll rlx rly rrx rry dz dsl dsr ecx ecy ebx eby ebz tbx tby tbz "
             "dxc dzc dxm dzm tcz amx amy czx czy").split()
    a = np.array(rows)
    return {k: a[:, i] for i, k in enumerate(names)}


if __name__ == "__main__":
    gait = sys.argv[1]
    spec = sys.argv[2] if len(sys.argv) > 2 else ""
    d = run(gait, spec)
    out = sys.argv[4] if len(sys.argv) > 4 else f"/tmp/diag_{gait}.npz"
    np.savez(out, **d)
    # base drift: true minus estimated base position (estimation anchored at planned feet)
    for k in range(0, int(d["step"].max()) + 1, 2):
        i = np.flatnonzero(d["step"] == k)
        if i.size == 0:
            continue
        j = i[-1]
        print(f"step {k:2d} t {d['t'][j]:5.2f} base true-est x {100*(d['tbx'][j]-d['ebx'][j]):6.2f} y {100*(d['tby'][j]-d['eby'][j]):6.2f} z {100*(d['tbz'][j]-d['ebz'][j]):6.2f} cm"
              f"  yaw {np.degrees(d['yaw'][j]):5.2f}  est com - ref x {100*(d['ecx'][j]-d['crx'][j]):5.2f} y {100*(d['ecy'][j]-d['cry'][j]):5.2f}")
