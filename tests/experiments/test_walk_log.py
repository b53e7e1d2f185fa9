"""The per-cycle log: its columns, their values in a real walk, the CSV."""

from __future__ import annotations

import csv
import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from eventwalk.config import GaitConfig, RunConfig
from eventwalk.experiments.walk import WalkResult, run_walk
from eventwalk.experiments.walk_log import EVENT_KINDS, LOG_COLUMNS, LogRecorder, WalkLog
from eventwalk.robot.model import compile_model
from eventwalk.robot.params import JOINT_NAMES, RobotParams
from eventwalk.sim.terrain import platform

LEG_JOINTS = [j for j in JOINT_NAMES if j[:2] in ("l_", "r_") and "shoulder" not in j
              and "elbow" not in j]  # fmt: skip


@pytest.fixture(scope="module")
def walk() -> tuple[WalkResult, WalkLog]:
    # a 3 cm platform: nominal, late (the step down) and early touchdowns in one walk
    gait = dataclasses.replace(GaitConfig(), n_steps=4, stand_time=0.5)
    result, log = run_walk(RunConfig(mode="impact+glide", gait=gait), platform(0.03))
    assert log is not None and not result.fell
    return result, log


def _standing(log: WalkLog) -> np.ndarray:
    """Cycles of the standing start (after 0.1 s, before the first SSP)."""
    t = log.column("t")
    first_ssp = t[log.phases.index("SSP")]
    return (t > 0.1) & (t < first_ssp - 0.01)


def test_columns_are_named_after_the_joints() -> None:
    assert LOG_COLUMNS[0] == "t" and len(set(LOG_COLUMNS)) == len(LOG_COLUMNS)
    for j in JOINT_NAMES:
        assert {f"q_des_{j}", f"q_{j}", f"tau_{j}"} <= set(LOG_COLUMNS)
    for c in ("cop_left_x", "cop_left_y", "cop_right_x", "cop_right_y", "left_fz", "right_fz",
              "foot_ref_left_x", "foot_ref_left_z", "foot_ref_right_y", "event"):
        assert c in LOG_COLUMNS


def test_standing_joints_track_their_commands(walk: tuple[WalkResult, WalkLog]) -> None:
    _, log = walk
    st = _standing(log)
    assert st.sum() > 500
    for j in LEG_JOINTS:
        err = np.abs(log.column(f"q_{j}")[st] - log.column(f"q_des_{j}")[st])
        assert err.max() < 0.005, j  # stiff servos: a few mrad
    # the knees carry the body: tens of N m, within the servo limits
    p = RobotParams()
    for j in JOINT_NAMES:
        tau = log.column(f"tau_{j}")
        assert np.isfinite(tau).all() and np.abs(tau).max() <= p.servo(j).torque_limit + 1e-6
    assert np.abs(log.column("tau_l_knee")[st]).mean() > 10.0


def test_feet_carry_the_weight_in_double_support(walk: tuple[WalkResult, WalkLog]) -> None:
    _, log = walk
    st = _standing(log)
    weight = float(compile_model(RobotParams()).body_mass.sum()) * 9.81
    total = log.column("left_fz")[st] + log.column("right_fz")[st]
    assert np.abs(total - weight).max() < 0.03 * weight
    # standing, each loaded foot's CoP lies under its sole; an unloaded foot has none
    p = RobotParams()
    for side in ("left", "right"):
        fz = log.column(f"{side}_fz")
        loaded = fz > 50.0
        assert loaded[st].mean() > 0.5
        assert np.isnan(log.column(f"cop_{side}_x")[np.abs(fz) < 1.0]).all()
        dx = (log.column(f"cop_{side}_x") - log.column(f"foot_{side}_x"))[loaded & st]
        dy = (log.column(f"cop_{side}_y") - log.column(f"foot_{side}_y"))[loaded & st]
        assert (dx > -p.heel_back).all() and (dx < p.sole_length - p.heel_back).all()
        assert (np.abs(dy) < 0.5 * p.sole_width).all()


def test_swing_foot_references(walk: tuple[WalkResult, WalkLog]) -> None:
    _, log = walk
    st = _standing(log)
    for side in ("left", "right"):
        for ax in "xy":
            ref, meas = log.column(f"foot_ref_{side}_{ax}"), log.column(f"foot_{side}_{ax}")
            assert np.abs(ref[st] - meas[st]).max() < 0.005
        assert log.column(f"foot_ref_{side}_z").max() > 0.05  # the swing lifts the foot


def test_event_column_marks_each_touchdown(walk: tuple[WalkResult, WalkLog]) -> None:
    result, log = walk
    t, ev = log.column("t"), log.events
    marked = [(float(t[i]), ev[i]) for i in range(len(ev)) if ev[i]]
    expected = [(e["t_s"], e["kind"]) for e in result.events]
    assert [k for _, k in marked] == [k for _, k in expected]
    assert np.allclose([a for a, _ in marked], [b for b, _ in expected], atol=1e-9)
    assert {"nominal", "late"} <= {k for _, k in marked}


def test_csv_is_plain_and_complete(walk: tuple[WalkResult, WalkLog], tmp_path: Path) -> None:
    _, log = walk
    path = tmp_path / "walk.csv"
    log.write_csv(path)
    first = path.read_text().split("\n", 1)[0]
    assert first == ",".join(LOG_COLUMNS)  # plain header: no quotes, no spaces, t first
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    assert len(rows) == len(log.data) + 1
    col = {n: i for i, n in enumerate(rows[0])}
    body = rows[1:]
    assert {r[col["event"]] for r in body} <= set(EVENT_KINDS)
    assert all(r[col["phase"]] in ("DSP", "SSP", "impact", "glide") for r in body)
    assert math.isclose(float(body[-1][col["t"]]), float(log.column("t")[-1]), rel_tol=1e-5)
    # PlotJuggler-friendly: time first and strictly increasing, the first row complete
    t = [float(r[0]) for r in body]
    assert all(b > a for a, b in zip(t, t[1:], strict=False))
    assert [n for n, v in zip(rows[0], body[0], strict=True) if v == ""] == ["event"]
    # an unloaded foot has no CoP: an empty field, never "nan"
    cops = [r[col["cop_left_x"]] for r in body]
    assert "" in cops and "nan" not in cops
    float(body[10][col["tau_r_knee"]])


def test_recorder_is_one_array_of_the_capacity() -> None:
    rec = LogRecorder(5, 0.1)
    assert rec.log().data.shape == (0, len(LOG_COLUMNS))
    assert rec._data.shape == (5, len(LOG_COLUMNS)) and rec._data.dtype == np.float64
