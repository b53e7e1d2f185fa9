from __future__ import annotations

import json
import sqlite3
from pathlib import Path

import numpy as np
import pytest

import eventwalk
from eventwalk.experiments.store import RunStore, run_key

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
