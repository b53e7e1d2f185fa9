"""One closed-loop walk: a pure function of (config, terrain, seed).

:func:`run_walk` builds the simulated robot on the terrain, the controller (which plans for
flat ground at its start height and never sees the terrain), and runs the 1 ms loop::

    sensors = sim.read_sensors(); cmd = controller.step(sensors); sim.apply(cmd); sim.step()

until the walk's planned end, a fall or a diverging simulation. It returns a
:class:`WalkResult` (the ``--json`` object) and optionally writes the per-cycle log (CSV),
a plot and a video.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from eventwalk.config import ConfigError, RunConfig
from eventwalk.experiments.walk_log import LOG_COLUMNS, PHASES, LogRecorder, WalkLog
from eventwalk.records import FloatArray
from eventwalk.robot.params import RobotParams
from eventwalk.sim.simulator import Simulator
from eventwalk.sim.terrain import Terrain
from eventwalk.walking.controller import WalkingController

__all__ = ["LOG_COLUMNS", "PHASES", "WalkLog", "WalkResult", "run_walk", "zmp_metrics"]


@dataclass
class WalkResult:
    """The outcome of one walk (the ``--json`` object; keys are a stable interface)."""

    mode: str
    terrain: str
    fell: bool
    joint_limit: bool
    steps_completed: int
    distance_m: float
    max_abs_pitch_deg: float
    max_abs_roll_deg: float
    sim_time_s: float
    wall_time_s: float
    realtime_factor: float
    events: list[dict[str, Any]]
    failure: str | None = None
    failure_joint: str | None = None
    limited_joints: list[str] = field(default_factory=list)
    seed: int = 0
    height_m: float = 0.0
    zmp_rms_x_m: float = float("nan")
    zmp_rms_y_m: float = float("nan")
    zmp_outside_share: float = float("nan")
    zmp_max_outside_m: float = float("nan")

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


def support_polygon_distance(
    zmp: FloatArray, foot_xy: list[FloatArray], sole: tuple[float, float, float]
) -> float:
    """Distance [m] by which ``zmp`` lies outside the support polygon (0 inside).

    The polygon is the convex hull of the soles (rectangles ``sole = (back, front, half
    width)`` around each ankle's ground point, feet facing +x) of the feet in contact.
    """
    back, front, half = sole
    pts = []
    for c in foot_xy:
        pts += [
            (c[0] - back, c[1] - half), (c[0] + front, c[1] - half),
            (c[0] + front, c[1] + half), (c[0] - back, c[1] + half),
        ]
    hull = _convex_hull(pts)
    x, y = float(zmp[0]), float(zmp[1])
    inside = True
    best = math.inf
    n = len(hull)
    for i in range(n):
        (x1, y1), (x2, y2) = hull[i], hull[(i + 1) % n]
        ex, ey = x2 - x1, y2 - y1
        cross = ex * (y - y1) - ey * (x - x1)
        if cross < 0:
            inside = False
        L2 = ex * ex + ey * ey
        u = max(0.0, min(1.0, ((x - x1) * ex + (y - y1) * ey) / L2)) if L2 > 0 else 0.0
        best = min(best, math.hypot(x - (x1 + u * ex), y - (y1 + u * ey)))
    return 0.0 if inside else best


def _convex_hull(points: list[tuple[float, float]]) -> list[tuple[float, float]]:
    """Counter-clockwise convex hull (Andrew's monotone chain)."""
    pts = sorted(set(points))
    if len(pts) <= 2:
        return pts

    def cross(o: tuple[float, float], a: tuple[float, float], b: tuple[float, float]) -> float:
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list[tuple[float, float]] = []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    upper: list[tuple[float, float]] = []
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return lower[:-1] + upper[:-1]


def zmp_metrics(log: WalkLog, sole: tuple[float, float, float]) -> dict[str, float]:
    """RMS of measured minus reference ZMP, and how much of the time it left the polygon.

    Only cycles of the walk proper count (some load on the feet, after the first step began).
    """
    zx, zy = log.column("zmp_x"), log.column("zmp_y")
    ok = np.isfinite(zx) & np.isfinite(zy)
    if not ok.any():
        return {"zmp_rms_x_m": math.nan, "zmp_rms_y_m": math.nan,
                "zmp_outside_share": math.nan, "zmp_max_outside_m": math.nan}
    ex = zx[ok] - log.column("zmp_ref_x")[ok]
    ey = zy[ok] - log.column("zmp_ref_y")[ok]
    lc, rc = log.column("left_contact"), log.column("right_contact")
    fl = np.stack([log.column("foot_left_x"), log.column("foot_left_y")], axis=1)
    fr = np.stack([log.column("foot_right_x"), log.column("foot_right_y")], axis=1)
    dist = []
    for i in np.flatnonzero(ok)[::10]:
        feet = []
        if lc[i] > 0.5:
            feet.append(fl[i])
        if rc[i] > 0.5:
            feet.append(fr[i])
        if feet:
            dist.append(support_polygon_distance(np.array([zx[i], zy[i]]), feet, sole))
    d = np.array(dist) if dist else np.array([math.nan])
    return {
        "zmp_rms_x_m": float(np.sqrt(np.mean(ex**2))),
        "zmp_rms_y_m": float(np.sqrt(np.mean(ey**2))),
        "zmp_outside_share": float(np.mean(d > 0.0)),
        "zmp_max_outside_m": float(np.max(d)),
    }


MAX_SEED = 2**63
"""Seeds are integers in ``[0, MAX_SEED)``."""


def check_seed(seed: object, name: str = "seed") -> int:
    """``seed`` if it is an integer in ``[0, 2**63)`` (numpy integers too), else
    :class:`~eventwalk.config.ConfigError`."""
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
        raise ConfigError(f"{name} = {seed!r} must be an integer in [0, 2**63)")
    if not 0 <= int(seed) < MAX_SEED:
        raise ConfigError(f"{name} = {seed!r} is out of range [0, 2**63)")
    return int(seed)


def run_walk(
    cfg: RunConfig,
    terrain: Terrain,
    seed: int = 0,
    *,
    keep_log: bool = True,
    video_path: str | Path | None = None,
    viewer: Any = None,
    height_m: float = 0.0,
    plant: RobotParams | None = None,
    observers: Sequence[Callable[[Simulator], object]] = (),
) -> tuple[WalkResult, WalkLog | None]:
    """Simulate one walk. Returns the result and (with ``keep_log``) the per-cycle log.

    ``viewer`` and each of ``observers`` are called with the simulator after every control
    cycle (a live view, a 3-D recording); the video file is closed however the walk ends.
    ``plant`` is the simulated robot's parameter set when it differs from the one the
    controller is built with (``cfg.robot``), e.g. a mass the controller is not told.
    :class:`~eventwalk.config.ConfigError` for a seed outside ``[0, 2**63)`` (``None``
    included: a run must be reproducible) and for a walk longer than ``sim.max_time``.
    """
    check_seed(seed)
    cfg.validate()
    if plant is not None:
        plant.validate()
    sim = Simulator(cfg.robot if plant is None else plant, cfg.sim, terrain.boxes, seed=seed)
    ctl = WalkingController(cfg, ground_z=terrain.start_height)
    if ctl.done_time > cfg.sim.max_time:
        raise ConfigError(
            f"sim.max_time = {cfg.sim.max_time:g} s is shorter than the planned walk "
            f"({ctl.done_time:.1f} s): raise it or walk fewer steps"
        )
    base_pos, base_quat, q0 = ctl.initial_pose()
    sim.reset(base_pos, base_quat, q0)
    dt = cfg.sim.control_dt
    n_max = int(round(min(ctl.done_time, cfg.sim.max_time) / dt))
    recorder = None
    if video_path is not None:
        from eventwalk.sim.render import VideoRecorder

        recorder = VideoRecorder(sim.model, str(video_path))
    rows = LogRecorder(n_max, cfg.robot.ankle_height) if keep_log else None
    start_x = float(sim.truth().base_pos[0])
    failure: str | None = None
    max_pitch = max_roll = 0.0
    n = 0
    events = ctl.events
    wall0 = time.perf_counter()
    try:
        for n in range(n_max):  # noqa: B007 (n: the cycles done, after the loop)
            n_events = len(events)
            sensors = sim.read_sensors()
            cmd = ctl.step(sensors)
            sim.apply(cmd)
            sim.step()
            tel = ctl.telemetry
            assert tel is not None
            max_pitch = max(max_pitch, abs(tel.pitch_deg))
            max_roll = max(max_roll, abs(tel.roll_deg))
            if rows is not None:
                tr = sim.truth()
                roll, pitch, _ = tr.base_rpy.tolist()
                rows.record(
                    tel, sensors, cmd, sim.joint_torques(), (tel.ankle_left, tel.ankle_right),
                    (pitch, roll, tr.com), events[-1].kind if len(events) > n_events else "",
                )  # fmt: skip
            if recorder is not None:
                recorder.capture(sim.data)
            if viewer is not None:
                viewer(sim)
            for observe in observers:
                observe(sim)
            failure = sim.check()
            if failure is not None:
                break
    finally:
        if recorder is not None:
            recorder.close()
    wall = time.perf_counter() - wall0
    n_done = n + 1
    sim_time = n_done * dt
    fell = failure is not None
    limited = sorted(ctl.limited_joints)
    result = WalkResult(
        mode=cfg.mode,
        terrain=terrain.name,
        fell=fell,
        failure=failure,
        joint_limit=ctl.joint_limit,
        failure_joint=limited[0] if limited else None,
        limited_joints=limited,
        steps_completed=len(ctl.events),
        distance_m=float(sim.truth().base_pos[0]) - start_x,
        max_abs_pitch_deg=max_pitch,
        max_abs_roll_deg=max_roll,
        sim_time_s=sim_time,
        wall_time_s=wall,
        realtime_factor=sim_time / wall if wall > 0 else math.inf,
        events=[e.to_dict() for e in ctl.events],
        seed=seed,
        height_m=height_m,
    )
    walk_log = rows.log() if rows is not None else None
    if walk_log is not None:
        p = cfg.robot
        sole = (p.heel_back, p.sole_length - p.heel_back, 0.5 * p.sole_width)
        for k, v in zmp_metrics(walk_log, sole).items():
            setattr(result, k, v)
    return result, walk_log
