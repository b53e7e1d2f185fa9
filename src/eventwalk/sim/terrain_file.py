"""Terrain files (TOML) and the command line's ``--terrain`` value.

Terrain files (TOML, see :func:`load_toml`)::

    name = "steps"              # optional, the file's stem otherwise
    [[box]]
    min = [-1.0, -0.6, 0.0]     # one corner [m]
    max = [1.05, 0.6, 0.05]     # the opposite corner [m]
    friction = 1.0              # optional, in (0, 5]
    yaw_deg = 0.0               # optional, in (-90, 90]: the box turned about its centre

An optional ``[course]`` table carries a benchmark course's gait and nuisances
(:mod:`eventwalk.sim.course_table`); :func:`to_toml` writes a terrain with it.

The file is a regular file of at most 1 MB (a FIFO or a device is refused at once), and no
box may rise into the robot's start pose or float under it (:func:`check_start_pose`).

:func:`parse_terrain` reads ``--terrain``: ``flat``, ``platform``, ``obstacle``
(:mod:`eventwalk.sim.terrain`) or a file.
"""

from __future__ import annotations

import json
import math
import re
import tomllib
from pathlib import Path

from eventwalk.config import ConfigError
from eventwalk.paths import read_bounded
from eventwalk.sim.course_table import parse_course_table
from eventwalk.sim.terrain import (
    MAX_BOX_SIZE,
    Terrain,
    TerrainError,
    check_start_pose,
    flat,
    obstacle,
    platform,
)
from eventwalk.sim.terrain_types import Box

CLI_MAX_HEIGHT = 0.3
"""Largest platform height accepted by :func:`parse_terrain` (``--height``) [m]."""
MAX_FRICTION = 5.0
"""Largest friction coefficient accepted from a terrain file."""

MAX_TERRAIN_FILE_BYTES = 1_000_000

_TOP_KEYS = ("box", "name", "course")
_BOX_KEYS = ("min", "max", "friction", "yaw_deg")
_AXES = "xyz"


_LINE_RE = re.compile(r"\(at line (\d+), column (\d+)\)")


def _is_number(v: object) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _parse_box(where: str, raw: object) -> Box:
    if not isinstance(raw, dict):
        raise TerrainError(f"{where}: must be a table with keys {', '.join(_BOX_KEYS)}")
    for key in raw:
        if key not in _BOX_KEYS:
            raise TerrainError(f"{where}: unknown key {key!r} (allowed: {', '.join(_BOX_KEYS)})")
    corners: dict[str, tuple[float, float, float]] = {}
    for key in ("min", "max"):
        if key not in raw:
            raise TerrainError(f"{where}: missing {key!r} (a list of 3 numbers)")
        value = raw[key]
        if not isinstance(value, list) or len(value) != 3:
            raise TerrainError(f"{where}: {key!r} must be a list of 3 numbers, got {value!r}")
        for i, v in enumerate(value):
            if not _is_number(v):
                raise TerrainError(
                    f"{where}: {key!r}[{i}] ({_AXES[i]}) must be a number, got {v!r}"
                )
            if not math.isfinite(v):
                raise TerrainError(f"{where}: {key!r}[{i}] ({_AXES[i]}) must be finite, got {v!r}")
        corners[key] = (float(value[0]), float(value[1]), float(value[2]))
    lo, hi = corners["min"], corners["max"]
    for i, axis in enumerate(_AXES):
        if not lo[i] < hi[i]:
            raise TerrainError(
                f"{where}: min {axis} ({lo[i]:g}) must be below max {axis} ({hi[i]:g})"
            )
        if hi[i] - lo[i] > MAX_BOX_SIZE:
            raise TerrainError(
                f"{where}: size in {axis} ({hi[i] - lo[i]:g} m) is larger than {MAX_BOX_SIZE:g} m"
            )
        if max(abs(lo[i]), abs(hi[i])) > 10 * MAX_BOX_SIZE:
            raise TerrainError(
                f"{where}: {axis} extent [{lo[i]:g}, {hi[i]:g}] lies more than "
                f"{10 * MAX_BOX_SIZE:g} m from the origin"
            )
    if lo[2] < 0.0:
        raise TerrainError(f"{where}: min z ({lo[2]:g}) is below the ground plane z = 0")
    friction = raw.get("friction", 1.0)
    if not _is_number(friction):
        raise TerrainError(f"{where}: 'friction' must be a number, got {friction!r}")
    if not (math.isfinite(friction) and 0.0 < friction <= MAX_FRICTION):
        raise TerrainError(
            f"{where}: 'friction' = {friction!r} is out of range (0, {MAX_FRICTION:g}]"
        )
    yaw = raw.get("yaw_deg", 0.0)
    if not _is_number(yaw):
        raise TerrainError(f"{where}: 'yaw_deg' must be a number, got {yaw!r}")
    if not (math.isfinite(yaw) and -90.0 < yaw <= 90.0):
        raise TerrainError(f"{where}: 'yaw_deg' = {yaw!r} is out of range (-90, 90]")
    return Box(lo, hi, float(friction), float(yaw))


