"""Terrain files (TOML) and the --terrain value."""

from __future__ import annotations

from pathlib import Path

import pytest

from eventwalk.config import ConfigError
from eventwalk.sim.terrain import (
    Terrain,
    TerrainError,
    flat,
    obstacle,
    platform,
    surface_height,
)
from eventwalk.sim.terrain_file import load_toml, parse_terrain, to_toml
from eventwalk.sim.terrain_types import Box

# -- terrain files ----------------------------------------------------------------------

VALID = """
name = "steps"
[[box]]
min = [-1.0, -0.6, 0.0]
max = [1, 0.6, 0.05]
[[box]]
min = [1.0, -0.6, 0]
max = [2.0, 0.6, 0.1]
friction = 0.8
"""


def write(tmp_path: Path, text: str | bytes, name: str = "t.toml") -> Path:
    p = tmp_path / name
    if isinstance(text, bytes):
        p.write_bytes(text)
    else:
        p.write_text(text)
    return p


def test_load_valid_file(tmp_path: Path) -> None:
    t = load_toml(write(tmp_path, VALID))
    assert t.name == "steps"
    assert t.boxes == (
        Box((-1.0, -0.6, 0.0), (1.0, 0.6, 0.05), 1.0),
        Box((1.0, -0.6, 0.0), (2.0, 0.6, 0.1), 0.8),
    )
    assert all(isinstance(v, float) for b in t.boxes for v in (*b.min, *b.max))
    assert t.start_height == 0.05
    assert surface_height(t, 1.5, 0.0) == 0.1


def test_name_defaults_to_the_stem(tmp_path: Path) -> None:
    t = load_toml(write(tmp_path, "[[box]]\nmin = [-1, -1, 0]\nmax = [1, 1, 1]\n", "ramp.toml"))
    assert t.name == "ramp" and t.start_height == 1.0


BOX = "[[box]]\nmin = [-1.0, -0.6, 0.0]\nmax = [1.0, 0.6, 0.05]\n"


def one_box(**fields: str) -> str:
    lines = {"min": "[-1.0, -0.6, 0.0]", "max": "[1.0, 0.6, 0.05]", **fields}
    return "[[box]]\n" + "".join(f"{k} = {v}\n" for k, v in lines.items() if v)


BAD_FILES = [
    # TOML syntax, with the line number
    ("[[box]]\nmin = [-1, -0.6, 0]\nmax = [1, 0.6, @]\n", ["TOML syntax", "line 3"]),
    ("[[box]]\nmin = [-1, -0.6, 0]\nmax = [1, 0.6", ["TOML syntax", "line 3"]),
    ("[[box]\n", ["TOML syntax", "line 1"]),
    # keys
    ("boxes = 1\n" + BOX, ["unknown top-level key 'boxes'", "allowed: box, name"]),
    (one_box(frction="1.0"), ["box 1: unknown key 'frction'", "allowed: min, max, friction"]),
    (BOX + one_box(color='"red"'), ["box 2: unknown key 'color'"]),
    ('name = "x"\n', ["no boxes"]),
    ("", ["no boxes"]),
    ("box = []\n", ["no boxes"]),
    ("box = 3\n", ["'box' must be an array of tables"]),
    ("box = [1, 2]\n", ["box 1: must be a table"]),
    ("name = 3\n" + BOX, ["'name' must be a non-empty string"]),
    (one_box(max=""), ["box 1: missing 'max'"]),
    (one_box(min=""), ["box 1: missing 'min'"]),
    # corners
    (BOX + one_box(max="[1, 2]"), ["box 2: 'max' must be a list of 3 numbers, got [1, 2]"]),
    (one_box(min="[1, 2, 3, 4]"), ["box 1: 'min' must be a list of 3 numbers, got [1, 2, 3, 4]"]),
    (one_box(max='"abc"'), ["box 1: 'max' must be a list of 3 numbers, got 'abc'"]),
    (one_box(max="1.0"), ["'max' must be a list of 3 numbers, got 1.0"]),
    (one_box(min="[0, true, 0]"), ["box 1: 'min'[1] (y) must be a number, got True"]),
    (one_box(max='[1, 1, "0.1"]'), ["box 1: 'max'[2] (z) must be a number, got '0.1'"]),
    (one_box(max="[nan, 1, 1]"), ["box 1: 'max'[0] (x) must be finite"]),
    (one_box(max="[inf, 1, 1]"), ["box 1: 'max'[0] (x) must be finite"]),
    # min below max, per axis
    (one_box(max="[-1.0, 0.6, 0.05]"), ["box 1: min x (-1) must be below max x (-1)"]),
    (one_box(max="[1.0, -0.7, 0.05]"), ["box 1: min y (-0.6) must be below max y (-0.7)"]),
    (one_box(min="[-1, -0.6, 0.05]"), ["box 1: min z (0.05) must be below max z (0.05)"]),
    # friction
    (one_box(friction="0"), ["box 1: 'friction' = 0 is out of range (0, 5]"]),
    (one_box(friction="-0.5"), ["'friction' = -0.5 is out of range (0, 5]"]),
    (one_box(friction="5.5"), ["'friction' = 5.5 is out of range (0, 5]"]),
    (one_box(friction="nan"), ["'friction' = nan is out of range (0, 5]"]),
    (one_box(friction="true"), ["box 1: 'friction' must be a number, got True"]),
    (one_box(friction='"high"'), ["'friction' must be a number, got 'high'"]),
    # below the ground, absurd sizes
    (one_box(min="[-1, -0.6, -0.01]"), ["box 1: min z (-0.01) is below the ground plane"]),
    (one_box(max="[150, 0.6, 0.05]"), ["box 1: size in x (151 m) is larger than 100 m"]),
    (one_box(min="[-1, -0.6, 0]", max="[1, 0.6, 120]"), ["size in z (120 m)"]),
    (one_box(min="[5000, 0, 0]", max="[5001, 1, 1]"), ["more than 1000 m from the origin"]),
    (b"\xff\xfe[[box]]", ["not UTF-8"]),
    (one_box(yaw_deg="-90"), ["box 1: 'yaw_deg' = -90 is out of range (-90, 90]"]),
    (one_box(yaw_deg='"x"'), ["box 1: 'yaw_deg' must be a number, got 'x'"]),
]


