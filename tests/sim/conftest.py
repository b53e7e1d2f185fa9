"""Helpers for the simulator tests."""

from __future__ import annotations

import mujoco
import numpy as np

from eventwalk.config import SimConfig
from eventwalk.records import CommandRecord, SensorRecord
from eventwalk.robot.bodies import sole_geom_names
from eventwalk.robot.params import RobotParams
from eventwalk.sim.simulator import Simulator
from eventwalk.sim.terrain_types import Box

QUIET = SimConfig(imu_noise_deg=0.0, ft_noise=0.0, ft_torque_noise=0.0)
P = RobotParams()


def make_sim(
    sim: SimConfig = QUIET, terrain_boxes: tuple[Box, ...] = (), seed: int = 0
) -> Simulator:
    return Simulator(P, sim, terrain_boxes, seed=seed)


def hold(sim: Simulator, q: np.ndarray, seconds: float) -> SensorRecord:
    """Command ``q`` for ``seconds``, asserting nothing fails; the last sensor record."""
    cmd = CommandRecord(q_des=np.asarray(q, dtype=float))
    for _ in range(round(seconds / sim.sim.control_dt)):
        sim.apply(cmd)
        sim.step()
        reason = sim.check()
        assert reason is None, reason
    return sim.read_sensors()


def ramp(sim: Simulator, q0: np.ndarray, q1: np.ndarray, seconds: float) -> None:
    """Move the command linearly from ``q0`` to ``q1`` in ``seconds`` (nothing may fail)."""
    n = round(seconds / sim.sim.control_dt)
    for k in range(1, n + 1):
        sim.apply(CommandRecord(q_des=q0 + (q1 - q0) * (k / n)))
        sim.step()
        reason = sim.check()
        assert reason is None, reason


def contact_cop(sim: Simulator, side: str) -> tuple[np.ndarray, float]:
    """Ground truth from the contacts: centre of pressure (world) and normal force on a sole."""
    m, d = sim.model, sim.data
    soles = {m.geom(g).id for g in sole_geom_names(side)}
    total = 0.0
    moment = np.zeros(3)
    f6 = np.zeros(6)
    for i in range(d.ncon):
        g1, g2 = (int(g) for g in d.contact.geom[i])
        if g1 not in soles and g2 not in soles:
            continue
        mujoco.mj_contactForce(m, d, i, f6)
        fn = abs(f6[0])  # normal force (flat ground: vertical)
        total += fn
        moment += fn * d.contact.pos[i]
    return moment / max(total, 1e-12), total
