from __future__ import annotations

import json
import math
import socket
import sqlite3
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import eventwalk
from eventwalk.experiments.store import RunStore, StoreError, run_key

RESULT = {
    "height_m": 0.034,
    "fell": False,
    "joint_limit": True,
    "failure_joint": "r_knee",
    "max_abs_pitch_deg": 4.5,
    "wall_time_s": 12.5,
    "extra": {"trace": [1.0, 2.0]},
}


def test_put_get_roundtrip_and_columns(tmp_path: Path) -> None:
    db = tmp_path / "sub" / "runs.sqlite"
    with RunStore(db) as store:
        assert store.get("a") is None
        assert store.put("a", RESULT) is True
        assert store.get("a") == RESULT
    with sqlite3.connect(db) as con:
        row = con.execute(
            "SELECT height_m, fell, joint_limit, failure_joint, max_abs_pitch_deg, wall_time_s,"
            " result FROM runs WHERE key = 'a'"
        ).fetchone()
    assert row[:6] == (0.034, 0, 1, "r_knee", 4.5, 12.5)
    assert json.loads(row[6]) == RESULT


def test_put_is_idempotent(tmp_path: Path) -> None:
    with RunStore(tmp_path / "runs.sqlite") as store:
        store.put("a", RESULT)
        assert store.put("a", {**RESULT, "fell": True}) is False
        store.put("b", RESULT)
        store.put("a", RESULT)
        assert store.keys() == ["a", "b"]
        assert len(store) == 2
        assert store.get("a") == RESULT  # the first result is kept
        assert "a" in store and "c" not in store


def test_put_is_committed_at_once_and_persists(tmp_path: Path) -> None:
    db = tmp_path / "runs.sqlite"
    store = RunStore(db)
    store.put("a", RESULT)
    # another connection sees it before the store is closed
    with sqlite3.connect(db) as con:
        assert con.execute("SELECT key FROM runs").fetchall() == [("a",)]
        assert con.execute("PRAGMA journal_mode").fetchone()[0] == "wal"
    store.close()
    with RunStore(db) as again:
        assert again.get("a") == RESULT


def test_numpy_values_are_stored(tmp_path: Path) -> None:
    result = {
        "fell": np.bool_(True),
        "joint_limit": False,
        "max_abs_pitch_deg": np.float64(3.5),
        "trace": np.array([1.0, 2.0]),
    }
    with RunStore(tmp_path / "runs.sqlite") as store:
        store.put("k", result)
        assert store.get("k") == {
            "fell": True,
            "joint_limit": False,
            "max_abs_pitch_deg": 3.5,
            "trace": [1.0, 2.0],
        }


def test_unserialisable_result_is_rejected(tmp_path: Path) -> None:
    with RunStore(tmp_path / "runs.sqlite") as store:
        with pytest.raises(TypeError, match="not JSON serialisable"):
            store.put("k", {"fell": False, "joint_limit": False, "obj": object()})
        assert len(store) == 0


def test_run_key_names_everything_that_determines_a_run() -> None:
    base = run_key("normal", 0.034, "t1", "c1")
    assert eventwalk.__version__ in base
    assert "0.034000" in base
    assert run_key("normal", 0.034 + 1e-12, "t1", "c1") == base
    others = [
        run_key("impact", 0.034, "t1", "c1"),
        run_key("normal", 0.035, "t1", "c1"),
        run_key("normal", 0.034, "t2", "c1"),
        run_key("normal", 0.034, "t1", "c2"),
        run_key("normal", 0.034, "t1", "c1", seed=1),
        run_key("normal", 0.034, "t1", "c1", version="9.9.9"),
    ]
    assert len({base, *others}) == 7


# -- a store that defends itself ------------------------------------------------------------

OK = {"fell": False, "joint_limit": False, "max_abs_pitch_deg": 1.0}


def _raw_put(db: Path, key: str, text: str, nonfinite: str | None = None) -> None:
    with sqlite3.connect(db) as con:
        con.execute("INSERT INTO runs (key, result, nonfinite) VALUES (?, ?, ?)",
                    (key, text, nonfinite))


