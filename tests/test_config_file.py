"""TOML configuration files: the dump lists every field, loads back equal, and bad files
get one line naming the file, the key and the range."""

from __future__ import annotations

import argparse
import os
import tomllib
from pathlib import Path

import pytest

from eventwalk.checks import FieldSpec, Range, leaf_specs, replaced
from eventwalk.config import ConfigError, GaitConfig, RunConfig
from eventwalk.config_file import (
    MAX_CONFIG_BYTES,
    add_config_argument,
    config_of_args,
    dump_config,
    field_docs,
    load_config,
)

LEAVES = list(leaf_specs(RunConfig))


def write(tmp_path: Path, text: str, name: str = "c.toml") -> Path:
    p = tmp_path / name
    p.write_text(text)
    return p


def test_dump_lists_every_field_with_range_unit_and_default() -> None:
    text = dump_config()
    table = tomllib.loads(text)
    lines = text.splitlines()
    for name, spec in LEAVES:
        *sections, key = name.split(".")
        node = table
        for s in sections:
            node = node[s]
        assert key in node, name
        header = f"[{'.'.join(sections)}]" if sections else None
        start = lines.index(header) if header else 0
        line = next(ln for ln in lines[start:] if ln.startswith(f"{key} = "))
        if isinstance(spec.rule, Range):
            assert spec.rule.text() in line, line
        assert "default" in line
    assert "step_length = 0.3  # a number in [-0.3, 0.6] m; default 0.3" in lines
    assert "[robot.servo_knee]" in lines
    assert "# Forward distance between consecutive footholds of the two feet [m]." in lines


def test_field_docs_come_from_the_attribute_docstrings() -> None:
    docs = field_docs(GaitConfig)
    assert docs["step_time"] == "Duration of one step, DSP + SSP [s]."
    assert set(docs) == set(GaitConfig.__dataclass_fields__)


def test_round_trip_is_exact(tmp_path: Path) -> None:
    cfg = load_config(write(tmp_path, dump_config()))
    assert cfg == RunConfig() and cfg.digest() == RunConfig().digest()
    changed = replaced(replaced(RunConfig(mode="impact"), "control.incl_kp", 412.5),
                       "robot.servo_knee.kp", 8.5e4)
    again = load_config(write(tmp_path, dump_config(changed), "d.toml"))
    assert again == changed
    assert "incl_kp = 412.5  # a number in [0, 100000] N m / rad; default 600.0" in (
        dump_config(changed))


