"""Bad input, as a new user gives it: every case gets exit 2 (or a ``ConfigError`` from the
library), one line on stderr, no traceback, and nothing a user gave is changed.

The CLI runs in-process with the working directory in a scratch folder that holds one of
each kind of file (a valid terrain, a text file, a folder, a FIFO, a store, ...). Before and
after each case every file there is hashed: a bad input must neither change nor create one.
No case may start a simulation (the checks come first; a case that slipped through would
run a walk and fail the exit-code assertion).
"""

from __future__ import annotations

import hashlib
import math
import os
import shutil
import sqlite3
import stat
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from eventwalk import cli
from eventwalk.config import ConfigError, RunConfig, SimConfig
from eventwalk.experiments.store import RunStore, StoreError

TERRAIN = "[[box]]\nmin = [-1.0, -0.6, 0.0]\nmax = [1.0, 0.6, 0.05]\n"


def _make_store(path: Path, sql: str) -> None:
    con = sqlite3.connect(path)
    con.executescript(sql)
    con.commit()
    con.close()


def _regular_files(root: Path) -> None:
    (root / "terrain.toml").write_text(TERRAIN)
    (root / "text.txt").write_text("hello\n")
    (root / "notes.json").write_text('{"keep": true}\n')
    (root / "old.csv").write_text("a,b\n1,2\n")
    (root / "t.json").write_text("{}\n")
    for d in ("dir", "dir.toml", "dir.json", "sub", "out", "out2", "out/report.md"):
        (root / d).mkdir()  # out/report.md: a folder where reproduce writes a file
    (root / "out2" / "sweeps.sqlite").write_text("not a store\n")
    (root / "big.toml").write_text("# " + "x" * 1_100_000 + "\n" + TERRAIN)
    (root / "latin1.toml").write_bytes(b"name = \"caf\xe9\"\n" + TERRAIN.encode())
    with RunStore(root / "store.sqlite"):
        pass
    good = (root / "store.sqlite").read_bytes()
    (root / "truncated.sqlite").write_bytes(good[: len(good) // 3 or 100])
    scrambled = bytearray(good)
    for i in range(100, len(scrambled), 7):
        scrambled[i] ^= 0x5A
    (root / "scrambled.sqlite").write_bytes(bytes(scrambled))
    (root / "text.sqlite").write_text("SELECT 1;\n")
    _make_store(root / "other.sqlite", "CREATE TABLE things (a INTEGER);")
    _make_store(root / "v99.sqlite", "CREATE TABLE meta (name TEXT PRIMARY KEY, value "
                "TEXT); INSERT INTO meta VALUES ('format', 'eventwalk-runs'), "
                "('schema_version', '99');")
    _make_store(root / "foreign_meta.sqlite", "CREATE TABLE meta (name TEXT PRIMARY KEY, "
                "value TEXT); INSERT INTO meta VALUES ('format', 'someone-else');")
    _make_store(root / "runs_other_cols.sqlite", "CREATE TABLE runs (key TEXT, x REAL);")


@pytest.fixture(scope="module")
def template(tmp_path_factory: pytest.TempPathFactory) -> Path:
    root = tmp_path_factory.mktemp("bad_inputs_template")
    _regular_files(root)
    return root


@pytest.fixture
def scratch(template: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A working folder with one file of each kind; the CLI runs in it."""
    root = tmp_path / "w"
    shutil.copytree(template, root)
    for name in ("fifo.toml", "fifo.json", "fifo.sqlite"):
        os.mkfifo(root / name)
    (root / "zero.toml").symlink_to("/dev/zero")
    (root / "t.json.toml").symlink_to("t.json")
    os.link(root / "terrain.toml", root / "terrain.json")
    (root / "plot.png").symlink_to("old.csv")
    (root / "st.json").symlink_to("store.sqlite")
    monkeypatch.chdir(root)
    return root


def snapshot(root: Path) -> dict[str, str]:
    """Every entry under ``root`` -> a hash of its content (files) or its kind."""
    out: dict[str, str] = {}
    for p in sorted(root.rglob("*")):
        rel = str(p.relative_to(root))
        st = os.lstat(p)
        if stat.S_ISREG(st.st_mode):
            out[rel] = hashlib.sha256(p.read_bytes()).hexdigest()
        elif stat.S_ISLNK(st.st_mode):
            out[rel] = "link:" + os.readlink(p)
        else:
            out[rel] = "dir" if stat.S_ISDIR(st.st_mode) else "special"
    return out


def assert_bad_cli(
    argv: list[str], needle: str, root: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    before = snapshot(root)
    code = cli.main(argv)
    out, err = capsys.readouterr()
    assert code == 2, (argv, out, err)
    assert err.startswith("eventwalk: error: ") and err.count("\n") == 1, err
    assert "Traceback" not in err and out == "", (out, err)
    assert needle in err, err
    assert snapshot(root) == before, "a bad input changed or created files"


# -- walk: flags --------------------------------------------------------------------------

WALK_FLAGS = [
    (["--mode", "fast"], "--mode 'fast' is not one of"),
    (["--mode", ""], "--mode '' is not one of"),
    (["--mode", "NORMAL"], "is not one of"),
    (["--steps", "0"], "--steps"),
    (["--steps", "-3"], "--steps"),
    (["--steps", "501"], "--steps"),
    (["--steps", "2.5"], "invalid int value"),
    (["--steps", "x"], "invalid int value"),
    (["--step-length", "nan"], "--step-length"),
    (["--step-length", "inf"], "--step-length"),
    (["--step-length", "0.7"], "--step-length"),
    (["--step-length", "-0.5"], "--step-length"),
    (["--step-length", "abc"], "invalid float value"),
    (["--step-time", "0.1"], "--step-time"),
    (["--step-time", "5"], "--step-time"),
    (["--step-time", "-inf"], "--step-time"),
    (["--seed", "-1"], "--seed -1 is out of range [0, 2**63)"),
    (["--seed", str(2**63)], f"--seed {2**63} is out of range [0, 2**63)"),
    (["--seed", str(2**70)], "is out of range [0, 2**63)"),
    (["--seed", "1.5"], "invalid int value"),
    (["--terrain", "platform"], "needs --height"),
    (["--terrain", "obstacle"], "needs --height"),
    (["--terrain", "platform", "--height", "-0.01"], "--height = -0.01 is out of range"),
    (["--terrain", "platform", "--height", "0.31"], "is out of range [0, 0.3]"),
    (["--terrain", "platform", "--height", "nan"], "is out of range [0, 0.3]"),
    (["--terrain", "obstacle", "--height", "inf"], "is out of range [0, 0.3]"),
    (["--terrain", "flat", "--height", "0.05"], "--height applies to"),
    (["--terrain", "stairs"], "unknown terrain 'stairs'"),
    (["--terrain", "text.txt"], "unknown terrain"),
    (["--terrain", ""], "unknown terrain"),
    (["--bogus"], "unrecognized arguments: --bogus"),
    (["--height"], "expected one argument"),
]


@pytest.mark.parametrize(("argv", "needle"), WALK_FLAGS)
def test_walk_flags(argv: list[str], needle: str, scratch: Path,
                    capsys: pytest.CaptureFixture[str]) -> None:
    assert_bad_cli(["walk", *argv], needle, scratch, capsys)


# -- walk: output paths -------------------------------------------------------------------

GOOD_NAME = {"--json": "r.json", "--log": "r.csv", "--plot": "r.png", "--video": "r.mp4"}
BAD_EXT = {"--json": "r.txt", "--log": "r.json", "--plot": "r.xyz", "--video": "r.avi"}
OUTPUT_CASES: list[tuple[str, str, str]] = []
for _flag, _name in GOOD_NAME.items():
    OUTPUT_CASES += [
        (_flag, "dir", "is a folder, expected a file"),
        (_flag, f"dir{Path(_name).suffix}" if _flag == "--json" else "sub", "is a folder"),
        (_flag, BAD_EXT[_flag], "unknown extension"),
        (_flag, "r", "unknown extension '(none)'"),
        (_flag, f"text.txt/{_name}", "text.txt is a file, not a folder"),
        (_flag, f"nowhere/{_name}", "folder"),
        (_flag, f"/proc/{_name}", "lies under /proc"),
        (_flag, f"/sys/{_name}", "lies under /sys"),
        (_flag, "", "empty path"),
    ]
OUTPUT_CASES += [
    ("--json", "fifo.json", "is not a regular file"),
    ("--video", "/dev/null.mp4", "lies under /dev"),
]


@pytest.mark.parametrize(("flag", "path", "needle"), OUTPUT_CASES)
def test_walk_output_paths(flag: str, path: str, needle: str, scratch: Path,
                           capsys: pytest.CaptureFixture[str]) -> None:
    assert_bad_cli(["walk", flag, path], needle, scratch, capsys)


SAME_FILE_CASES = [
    # the extensions keep most collisions out; links get past them, the resolved file not
    (["walk", "--terrain", "t.json.toml", "--json", "t.json"],
     "--json t.json: is the same file as --terrain t.json.toml"),
    (["walk", "--terrain", "terrain.toml", "--json", "terrain.json"],
     "--json terrain.json: is the same file as --terrain terrain.toml"),
    (["walk", "--log", "old.csv", "--plot", "plot.png"],
     "--plot plot.png: is the same file as --log old.csv"),
    (["walk", "--json", "new.json", "--log", "new.csv", "--plot", "new.png", "--video",
      "new.mp4", "--terrain", "new.toml"], "--terrain new.toml: not found"),
    (["sweep", "--mode", "normal", "--db", "store.sqlite", "--json", "st.json"],
     "--json st.json: is the same file as --db store.sqlite"),
    (["sweep", "--mode", "normal", "--db", "sub/../new.sqlite", "--json", "new.sqlite"],
     "unknown extension"),
]


@pytest.mark.parametrize(("argv", "needle"), SAME_FILE_CASES)
def test_output_equal_to_an_input_or_another_output(
    argv: list[str], needle: str, scratch: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert_bad_cli(argv, needle, scratch, capsys)


# -- walk: the terrain file ---------------------------------------------------------------

def _terrain_file(root: Path, text: str, name: str = "t.toml") -> str:
    (root / name).write_text(text)
    return name


TERRAIN_INPUTS = [
    ("missing.toml", None, "--terrain missing.toml: not found"),
    ("dir.toml", None, "--terrain dir.toml: is a folder, expected a file"),
    ("fifo.toml", None, "is not a regular file (a FIFO or a device)"),
    ("zero.toml", None, "is not a regular file (a FIFO or a device)"),
    ("big.toml", None, "bytes, larger than the 1000000 allowed"),
    ("latin1.toml", None, "not UTF-8"),
    ("t.toml", "[[box]\n", "TOML syntax error at line 1"),
    ("t.toml", "", "no boxes"),
    ("t.toml", "box = 3\n", "'box' must be an array of tables"),
    ("t.toml", "[[box]]\nmin = [0, 0]\nmax = [1, 1, 1]\n", "box 1: 'min' must be a list of 3"),
    ("t.toml", TERRAIN + "[[box]]\nmin = [2, 0, 0]\nmax = [1, 1, 1]\n",
     "box 2: min x (2) must be below max x (1)"),
    ("t.toml", "[[box]]\nmin = [-1, -1, -0.1]\nmax = [1, 1, 0.05]\n", "below the ground plane"),
    ("t.toml", TERRAIN + "[[box]]\nmin = [3, 0, 0]\nmax = [4, 1, 0.1]\nfriction = 9\n",
     "box 2: 'friction' = 9 is out of range (0, 5]"),
    ("t.toml", "[[box]]\nmin = [-1, -1, 0]\nmax = [1, 1, nan]\n", "must be finite"),
    ("t.toml", "colour = 1\n" + TERRAIN, "unknown top-level key 'colour'"),
    # the start pose: a pole through the legs, a box floating under the feet, one foot off
    ("t.toml", "[[box]]\nmin = [-0.02, 0.005, 0]\nmax = [0.02, 0.015, 2.0]\n",
     "box 1 (z 0 to 2) rises into the robot's start pose"),
    ("t.toml", "[[box]]\nmin = [-0.02, -0.3, 0]\nmax = [0.02, 0.3, 2.0]\n",
     "the left sole at the start has ground at z = 0"),
    ("t.toml", TERRAIN + "[[box]]\nmin = [0.1, 0.05, 0.05]\nmax = [0.12, 0.1, 0.3]\n",
     "box 2 (z 0.05 to 0.3) rises into the robot's start pose"),
    ("t.toml", "[[box]]\nmin = [-0.5, -0.5, 0.2]\nmax = [0.5, 0.5, 0.25]\n",
     "box 1 floats above the ground under the robot's start"),
    ("t.toml", "[[box]]\nmin = [-0.5, 0.001, 0.0]\nmax = [0.5, 0.5, 0.05]\n",
     "box 1 (z 0 to 0.05) rises into the robot's start pose"),
    ("t.toml", "[[box]]\nmin = [-0.5, -0.01, 0.0]\nmax = [0.5, 0.5, 0.05]\n",
     "the right sole at the start has ground at z = 0"),
    ("t.toml", "[[box]]\nmin = [-0.03, -0.5, 0.0]\nmax = [0.5, 0.5, 0.05]\n",
     "the left sole at the start has ground at z = 0"),
]


@pytest.mark.parametrize(("name", "text", "needle"), TERRAIN_INPUTS)
def test_walk_terrain_inputs(name: str, text: str | None, needle: str, scratch: Path,
                             capsys: pytest.CaptureFixture[str]) -> None:
    if text is not None:
        _terrain_file(scratch, text, name)
    assert_bad_cli(["walk", "--terrain", name, "--json", "r.json"], needle, scratch, capsys)


# -- model --------------------------------------------------------------------------------

@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        ([], "the following arguments are required: --out"),
        (["--out", "dir"], "is a folder, expected a file"),
        (["--out", "m.json"], "unknown extension '.json', expected .xml or .mjcf"),
        (["--out", "text.txt/m.xml"], "is a file, not a folder"),
        (["--out", "/proc/m.xml"], "lies under /proc"),
        (["--out", "nowhere/m.xml"], "does not exist"),
        (["--out", "m.xml", "--steps", "3"], "unrecognized arguments"),
    ],
)
def test_model_paths(argv: list[str], needle: str, scratch: Path,
                     capsys: pytest.CaptureFixture[str]) -> None:
    assert_bad_cli(["model", *argv], needle, scratch, capsys)


# -- sweep --------------------------------------------------------------------------------

SWEEP_CASES = [
    (["--mode", "fast"], "is not one of normal, impact, impact+glide, impact+glide+height, all"),
    (["--start", "-0.01"], "--start -0.01 is out of range [0, 0.3]"),
    (["--start", "inf"], "--start inf is out of range"),
    (["--stop", "0.5"], "--stop 0.5 is out of range [0, 0.3]"),
    (["--stop", "nan"], "--stop nan is out of range"),
    (["--increment", "0"], "--increment 0.0 is out of range [0.0001, 0.3]"),
    (["--increment", "-0.001"], "--increment -0.001 is out of range"),
    (["--start", "0.1", "--stop", "0.05"], "--stop 0.05 is below --start 0.1"),
    (["--workers", "0"], "--workers 0 is out of range [1, 256]"),
    (["--workers", "257"], "--workers 257 is out of range [1, 256]"),
    (["--workers", "two"], "invalid int value"),
    (["--executor", "slurm"], "--executor 'slurm' is not one of local, ray"),
    (["--address", "10.0.0.1:6379"], "--address applies to --executor ray only"),
    (["--seed", "-1"], "--seed -1 is out of range [0, 2**63)"),
    (["--seed", str(2**63)], "is out of range [0, 2**63)"),
    (["--json", "nowhere/x.json"], "folder"),
    (["--json", "dir"], "is a folder, expected a file"),
    (["--json", "s.csv"], "unknown extension '.csv', expected .json"),
    (["--json", "/proc/s.json"], "lies under /proc"),
    (["--json", "text.txt/s.json"], "is a file, not a folder"),
    (["--json", "store.sqlite.json", "--db", "store.sqlite.json"],
     "--json store.sqlite.json: is the same file as --db"),
    (["--json", "./sub/../s.json", "--db", "s.json"], "is the same file as --db"),
    (["--db", "dir"], "--db dir: is a folder, expected a file"),
    (["--db", "fifo.sqlite"], "is not a regular file (a FIFO or a device)"),
    (["--db", "text.txt/s.sqlite"], "--db text.txt: is a file, expected a folder"),
    (["--db", "/proc/s.sqlite"], "lies under /proc"),
    (["--out", "text.txt"], "--out text.txt: is a file, expected a folder"),
    (["--out", "text.txt/o"], "is a file, not a folder"),
    (["--bogus"], "unrecognized arguments"),
]


@pytest.mark.parametrize(("argv", "needle"), SWEEP_CASES)
def test_sweep_flags_and_paths(argv: list[str], needle: str, scratch: Path,
                               capsys: pytest.CaptureFixture[str]) -> None:
    assert_bad_cli(["sweep", "--mode", "normal", "--stop", "0.002", "--workers", "1", *argv]
                   if "--mode" not in argv else ["sweep", *argv], needle, scratch, capsys)


# -- store files --------------------------------------------------------------------------

STORE_FILES = [
    ("text.txt", "not an eventwalk results store (not an SQLite database)"),
    ("text.sqlite", "not an SQLite database"),
    ("notes.json", "not an SQLite database"),
    ("truncated.sqlite", "not an eventwalk results store"),
    ("scrambled.sqlite", "not an eventwalk results store"),
    ("other.sqlite", "not an eventwalk results store (tables things)"),
    ("runs_other_cols.sqlite", "not an eventwalk results store (tables runs)"),
    ("v99.sqlite", "eventwalk store of schema version 99, this eventwalk reads version 2"),
    ("foreign_meta.sqlite", "format 'someone-else'"),
]


@pytest.mark.parametrize(("name", "needle"), STORE_FILES)
def test_sweep_store_files(name: str, needle: str, scratch: Path,
                           capsys: pytest.CaptureFixture[str]) -> None:
    assert_bad_cli(["sweep", "--mode", "normal", "--stop", "0.002", "--workers", "1",
                    "--db", name], needle, scratch, capsys)


@pytest.mark.parametrize(("name", "needle"), STORE_FILES)
def test_store_files_in_the_library(name: str, needle: str, scratch: Path) -> None:
    before = snapshot(scratch)
    with pytest.raises(StoreError) as info:
        RunStore(scratch / name)
    assert needle in str(info.value) and "\n" not in str(info.value)
    assert str(scratch / name) in str(info.value)
    assert snapshot(scratch) == before


# -- reproduce ----------------------------------------------------------------------------

@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        ([], "the following arguments are required: --out"),
        (["--out", "text.txt"], "--out text.txt: is a file, expected a folder"),
        (["--out", "text.txt/sub"], "is a file, not a folder"),
        (["--out", "/proc/out"], "lies under /proc"),
        (["--out", "/sys/out"], "lies under /sys"),
        (["--out", "out"], "report.md: is a folder, expected a file"),
        (["--out", "out2"], "out2/sweeps.sqlite: not an eventwalk results store"),
        (["--out", "o", "--workers", "0"], "--workers 0 is out of range [1, 256]"),
        (["--out", "o", "--executor", "dask"], "--executor 'dask' is not one of local, ray"),
        (["--out", "o", "--address", "auto"], "--address applies to --executor ray only"),
        (["--out", "o", "--quick", "--steps", "3"], "unrecognized arguments: --steps 3"),
        (["--out", ""], "empty path"),
    ],
)
def test_reproduce_flags_and_paths(argv: list[str], needle: str, scratch: Path,
                                   capsys: pytest.CaptureFixture[str]) -> None:
    assert_bad_cli(["reproduce", *argv], needle, scratch, capsys)


# -- library calls ------------------------------------------------------------------------

def _run_walk(**kw: Any) -> Any:
    from eventwalk.experiments.walk import run_walk
    from eventwalk.sim.terrain import flat

    cfg = kw.pop("cfg", RunConfig())
    return run_walk(cfg, flat(), **kw)


def _sweep_grid(*a: Any) -> Any:
    from eventwalk.experiments.sweep import sweep_grid

    return sweep_grid(*a)


def _executor(*a: Any) -> Any:
    from eventwalk.experiments.executors import make_executor

    return make_executor(*a)


def _terrain(fn: str, *a: Any) -> Callable[[], Any]:
    from eventwalk.sim import terrain, terrain_file

    module = terrain_file if fn in ("parse_terrain", "load_toml") else terrain
    return lambda: getattr(module, fn)(*a)


def _paths(*outputs: Any, inputs: Any = ()) -> Callable[[], Any]:
    from eventwalk.paths import check_paths

    return lambda: check_paths(list(outputs), list(inputs))


def _out(flag: str, path: str, *suffixes: str, folder: bool = False) -> Any:
    from eventwalk.paths import Output

    return Output(flag, Path(path), tuple(suffixes), folder)


def _in(flag: str, path: str, **kw: Any) -> Any:
    from eventwalk.paths import Input

    return Input(flag, Path(path), **kw)


LIBRARY_CALLS: list[tuple[str, Callable[[], Any], str]] = [
    ("run_walk seed None", lambda: _run_walk(seed=None), "seed = None must be an integer"),
    ("run_walk seed -1", lambda: _run_walk(seed=-1), "seed = -1 is out of range [0, 2**63)"),
    ("run_walk seed 2**63", lambda: _run_walk(seed=2**63), "is out of range [0, 2**63)"),
    ("run_walk seed 1.0", lambda: _run_walk(seed=1.0), "must be an integer"),
    ("run_walk seed True", lambda: _run_walk(seed=True), "must be an integer"),
    ("run_walk seed '0'", lambda: _run_walk(seed="0"), "must be an integer"),
    ("run_walk max_time", lambda: _run_walk(cfg=RunConfig(sim=SimConfig(max_time=1.0))),
     "sim.max_time = 1 s is shorter than the planned walk"),
    ("run_walk mode", lambda: _run_walk(cfg=RunConfig(mode="fast")), "mode = 'fast'"),
    ("sweep_grid nan", lambda: _sweep_grid(math.nan, 0.001, 0.01), "finite number"),
    ("sweep_grid negative", lambda: _sweep_grid(-0.1, 0.001, 0.01), "must be >= 0"),
    ("sweep_grid increment", lambda: _sweep_grid(0.0, 0.0, 0.01), "must be >= 1e-6"),
    ("sweep_grid stop", lambda: _sweep_grid(0.1, 0.001, 0.01), "is below start"),
    ("sweep_grid bool", lambda: _sweep_grid(True, 0.001, 0.01), "finite number"),
    ("executor name", lambda: _executor("dask", 2), "'dask' is not one of local, ray"),
    ("executor workers", lambda: _executor("local", 0), "workers must be an integer >= 1"),
    ("executor address", lambda: _executor("local", 2, "auto"), "ray executor only"),
    ("platform height", _terrain("platform", -0.1), "platform height = -0.1 is out of range"),
    ("platform nan", _terrain("platform", math.nan), "is out of range"),
    ("obstacle x", _terrain("obstacle", 0.05, 0.02, 0.94, (0.5, 1.0)), "must lie beyond"),
    ("parse_terrain", _terrain("parse_terrain", "hills"), "unknown terrain 'hills'"),
    ("load_toml dir", _terrain("load_toml", "/"), "is a folder, expected a file"),
    ("load_toml dev", _terrain("load_toml", "/dev/zero"), "is not a regular file"),
    ("paths folder", _paths(_out("--json", "/", ".json")), "is a folder, expected a file"),
    ("paths proc", _paths(_out("--json", "/proc/x.json")), "lies under /proc"),
    ("paths same", _paths(_out("--a", "/tmp/x.json"), _out("--b", "/tmp/../tmp/x.json")),
     "--b /tmp/../tmp/x.json: is the same file as --a"),
    ("paths in=out", _paths(_out("--json", "/etc/hostname"),
                            inputs=[_in("--terrain", "/etc/hostname")]),
     "is the same file as --terrain"),
    ("paths input dev", _paths(inputs=[_in("--x", "/dev/null")]), "is not a regular file"),
    ("paths input size", _paths(inputs=[_in("--x", "/etc/passwd", max_bytes=3)]),
     "larger than the 3 allowed"),
    ("paths folder file", _paths(_out("--out", "/etc/hostname", folder=True)),
     "is a file, expected a folder"),
]


@pytest.mark.parametrize(("what", "call", "needle"), LIBRARY_CALLS,
                         ids=[c[0] for c in LIBRARY_CALLS])
def test_library_calls(what: str, call: Callable[[], Any], needle: str) -> None:
    with pytest.raises(ConfigError) as info:
        call()
    msg = str(info.value)
    assert needle in msg and "\n" not in msg, msg
