"""RunConfig: every field of every section refused outside its declared range, the types,
the digest, and the layering (no import circle with robot/params.py).

The cases are generated from the declarations (``Annotated[..., Range(...)]``), so a field
added with a range is tested without editing this file. The robot's and the servos' fields
are in ``tests/robot/test_params.py``, the cross-field checks in ``test_cross_checks.py``.
"""

from __future__ import annotations

import ast
import functools
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from eventwalk import config
from eventwalk.checks import FieldSpec, Range, check_field, leaf_specs, replaced
from eventwalk.config import MODES, ConfigError, GaitConfig, RunConfig

SECTION_FIELDS = [(n, s) for n, s in leaf_specs(RunConfig) if not n.startswith("robot.")]
NUMERIC = [(n, s) for n, s in SECTION_FIELDS if isinstance(s.rule, Range)]
FLOATS = [(n, s) for n, s in NUMERIC if s.kind is float]
INTS = [(n, s) for n, s in NUMERIC if s.kind is int]
SRC = Path(config.__file__).parent


def value_at(record: object, dotted: str) -> object:
    return functools.reduce(getattr, dotted.split("."), record)


def refused(cfg: RunConfig) -> str:
    with pytest.raises(ConfigError) as e:
        cfg.validate()
    msg = str(e.value)
    assert "\n" not in msg
    return msg


def test_every_section_field_declares_a_rule() -> None:
    assert len(SECTION_FIELDS) >= 60
    untyped = [n for n, s in SECTION_FIELDS if s.rule is None and s.kind is not bool]
    assert untyped == []


def test_defaults_are_valid() -> None:
    assert RunConfig().validate() == RunConfig()
    for mode in MODES:
        RunConfig(mode=mode).validate()


@pytest.mark.parametrize(
    ("name", "value"),
    [(n, v) for n, s in NUMERIC for v in s.nearest_outside()],
)
def test_every_field_is_refused_just_outside_its_range(name: str, value: float) -> None:
    spec = dict(NUMERIC)[name]
    assert isinstance(spec.rule, Range)
    msg = refused(replaced(RunConfig(), name, value))
    assert msg.startswith(f"{name} = ") and spec.rule.text() in msg


@pytest.mark.parametrize(("name", "spec"), NUMERIC, ids=[n for n, _ in NUMERIC])
def test_the_range_is_closed(name: str, spec: FieldSpec) -> None:
    assert isinstance(spec.rule, Range)
    for bound in (spec.rule.lo, spec.rule.hi):
        check_field(name, spec.kind(bound), spec)


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
@pytest.mark.parametrize("name", [n for n, _ in FLOATS])
def test_every_float_refuses_nan_and_inf(name: str, bad: float) -> None:
    assert refused(replaced(RunConfig(), name, bad)).startswith(f"{name} = ")


@pytest.mark.parametrize("name", [n for n, _ in NUMERIC])
@pytest.mark.parametrize("bad", [True, "1", None, (1.0,)])
def test_every_number_refuses_other_types(name: str, bad: object) -> None:
    assert refused(replaced(RunConfig(), name, bad)).startswith(f"{name} must be ")


@pytest.mark.parametrize("name", [n for n, _ in INTS])
def test_integers_refuse_floats_and_take_numpy_integers(name: str) -> None:
    default = RunConfig()
    value = value_at(default, name)
    assert "must be an integer" in refused(replaced(default, name, float(value)))
    replaced(default, name, np.int64(value)).validate()


@pytest.mark.parametrize("name", [n for n, _ in FLOATS])
def test_floats_take_numpy_scalars(name: str) -> None:
    default = RunConfig()
    value = value_at(default, name)
    replaced(default, name, np.float64(value)).validate()


def test_bool_and_mode() -> None:
    assert "events.glide_lateral must be true or false, got 1" in refused(
        replaced(RunConfig(), "events.glide_lateral", 1))
    replaced(RunConfig(), "events.glide_lateral", np.bool_(False)).validate()
    assert "mode = 'fast' is not one of normal, impact, impact+glide" in refused(
        RunConfig(mode="fast"))
    assert "mode must be a string" in refused(RunConfig(mode=1))  # type: ignore[arg-type]


def test_a_section_of_the_wrong_type_is_named() -> None:
    assert "gait must be a GaitConfig" in refused(RunConfig(gait=3))  # type: ignore[arg-type]


def test_section_validate_methods_remain() -> None:
    with pytest.raises(ConfigError, match=r"gait.n_steps = 0 is out of range \[1, 500\]"):
        GaitConfig(n_steps=0).validate()


def test_digest_of_the_defaults_is_unchanged() -> None:
    # the store keys runs by this digest: a default changed on purpose changes it (and the
    # sweeps recompute); the validation layer must not (issue 9: the switches beyond the paper;
    # the ankle conform, the edge hold, the glide from the estimated CoM, the heel lift, the
    # experimental F/T inertia switch, the capture step's triggers, the DCM feedback and the
    # conform's edge roll, the re-glide, the capture step's C4x and the stop at contact
    # changed it)
    assert RunConfig().digest() == "e7c74612feda8893"
    assert RunConfig(mode="impact").digest() != RunConfig().digest()


def _eventwalk_imports(path: Path) -> set[str]:
    tree = ast.parse(path.read_text())
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.module:
            names.add(node.module)
        elif isinstance(node, ast.Import):
            names.update(a.name for a in node.names)
    return {n for n in names if n.startswith("eventwalk")}


def test_no_import_circle_between_config_and_robot_params() -> None:
    # every import, type-only ones included: the layers are checks <- robot.params <-
    # cross_checks <- config
    assert _eventwalk_imports(SRC / "checks.py") == set()
    assert _eventwalk_imports(SRC / "robot" / "params.py") == {"eventwalk.checks"}
    assert _eventwalk_imports(SRC / "cross_checks.py") == {"eventwalk.checks",
                                                           "eventwalk.robot.params"}
    # and robot.params imports on its own, first, in a fresh interpreter
    code = "import eventwalk.robot.params, sys; assert 'eventwalk.config' not in sys.modules"
    subprocess.run([sys.executable, "-c", code], check=True)


def test_public_names_stay_where_they_were() -> None:
    from eventwalk.config import (  # noqa: F401
        CollocationConfig,
        ControlConfig,
        EventConfig,
        SimConfig,
        check_int,
        check_range,
    )
    from eventwalk.robot.params import RobotParams, ServoParams  # noqa: F401

    assert config.ConfigError is __import__("eventwalk.checks").checks.ConfigError


def test_the_height_mode_and_its_section() -> None:
    """impact+glide+height validates, has the glide's transitions, and only its digest
    depends on the height section (the paper's modes keep their store keys)."""
    import dataclasses

    from eventwalk.config import MODES, ConfigError, HeightConfig

    assert "impact+glide+height" in MODES
    cfg = RunConfig(mode="impact+glide+height").validate()
    assert cfg.glide_enabled and cfg.impact_enabled and cfg.height_enabled
    deeper = RunConfig(mode="impact+glide+height", height=HeightConfig(swing_slack=0.05))
    assert deeper.digest() != cfg.digest()
    paper = RunConfig(mode="impact+glide")
    changed = dataclasses.replace(paper, height=HeightConfig(swing_slack=0.05))
    assert changed.digest() == paper.digest()
    import pytest

    with pytest.raises(ConfigError, match="height.max_acc"):
        RunConfig(mode="impact+glide+height", height=HeightConfig(max_acc=20.0)).validate()
