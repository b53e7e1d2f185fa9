"""A SQLite results store for sweeps: one row per finished run, keyed by what determines it.

Every :meth:`RunStore.put` is its own committed transaction (WAL journal,
``synchronous=FULL``), so a sweep killed between runs loses nothing that finished. Writing
the same key twice keeps the first row (``INSERT OR IGNORE``): rows are never duplicated.
The store is meant for the parent processes of sweeps; workers return their results to
their parent, which stores them.

The store defends itself:

* opening checks that the file is an eventwalk store of a known schema version (table
  ``meta``: ``format = eventwalk-runs``, ``schema_version``); a text file, a truncated or
  scrambled database or another schema is a :class:`StoreError` naming the file; a store
  of the first version (table ``runs`` alone) is upgraded in place;
* a row that does not parse, or whose ``fell``/``joint_limit`` is not a bool, is reported
  (``on_warning``), deleted and computed again;
* NaN and infinities are stored as JSON ``null`` (valid JSON, so SQLite's
  ``json_extract`` reads every row) with their places in the column ``nonfinite``, and read
  back as they were;
* a locked database is waited for (busy timeout, then retries) so a computed run is never
  lost to a lock;
* :meth:`RunStore.claim` lets concurrent sweeps share the work: a key is claimed before it
  is computed; a claim of a dead process (same host, its pid gone) or older than
  :data:`CLAIM_TTL_S` is stale and taken over.

A key is built by :func:`run_key` from everything that determines a run: the mode, the
height, the terrain digest, the config digest, the seed, the package version and the
versions of MuJoCo, numpy and scipy.
"""

from __future__ import annotations

import os
import socket
import sqlite3
import time
import uuid
from collections.abc import Callable, Iterator, Mapping
from contextlib import contextmanager
from functools import cache
from importlib import metadata
from pathlib import Path
from typing import Any, Literal

import eventwalk
from eventwalk.closing import Closing
from eventwalk.config import ConfigError
from eventwalk.experiments.result_json import (
    decode_result,
    encode_result,
    opt_bool,
    opt_float,
)

FORMAT = "eventwalk-runs"
SCHEMA_VERSION = 2
"""Version 1: table ``runs`` only. Version 2: ``meta``, ``claims``, ``runs.nonfinite``."""
CLAIM_TTL_S = 3600.0
"""A claim older than this is stale whatever its process (another host's crashed sweep)."""
BUSY_TIMEOUT_S = 5.0
LOCK_NOTICE_S = 30.0
_SQLITE_MAGIC = b"SQLite format 3\x00"
_RUN_COLUMNS = ("key", "result", "height_m", "fell", "joint_limit", "failure_joint",
                "max_abs_pitch_deg", "wall_time_s", "created_at")
_SCHEMA = """
CREATE TABLE IF NOT EXISTS meta (name TEXT PRIMARY KEY NOT NULL, value TEXT NOT NULL);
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
);
CREATE TABLE IF NOT EXISTS claims (
    key TEXT PRIMARY KEY NOT NULL, owner TEXT NOT NULL, host TEXT NOT NULL,
    pid INTEGER NOT NULL, claimed_at REAL NOT NULL
);
"""
ClaimStatus = Literal["done", "mine", "taken"]


class StoreError(ConfigError):
    """The file is not a usable eventwalk results store (one line naming it)."""


@cache
def library_versions() -> str:
    """``mujoco=X,numpy=Y,scipy=Z``: the libraries whose versions change a run's numbers."""
    parts = []
    for name in ("mujoco", "numpy", "scipy"):
        try:
            parts.append(f"{name}={metadata.version(name)}")
        except metadata.PackageNotFoundError:
            parts.append(f"{name}=none")
    return ",".join(parts)


def run_key(
    mode: str,
    height_m: float,
    terrain_digest: str,
    config_digest: str,
    seed: int = 0,
    version: str | None = None,
    libraries: str | None = None,
) -> str:
    """The store key of one run; the height is written with 6 decimals (1 um)."""
    v = eventwalk.__version__ if version is None else version
    libs = library_versions() if libraries is None else libraries
    return (
        f"eventwalk={v}|mode={mode}|height_m={height_m:.6f}|terrain={terrain_digest}"
        f"|config={config_digest}|seed={seed}|{libs}"
    )


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


