"""A walk as a Rerun recording: ``walk --rerun PATH.rrd`` and ``--rerun-spawn`` (optional
extra ``eventwalk[rerun]``).

Everything is on one timeline, ``sim_time`` (simulated seconds):

* ``world/robot/<body>/<geom>``: the robot's bodies in 3-D, drawn from the MuJoCo model's
  geoms (boxes, capsules, cylinders, spheres, in their colours); each body's world pose
  (``xpos``, ``xquat``) at ``rate_hz`` (:data:`RATE_HZ`, 50 Hz).
* ``world/terrain``: the ground and the terrain boxes (the model's world-body geoms).
* ``world/footholds/planned``: the soles at the planned footholds (the blind plan for flat
  ground); ``world/footholds/touchdown``: where each swing foot touched down, labelled with
  the event's kind (``nominal``, ``early``, ``late``).
* ``world/zmp/{reference,measured}``, ``world/cog/{reference,estimate,true}``: the whole
  trajectories as lines, and the current point at each frame.
* ``series/...``: every column of the per-cycle log
  (:mod:`~eventwalk.experiments.walk_log`) as a time series at 1 kHz, grouped into plots
  by :mod:`~eventwalk.experiments.rerun_layout` (``series/zmp``, ``series/cog``,
  ``series/force``, ``series/joints/<joint>`` with ``q_des`` and ``q``, ``series/torque``);
  ``events/touchdown``: one text line per touchdown, ``events/phase`` at each phase change.

The recorder is a per-cycle observer of :func:`~eventwalk.experiments.walk.run_walk`; the
body poses are buffered and, with the time series, sent in columns by :meth:`finish`
(``send_columns``), so recording costs the loop little. Rerun's API changes between minor
versions: the extra pins one (``pyproject.toml``).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import mujoco
import numpy as np

from eventwalk.closing import Closing
from eventwalk.config import GaitConfig
from eventwalk.experiments.rerun_layout import blueprint, series_groups
from eventwalk.experiments.walk_log import PHASES, WalkLog
from eventwalk.planning.footsteps import Footstep, plan_straight
from eventwalk.records import FloatArray
from eventwalk.robot.params import RobotParams

if TYPE_CHECKING:
    from eventwalk.sim.simulator import Simulator

RATE_HZ = 50.0
"""Frames of the 3-D scene per simulated second."""
TIMELINE = "sim_time"
INSTALL_HINT = "pip install 'eventwalk[rerun]'"
_G = mujoco.mjtGeom
_PALETTE = {
    "reference": (20, 20, 20), "measured": (120, 120, 120), "estimate": (150, 150, 40),
    "true": (40, 160, 60), "planned": (70, 120, 220), "touchdown": (230, 80, 40),
}  # fmt: skip


class RerunUnavailable(RuntimeError):
    """rerun-sdk is not installed (one-line message with the fix)."""


def import_rerun() -> Any:
    """The ``rerun`` module, or :class:`RerunUnavailable` naming the extra to install."""
    try:
        import rerun
    except ImportError as e:
        raise RerunUnavailable(f"rerun-sdk is not installed ({e}); {INSTALL_HINT}") from None
    return rerun


def _xyzw(wxyz: FloatArray) -> FloatArray:
    """MuJoCo's ``(w, x, y, z)`` quaternions (last axis) as Rerun's ``(x, y, z, w)``."""
    return np.concatenate([wxyz[..., 1:], wxyz[..., :1]], axis=-1)


def _rgb(rgba: FloatArray) -> tuple[int, int, int]:
    r, g, b = (int(round(255 * float(c))) for c in rgba[:3])
    return r, g, b


def _geom_shape(rr: Any, model: mujoco.MjModel, g: int) -> Any | None:
    """The Rerun archetype of geom ``g`` in its own frame (``None``: not drawn)."""
    size, color = model.geom_size[g], _rgb(model.geom_rgba[g])
    kind = model.geom_type[g]
    if kind == _G.mjGEOM_BOX:
        return rr.Boxes3D(half_sizes=[size], colors=[color], fill_mode="solid")
    if kind == _G.mjGEOM_CAPSULE:  # MuJoCo: centred on z; Rerun: from 0 to length on z
        return rr.Capsules3D(lengths=[2 * size[1]], radii=[size[0]], colors=[color],
                             translations=[(0.0, 0.0, -size[1])], fill_mode="solid")
    if kind == _G.mjGEOM_CYLINDER:
        return rr.Cylinders3D(lengths=[2 * size[1]], radii=[size[0]], colors=[color],
                              fill_mode="solid")
    if kind == _G.mjGEOM_SPHERE:
        return rr.Ellipsoids3D(radii=[size[0]], colors=[color], fill_mode="solid")
    return None


class RerunRecorder(Closing):
    """Records a walk for Rerun: call it with the simulator every cycle, then
    :meth:`finish` with the walk's log and events, then :meth:`close`.

    Args:
        model: the simulator's model (geoms and bodies).
        robot: the robot's parameters (the sole's size, for the footholds).
        footholds: the planned footholds (:func:`planned_footholds`).
        path: write an ``.rrd`` file here.
        spawn: start a Rerun viewer and stream to it.
        rate_hz: 3-D frames per simulated second.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        robot: RobotParams,
        footholds: Sequence[Footstep] = (),
        *,
        path: str | Path | None = None,
        spawn: bool = False,
        rate_hz: float = RATE_HZ,
    ) -> None:
        if path is None and not spawn:
            raise ValueError("RerunRecorder: give a path, spawn, or both")
        if not rate_hz > 0.0:
            raise ValueError("RerunRecorder: rate_hz must be positive")
        rr = self._rr = import_rerun()
        self.model = model
        self.robot = robot
        self.footholds = list(footholds)
        self.period = 1.0 / rate_hz
        self._next_t = 0.0
        self._times: list[float] = []
        self._poses: list[FloatArray] = []
        self._bodies = sorted({int(b) for b in model.geom_bodyid if b != 0})
        self._names = [model.body(b).name for b in self._bodies]
        rec = self._rec = rr.RecordingStream("eventwalk")
        if spawn:
            rec.spawn(connect=False)
            sinks = [rr.GrpcSink()] + ([rr.FileSink(str(path))] if path is not None else [])
            rec.set_sinks(*sinks)
        else:
            rec.save(str(path))
        rec.send_blueprint(blueprint())
        self._closed = False
        rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        self._log_robot_geoms()

    def _log_robot_geoms(self) -> None:
        rr, rec, m = self._rr, self._rec, self.model
        for g in range(m.ngeom):
            body = int(m.geom_bodyid[g])
            shape = _geom_shape(rr, m, g)
            if body == 0 or shape is None:
                continue
            path = f"world/robot/{m.body(body).name}/{m.geom(g).name or f'geom_{g}'}"
            pose = rr.Transform3D(translation=m.geom_pos[g], quaternion=_xyzw(m.geom_quat[g]))
            rec.log(path, pose, shape, static=True)

    def __call__(self, sim: Simulator) -> None:
        """Buffer the body poses when a frame is due (every control cycle)."""
        t = sim.time
        if t + 1e-9 < self._next_t:
            return
        d = sim.data
        b = self._bodies
        self._poses.append(np.concatenate([d.xpos[b], d.xquat[b]], axis=1))
        self._times.append(t)
        self._next_t = max(self._next_t + self.period, t + 0.5 * self.period)

    @property
    def frames(self) -> int:
        return len(self._times)

    def finish(self, log: WalkLog, events: Sequence[dict[str, Any]]) -> None:
        """Send the body motion, the terrain, footholds, ZMP/CoG and the log's series."""
        rr, rec = self._rr, self._rec
        if self._times:
            times = rr.TimeColumn(TIMELINE, duration=np.array(self._times))
            poses = np.stack(self._poses)  # (frames, bodies, 7)
            for i, name in enumerate(self._names):
                cols = rr.Transform3D.columns(
                    translation=poses[:, i, :3], quaternion=_xyzw(poses[:, i, 3:])
                )
                rec.send_columns(f"world/robot/{name}", indexes=[times], columns=cols)
        self._log_terrain(log)
        self._log_footholds(log, events)
        self._log_trajectories(log)
        self._log_series(log, events)

    def _log_terrain(self, log: WalkLog) -> None:
        rr, rec, m = self._rr, self._rec, self.model
        x = log.column("foot_left_x")
        x0, x1 = (float(np.nanmin(x)) - 1.0, float(np.nanmax(x)) + 1.0) if len(x) else (-1, 1)
        for g in range(m.ngeom):
            if int(m.geom_bodyid[g]) != 0:
                continue
            name = m.geom(g).name or f"geom_{g}"
            color = [_rgb(m.geom_rgba[g])]
            if m.geom_type[g] == _G.mjGEOM_PLANE:  # the ground: a thin slab under the walk
                box = rr.Boxes3D(centers=[(0.5 * (x0 + x1), 0.0, -0.005)],
                                 half_sizes=[(0.5 * (x1 - x0), 1.0, 0.005)], colors=color,
                                 fill_mode="solid")
            elif m.geom_type[g] == _G.mjGEOM_BOX:
                box = rr.Boxes3D(centers=[m.geom_pos[g]], half_sizes=[m.geom_size[g]],
                                 colors=[(190, 150, 110)], fill_mode="solid")
            else:
                continue
            rec.log(f"world/terrain/{name}", box, static=True)

    def _log_footholds(self, log: WalkLog, events: Sequence[dict[str, Any]]) -> None:
        rr, rec, p = self._rr, self._rec, self.robot
        if self.footholds:
            dx = 0.5 * p.sole_length - p.heel_back
            centers = [(f.pos[0] + dx, f.pos[1], f.pos[2] + 0.002) for f in self.footholds]
            rec.log("world/footholds/planned", rr.Boxes3D(
                centers=centers, half_sizes=[(0.5 * p.sole_length, 0.5 * p.sole_width, 0.002)],
                colors=[_PALETTE["planned"]], labels=[f"step {f.index}" for f in self.footholds],
                show_labels=False,
            ), static=True)  # fmt: skip
        t = log.column("t")
        side = {f.index: f.side for f in self.footholds}
        pts, labels = [], []
        for e in events:
            if int(e["step"]) not in side or len(t) == 0:
                continue
            i = min(int(np.searchsorted(t, float(e["t_s"]) - 1e-9)), len(t) - 1)
            foot = "left" if side[int(e["step"])] == "l" else "right"
            pts.append([log.column(f"foot_{foot}_{a}")[i] for a in "xyz"])
            labels.append(f"{e['step']}: {e['kind']}")
        if pts:
            rec.log("world/footholds/touchdown", rr.Points3D(
                pts, radii=0.02, colors=[_PALETTE["touchdown"]], labels=labels,
            ), static=True)  # fmt: skip

    def _trajectories(self, log: WalkLog) -> dict[str, FloatArray]:
        """World-space ZMP (on the supporting sole's height) and CoG paths, per cycle."""
        lc, rc = log.column("left_contact") > 0.5, log.column("right_contact") > 0.5
        zl, zr = log.column("foot_left_z"), log.column("foot_right_z")
        ground = np.where(lc & rc, 0.5 * (zl + zr), np.where(lc, zl, np.where(rc, zr,
                                                                           np.minimum(zl, zr))))

        def xyz(prefix: str, z: FloatArray | None = None) -> FloatArray:
            cz = log.column(f"{prefix}_z") if z is None else z
            return np.stack([log.column(f"{prefix}_x"), log.column(f"{prefix}_y"), cz], axis=1)

        return {
            "zmp/reference": xyz("zmp_ref", ground + 0.003),
            "zmp/measured": xyz("zmp", ground + 0.003),
            "cog/reference": xyz("cog_ref"), "cog/estimate": xyz("cog"),
            "cog/true": xyz("true_com"),
        }  # fmt: skip

    def _log_trajectories(self, log: WalkLog) -> None:
        rr, rec = self._rr, self._rec
        t = log.column("t")
        if len(t) == 0:
            return
        frames = np.unique(np.searchsorted(t, np.arange(t[0], t[-1], self.period)))
        times = rr.TimeColumn(TIMELINE, duration=t[frames])
        for name, xyz in self._trajectories(log).items():
            color = _PALETTE[name.split("/")[1]]
            ok = np.isfinite(xyz).all(axis=1)
            rec.log(f"world/{name}/path", rr.LineStrips3D([xyz[ok][::10]], radii=0.004,
                                                          colors=[color]), static=True)
            rec.log(f"world/{name}/now", rr.Points3D.from_fields(radii=0.015, colors=[color]),
                    static=True)
            rec.send_columns(f"world/{name}/now", indexes=[times],
                             columns=rr.Points3D.columns(positions=xyz[frames]))

    def _log_series(self, log: WalkLog, events: Sequence[dict[str, Any]]) -> None:
        rr, rec = self._rr, self._rec
        t = log.column("t")
        times = rr.TimeColumn(TIMELINE, duration=t)
        for entity, columns in series_groups().items():
            names = [c.removeprefix("tau_") if entity == "series/torque" else c
                     for c in columns]  # fmt: skip
            rec.log(entity, rr.SeriesLines(names=names), static=True)
            values = np.stack([log.column(c) for c in columns], axis=1)
            rec.send_columns(entity, indexes=[times],
                             columns=rr.Scalars.columns(scalars=values.reshape(-1)).partition(
                                 np.full(len(t), len(columns))))  # fmt: skip
        code = log.column("phase").astype(int)
        change = np.flatnonzero(np.diff(code, prepend=-1))
        rec.send_columns("events/phase", indexes=[rr.TimeColumn(TIMELINE, duration=t[change])],
                         columns=rr.TextLog.columns(text=[PHASES[c] for c in code[change]]))
        if events:
            rec.send_columns("events/touchdown", indexes=[rr.TimeColumn(
                TIMELINE, duration=[float(e["t_s"]) for e in events])],
                columns=rr.TextLog.columns(text=[
                    f"step {e['step']}: {e['kind']} touchdown (glide {e['glide_s']:.3f} s)"
                    for e in events]))  # fmt: skip

    def close(self) -> None:
        """Flush and close the file or the viewer connection (idempotent)."""
        if self._closed:
            return
        self._closed = True
        self._rec.flush(timeout_sec=10.0)
        self._rec.disconnect()


def planned_footholds(gait: GaitConfig, ground_z: float) -> list[Footstep]:
    """The footholds the controller plans (blind: flat ground at the start height)."""
    half = 0.5 * gait.step_width
    return plan_straight(gait, (0.0, half, ground_z), (0.0, -half, ground_z))
