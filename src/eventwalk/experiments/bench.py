"""``eventwalk bench``: the same seeded courses for every mode, in the results store.

Course ``i`` of family ``F`` in a benchmark of seed ``S`` is course seed
``c = S * MAX_COURSES + i`` of :func:`eventwalk.courses.generate` (so ``bench --export F c``
writes it). A run is one walk of one course in one mode: the controller is built with the
nominal robot and the course's gait, the simulated robot (the *plant*) has the course's
friction and upper-body mass error, the sensor noise the course's seed
(:class:`~eventwalk.sim.course_table.CourseTable`). It succeeds if it neither falls nor
reaches a joint limit and takes every planned step (``n_steps + 2``, the start and the
stop step included).

Each finished run is stored at once (:class:`~eventwalk.experiments.store.RunStore`) under
a key naming everything that determines it (:func:`bench_key`), so a killed benchmark
resumes where it stopped; runs go to any :mod:`~eventwalk.experiments.executors` executor.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import partial
from typing import Any, NamedTuple

from eventwalk.config import MODES, ConfigError, RunConfig
from eventwalk.courses import FAMILIES, generate
from eventwalk.experiments.executors import Executor, SerialExecutor
from eventwalk.experiments.scenarios import code_version, failure_kind
from eventwalk.experiments.store import RunStore, run_key
from eventwalk.experiments.sweep import SweepProgress
from eventwalk.paper import paper_config
from eventwalk.robot.params import RobotParams
from eventwalk.sim.terrain import Terrain

MAX_COURSES = 10_000
"""Courses per family at most; course seeds of benchmark seed ``S`` start at ``S *`` this."""
MAX_SEED = 10**9
BENCH_CONFIG = RunConfig()
"""The controller's configuration but the gait (each course sets its own)."""


class BenchItem(NamedTuple):
    """One run of the benchmark: a course and a mode."""

    family: str
    course_seed: int
    mode: str


def course_seed(bench_seed: int, index: int) -> int:
    """The course seed of course ``index`` of a benchmark of seed ``bench_seed``."""
    if not 0 <= index < MAX_COURSES:
        raise ConfigError(f"course index {index} is out of range [0, {MAX_COURSES})")
    return bench_seed * MAX_COURSES + index


def course_setup(
    terrain: Terrain, mode: str, paper: bool = False, base: RunConfig = BENCH_CONFIG
) -> tuple[RunConfig, RobotParams, int]:
    """The controller's config, the plant and the noise seed of a course walked in ``mode``.

    The one place a course's table becomes a walk: the benchmark and ``eventwalk walk
    --terrain COURSE.toml`` both use it.
    """
    table = terrain.course
    if table is None:
        raise ConfigError(f"terrain {terrain.name!r} has no [course] table")
    if mode not in MODES:
        raise ConfigError(f"mode {mode!r} is not one of {', '.join(MODES)}")
    cfg = table.run_config(base.replace(mode=mode))
    if paper:
        cfg = paper_config(cfg)
    return cfg, table.plant(cfg.robot), table.noise_seed


def planned_steps(terrain: Terrain) -> int:
    """Steps of the course's walk: the start step, ``n_steps`` and the stop step."""
    assert terrain.course is not None
    return terrain.course.n_steps + 2


def is_success(result: dict[str, Any], n_planned: int) -> bool:
    """No fall, no joint limit, every planned step taken."""
    return (not result["fell"] and not result["joint_limit"]
            and int(result["steps_completed"]) >= n_planned)


def bench_run(item: BenchItem, paper: bool = False) -> dict[str, Any]:
    """Walk one course in one mode (top-level: picklable for process pools).

    The :class:`~eventwalk.experiments.walk.WalkResult` dict plus ``family``,
    ``course_seed``, ``difficulty_m`` (also as ``height_m``, the store's column),
    ``planned_steps``, ``success``, ``cpu_time_s`` (this process's CPU time for the run:
    the cost on an idle core, where ``wall_time_s`` also counts waiting for a busy one);
    ``failure`` is ``fall``, ``joint_limit`` or ``None``
    and the simulator's message is in ``failure_detail`` (as in the sweep's results).
    """
    import time

    from eventwalk.experiments.walk import run_walk

    cpu0 = time.process_time()
    terrain = generate(item.family, item.course_seed)
    cfg, plant, noise_seed = course_setup(terrain, item.mode, paper)
    assert terrain.course is not None
    difficulty = terrain.course.difficulty_m
    result, _ = run_walk(cfg, terrain, noise_seed, keep_log=False, plant=plant,
                         height_m=difficulty)
    out = result.to_dict()
    out["failure_detail"] = out.get("failure")
    out["failure"] = failure_kind(out)
    n = planned_steps(terrain)
    out.update(family=item.family, course_seed=item.course_seed, difficulty_m=difficulty,
               planned_steps=n, success=is_success(out, n),
               cpu_time_s=time.process_time() - cpu0)
    return out


