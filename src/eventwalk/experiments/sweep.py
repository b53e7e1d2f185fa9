"""The paper's height sweep (method.md §8), independent of what a run is.

For one mode the platform height is raised from ``start`` in steps of ``increment`` until
the robot falls or reaches a joint limit; the answer is the largest height before the
first failing one. :func:`sweep_heights` gives the same answer as that sequential protocol
but evaluates ``batch`` consecutive heights at a time on an executor, reuses the results
already in a :class:`~eventwalk.experiments.store.RunStore` and stores each new result as
soon as it finishes (so a killed sweep resumes where it stopped).

The run function is called as ``run_fn(mode, height_m)`` and returns a dict with at least
``fell: bool``, ``joint_limit: bool``, ``failure_joint: str | None`` and
``max_abs_pitch_deg: float``. For process pools it must be picklable: a top-level function
or a :func:`functools.partial` of one.
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import asdict, dataclass, field
from functools import partial
from typing import Any, Protocol

from eventwalk.config import ConfigError
from eventwalk.experiments.executors import Executor, SerialExecutor
from eventwalk.experiments.store import RunStore

RunFn = Callable[[str, float], Mapping[str, Any]]
KeyFn = Callable[[str, float], str]

FAILURES = ("fall", "joint_limit", "stop")
HEIGHT_DECIMALS = 6
MAX_HEIGHTS = 1_000_000
POLL_S = 0.2
"""How often a sweep looks for a run another sweep is computing [s]."""


@dataclass(frozen=True)
class SweepProgress:
    """One finished (or reused) run of a sweep, for a progress display."""

    mode: str
    height_m: float
    result: dict[str, Any]
    cached: bool
    """Taken from the store rather than computed."""
    failed: bool
    done: int
    """Heights known so far in this sweep (computed or cached)."""
    n_heights: int
    """Heights from ``start`` to ``stop``: the most the sweep can take."""


ProgressFn = Callable[[SweepProgress], None]


@dataclass
class SweepResult:
    """The answer of a sweep for one mode."""

    mode: str
    max_height_m: float | None
    """Largest height before the first failing one (``None``: the first height failed)."""
    failure: str
    """What ended the sweep: ``fall``, ``joint_limit`` or ``stop`` (no failure up to stop)."""
    failure_joint: str | None
    """The joint that reached its limit (``failure == 'joint_limit'`` only)."""
    runs: list[dict[str, Any]] = field(default_factory=list)
    """``height_m, fell, joint_limit, max_abs_pitch_deg`` per height, in height order, up to
    and including the first failure."""
    failure_height_m: float | None = None
    """The first failing height (``None`` for ``stop``)."""
    n_computed: int = 0
    """Runs computed by this sweep (the others came from the store)."""
    n_cached: int = 0

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)

    def to_json(self) -> str:
        return json.dumps(self.to_dict(), indent=2)


def sweep_grid(start: float, increment: float, stop: float) -> list[float]:
    """Heights ``start + i * increment <= stop`` (``i = 0, 1, ...``), rounded to 1e-6 m."""
    for name, v in (("start", start), ("increment", increment), ("stop", stop)):
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise ConfigError(f"sweep {name} must be a finite number, got {v!r}")
    if start < 0:
        raise ConfigError(f"sweep start = {start!r} must be >= 0")
    if increment < 10.0**-HEIGHT_DECIMALS:
        raise ConfigError(f"sweep increment = {increment!r} must be >= 1e-6 m")
    if stop < start:
        raise ConfigError(f"sweep stop = {stop!r} is below start = {start!r}")
    n = math.floor((stop - start) / increment + 1e-9) + 1
    if n > MAX_HEIGHTS:
        raise ConfigError(f"sweep has {n} heights, more than {MAX_HEIGHTS}")
    heights = [round(start + i * increment, HEIGHT_DECIMALS) for i in range(n)]
    return [h for h in heights if h <= round(stop, HEIGHT_DECIMALS)]


def is_failure(result: Mapping[str, Any]) -> bool:
    return bool(result["fell"]) or bool(result["joint_limit"])


def _check_result(mode: str, height: float, result: object) -> dict[str, Any]:
    if not isinstance(result, Mapping):
        raise TypeError(
            f"run function returned {type(result).__name__} for mode {mode!r} at "
            f"{height:g} m, expected a dict"
        )
    missing = [k for k in ("fell", "joint_limit") if k not in result]
    if missing:
        raise ValueError(f"run result for mode {mode!r} at {height:g} m lacks {', '.join(missing)}")
    return dict(result)


def timed_run(run_fn: RunFn, mode: str, height: float) -> dict[str, Any]:
    """``run_fn(mode, height)`` with ``height_m`` and ``wall_time_s`` filled in if absent.

    Top-level, so ``partial(timed_run, run_fn, mode)`` pickles for process pools.
    """
    t0 = time.perf_counter()
    result = dict(run_fn(mode, height))
    result.setdefault("height_m", height)
    result.setdefault("wall_time_s", time.perf_counter() - t0)
    return result


def sweep_heights(
    run_fn: RunFn,
    mode: str,
    start: float = 0.0,
    increment: float = 0.001,
    stop: float = 0.15,
    *,
    executor: Executor | None = None,
    store: RunStore | None = None,
    key_fn: KeyFn | None = None,
    batch: int | None = None,
    progress: ProgressFn | None = None,
    poll_s: float = POLL_S,
) -> SweepResult:
    """Raise the height from ``start`` by ``increment`` up to ``stop`` until a run fails.

    Heights are evaluated in batches of ``batch`` (default ``executor.workers``) consecutive
    heights that are not in ``store`` yet; each is claimed in the store before it is
    computed (:meth:`~eventwalk.experiments.store.RunStore.claim`) and stored under
    ``key_fn(mode, height)`` as soon as it finishes. A height another live sweep claimed is
    waited for (polled every ``poll_s``) and taken from the store, so two sweeps on one
    store compute each run once. No batch is launched once a failure is known: every height
    below it has been evaluated by then, so the answer is that of the sequential protocol.
    """
    executor = SerialExecutor() if executor is None else executor
    if store is not None and key_fn is None:
        raise ConfigError("a sweep with a store needs key_fn(mode, height) for the keys")
    if batch is None:
        batch = executor.workers
    if isinstance(batch, bool) or not isinstance(batch, int) or batch < 1:
        raise ConfigError(f"sweep batch must be an integer >= 1, got {batch!r}")
    heights = sweep_grid(start, increment, stop)
    n = len(heights)
    results: dict[int, dict[str, Any]] = {}
    cached: set[int] = set()

    def key(i: int) -> str:
        assert key_fn is not None
        return key_fn(mode, heights[i])

    def report(i: int, was_cached: bool) -> None:
        if progress is not None:
            r = results[i]
            progress(SweepProgress(mode, heights[i], r, was_cached, is_failure(r), len(results), n))

    def lowest_failure() -> int | None:
        return min((j for j in results if is_failure(results[j])), default=None)

    def take(i: int) -> str:
        """Claim height ``i``: ``done`` (known now), ``mine`` (to compute) or ``taken``."""
        if store is None:
            return "mine"
        status, got = store.claim(key(i))
        if got is not None:
            results[i] = _check_result(mode, heights[i], got)
            cached.add(i)
            report(i, True)
        return status

    fn = partial(timed_run, run_fn, mode)
    index_of = {h: i for i, h in enumerate(heights)}
    mine: list[int] = []
    others: set[int] = set()  # claimed by another live sweep
    i = 0
    try:
        while True:
            ff = lowest_failure()
            limit = n if ff is None else ff
            others = {j for j in others if j < limit}
            while i < limit and len(mine) < batch:
                status = take(i)
                i += 1
                if status == "mine":
                    mine.append(i - 1)
                elif status == "taken":
                    others.add(i - 1)
                elif is_failure(results[i - 1]):
                    break
            if mine:
                for h, res in executor.map_unordered(fn, [heights[j] for j in mine]):
                    j = index_of[h]
                    results[j] = _check_result(mode, h, res)
                    if store is not None:
                        store.put(key(j), results[j])
                    mine.remove(j)
                    report(j, False)
            elif others:
                before = len(results)
                for j in sorted(others):
                    status = take(j)
                    if status != "taken":
                        others.discard(j)
                        if status == "mine":
                            mine.append(j)
                if not mine and len(results) == before:
                    time.sleep(poll_s)
            elif i >= limit:
                break
    finally:
        if store is not None and mine:
            store.release([key(j) for j in mine])

    first_fail = lowest_failure()
    if first_fail is None:
        last = max(results) if results else -1
        assert last == n - 1
        end, failure, joint = n - 1, "stop", None
    else:
        end = first_fail
        r = results[first_fail]
        failure = "fall" if r["fell"] else "joint_limit"
        joint = None if failure == "fall" else r.get("failure_joint")
    runs = [
        {
            "height_m": heights[j],
            "fell": bool(results[j]["fell"]),
            "joint_limit": bool(results[j]["joint_limit"]),
            "max_abs_pitch_deg": results[j].get("max_abs_pitch_deg"),
        }
        for j in range(end + 1)
    ]
    max_height = None if first_fail == 0 else heights[end if first_fail is None else end - 1]
    n_cached = sum(1 for j in range(end + 1) if j in cached)
    return SweepResult(
        mode=mode,
        max_height_m=max_height,
        failure=failure,
        failure_joint=None if joint is None else str(joint),
        runs=runs,
        failure_height_m=None if first_fail is None else heights[first_fail],
        n_computed=len(results) - len(cached),
        n_cached=n_cached,
    )


class ModeProgress(Protocol):
    """A progress display of several sweeps (:class:`~.progress.SweepProgressPrinter`)."""

    def __call__(self, p: SweepProgress) -> None: ...

    def note(self, text: str) -> None: ...

    def finish(self) -> None: ...


def one_line(e: BaseException) -> str:
    """``Type: message`` on one line."""
    text = " ".join(str(e).split())
    return f"{type(e).__name__}: {text}" if text else type(e).__name__


def sweep_modes(
    modes: Sequence[str],
    start: float,
    increment: float,
    stop: float,
    *,
    run_fn: RunFn,
    key_fn: KeyFn,
    executor: Executor,
    store: RunStore,
    progress: ModeProgress | None = None,
    keep_going: bool = False,
) -> tuple[dict[str, SweepResult], dict[str, str]]:
    """The sweep of each mode, one after the other, on ``executor``.

    Returns the results and, with ``keep_going``, the one-line errors of the modes whose
    runs raised (without it the first error propagates; an interrupt always does). Every
    finished run is in ``store``.
    """
    results: dict[str, SweepResult] = {}
    errors: dict[str, str] = {}
    for mode in modes:
        try:
            results[mode] = sweep_heights(
                run_fn, mode, start, increment, stop, executor=executor, store=store,
                key_fn=key_fn, progress=progress,
            )
        except Exception as e:
            if progress is not None:
                progress.finish()
            if not keep_going:
                raise
            errors[mode] = one_line(e)
            if progress is not None:
                progress.note(f"sweep {mode}: a run failed: {errors[mode]}")
            continue
        if progress is not None:
            progress.finish()
    return results, errors
