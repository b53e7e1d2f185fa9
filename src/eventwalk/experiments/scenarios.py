"""The experiments' scenarios (method.md §8): the platform drop and the obstacle after it.

Platform-drop protocol (paper, Results, Table 1): the robot starts on a platform of height
``h`` whose edge is at ``x = 0.94`` (:data:`~eventwalk.sim.terrain.DEFAULT_EDGE`) and plans
blind for flat ground at the platform's height. With the default gait the footholds are at
``x = 0, 0.15, 0.45, 0.75, 1.05, ...``: step 3 (foothold 1.05) is the first one beyond the
edge, where the ground is ``h`` lower than planned (the late contact). The walk of
:data:`PLATFORM_CONFIG` has ``n_steps = 9``: after that drop step it walks on at ground level
for six more full steps (footholds 1.35 ... 2.85), the stop step and 2 s of standing, so a
robot that only survives the touchdown but not the steps after it counts as failed.

:func:`platform_run` is the sweep's run function (top-level, picklable); :func:`platform_key`
and :func:`platform_key_fn` give the results store's keys. :func:`logged_run` runs any
scenario with its per-cycle log (for the figures) and optionally a video.
"""

from __future__ import annotations

import dataclasses
import hashlib
import math
from collections.abc import Callable
from dataclasses import dataclass
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np

import eventwalk
from eventwalk.config import MODES, ConfigError, GaitConfig, RunConfig
from eventwalk.experiments.store import run_key
from eventwalk.experiments.sweep import KeyFn, RunFn, one_line
from eventwalk.planning.footsteps import Footstep, plan_straight
from eventwalk.records import FloatArray
from eventwalk.sim.terrain import DEFAULT_EDGE, Terrain, obstacle, platform

PLATFORM_STEPS = 9
"""Walking steps of the protocol's walk (the start and the stop step come on top)."""
MIN_GROUND_STEPS = 6
"""Full steps the protocol walks at ground level after the drop step, at least."""
MIN_STAND_TIME = 2.0
"""Standing time at the end of the protocol's walk, at least [s]."""
PLATFORM_CONFIG = RunConfig(gait=dataclasses.replace(GaitConfig(), n_steps=PLATFORM_STEPS))
"""The platform-drop protocol's run configuration (Lola's defaults but the walk length;
the same as ``eventwalk walk --steps 9``)."""
OBSTACLE_PLATFORM_HEIGHT = 0.06
"""Platform height of the obstacle scenario (paper Fig. 10-11) [m]: a drop the ``impact``
mode survives alone (Table 1: up to 7.6 cm) but not with the obstacle (2 cm high,
:func:`~eventwalk.sim.terrain.obstacle`) two steps after it. ``scripts/acceptance.py``
scans the platform height of this scenario (``docs/results.md``): the paper's outcome
(``impact`` falls, ``impact+glide`` walks through) holds at 5.5 and 6 cm, not everywhere:
at 3, 5 and 6.5 cm ``impact`` walks through too, at 4 and 5 cm ``impact+glide`` falls (its
foot, stopped short by the early contact, lands on the obstacle's edge), at 7 cm both fall;
``normal`` falls at every height from 3 cm."""
SCENARIOS = ("platform", "obstacle")

FAILURE_KINDS = ("fall", "joint_limit")

_RUN_CODE = ("config.py", "event_config.py", "filters.py", "jit.py", "records.py", "types.py",
             "control", "phases", "planning", "robot", "sim", "walking", "experiments/walk.py",
             "experiments/scenarios.py")
"""The package's sources that determine a run (the rest only reports on runs)."""


def _source_digest() -> str:
    root = Path(eventwalk.__file__).resolve().parent
    h = hashlib.sha256()
    for entry in _RUN_CODE:
        p = root / entry
        files = sorted(p.rglob("*.py")) if p.is_dir() else [p]
        for f in files:
            h.update(f.relative_to(root).as_posix().encode() + b"\0")
            h.update(f.read_bytes() + b"\0")
    return h.hexdigest()[:12]


SOURCE_DIGEST = _source_digest()
"""Digest of the run-determining sources as imported by this process: part of the store
keys' version, so results of an edited controller are never reused (during development the
package version alone does not change)."""