BAD_ROWS = [
    ("{not json", None, "is not a valid result"),
    ("[]", None, "not a JSON object"),
    ('"fell"', None, "not a JSON object"),
    ('{"joint_limit": false}', None, "'fell' is None, not a bool"),
    ('{"fell": null, "joint_limit": false}', None, "'fell' is None, not a bool"),
    ('{"fell": "yes", "joint_limit": false}', None, "'fell' is 'yes', not a bool"),
    ('{"fell": 0, "joint_limit": false}', None, "'fell' is 0, not a bool"),
    ('{"fell": false}', None, "'joint_limit' is None, not a bool"),
    ('{"fell": false, "joint_limit": false, "a": [1]}', "garbage", "is not a valid result"),
    ('{"fell": false, "joint_limit": false, "a": [1]}', '[[["a", 5], "nan"]]',
     "is not a valid result"),
    ('{"fell": false, "joint_limit": false}', '[[["b", "c"], "nan"]]', "is not a valid result"),
]


@pytest.mark.parametrize(("text", "nonfinite", "needle"), BAD_ROWS)
def test_a_bad_row_is_reported_and_computed_again(
    tmp_path: Path, text: str, nonfinite: str | None, needle: str
) -> None:
    from sweep_fakes import fake_run

    from eventwalk.experiments.sweep import sweep_heights

    db = tmp_path / "runs.sqlite"
    RunStore(db).close()
    key_fn = "k|{}|{:.6f}".format
    _raw_put(db, key_fn("normal", 0.001), text, nonfinite)
    warnings: list[str] = []
    with RunStore(db, on_warning=warnings.append) as store:
        res = sweep_heights(fake_run, "normal", 0.0, 0.001, 0.002, store=store, key_fn=key_fn)
        assert res.n_computed == 3 and res.n_cached == 0  # the bad row was computed again
        assert len(warnings) == 1 and "\n" not in warnings[0]
        assert key_fn("normal", 0.001) in warnings[0] and needle in warnings[0]
        assert store.get(key_fn("normal", 0.001))["fell"] is False
    with RunStore(db) as store:  # and the recomputed row is good
        res = sweep_heights(fake_run, "normal", 0.0, 0.001, 0.002, store=store, key_fn=key_fn)
        assert res.n_cached == 3


def test_nan_and_infinities_are_stored_as_null_and_read_back(tmp_path: Path) -> None:
    db = tmp_path / "runs.sqlite"
    result = {**OK, "zmp_rms_x_m": float("nan"), "rtf": float("inf"), "lo": float("-inf"),
              "trace": [1.0, float("nan")], "events": [{"glide_s": float("nan")}]}
    with RunStore(db) as store:
        store.put("k", result)
        got = store.get("k")
    assert got is not None
    assert math.isnan(got["zmp_rms_x_m"]) and got["rtf"] == math.inf and got["lo"] == -math.inf
    assert got["trace"][0] == 1.0 and math.isnan(got["trace"][1])
    assert math.isnan(got["events"][0]["glide_s"])
    with sqlite3.connect(db) as con:
        text = con.execute("SELECT result FROM runs").fetchone()[0]
        json.loads(text, parse_constant=lambda c: pytest.fail(f"{c} in the stored JSON"))
        # SQLite's JSON functions read every row
        assert con.execute("SELECT json_extract(result, '$.zmp_rms_x_m'), "
                           "json_extract(result, '$.fell') FROM runs").fetchone() == (None, 0)


