"""A short closed-loop walk in MuJoCo: it walks, the records and the log are complete."""

from __future__ import annotations

import dataclasses
import json
import math

import pytest

from eventwalk.cli import main
from eventwalk.config import GaitConfig, RunConfig
from eventwalk.experiments.walk import LOG_COLUMNS, run_walk, support_polygon_distance
from eventwalk.sim.terrain import flat, platform

SHORT = dataclasses.replace(GaitConfig(), n_steps=2, stand_time=0.5)


@pytest.mark.parametrize("mode", ["normal", "impact+glide"])
def test_a_short_walk_on_flat_ground_does_not_fall(mode: str) -> None:
    result, log = run_walk(RunConfig(mode=mode, gait=SHORT), flat())
    assert not result.fell and result.failure is None
    assert not result.joint_limit
    assert result.steps_completed == 4  # start step, 2 steps, stop step
    assert result.distance_m == pytest.approx(0.75, abs=0.03)  # half step, 2 steps, feet together
    assert result.max_abs_pitch_deg < 2.0 and result.max_abs_roll_deg < 2.0
    assert result.zmp_rms_x_m < 0.03 and result.zmp_rms_y_m < 0.03
    assert result.zmp_outside_share == 0.0
    assert {e["kind"] for e in result.events} <= {"nominal", "early"}
    assert log is not None and log.data.shape[1] == len(LOG_COLUMNS)
    assert set(log.phases) == {"DSP", "SSP"} if mode == "normal" else {"DSP", "SSP"} <= set(
        log.phases
    )


def test_fast_gait_on_flat_ground_starts_no_glide() -> None:
    # 0.4 m / 0.6 s: without the swing height feedback the swing feet met the ground
    # 20-40 ms late and every step glided (ZMP RMS 5.6 cm); on flat ground no step is late
    gait = dataclasses.replace(SHORT, n_steps=5, step_length=0.4, step_time=0.6)
    result, log = run_walk(RunConfig(mode="impact+glide", gait=gait), flat())
    assert not result.fell
    assert all(e["glide_s"] == 0.0 for e in result.events), result.events
    assert log is not None and "glide" not in log.phases
    assert result.zmp_rms_x_m < 0.015 and result.zmp_rms_y_m < 0.015


def test_a_platform_drop_glides_in_impact_glide_mode() -> None:
    cfg = RunConfig(mode="impact+glide", gait=dataclasses.replace(SHORT, n_steps=4))
    result, log = run_walk(cfg, platform(0.03), keep_log=True)
    assert not result.fell
    late = [e for e in result.events if e["kind"] == "late"]
    assert late and late[0]["glide_s"] > 0.0
    assert log is not None and "glide" in log.phases


def test_walk_cli_writes_json_log_and_plot(tmp_path) -> None:
    out = tmp_path / "r.json"
    csv = tmp_path / "r.csv"
    png = tmp_path / "r.png"
    rc = main(["walk", "--steps", "1", "--json", str(out), "--log", str(csv), "--plot", str(png)])
    assert rc == 0
    data = json.loads(out.read_text())
    for key in ("mode", "terrain", "fell", "joint_limit", "steps_completed", "distance_m",
                "max_abs_pitch_deg", "max_abs_roll_deg", "sim_time_s", "wall_time_s",
                "realtime_factor", "events"):
        assert key in data
    assert data["fell"] is False and data["events"][0].keys() >= {"step", "kind", "t_s", "glide_s"}
    header = csv.read_text().splitlines()[0].split(",")
    for col in ("t", "phase", "step", "zmp_ref_x", "zmp_ref_y", "zmp_x", "zmp_y", "cog_ref_x",
                "cog_ref_y", "cog_ref_z", "cog_x", "cog_y", "cog_z", "pitch_deg", "roll_deg",
                "left_contact", "right_contact", "left_fz", "right_fz"):
        assert col in header
    assert png.stat().st_size > 10_000


@pytest.mark.parametrize(
    "argv, needle",
    [
        (["walk", "--steps", "0"], "--steps"),
        (["walk", "--step-length", "2"], "--step-length"),
        (["walk", "--step-time", "0.1"], "--step-time"),
        (["walk", "--mode", "fast"], "--mode"),
        (["walk", "--terrain", "platform"], "--height"),
        (["walk", "--terrain", "platform", "--height", "0.5"], "height"),
        (["walk", "--seed", "-1"], "--seed"),
        (["walk", "--steps", "x"], "--steps"),
    ],
)
def test_bad_walk_flags_get_one_line_errors(argv, needle, capsys) -> None:
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and needle in err and "Traceback" not in err


def test_support_polygon_distance() -> None:
    sole = (0.07, 0.15, 0.075)
    assert support_polygon_distance([0.0, 0.0], [[0.0, 0.0]], sole) == 0.0
    assert support_polygon_distance([0.25, 0.0], [[0.0, 0.0]], sole) == pytest.approx(0.10)
    # between two feet the hull covers the gap
    feet = [[0.0, 0.1], [0.3, -0.1]]
    assert support_polygon_distance([0.15, 0.0], feet, sole) == 0.0
    assert math.isclose(support_polygon_distance([0.0, 0.3], feet, sole), 0.125, abs_tol=1e-9)


def test_the_plant_is_simulated_and_the_controller_keeps_the_nominal_robot(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    from eventwalk.experiments import walk as walk_module
    from eventwalk.robot.params import RobotParams

    seen: dict[str, object] = {}

    class Stop(Exception):
        pass

    def fake_sim(params: RobotParams, *a: object, **kw: object) -> None:
        seen["sim"] = params
        raise Stop

    def fake_ctl(cfg: RunConfig, **kw: object) -> None:
        seen["ctl"] = cfg.robot

    monkeypatch.setattr(walk_module, "Simulator", fake_sim)
    monkeypatch.setattr(walk_module, "WalkingController", fake_ctl)
    heavy = dataclasses.replace(RobotParams(), mass_upper_body=24.2, friction=0.7)
    with pytest.raises(Stop):
        run_walk(RunConfig(), flat(), plant=heavy)
    assert seen["sim"] is heavy and "ctl" not in seen  # the plant is built first
    with pytest.raises(Stop):
        run_walk(RunConfig(), flat())
    assert seen["sim"] == RobotParams()
