"""The benchmark's runs without simulating: items, keys, the course setup, Wilson."""

from __future__ import annotations

from typing import Any

import pytest

from eventwalk.config import ConfigError, RunConfig
from eventwalk.courses import FAMILIES, generate
from eventwalk.experiments import bench
from eventwalk.experiments.bench import (
    MAX_COURSES,
    BenchItem,
    bench_items,
    bench_key,
    course_seed,
    course_setup,
    is_success,
    run_bench,
    wilson_interval,
)
from eventwalk.experiments.store import RunStore
from eventwalk.robot.params import RobotParams
from eventwalk.sim.terrain import platform


@pytest.mark.parametrize(
    ("k", "n", "lo", "hi"),
    [  # by hand: (p + z^2/2n -+ z sqrt(p(1-p)/n + z^2/4n^2)) / (1 + z^2/n), z = 1.96
        (8, 10, 0.4902, 0.9433),
        (0, 10, 0.0, 0.2775),
        (10, 10, 0.7225, 1.0),
        (20, 40, 0.3520, 0.6480),
        (36, 40, 0.7695, 0.9604),
        (1, 1, 0.2065, 1.0),
    ],
)
def test_wilson_interval_by_hand(k: int, n: int, lo: float, hi: float) -> None:
    a, b = wilson_interval(k, n)
    assert a == pytest.approx(lo, abs=6e-5) and b == pytest.approx(hi, abs=6e-5)


def test_wilson_edge_cases() -> None:
    assert wilson_interval(0, 0) == (0.0, 1.0)
    with pytest.raises(ValueError):
        wilson_interval(3, 2)


def test_course_seeds() -> None:
    assert course_seed(0, 5) == 5 and course_seed(2, 5) == 2 * MAX_COURSES + 5
    with pytest.raises(ConfigError):
        course_seed(0, MAX_COURSES)


def test_items_are_the_same_courses_for_every_mode() -> None:
    items = bench_items(["drop", "rough"], 3, ["normal", "impact"], 1)
    assert len(items) == 12
    for m in ("normal", "impact"):
        assert [i.course_seed for i in items if i.mode == m and i.family == "drop"] == [
            MAX_COURSES, MAX_COURSES + 1, MAX_COURSES + 2]
    for bad, needle in (((["x"], 1, ["normal"], 0), "family 'x'"),
                        ((["drop"], 0, ["normal"], 0), "courses = 0"),
                        ((["drop"], 1, ["slow"], 0), "mode 'slow'"),
                        ((["drop"], 1, ["normal"], -1), "seed = -1")):
        with pytest.raises(ConfigError, match=needle):
            bench_items(*bad)


def test_course_setup_keeps_the_controller_nominal() -> None:
    t = generate("drop", 4)
    assert t.course is not None
    cfg, plant, seed = course_setup(t, "impact+glide")
    assert cfg.mode == "impact+glide" and cfg.robot == RobotParams()
    assert cfg.gait.step_length == t.course.step_length
    assert cfg.gait.n_steps == t.course.n_steps
    assert plant.mass_upper_body == pytest.approx(22.0 * (1 + t.course.mass_error))
    assert plant.friction == t.course.friction and seed == t.course.noise_seed
    with pytest.raises(ConfigError, match="no \\[course\\] table"):
        course_setup(platform(0.05), "normal")


def test_keys_name_everything_that_determines_a_run() -> None:
    keys = {bench_key(BenchItem(f, s, m)) for f in FAMILIES for s in (0, 1)
            for m in ("normal", "impact")}
    assert len(keys) == len(FAMILIES) * 4
    k = bench_key(BenchItem("drop", 0, "normal"))
    t = generate("drop", 0)
    assert t.course is not None
    assert f"terrain={t.digest()}" in k and f"seed={t.course.noise_seed}" in k
    assert f"height_m={t.course.difficulty_m:.6f}" in k and "+plant." in k
    assert bench_key(BenchItem("drop", 0, "normal")) == k


def test_the_plant_is_in_the_key(monkeypatch: pytest.MonkeyPatch) -> None:
    k = bench_key(BenchItem("drop", 0, "normal"))
    real = bench.course_setup

    def heavier(*a: Any, **kw: Any) -> tuple[RunConfig, RobotParams, int]:
        cfg, plant, seed = real(*a, **kw)
        return cfg, RobotParams(mass_upper_body=plant.mass_upper_body + 1.0), seed

    monkeypatch.setattr(bench, "course_setup", heavier)
    assert bench_key(BenchItem("drop", 0, "normal")) != k


def test_success_needs_every_step() -> None:
    ok = {"fell": False, "joint_limit": False, "steps_completed": 9}
    assert is_success(ok, 9) and not is_success(ok, 10)
    assert not is_success(dict(ok, fell=True), 9)
    assert not is_success(dict(ok, joint_limit=True), 9)


def _fake_run(item: BenchItem, paper: bool = False) -> dict[str, Any]:
    t = generate(item.family, item.course_seed)
    assert t.course is not None
    fell = item.mode == "normal" and item.course_seed % 2 == 1
    return {"family": item.family, "course_seed": item.course_seed, "mode": item.mode,
            "difficulty_m": t.course.difficulty_m, "height_m": t.course.difficulty_m,
            "fell": fell, "joint_limit": False, "success": not fell,
            "max_abs_pitch_deg": 1.0, "max_abs_roll_deg": 0.5, "paper": paper}


def test_run_bench_stores_and_reuses(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(bench, "bench_run", _fake_run)
    seen = []
    with RunStore(":memory:") as store:
        a = run_bench(["drop"], 3, ["normal", "impact"], 0, store=store, progress=seen.append)
        assert (a.n_computed, a.n_cached, len(store)) == (6, 0, 6)
        b = run_bench(["drop"], 4, ["normal", "impact"], 0, store=store)
    assert (b.n_computed, b.n_cached) == (2, 6)
    assert b.results[:6] == a.results
    assert [p.done for p in seen] == [1, 2, 3, 4, 5, 6] and seen[-1].n_heights == 6
    assert [r["mode"] for r in a.results] == ["normal", "impact"] * 3