def load_toml(path: str | Path) -> Terrain:
    """Read a terrain file (format in the module docstring); :class:`TerrainError` if bad."""
    p = Path(path)
    head = f"terrain file {p}"
    try:
        data = read_bounded("terrain file", p, MAX_TERRAIN_FILE_BYTES)
    except ConfigError as e:
        raise TerrainError(str(e)) from None
    except OSError as e:
        raise TerrainError(f"{head}: cannot read: {e.strerror or e}") from None
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise TerrainError(f"{head}: not UTF-8 text (byte {e.start})") from None
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        msg = str(e)
        m = _LINE_RE.search(msg)
        if m:
            detail = _LINE_RE.sub("", msg).strip()
            raise TerrainError(
                f"{head}: TOML syntax error at line {m.group(1)}, column {m.group(2)}: {detail}"
            ) from None
        if "(at end of document)" in msg:
            detail = msg.replace("(at end of document)", "").strip()
            last = max(1, len(text.splitlines()))
            raise TerrainError(
                f"{head}: TOML syntax error at line {last} (end of file): {detail}"
            ) from None
        raise TerrainError(f"{head}: TOML syntax error: {msg}") from None
    for key in doc:
        if key not in _TOP_KEYS:
            raise TerrainError(
                f"{head}: unknown top-level key {key!r} (allowed: {', '.join(_TOP_KEYS)})"
            )
    name = doc.get("name", p.stem)
    if not isinstance(name, str) or not name:
        raise TerrainError(f"{head}: 'name' must be a non-empty string, got {name!r}")
    raw_boxes = doc.get("box")
    if raw_boxes is None:
        raise TerrainError(f"{head}: no boxes (add at least one [[box]] table)")
    if not isinstance(raw_boxes, list):
        raise TerrainError(f"{head}: 'box' must be an array of tables ([[box]]), got {raw_boxes!r}")
    if not raw_boxes:
        raise TerrainError(f"{head}: no boxes (add at least one [[box]] table)")
    boxes = tuple(_parse_box(f"{head}: box {i}", b) for i, b in enumerate(raw_boxes, start=1))
    check_start_pose(boxes, head)
    course = None
    if "course" in doc:
        try:
            course = parse_course_table(f"{head}: [course]", doc["course"])
        except ConfigError as e:
            raise TerrainError(str(e)) from None
    return Terrain(name, boxes, course)


def to_toml(terrain: Terrain) -> str:
    """``terrain`` as terrain-file text (:func:`load_toml` reads it back to equal boxes)."""
    out = [f"name = {json.dumps(terrain.name)}", ""]
    if terrain.course is not None:
        out += [terrain.course.to_toml()]
    for b in terrain.boxes:
        out += [
            "[[box]]",
            f"min = [{', '.join(repr(float(v)) for v in b.min)}]",
            f"max = [{', '.join(repr(float(v)) for v in b.max)}]",
            f"friction = {float(b.friction)!r}",
            *([f"yaw_deg = {b.yaw_deg!r}"] if b.yaw_deg else []),
            "",
        ]
    return "\n".join(out)


def parse_terrain(spec: str, height: float | None = None) -> Terrain:
    """The CLI's ``--terrain`` value: ``flat``, ``platform``, ``obstacle`` or a ``.toml`` path.

    ``platform`` and ``obstacle`` need ``height`` (``--height``, in [0, 0.3] m). ``flat``
    and a terrain file take no height (``None`` or 0).
    """
    kind = spec.strip()
    if kind in ("platform", "obstacle"):
        if height is None:
            raise TerrainError(
                f"--terrain {kind} needs --height (the platform height in metres, "
                f"in [0, {CLI_MAX_HEIGHT:g}])"
            )
        if isinstance(height, bool) or not isinstance(height, (int, float)):
            raise TerrainError(f"--height must be a number in metres, got {height!r}")
        if not (math.isfinite(height) and 0.0 <= height <= CLI_MAX_HEIGHT):
            raise TerrainError(
                f"--height = {height!r} is out of range [0, {CLI_MAX_HEIGHT:g}] (metres)"
            )
        return platform(height) if kind == "platform" else obstacle(height)
    is_file = kind.lower().endswith(".toml")
    if kind == "flat" or is_file:
        if height is not None and height != 0:
            raise TerrainError(f"--height applies to --terrain platform or obstacle, not {kind!r}")
        return flat() if kind == "flat" else load_toml(kind)
    raise TerrainError(
        f"unknown terrain {spec!r}: expected flat, platform, obstacle or a .toml file"
    )