def test_a_locked_store_is_waited_for_and_the_run_kept(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from eventwalk.experiments import store as store_mod

    monkeypatch.setattr(store_mod, "BUSY_TIMEOUT_S", 0.05)
    monkeypatch.setattr(store_mod, "LOCK_NOTICE_S", 0.2)
    db = tmp_path / "runs.sqlite"
    warnings: list[str] = []
    store = RunStore(db, on_warning=warnings.append)
    locker = sqlite3.connect(db, isolation_level=None, check_same_thread=False)
    locker.execute("BEGIN EXCLUSIVE")
    t = threading.Timer(1.0, locker.execute, ("COMMIT",))
    t.start()
    t0 = time.monotonic()
    assert store.put("k", OK) is True  # waited past the busy timeout, then stored
    assert time.monotonic() - t0 >= 0.9
    t.join()
    assert store.get("k") == OK
    assert warnings and "is locked by another process; waiting" in warnings[0]
    # with a bound on the wait: a one-line StoreError, not a lost row silently
    bounded = RunStore(db, lock_wait_s=0.3)
    locker.execute("BEGIN EXCLUSIVE")
    with pytest.raises(StoreError, match="locked by another process"):
        bounded.put("k2", OK)
    locker.execute("COMMIT")
    locker.close()
    bounded.close()
    store.close()


def test_claims_share_the_work_and_stale_claims_are_taken_over(tmp_path: Path) -> None:
    from eventwalk.experiments import store as store_mod

    db = tmp_path / "runs.sqlite"
    a, b = RunStore(db), RunStore(db)
    assert a.claim("k") == ("mine", None)
    assert a.claim("k") == ("mine", None)  # its own claim again
    assert b.claim("k") == ("taken", None)  # a live sweep holds it
    a.put("k", OK)
    assert b.claim("k") == ("done", OK)
    # a claim of a dead process on this host is stale
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    with sqlite3.connect(db) as con:
        con.execute("INSERT INTO claims VALUES ('d', 'x', ?, ?, ?)",
                    (socket.gethostname(), dead.pid, time.time()))
        con.execute("INSERT INTO claims VALUES ('old', 'y', 'elsewhere', 1, ?)",
                    (time.time() - store_mod.CLAIM_TTL_S - 1,))
        con.execute("INSERT INTO claims VALUES ('live', 'z', 'elsewhere', 1, ?)",
                    (time.time(),))
    assert b.claim("d") == ("mine", None)
    assert b.claim("old") == ("mine", None)
    assert b.claim("live") == ("taken", None)  # another host, recent: trusted
    # closing releases the claims
    assert a.claim("m") == ("mine", None)
    a.close()
    assert b.claim("m") == ("mine", None)
    b.close()


def test_a_version_1_store_is_upgraded_in_place(tmp_path: Path) -> None:
    db = tmp_path / "v1.sqlite"
    with sqlite3.connect(db) as con:
        con.execute(
            "CREATE TABLE runs (key TEXT PRIMARY KEY NOT NULL, result TEXT NOT NULL, height_m "
            "REAL, fell INTEGER, joint_limit INTEGER, failure_joint TEXT, max_abs_pitch_deg "
            "REAL, wall_time_s REAL, created_at TEXT NOT NULL DEFAULT (strftime('%Y', 'now')))")
        con.execute("INSERT INTO runs (key, result) VALUES ('a', ?)", (json.dumps(OK),))
    with RunStore(db) as store:
        assert store.get("a") == OK
    with sqlite3.connect(db) as con:
        assert dict(con.execute("SELECT name, value FROM meta")) == {
            "format": "eventwalk-runs", "schema_version": "2"}


def test_run_key_names_the_library_versions() -> None:
    from eventwalk.experiments.store import library_versions

    libs = library_versions()
    assert libs.startswith("mujoco=") and ",numpy=" in libs and ",scipy=" in libs
    assert libs in run_key("normal", 0.0, "t", "c")
    assert run_key("normal", 0.0, "t", "c", libraries="mujoco=9") != run_key(
        "normal", 0.0, "t", "c")


def test_an_interrupt_right_after_the_commit_keeps_the_row(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Ctrl-C lands between statements: after COMMIT the row stays and the interrupt is
    what comes out (not a 'no transaction is active' error from the rollback)."""
    store = RunStore(tmp_path / "runs.sqlite")
    real = store._db

    class InterruptAfterCommit:
        in_transaction = property(lambda self: real.in_transaction)

        def execute(self, sql: str, *a: object) -> object:
            out = real.execute(sql, *a)
            if sql == "COMMIT":
                raise KeyboardInterrupt
            return out

    monkeypatch.setattr(store, "_db", InterruptAfterCommit())
    with pytest.raises(KeyboardInterrupt):
        store.put("k", OK)
    monkeypatch.setattr(store, "_db", real)
    assert store.get("k") == OK
    store.close()