def bench_key(item: BenchItem, paper: bool = False) -> str:
    """The store key of a run: mode, difficulty, terrain digest (boxes and friction), the
    controller's config and the plant's, the noise seed and the code version."""
    terrain = generate(item.family, item.course_seed)
    cfg, plant, noise_seed = course_setup(terrain, item.mode, paper)
    assert terrain.course is not None
    config_digest = f"{cfg.digest()}+plant.{cfg.replace(robot=plant).digest()}"
    return run_key(item.mode, terrain.course.difficulty_m, terrain.digest(), config_digest,
                   noise_seed, code_version())


@dataclass(frozen=True)
class BenchRuns:
    """The runs of a benchmark, ordered by family, course, mode."""

    seed: int
    n_courses: int
    families: tuple[str, ...]
    modes: tuple[str, ...]
    paper: bool
    results: tuple[dict[str, Any], ...]
    n_computed: int
    n_cached: int


def bench_items(
    families: Sequence[str], n_courses: int, modes: Sequence[str], seed: int
) -> list[BenchItem]:
    """Every run: for each family and course, each mode (the same courses for every mode)."""
    for f in families:
        if f not in FAMILIES:
            raise ConfigError(f"family {f!r} is not one of {', '.join(FAMILIES)}")
    for m in modes:
        if m not in MODES:
            raise ConfigError(f"mode {m!r} is not one of {', '.join(MODES)}")
    if not 1 <= n_courses <= MAX_COURSES:
        raise ConfigError(f"courses = {n_courses} is out of range [1, {MAX_COURSES}]")
    if not 0 <= seed <= MAX_SEED:
        raise ConfigError(f"seed = {seed} is out of range [0, {MAX_SEED}]")
    return [BenchItem(f, course_seed(seed, i), m)
            for f in families for i in range(n_courses) for m in modes]


def run_bench(
    families: Sequence[str],
    n_courses: int,
    modes: Sequence[str],
    seed: int = 0,
    *,
    paper: bool = False,
    executor: Executor | None = None,
    store: RunStore | None = None,
    progress: Callable[[SweepProgress], None] | None = None,
) -> BenchRuns:
    """Run (or take from ``store``) every run of the benchmark; store each as it finishes."""
    executor = SerialExecutor() if executor is None else executor
    items = bench_items(families, n_courses, modes, seed)
    total = len(items)
    results: dict[BenchItem, dict[str, Any]] = {}
    keys = {it: bench_key(it, paper) for it in items} if store is not None else {}

    def report(it: BenchItem, cached: bool) -> None:
        if progress is not None:
            r = results[it]
            progress(SweepProgress(f"{it.family} {it.mode}", float(r["difficulty_m"]), r,
                                   cached, not r["success"], len(results), total))

    todo: list[BenchItem] = []
    for it in items:
        got = store.get(keys[it]) if store is not None else None
        if got is not None:
            results[it] = got
            report(it, True)
        else:
            todo.append(it)
    n_cached = len(results)
    fn = partial(bench_run, paper=paper)
    for it, res in executor.map_unordered(fn, todo):
        results[it] = res
        if store is not None:
            store.put(keys[it], res)
        report(it, False)
    return BenchRuns(seed, n_courses, tuple(families), tuple(modes), paper,
                     tuple(results[it] for it in items), len(todo), n_cached)


Z95 = 1.959963984540054
"""The standard normal's 97.5 % quantile."""


def wilson_interval(k: int, n: int, z: float = Z95) -> tuple[float, float]:
    """Wilson score interval of ``k`` successes in ``n`` trials (95 % for the default ``z``).

    ``(p + z^2/2n -+ z sqrt(p (1 - p)/n + z^2/4n^2)) / (1 + z^2/n)``, ``p = k / n``;
    ``(0, 1)`` for ``n = 0``.
    """
    if n <= 0:
        return 0.0, 1.0
    if not 0 <= k <= n:
        raise ValueError(f"successes {k} must lie in [0, {n}]")
    p = k / n
    z2 = z * z
    denom = 1.0 + z2 / n
    centre = (p + z2 / (2 * n)) / denom
    half = z * math.sqrt(p * (1.0 - p) / n + z2 / (4 * n * n)) / denom
    return max(0.0, centre - half), min(1.0, centre + half)