@pytest.mark.parametrize(("text", "expected"), BAD_FILES)
def test_bad_files(tmp_path: Path, text: str | bytes, expected: list[str]) -> None:
    path = write(tmp_path, text)
    with pytest.raises(TerrainError) as info:
        load_toml(path)
    msg = str(info.value)
    assert "\n" not in msg
    assert msg.startswith(f"terrain file {path}: ")
    for part in expected:
        assert part in msg, msg


def test_friction_limits_are_inclusive_at_5(tmp_path: Path) -> None:
    assert load_toml(write(tmp_path, one_box(friction="5"))).boxes[0].friction == 5.0


def test_missing_file(tmp_path: Path) -> None:
    with pytest.raises(TerrainError, match=r"terrain file .*nope\.toml: not found"):
        load_toml(tmp_path / "nope.toml")
    with pytest.raises(TerrainError, match="is a folder, expected a file"):
        load_toml(tmp_path)  # a directory


def test_terrain_error_is_a_value_and_config_error() -> None:
    assert issubclass(TerrainError, ValueError) and issubclass(TerrainError, ConfigError)


# -- the --terrain value ----------------------------------------------------------------


def test_parse_terrain(tmp_path: Path) -> None:
    assert parse_terrain("flat", None) == flat()
    assert parse_terrain("flat", 0.0) == flat()
    assert parse_terrain("platform", 0.05) == platform(0.05)
    assert parse_terrain("platform", 0.3) == platform(0.3)
    assert parse_terrain("platform", 0) == flat()
    assert parse_terrain("obstacle", 0.02) == obstacle(0.02)
    path = write(tmp_path, VALID, "steps.toml")
    assert parse_terrain(str(path), None) == load_toml(path)


@pytest.mark.parametrize(
    ("spec", "height", "msg"),
    [
        ("platform", None, "--terrain platform needs --height"),
        ("obstacle", None, "--terrain obstacle needs --height"),
        ("platform", 0.31, "--height = 0.31 is out of range [0, 0.3]"),
        ("platform", -0.01, "--height = -0.01 is out of range [0, 0.3]"),
        ("platform", float("nan"), "out of range"),
        ("platform", True, "--height must be a number"),
        ("flat", 0.05, "--height applies to --terrain platform or obstacle"),
        ("hills", None, "unknown terrain 'hills': expected flat, platform, obstacle"),
        ("missing.toml", None, "terrain file missing.toml: not found"),
    ],
)
def test_parse_terrain_errors(spec: str, height: float | None, msg: str) -> None:
    with pytest.raises(TerrainError) as info:
        parse_terrain(spec, height)
    assert msg in str(info.value)


def test_to_toml_round_trip_with_a_course_table(tmp_path: Path) -> None:
    from eventwalk.courses import generate

    for family in ("drop", "rough", "diagonal"):
        t = generate(family, 11)
        path = tmp_path / f"{family}.toml"
        path.write_text(to_toml(t))
        back = load_toml(path)
        assert back == t  # boxes to the last bit, the name and the [course] table
        assert back.digest() == t.digest()
    turned = Terrain("t", (Box((-1.0, -1.0, 0.0), (1.0, 1.0, 0.05), yaw_deg=20.0),))
    path = tmp_path / "turned.toml"
    path.write_text(to_toml(turned))
    assert load_toml(path) == turned and "yaw_deg = 20.0" in path.read_text()
    assert "yaw_deg" not in to_toml(platform(0.05))  # unturned boxes: files and digests as before
    plain = platform(0.05)
    path = tmp_path / "plain.toml"
    path.write_text(to_toml(plain))
    assert load_toml(path) == plain and load_toml(path).course is None


def test_a_bad_course_table_is_one_line(tmp_path: Path) -> None:
    from eventwalk.courses import generate

    text = to_toml(generate("drop", 1)).replace("friction = ", "friction = -", 1)
    path = write(tmp_path, text)
    with pytest.raises(TerrainError) as info:
        load_toml(path)
    msg = str(info.value)
    assert "\n" not in msg and "[course]: 'friction' = -" in msg and "[0.05, 3]" in msg