def test_a_subset_over_a_base(tmp_path: Path) -> None:
    text = 'mode = "impact+glide"\n[gait]\nstep_time = 1\n[robot.servo_hip]\nkv = 1400\n'
    p = write(tmp_path, text)
    base = RunConfig(gait=GaitConfig(n_steps=9))
    cfg = load_config(p, base)
    assert cfg.mode == "impact+glide" and cfg.gait.n_steps == 9
    assert cfg.gait.step_time == 1.0 and isinstance(cfg.gait.step_time, float)
    assert cfg.robot.servo_hip.kv == 1400.0 and cfg.robot.servo_hip.kp == 9.0e4
    assert cfg.robot.servo_knee == RunConfig().robot.servo_knee


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("[gait]\nstp_length = 0.3\n",
         "unknown key gait.stp_length (did you mean gait.step_length?)"),
        ("[gate]\nstep_length = 0.3\n", "unknown key gate (did you mean gait?)"),
        ("colour = 3\n", "unknown key colour (known: mode, gait, collocation"),
        ("[robot.servo_elbow]\nkp = 1.0\n", "unknown key robot.servo_elbow"),
        ("[gait]\nstep_length = 0.9\n", "gait.step_length = 0.9 is out of range [-0.3, 0.6] m"),
        ("[gait]\nstep_length = nan\n", "gait.step_length = nan is out of range [-0.3, 0.6] m"),
        ("[gait]\nstep_length = inf\n", "gait.step_length = inf is out of range"),
        ('[gait]\nstep_length = "0.3"\n',
         "gait.step_length must be a number in [-0.3, 0.6] m, got '0.3'"),
        ("[gait]\nstep_length = true\n", "gait.step_length must be a number"),
        ("[gait]\nstep_length = [0.3]\n", "gait.step_length must be a number"),
        ("[gait]\nstep_length = 1979-05-27\n", "gait.step_length must be a number"),
        ("[gait.step_length]\nx = 1\n",
         "gait.step_length must be a number in [-0.3, 0.6] m, got a table"),
        ("[gait]\nn_steps = 2.0\n", "gait.n_steps must be an integer in [1, 500], got 2.0"),
        ("[gait]\nn_steps = 0\n", "gait.n_steps = 0 is out of range [1, 500]"),
        ("[events]\nglide_lateral = 1\n", "events.glide_lateral must be true or false, got 1"),
        ('mode = "fast"\n', "mode = 'fast' is not one of normal, impact, impact+glide"),
        ("gait = 3\n", "gait must be a table [gait], got 3"),
        ("[robot]\nservo_knee = 3\n", "robot.servo_knee must be a table [robot.servo_knee]"),
        ("[robot.servo_knee]\ntime_constant = -0.001\n",
         "robot.servo_knee.time_constant = -0.001 is out of range [0, 0.1] s"),
        ("[robot]\nmass_thigh = -5.0\n", "robot.mass_thigh = -5.0 is out of range [0.05, 100] kg"),
        ("[gait]\ncog_height = 1.2\n", "gait.cog_height = 1.2 is out of range [0.712"),
        ("[gait]\n", None),
        ("[gait\n", "not valid TOML: "),
        ("a = 1\na = 2\n", "not valid TOML: "),
        ("[gait]\nn_steps = " + "9" * 5000 + "\n", "not valid TOML: a number of over 4300 digits"),
    ],
)
def test_bad_files_get_one_line(tmp_path: Path, text: str, message: str | None) -> None:
    p = write(tmp_path, text)
    if message is None:
        assert load_config(p) == RunConfig()
        return
    with pytest.raises(ConfigError) as e:
        load_config(p)
    msg = str(e.value)
    assert msg.startswith(f"{p}: ") and message in msg and "\n" not in msg


def test_bad_paths(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="no such file"):
        load_config(tmp_path / "missing.toml")
    with pytest.raises(ConfigError, match="a folder, expected a TOML file"):
        load_config(tmp_path)
    big = tmp_path / "big.toml"
    big.write_text("#" * (MAX_CONFIG_BYTES + 1))
    with pytest.raises(ConfigError, match="more than a config file's"):
        load_config(big)
    latin = tmp_path / "latin.toml"
    latin.write_bytes(b"# caf\xe9\n")
    with pytest.raises(ConfigError, match="not UTF-8 text"):
        load_config(latin)
    fifo = tmp_path / "fifo.toml"
    os.mkfifo(fifo)
    with pytest.raises(ConfigError, match="not a regular file"):
        load_config(fifo)


def test_argparse_helper(tmp_path: Path) -> None:
    parser = argparse.ArgumentParser()
    add_config_argument(parser)
    base = RunConfig(gait=GaitConfig(n_steps=9))
    assert config_of_args(parser.parse_args([]), base) is base
    p = write(tmp_path, "[control]\nincl_kd = 50.0\n")
    cfg = config_of_args(parser.parse_args(["--config", str(p)]), base)
    assert cfg.control.incl_kd == 50.0 and cfg.gait.n_steps == 9


RANGED = [(n, s) for n, s in LEAVES if isinstance(s.rule, Range)]


@pytest.mark.parametrize(("name", "spec"), RANGED, ids=[n for n, _ in RANGED])
def test_every_key_out_of_range_in_a_file_names_file_key_and_range(
    tmp_path: Path, name: str, spec: FieldSpec
) -> None:
    assert isinstance(spec.rule, Range)
    *sections, key = name.split(".")
    value = spec.nearest_outside()[1]
    p = write(tmp_path, f"[{'.'.join(sections)}]\n{key} = {value!r}\n")
    with pytest.raises(ConfigError) as e:
        load_config(p)
    assert str(e.value) == f"{p}: {name} = {value!r} is out of range {spec.rule.text()}"
