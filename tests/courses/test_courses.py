"""Every family: a course is a pure function of (family, seed, version), within its ranges."""

from __future__ import annotations

import math

import pytest

from eventwalk.config import ConfigError, GaitConfig, RunConfig
from eventwalk.courses import FAMILIES, generate
from eventwalk.courses import base as course_base
from eventwalk.courses.base import (
    FRICTION,
    MASS_ERROR,
    STAND_TIME,
    STEP_LENGTH,
    STEP_TIME,
    footholds_x,
)
from eventwalk.sim.terrain import SOLE_BACK, check_start_pose

SEEDS = range(40)
ISSUE_FAMILIES = ("drop", "step-up", "stairs-down", "stairs-up", "split", "diagonal", "rough",
                  "drop+obstacle")
ISSUE_RANGES = {  # the issue's table [m]
    "drop": (0.01, 0.08), "step-up": (0.01, 0.05), "stairs-down": (0.02, 0.06),
    "stairs-up": (0.01, 0.04), "split": (0.02, 0.06), "diagonal": (0.02, 0.06),
    "rough": (0.005, 0.025), "drop+obstacle": (0.02, 0.08),
}


def test_the_issues_families_in_its_order() -> None:
    assert tuple(FAMILIES) == ISSUE_FAMILIES
    for name, fam in FAMILIES.items():
        assert fam.name == name and fam.difficulty_range == ISSUE_RANGES[name]


@pytest.mark.parametrize("family", ISSUE_FAMILIES)
def test_same_family_and_seed_same_course(family: str) -> None:
    a, b = generate(family, 7), generate(family, 7)
    assert a == b and a.digest() == b.digest() and a.course == b.course
    others = {generate(family, s).digest() for s in range(8)}
    assert len(others) == 8  # every seed a different course


def test_a_course_depends_on_the_generator_version(monkeypatch: pytest.MonkeyPatch) -> None:
    a = generate("drop", 3)
    monkeypatch.setattr(course_base, "GENERATOR_VERSION", 2)
    b = generate("drop", 3)
    assert b.course is not None and b.course.generator == 2
    assert b.digest() != a.digest()


def test_course_seed_is_hashed_not_the_raw_numpy_seed() -> None:
    # the same seed in two families gives unrelated draws
    a, b = generate("drop", 5).course, generate("split", 5).course
    assert a is not None and b is not None and a.step_length != b.step_length


@pytest.mark.parametrize("family", ISSUE_FAMILIES)
def test_ranges_and_nuisances(family: str) -> None:
    lo, hi = ISSUE_RANGES[family]
    for seed in SEEDS:
        t = generate(family, seed)
        c = t.course
        assert c is not None and c.family == family and c.seed == seed
        assert lo <= c.difficulty_m <= hi
        assert STEP_LENGTH[0] <= c.step_length <= STEP_LENGTH[1]
        assert STEP_TIME[0] <= c.step_time <= STEP_TIME[1]
        assert FRICTION[0] <= c.friction <= FRICTION[1]
        assert MASS_ERROR[0] <= c.mass_error <= MASS_ERROR[1]
        assert c.stand_time == STAND_TIME
        assert all(b.friction == c.friction for b in t.boxes)
        c.run_config(RunConfig())  # a valid gait
        check_start_pose(t.boxes, f"{family} {seed}")  # loads as a terrain file
        # the robot stands on level ground at its start height over its first steps
        xs = footholds_x(c.step_length, c.n_steps)
        for x in (0.0, xs[0], xs[1]):
            for y in (-0.095, 0.095):
                assert t.surface_height(x, y) == pytest.approx(t.start_height)
        # the last STEPS_AFTER full soles are beyond the unknown ground, level
        last = [t.surface_height(x + dx, y) for x in xs[-3:] for dx in (-SOLE_BACK, 0.1)
                for y in (-0.095, 0.095)]
        assert max(last) - min(last) < 1e-12


def test_nuisances_cover_their_ranges() -> None:
    courses = [generate("drop", s).course for s in range(200)]
    fr = [c.friction for c in courses if c is not None]
    me = [c.mass_error for c in courses if c is not None]
    assert min(fr) < 0.65 and max(fr) > 1.15
    assert min(me) < -0.09 and max(me) > 0.09
    assert len({c.noise_seed for c in courses if c is not None}) == 200


def test_edges_fall_anywhere_relative_to_the_footholds() -> None:
    phases = []
    for s in range(200):
        c = generate("drop", s).course
        assert c is not None
        t = generate("drop", s)
        edge = t.boxes[0].max[0]
        phases.append(edge / c.step_length - 2.5)
    assert min(phases) >= 0.0 and max(phases) < 1.0
    hist = [sum(1 for p in phases if i / 4 <= p < (i + 1) / 4) for i in range(4)]
    assert min(hist) > 25  # about 50 each


def test_unknown_family_is_a_config_error() -> None:
    with pytest.raises(ConfigError, match="course family 'stairs' is not one of drop"):
        generate("stairs", 0)


def test_walks_stay_short() -> None:
    """The benchmark's time budget: the mean planned walk is well under 12 s."""
    times = []
    for family in ISSUE_FAMILIES:
        for s in range(20):
            c = generate(family, s).course
            assert c is not None
            times.append(GaitConfig.start_time + (c.n_steps + 2) * c.step_time + c.stand_time)
    assert sum(times) / len(times) < 12.0 and max(times) < 25.0
    assert all(math.isfinite(t) for t in times)
