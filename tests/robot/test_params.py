"""RobotParams and ServoParams: every field refused outside its declared range (cases
generated from the declarations), the types, the robot's cross-field checks, and that a
robot at any range end the checks accept compiles in MuJoCo."""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest

from eventwalk.checks import ConfigError, FieldSpec, Range, leaf_specs, replaced
from eventwalk.robot.model import compile_model
from eventwalk.robot.params import LOLA_RANGES_DEG, RobotParams, ServoParams

ROBOT_FIELDS = list(leaf_specs(RobotParams))
SERVO_FIELDS = list(leaf_specs(ServoParams))


def refused(record: RobotParams | ServoParams) -> str:
    with pytest.raises(ConfigError) as e:
        record.validate()
    assert "\n" not in str(e.value)
    return str(e.value)


def test_every_field_declares_a_range() -> None:
    assert len(ROBOT_FIELDS) == 34 + 7 * 5
    assert all(isinstance(s.rule, Range) and s.kind is float for _, s in ROBOT_FIELDS)
    assert {n for n, _ in SERVO_FIELDS} == {"kp", "kv", "armature", "torque_limit",
                                             "time_constant"}
    RobotParams().validate()


@pytest.mark.parametrize(
    ("name", "value"), [(n, v) for n, s in ROBOT_FIELDS for v in s.nearest_outside()]
)
def test_every_robot_field_is_refused_just_outside_its_range(name: str, value: float) -> None:
    spec = dict(ROBOT_FIELDS)[name]
    assert isinstance(spec.rule, Range)
    msg = refused(replaced(RobotParams(), name, value))
    assert msg.startswith(f"robot.{name} = ") and spec.rule.text() in msg


@pytest.mark.parametrize("bad", [math.nan, math.inf, -1e9, True, "0.1", None])
@pytest.mark.parametrize("name", [n for n, _ in ROBOT_FIELDS])
def test_every_robot_field_refuses_nan_inf_and_other_types(name: str, bad: object) -> None:
    assert refused(replaced(RobotParams(), name, bad)).startswith(f"robot.{name} ")


def test_numpy_scalars_are_accepted() -> None:
    p = replaced(RobotParams(), "mass_thigh", np.float32(5.0))
    replaced(p, "servo_knee.kp", np.int64(90000)).validate()


@pytest.mark.parametrize(("name", "spec"), SERVO_FIELDS, ids=[n for n, _ in SERVO_FIELDS])
def test_servo_fields_alone(name: str, spec: FieldSpec) -> None:
    servo = ServoParams(kp=1e4, kv=100.0, armature=0.1, torque_limit=100.0)
    servo.validate()
    for value in spec.nearest_outside():
        assert refused(replaced(servo, name, value)).startswith(f"servo.{name} = ")
    assert "must be a number" in refused(replaced(servo, name, False))


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"toe_length": 0.15, "sole_length": 0.15},
         "robot.toe_length = 0.15 is out of range [0.01, 0.1] m (a heel segment of at least"),
        ({"heel_back": 0.2}, "robot.heel_back = 0.2 is out of range [0, 0.16] m (the ankle"),
        ({"sole_thickness": 0.04, "ankle_height": 0.06},
         "robot.sole_thickness = 0.04 is out of range [0.005, 0.03] m"),
        ({"ft_sensor_height": 0.01}, "robot.ft_sensor_height = 0.01 is out of range [0.02, 0.09]"),
        ({"ft_sensor_height": 0.1}, "robot.ft_sensor_height = 0.1 is out of range [0.02, 0.09]"),
        ({"imu_height": 0.6}, "robot.imu_height = 0.6 is out of range [0, 0.52] m"),
        ({"software_margin_deg": 15.0},
         "robot.software_margin_deg = 15.0 is out of range [0, 14.4] deg (a software range of "
         "at least 1 deg; pelvis_roll spans 29.8 deg)"),
    ],
)
def test_robot_cross_checks(changes: dict[str, float], message: str) -> None:
    p = RobotParams()
    for k, v in changes.items():
        p = replaced(p, k, v)
    assert message in refused(p)


def test_software_ranges_inside_hardware_ranges_at_the_largest_margin() -> None:
    narrowest = min(hi - lo for lo, hi in LOLA_RANGES_DEG.values())
    p = RobotParams(software_margin_deg=(narrowest - 1.0) / 2)
    p.validate()
    for j in LOLA_RANGES_DEG:
        (slo, shi), (hlo, hhi) = p.software_range("r_" + j), p.hardware_range("r_" + j)
        assert hlo < slo < shi < hhi


def _value_at(record: object, dotted: str) -> object:
    return functools.reduce(getattr, dotted.split("."), record)


def test_a_robot_at_each_accepted_range_end_compiles() -> None:
    compiled = 0
    for name, spec in ROBOT_FIELDS:
        assert isinstance(spec.rule, Range)
        for bound in (spec.rule.lo, spec.rule.hi):
            p = replaced(RobotParams(), name, bound)
            try:
                p.validate()
            except ConfigError as e:  # a cross-field check naming this field or its partner
                assert str(e).startswith("robot.") and name in str(e), (name, bound, e)
                continue
            model = compile_model(p)
            assert model.nu == 48 and _value_at(p, name) == bound
            compiled += 1
    assert compiled >= 2 * len(ROBOT_FIELDS) - 10
