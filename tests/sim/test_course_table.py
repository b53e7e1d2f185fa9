"""The ``[course]`` table: validation, TOML text, the walk's config and plant."""

from __future__ import annotations

import dataclasses
import tomllib

import pytest

from eventwalk.config import ConfigError, RunConfig
from eventwalk.robot.params import RobotParams
from eventwalk.sim.course_table import CourseTable, parse_course_table

TABLE = CourseTable(
    family="drop", seed=3, generator=1, difficulty_m=0.046, step_length=0.27,
    step_time=0.83, n_steps=9, stand_time=1.0, noise_seed=12345, friction=0.8,
    mass_error=0.04,
)


def test_toml_round_trip() -> None:
    raw = tomllib.loads(TABLE.to_toml())["course"]
    assert parse_course_table("f", raw) == TABLE


def test_run_config_and_plant() -> None:
    cfg = TABLE.run_config(RunConfig(mode="impact"))
    assert (cfg.mode, cfg.gait.step_length, cfg.gait.step_time, cfg.gait.n_steps,
            cfg.gait.stand_time) == ("impact", 0.27, 0.83, 9, 1.0)
    assert cfg.robot == RobotParams()  # the controller keeps the nominal robot
    plant = TABLE.plant(cfg.robot)
    assert plant.mass_upper_body == pytest.approx(1.04 * RobotParams().mass_upper_body)
    assert plant.friction == 0.8
    assert dataclasses.replace(plant, mass_upper_body=22.0, friction=1.0) == dataclasses.replace(
        RobotParams(), mass_upper_body=22.0, friction=1.0)


@pytest.mark.parametrize(
    ("change", "needle"),
    [
        ({"friction": 0.0}, "f: 'friction' = 0.0 is out of range [0.05, 3]"),
        ({"mass_error": 0.7}, "f: 'mass_error' = 0.7 is out of range [-0.5, 0.5]"),
        ({"noise_seed": -1}, "f: 'noise_seed' = -1 is out of range [0, "),
        ({"n_steps": 1.5}, "f: 'n_steps' must be an integer"),
        ({"step_time": 0.1}, "f: step_time = 0.1 is out of range [0.3, 3]"),
        ({"family": ""}, "f: 'family' must be a non-empty string"),
        ({"speed": 1}, "f: unknown key 'speed'"),
    ],
)
def test_bad_values_name_the_key_and_range(change: dict[str, object], needle: str) -> None:
    raw = dict(TABLE.to_dict(), **change)
    with pytest.raises(ConfigError) as e:
        parse_course_table("f", raw)
    assert needle in str(e.value)


def test_missing_keys_are_named() -> None:
    raw = TABLE.to_dict()
    del raw["friction"], raw["seed"]
    with pytest.raises(ConfigError, match="f: missing 'seed', 'friction'"):
        parse_course_table("f", raw)