class RunStore(Closing):
    """Finished runs in a SQLite file (created with its parent directory if missing).

    ``on_warning`` receives one line per problem worked around (a bad row deleted for
    recomputation, a lock waited for); ``lock_wait_s`` bounds the wait for a lock
    (``None``: wait as long as it takes).
    """

    def __init__(
        self,
        path: str | Path,
        *,
        on_warning: Callable[[str], None] | None = None,
        lock_wait_s: float | None = None,
    ) -> None:
        self.path = Path(path)
        self.on_warning = on_warning
        self.lock_wait_s = lock_wait_s
        self.owner = uuid.uuid4().hex
        self.host = socket.gethostname()
        memory = str(path) == ":memory:"
        if not memory:
            self._check_file()
            self.path.parent.mkdir(parents=True, exist_ok=True)
        # autocommit mode: every statement is its own committed transaction
        self._db = sqlite3.connect(str(path), timeout=BUSY_TIMEOUT_S, isolation_level=None)
        try:
            self._retry(self._open_schema)
        except sqlite3.DatabaseError as e:
            self._db.close()
            raise StoreError(f"{self.path}: not an eventwalk results store ({e})") from None
        except StoreError:
            self._db.close()
            raise

    # -- opening ----------------------------------------------------------------------

    def _check_file(self) -> None:
        p = self.path
        if not p.exists():
            return
        if not p.is_file():
            raise StoreError(f"{p}: not a regular file, expected an eventwalk results store")
        with open(p, "rb") as f:
            head = f.read(len(_SQLITE_MAGIC))
        if head and head != _SQLITE_MAGIC:
            raise StoreError(f"{p}: not an eventwalk results store (not an SQLite database)")

    def _open_schema(self) -> None:
        db = self._db
        if db.execute("PRAGMA quick_check").fetchone()[0] != "ok":
            raise StoreError(f"{self.path}: damaged database (PRAGMA quick_check failed)")
        tables = {r[0] for r in db.execute("SELECT name FROM sqlite_master WHERE type='table'")}
        if tables and "meta" not in tables:
            self._check_version1(tables)
        elif "meta" in tables:
            meta = dict(db.execute("SELECT name, value FROM meta").fetchall())
            if meta.get("format") != FORMAT:
                raise StoreError(f"{self.path}: not an eventwalk results store (format "
                                 f"{meta.get('format')!r}, expected {FORMAT!r})")
            version = meta.get("schema_version")
            if version != str(SCHEMA_VERSION):
                raise StoreError(f"{self.path}: eventwalk store of schema version {version}, "
                                 f"this eventwalk reads version {SCHEMA_VERSION}")
        db.execute("PRAGMA journal_mode=WAL")
        db.execute("PRAGMA synchronous=FULL")
        with self._immediate():
            for stmt in _SCHEMA.split(";"):
                if stmt.strip():
                    db.execute(stmt)
            cols = [r[1] for r in db.execute("PRAGMA table_info(runs)")]
            if "nonfinite" not in cols:
                db.execute("ALTER TABLE runs ADD COLUMN nonfinite TEXT")
            db.execute("INSERT OR IGNORE INTO meta VALUES ('format', ?)", (FORMAT,))
            db.execute("INSERT OR IGNORE INTO meta VALUES ('schema_version', ?)",
                       (str(SCHEMA_VERSION),))

    def _check_version1(self, tables: set[str]) -> None:
        cols = tuple(r[1] for r in self._db.execute("PRAGMA table_info(runs)"))
        if tables != {"runs"} or cols != _RUN_COLUMNS:
            raise StoreError(f"{self.path}: not an eventwalk results store (tables "
                             f"{', '.join(sorted(tables))})")

    # -- locks ------------------------------------------------------------------------

    def _retry(self, fn: Callable[[], Any]) -> Any:
        """``fn()``, retried while the database is locked by another process."""
        t0 = last_notice = time.monotonic()
        delay = 0.05
        while True:
            try:
                return fn()
            except sqlite3.OperationalError as e:
                text = str(e)
                if "locked" not in text and "busy" not in text:
                    raise
                now = time.monotonic()
                if self.lock_wait_s is not None and now - t0 > self.lock_wait_s:
                    raise StoreError(f"{self.path}: locked by another process for "
                                     f"{now - t0:.0f} s") from None
                if now - last_notice > LOCK_NOTICE_S:
                    last_notice = now
                    self._warn(f"store {self.path} is locked by another process; waiting "
                               f"({now - t0:.0f} s so far)")
                time.sleep(delay)
                delay = min(1.0, delay * 2)

    @contextmanager
    def _immediate(self) -> Iterator[None]:
        """A write transaction; rolled back on any exception (Ctrl-C included) unless it
        has already committed (an interrupt right after ``COMMIT`` keeps the row)."""
        self._db.execute("BEGIN IMMEDIATE")
        try:
            yield
            self._db.execute("COMMIT")
        except BaseException:
            if self._db.in_transaction:
                self._db.execute("ROLLBACK")
            raise

    def _warn(self, text: str) -> None:
        if self.on_warning is not None:
            self.on_warning(text)

    # -- rows -------------------------------------------------------------------------

    def _valid_row(self, key: str) -> dict[str, Any] | None:
        row = self._db.execute(
            "SELECT result, nonfinite FROM runs WHERE key = ?", (key,)).fetchone()
        if row is None:
            return None
        try:
            return decode_result(row[0], row[1])
        except (ValueError, TypeError, KeyError, IndexError) as e:
            self._db.execute("DELETE FROM runs WHERE key = ?", (key,))
            self._warn(f"store {self.path}: the row of {key} is not a valid result "
                       f"({' '.join(str(e).split())}); it is computed again")
            return None

    def get(self, key: str) -> dict[str, Any] | None:
        """The stored result of ``key``, or ``None`` (also for a bad row, now deleted)."""
        result: dict[str, Any] | None = self._retry(lambda: self._valid_row(key))
        return result

    def put(self, key: str, result: Mapping[str, Any]) -> bool:
        """Store ``result`` under ``key`` (committed at once, releasing this store's claim
        on it); ``False`` if already there."""
        text, nonfinite = encode_result(result)
        values = (
            key, text, opt_float(result.get("height_m")), opt_bool(result.get("fell")),
            opt_bool(result.get("joint_limit")),
            None if result.get("failure_joint") is None else str(result["failure_joint"]),
            opt_float(result.get("max_abs_pitch_deg")), opt_float(result.get("wall_time_s")),
            nonfinite,
        )

        def write() -> bool:
            with self._immediate():
                cur = self._db.execute(
                    "INSERT OR IGNORE INTO runs (key, result, height_m, fell, joint_limit,"
                    " failure_joint, max_abs_pitch_deg, wall_time_s, nonfinite)"
                    " VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)", values)
                self._db.execute("DELETE FROM claims WHERE key = ? AND owner = ?",
                                 (key, self.owner))
            return cur.rowcount == 1

        done: bool = self._retry(write)
        return done

    # -- claims -----------------------------------------------------------------------

    def _stale(self, host: str, pid: int, claimed_at: float) -> bool:
        if time.time() - claimed_at > CLAIM_TTL_S:
            return True
        return host == self.host and pid != os.getpid() and not _pid_alive(pid)

    def claim(self, key: str) -> tuple[ClaimStatus, dict[str, Any] | None]:
        """``('done', result)`` if ``key`` is stored, ``('mine', None)`` if this store now
        holds its claim (compute it, then :meth:`put`), ``('taken', None)`` if a live sweep
        elsewhere claimed it."""

        def attempt() -> tuple[ClaimStatus, dict[str, Any] | None]:
            db = self._db
            with self._immediate():
                got = self._valid_row(key)
                status: ClaimStatus
                if got is not None:
                    status = "done"
                else:
                    row = db.execute("SELECT owner, host, pid, claimed_at FROM claims "
                                     "WHERE key = ?", (key,)).fetchone()
                    if row is not None and row[0] != self.owner and not self._stale(*row[1:]):
                        status = "taken"
                    else:
                        db.execute("INSERT OR REPLACE INTO claims VALUES (?, ?, ?, ?, ?)",
                                   (key, self.owner, self.host, os.getpid(), time.time()))
                        status = "mine"
            return status, got

        out: tuple[ClaimStatus, dict[str, Any] | None] = self._retry(attempt)
        return out

    def release(self, keys: list[str] | None = None) -> None:
        """Drop this store's claims on ``keys`` (``None``: all of them)."""
        if keys is None:
            self._retry(lambda: self._db.execute(
                "DELETE FROM claims WHERE owner = ?", (self.owner,)))
            return
        rows = [(k, self.owner) for k in keys]
        self._retry(lambda: self._db.executemany(
            "DELETE FROM claims WHERE key = ? AND owner = ?", rows))

    # -- the rest ---------------------------------------------------------------------

    def keys(self) -> list[str]:
        """All stored keys, in insertion order."""
        rows = self._retry(lambda: self._db.execute(
            "SELECT key FROM runs ORDER BY rowid").fetchall())
        return [r[0] for r in rows]

    def __contains__(self, key: object) -> bool:
        if not isinstance(key, str):
            return False
        return self.get(key) is not None

    def __len__(self) -> int:
        return int(self._retry(lambda: self._db.execute(
            "SELECT COUNT(*) FROM runs").fetchone()[0]))

    def __iter__(self) -> Iterator[str]:
        return iter(self.keys())

    def close(self) -> None:
        try:
            self.release()
        except sqlite3.Error:
            pass
        finally:
            self._db.close()