def code_version() -> str:
    """The version in the store keys: ``<package version>+src.<source digest>``."""
    return f"{eventwalk.__version__}+src.{SOURCE_DIGEST}"


def scenario_terrain(scenario: str, height: float) -> Terrain:
    """The terrain of ``scenario`` (``platform`` or ``obstacle``) for platform ``height``."""
    if scenario == "platform":
        return platform(height)
    if scenario == "obstacle":
        return obstacle(height)
    raise ConfigError(f"scenario {scenario!r} is not one of {', '.join(SCENARIOS)}")


def mode_config(mode: str, base: RunConfig = PLATFORM_CONFIG) -> RunConfig:
    """``base`` with ``mode`` (validated)."""
    if mode not in MODES:
        raise ConfigError(f"mode {mode!r} is not one of {', '.join(MODES)}")
    return base.replace(mode=mode).validate()


def planned_footholds(cfg: RunConfig) -> list[Footstep]:
    """The footholds the controller plans for a straight walk from standing at ``x = 0``."""
    half = 0.5 * cfg.gait.step_width
    return plan_straight(cfg.gait, (0.0, half, 0.0), (0.0, -half, 0.0))


def drop_step(cfg: RunConfig, edge: float = DEFAULT_EDGE) -> int | None:
    """The first step whose planned foothold lies beyond the platform edge (``None``: none)."""
    for fs in planned_footholds(cfg):
        if float(fs.pos[0]) > edge:
            return fs.index
    return None


def ground_steps_after_drop(cfg: RunConfig, edge: float = DEFAULT_EDGE) -> int:
    """Full walking steps after the drop step (the stop step excluded), all at ground level."""
    k = drop_step(cfg, edge)
    if k is None:
        return 0
    last_walking = cfg.gait.n_steps  # step n_steps + 1 is the stop step
    return max(0, last_walking - k)


def failure_kind(result: dict[str, Any]) -> str | None:
    """``'fall'``, ``'joint_limit'`` or ``None`` (a fall counts first, as in the sweep)."""
    if result.get("fell"):
        return "fall"
    if result.get("joint_limit"):
        return "joint_limit"
    return None


def _as_result_dict(result: Any, height: float) -> dict[str, Any]:
    out: dict[str, Any] = result.to_dict()
    out["height_m"] = float(height)
    # the simulator's message ("fell: ...", "diverged: ...") moves to failure_detail;
    # failure becomes the sweep's classification
    out["failure_detail"] = out.get("failure")
    out["failure"] = failure_kind(out)
    return out


def _run(
    scenario: str,
    mode: str,
    height: float,
    base: RunConfig,
    seed: int,
    keep_log: bool,
    video_path: str | Path | None = None,
) -> tuple[dict[str, Any], FloatArray | None]:
    from eventwalk.experiments.walk import run_walk

    cfg = mode_config(mode, base)
    terrain = scenario_terrain(scenario, height)
    result, log = run_walk(
        cfg, terrain, seed, keep_log=keep_log, video_path=video_path, height_m=float(height)
    )
    return _as_result_dict(result, height), None if log is None else log.data


def platform_run(
    mode: str, height: float, *, base: RunConfig = PLATFORM_CONFIG, seed: int = 0
) -> dict[str, Any]:
    """One walk of the platform-drop protocol: the sweep's run function.

    Returns the :class:`~eventwalk.experiments.walk.WalkResult` dict with ``height_m`` set;
    ``failure`` is ``'fall'``, ``'joint_limit'`` or ``None`` and the simulator's message
    (``"fell: ..."``/``"diverged: ..."``) is in ``failure_detail``. The walk keeps no log
    (a quarter faster), so the ZMP metrics are NaN; :func:`sweep_result` turns a logged
    walk's result into this one.
    """
    result, _ = _run("platform", mode, height, base, seed, keep_log=False)
    return result


ZMP_METRICS = ("zmp_rms_x_m", "zmp_rms_y_m", "zmp_outside_share", "zmp_max_outside_m")
"""Result keys computed from the log only (NaN in :func:`platform_run`'s results)."""


