# ruff: noqa: E501
"""Tuning-only variants of controller.py behaviour, to evaluate a recommended diff.

``SplitFFController``: the servo velocity feedforward is split into

* the derivative of the IK of the *nominal* pattern (no stabilizer offsets), unfiltered or
  lightly filtered (``NOMINAL_FILTER``, per-cycle gain; 1.0 = raw difference), and
* the low-passed derivative (controller.VELOCITY_FILTER) of the stabilizer's part, IK(with
  offsets) - IK(nominal),

so the swing leg is not delayed by the 20 ms filter while the force control's small, fast
corrections still are not differentiated into the damping loop.
"""

from __future__ import annotations

import numpy as np

import eventwalk.control.controller as ctlmod
from eventwalk.control import ik
from eventwalk.records import CommandRecord, SensorRecord

NOMINAL_FILTER = 1.0
OFFSET_FF = 1.0
LEAD = 0.0
"""Motor-lag compensation: the position command leads by ``LEAD * qd_nominal`` [s]."""
"""Scale of the filtered feedforward of the stabilizer's part (0 drops it)."""


class SplitFFController(ctlmod.WalkingController):
    def __init__(self, *a, **k) -> None:  # type: ignore[no-untyped-def]
        super().__init__(*a, **k)
        self._qn_prev: np.ndarray | None = None
        self._qo_prev: np.ndarray | None = None
        self._qd_n = np.zeros(len(self.q_min))
        self._qd_o = np.zeros(len(self.q_min))
        self._last_cmd = None
        self._folded = False
        update = self.machine.update

        def _update(t, contact):  # type: ignore[no-untyped-def]
            cmd = update(t, contact)
            # a phase folded a foot's offset into the plan: the nominal command jumps by
            # design this cycle (the total does not); hold the feedforward over it
            self._folded = bool(self.machine.ctx.reset_offset)
            return cmd

        self.machine.update = _update  # type: ignore[method-assign]

    def _ik(self, cmd, offsets):  # type: ignore[no-untyped-def]
        res = super()._ik(cmd, offsets)
        if offsets is not None:
            self._last_cmd = cmd
        return res

    def step(self, s: SensorRecord) -> CommandRecord:
        out = super().step(s)
        cmd = self._last_cmd
        p = self.robot
        body = cmd.cog_pos - self.body_offset + self.com_correction
        eye = np.eye(3)
        al, ar = cmd.foot_left + self.ankle, cmd.foot_right + self.ankle
        res = ik.solve(p, body, eye, al, eye, ar, eye)
        if cmd.swing is not None and cmd.phase == "SSP" and hasattr(self, "_toe_off"):
            res = self._toe_off(res, cmd.swing, body, al, eye, ar, eye)
        qn = res.q
        q = out.q_des
        qo = q - qn
        dt = self.dt
        if self._qn_prev is not None and not self._folded:
            self._qd_n += NOMINAL_FILTER * ((qn - self._qn_prev) / dt - self._qd_n)
            self._qd_o += ctlmod.VELOCITY_FILTER * ((qo - self._qo_prev) / dt - self._qd_o)
        self._qn_prev, self._qo_prev = qn, qo
        return CommandRecord(q_des=q + LEAD * self._qd_n, qd_des=self._qd_n + OFFSET_FF * self._qd_o)


def _replan_extrapolated(self) -> None:  # type: ignore[no-untyped-def]
    """PhaseContext.replan_from_last with the previous cycle's state carried forward by one
    cycle (the stock version starts the new plan at ``t`` from the state at ``t - dt``: a
    one-cycle hold of the commanded CoG at every DSP start)."""
    last = self.last
    if last is None:
        return
    dt = 0.001
    p = last.cog_pos[:2] + dt * last.cog_vel[:2] + 0.5 * dt * dt * last.cog_acc[:2]
    v = last.cog_vel[:2] + dt * last.cog_acc[:2]
    self.pattern.replan(self.t, p, v, last.cog_acc[:2])


def install(spec: str) -> None:
    """Apply ``ff=split`` (+ ``nf=``, ``off=``) from a sweep spec."""
    import eventwalk.experiments.walk as walk

    args = dict(a.split("=", 1) for a in spec.split())
    if args.get("rp") == "x":
        from eventwalk.phases.base import PhaseContext

        PhaseContext.replan_from_last = _replan_extrapolated  # type: ignore[method-assign]
    if "sw_early" in args:
        import eventwalk.planning.timeline as tlm

        early = float(args["sw_early"])
        orig = tlm.swing_trajectory

        def _swing(p0, p1, duration, height):  # type: ignore[no-untyped-def]
            return orig(p0, p1, max(duration - early, 0.5 * duration), height)

        tlm.swing_trajectory = _swing  # type: ignore[assignment]
    global NOMINAL_FILTER, OFFSET_FF, LEAD
    if args.get("ff") == "split":
        NOMINAL_FILTER = float(args.get("nf", 1.0))
        OFFSET_FF = float(args.get("off", 1.0))
        LEAD = float(args.get("lead", 0.0))
        walk.WalkingController = SplitFFController  # type: ignore[misc]
