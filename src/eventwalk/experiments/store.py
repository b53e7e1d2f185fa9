"""A SQLite results store for sweeps: one row per finished run, keyed by what determines it.

Every :meth:`RunStore.put` is its own committed transaction (WAL journal,
``synchronous=FULL``), so a sweep killed between runs loses nothing that finished. Writing
the same key twice keeps the first row (``INSERT OR IGNORE``): rows are never duplicated.
The store is meant for the parent process of a sweep only; workers return their results
to the parent, which stores them.

A key is built by :func:`run_key` from everything that determines a run: the mode, the
height, the terrain digest, the config digest, the seed and the package version.
"""

from __future__ import annotations

import json
import math
import sqlite3
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any

import eventwalk
from eventwalk.closing import Closing

_SCHEMA = """
CREATE TABLE IF NOT EXISTS runs (
    key               TEXT PRIMARY KEY NOT NULL,
    result            TEXT NOT NULL,
    height_m          REAL,
    fell              INTEGER,
    joint_limit       INTEGER,
    failure_joint     TEXT,
    max_abs_pitch_deg REAL,
    wall_time_s       REAL,
    created_at        TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
)
"""


def run_key(
    mode: str,
    height_m: float,
    terrain_digest: str,
    config_digest: str,
    seed: int = 0,
    version: str | None = None,
) -> str:
    """The store key of one run; the height is written with 6 decimals (1 um)."""
    v = eventwalk.__version__ if version is None else version
    return (
        f"eventwalk={v}|mode={mode}|height_m={height_m:.6f}|terrain={terrain_digest}"
        f"|config={config_digest}|seed={seed}"
    )


def _json_default(obj: Any) -> Any:
    # numpy scalars and arrays, without importing numpy here
    if hasattr(obj, "tolist"):
        return obj.tolist()
    if hasattr(obj, "item"):
        return obj.item()
    if isinstance(obj, (set, frozenset)):
        return list(obj)
    if isinstance(obj, Path):
        return str(obj)
    raise TypeError(f"result value of type {type(obj).__name__} is not JSON serialisable")


def _opt_float(v: Any) -> float | None:
    if v is None or isinstance(v, bool):
        return None
    try:
        f = float(v)
    except (TypeError, ValueError):
        return None
    return f if math.isfinite(f) else None


def _opt_bool(v: Any) -> int | None:
    return None if v is None else int(bool(v))


class RunStore(Closing):
    """Finished runs in a SQLite file (created with its parent directory if missing)."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        if str(path) != ":memory:":
            self.path.parent.mkdir(parents=True, exist_ok=True)
        # autocommit mode: every statement is its own committed transaction
        self._db = sqlite3.connect(str(path), timeout=30.0, isolation_level=None)
        self._db.execute("PRAGMA journal_mode=WAL")
        self._db.execute("PRAGMA synchronous=FULL")
        self._db.execute(_SCHEMA)

    def get(self, key: str) -> dict[str, Any] | None:
        """The stored result of ``key``, or ``None``."""
        row = self._db.execute("SELECT result FROM runs WHERE key = ?", (key,)).fetchone()
        if row is None:
            return None
        result: dict[str, Any] = json.loads(row[0])
        return result

    def put(self, key: str, result: Mapping[str, Any]) -> bool:
        """Store ``result`` under ``key`` (committed at once); ``False`` if already there."""
        text = json.dumps(dict(result), sort_keys=True, default=_json_default)
        cur = self._db.execute(
            "INSERT OR IGNORE INTO runs (key, result, height_m, fell, joint_limit,"
            " failure_joint, max_abs_pitch_deg, wall_time_s) VALUES (?, ?, ?, ?, ?, ?, ?, ?)",
            (
                key,
                text,
                _opt_float(result.get("height_m")),
                _opt_bool(result.get("fell")),
                _opt_bool(result.get("joint_limit")),
                None if result.get("failure_joint") is None else str(result["failure_joint"]),
                _opt_float(result.get("max_abs_pitch_deg")),
                _opt_float(result.get("wall_time_s")),
            ),
        )
        return cur.rowcount == 1

    def keys(self) -> list[str]:
        """All stored keys, in insertion order."""
        return [r[0] for r in self._db.execute("SELECT key FROM runs ORDER BY rowid")]

    def __contains__(self, key: object) -> bool:
        if not isinstance(key, str):
            return False
        row = self._db.execute("SELECT 1 FROM runs WHERE key = ?", (key,)).fetchone()
        return row is not None

    def __len__(self) -> int:
        return int(self._db.execute("SELECT COUNT(*) FROM runs").fetchone()[0])

    def __iter__(self) -> Iterator[str]:
        return iter(self.keys())

    def close(self) -> None:
        self._db.close()