def sweep_result(logged_result: dict[str, Any]) -> dict[str, Any]:
    """A logged walk's result as :func:`platform_run` gives it for the same walk.

    The simulation does not depend on the log; only the log-derived ZMP metrics (NaN
    without a log) and the timing differ.
    """
    out = dict(logged_result)
    for k in ZMP_METRICS:
        out[k] = math.nan
    return out


def platform_key(
    mode: str, height: float, *, base: RunConfig = PLATFORM_CONFIG, seed: int = 0
) -> str:
    """The results store's key of :func:`platform_run` ``(mode, height)``.

    It names the mode, the height (1 um), the terrain's digest, the run configuration's
    digest (with the mode), the seed and the package version with the digest of the sources
    that determine a run (:func:`code_version`).
    """
    cfg = mode_config(mode, base)
    return run_key(mode, height, platform(height).digest(), cfg.digest(), seed, code_version())


def platform_run_fn(
    base: RunConfig = PLATFORM_CONFIG, seed: int = 0
) -> Callable[[str, float], dict[str, Any]]:
    """``platform_run`` with ``base`` and ``seed`` bound (picklable, for process pools)."""
    return partial(platform_run, base=base, seed=seed)


def platform_key_fn(
    base: RunConfig = PLATFORM_CONFIG, seed: int = 0
) -> Callable[[str, float], str]:
    """``platform_key`` with ``base`` and ``seed`` bound: the sweep's ``key_fn``."""
    return partial(platform_key, base=base, seed=seed)


def platform_jobs(base: RunConfig = PLATFORM_CONFIG, seed: int = 0) -> tuple[RunFn, KeyFn]:
    """The sweep's ``run_fn`` and ``key_fn`` of the platform-drop protocol."""
    return platform_run_fn(base, seed), platform_key_fn(base, seed)


@dataclass(frozen=True)
class RunSpec:
    """One walk to run with its log: scenario, mode, platform height."""

    scenario: str
    mode: str
    height_m: float
    seed: int = 0
    video_path: str | None = None

    @property
    def label(self) -> str:
        return f"{self.scenario} {self.height_m * 100:g} cm, mode {self.mode}"


@dataclass
class LoggedRun:
    """A walk with its per-cycle log (``log`` rows are :data:`~.walk.LOG_COLUMNS`)."""

    spec: RunSpec
    result: dict[str, Any] | None
    log: FloatArray | None
    error: str | None = None
    """Why the walk did not run (an exception's one-line message), else ``None``."""
    video_error: str | None = None
    """Why the video could not be made (rendering unavailable), else ``None``."""

    @property
    def ok(self) -> bool:
        return self.error is None and self.result is not None

    @property
    def fell(self) -> bool:
        return bool(self.result and self.result.get("fell"))


def logged_run(spec: RunSpec, base: RunConfig = PLATFORM_CONFIG) -> LoggedRun:
    """Run ``spec`` with its log (top-level, picklable); never raises for a failing run.

    An exception in the walk is returned as ``error``; a video that cannot be rendered
    (:class:`~eventwalk.sim.render.RenderUnavailable`) is retried without video and reported
    as ``video_error``.
    """
    from eventwalk.sim.render import RenderUnavailable

    video_error: str | None = None
    try:
        try:
            result, log = _run(
                spec.scenario, spec.mode, spec.height_m, base, spec.seed, True, spec.video_path
            )
        except RenderUnavailable as e:
            video_error = str(e)
            result, log = _run(spec.scenario, spec.mode, spec.height_m, base, spec.seed, True)
    except Exception as e:  # a controller under construction may raise: report it
        return LoggedRun(spec, None, None, error=one_line(e), video_error=video_error)
    if log is not None:
        log = np.ascontiguousarray(log)
    return LoggedRun(spec, result, log, video_error=video_error)


def fmt_cm(height_m: float | None) -> str:
    """A height in cm with 0.1 mm resolution (``'-'`` for ``None``)."""
    if height_m is None or (isinstance(height_m, float) and math.isnan(height_m)):
        return "-"
    return f"{height_m * 100:.2f}".rstrip("0").rstrip(".")
