"""``eventwalk config`` and ``--config`` on walk, sweep and reproduce."""

from __future__ import annotations

import json
import tomllib
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import pytest

from eventwalk import cli
from eventwalk.cli.errors import UsageError
from eventwalk.cli.walk import config_from_args
from eventwalk.config import ConfigError, RunConfig
from eventwalk.config_file import dump_config, load_config
from eventwalk.experiments import reproduce as rep
from eventwalk.experiments import scenarios


def run_cli(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    code = cli.main(argv)
    out, err = capsys.readouterr()
    return code, out, err


def one_line_exit_2(argv: list[str], capsys: pytest.CaptureFixture[str], needle: str) -> None:
    code, out, err = run_cli(argv, capsys)
    assert code == 2 and out == "" and err.count("\n") == 1, (code, out, err)
    assert err.startswith("eventwalk: error: ") and needle in err, err
    assert "Traceback" not in err


def test_dump_to_stdout_is_the_default_config(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run_cli(["config", "--dump"], capsys)
    assert code == 0 and out == dump_config()
    assert tomllib.loads(out)["gait"]["n_steps"] == 20
    code, out, _ = run_cli(["config", "--dump", "--for", "sweep"], capsys)
    assert code == 0 and tomllib.loads(out)["gait"]["n_steps"] == 9


def test_dump_out_never_overwrites_without_force(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    p = tmp_path / "c.toml"
    assert run_cli(["config", "--dump", "--out", str(p)], capsys)[0] == 0
    assert load_config(p) == RunConfig()
    p.write_text("# mine\n")
    one_line_exit_2(["config", "--dump", "--out", str(p)], capsys, "exists (--force overwrites")
    assert p.read_text() == "# mine\n"
    assert run_cli(["config", "--dump", "--out", str(p), "--force"], capsys)[0] == 0
    assert load_config(p) == RunConfig()


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["config"], "one of the arguments --dump --check is required"),
        (["config", "--dump", "--for", "bench9"], "--for 'bench9' is not one of walk, sweep"),
        (["config", "--dump", "--out", "{tmp}"], "is a folder, expected a file"),
        (["config", "--dump", "--out", "{tmp}/no/c.toml"], "does not exist"),
        (["config", "--check", "{tmp}/none.toml"], "none.toml: no such file"),
        (["config", "--check", "{tmp}/bad.toml"], "bad.toml: gait.step_time = 9.0 is out of range"),
        (["config", "--check", "{tmp}/bad.toml", "--out", "x"], "apply to --dump only"),
        (["config", "--dump", "--check", "x"], "not allowed with argument"),
    ],
)
def test_config_command_errors(
    argv: list[str], needle: str, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    (tmp_path / "bad.toml").write_text("[gait]\nstep_time = 9.0\n")
    one_line_exit_2([a.replace("{tmp}", str(tmp_path)) for a in argv], capsys, needle)


def test_check_says_what_differs(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    p = tmp_path / "c.toml"
    p.write_text("[control]\nincl_kp = 500.0\n[robot.servo_knee]\nkp = 9.0e4\n")
    code, out, _ = run_cli(["config", "--check", str(p)], capsys)
    assert code == 0 and "1 value(s) differ from the walk defaults: control.incl_kp" in out


BAD_FILES = [
    ("[gait]\nstep_lenght = 0.3\n", "unknown key gait.step_lenght"),
    ("[control]\nincl_kp = -1.0\n", "control.incl_kp = -1.0 is out of range [0, 100000] N m / rad"),
    ("[control]\nincl_kp = nan\n", "control.incl_kp = nan is out of range"),
    ("[robot]\nmass_shank = 0.0\n", "robot.mass_shank = 0.0 is out of range [0.05, 100] kg"),
    ("[robot.servo_ankle]\nkv = 'high'\n", "robot.servo_ankle.kv must be a number"),
    ("[sim]\nphysics_substeps = 1.5\n", "sim.physics_substeps must be an integer in [1, 10]"),
    ("[gait]\ncog_height = 1.25\n", "gait.cog_height = 1.25 is out of range [0.712"),
    ("mode = 3\n", "mode must be a string, got 3"),
    ("[gait\n", "not valid TOML"),
]


@pytest.mark.parametrize(("text", "needle"), BAD_FILES)
@pytest.mark.parametrize("command", ["walk", "sweep", "reproduce"])
def test_a_bad_file_is_one_line_before_any_work(
    command: str, text: str, needle: str, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    p = tmp_path / "c.toml"
    p.write_text(text)
    out = tmp_path / "out"
    argv = {"walk": ["walk", "--json", str(tmp_path / "a.json")],
            "sweep": ["sweep", "--out", str(out), "--workers", "1"],
            "reproduce": ["reproduce", "--out", str(out), "--workers", "1"]}[command]
    one_line_exit_2([*argv, "--config", str(p)], capsys, f"{p}: {needle}")
    assert not (tmp_path / "a.json").exists() and not out.exists()


def _walk_args(argv: list[str]) -> Any:
    return cli.build_parser().parse_args(["walk", *argv])


def test_flags_override_the_file(tmp_path: Path) -> None:
    p = tmp_path / "c.toml"
    p.write_text('mode = "impact"\n[gait]\nn_steps = 3\nstep_time = 0.9\nstep_length = 0.2\n')
    cfg = config_from_args(_walk_args(["--config", str(p), "--steps", "2", "--mode",
                                           "normal"]))
    assert (cfg.mode, cfg.gait.n_steps, cfg.gait.step_time, cfg.gait.step_length) == (
        "normal", 2, 0.9, 0.2)
    cfg = config_from_args(_walk_args(["--config", str(p)]))
    assert (cfg.mode, cfg.gait.n_steps) == ("impact", 3)
    assert config_from_args(_walk_args([])) == RunConfig()


def test_a_flag_error_names_the_flag_a_file_error_the_file(tmp_path: Path) -> None:
    p = tmp_path / "c.toml"
    p.write_text("[gait]\ndsp_fraction = 0.55\n")
    with pytest.raises(UsageError, match=r"^--step-time = 5.0 is out of range \[0.3, 3\] s"):
        config_from_args(_walk_args(["--config", str(p), "--step-time", "5"]))
    # the flag makes the file's DSP fraction leave too short an SSP: named as a field
    with pytest.raises(UsageError, match=r"^gait.dsp_fraction = 0.55 is out of range"):
        config_from_args(_walk_args(["--config", str(p), "--step-time", "0.3"]))
    p.write_text("[gait]\nstep_time = 5.0\n")
    with pytest.raises(ConfigError, match=rf"^{p}: gait.step_time = 5.0 is out of range"):
        config_from_args(_walk_args(["--config", str(p)]))


def _result(path: Path) -> dict[str, Any]:
    doc = json.loads(path.read_text())
    del doc["wall_time_s"], doc["realtime_factor"]
    return doc


def test_a_dumped_file_walks_as_the_defaults_and_a_changed_gain_changes_it(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    c, a, b, k = (tmp_path / n for n in ("c.toml", "a.json", "b.json", "k.json"))
    assert run_cli(["config", "--dump", "--out", str(c)], capsys)[0] == 0
    assert run_cli(["walk", "--config", str(c), "--steps", "2", "--json", str(a)], capsys)[0] == 0
    assert run_cli(["walk", "--steps", "2", "--json", str(b)], capsys)[0] == 0
    assert _result(a) == _result(b)
    text = c.read_text()
    assert "\nincl_kp = 600.0  #" in text
    changed = tmp_path / "k.toml"
    changed.write_text(text.replace("\nincl_kp = 600.0  #", "\nincl_kp = 400.0  #"))
    assert run_cli(["walk", "--config", str(changed), "--steps", "2", "--json", str(k)],
                   capsys)[0] == 0
    ra, rk = _result(a), _result(k)
    assert ra["steps_completed"] == rk["steps_completed"] and not rk["fell"]
    assert rk["max_abs_pitch_deg"] != ra["max_abs_pitch_deg"]


def test_sweep_and_reproduce_walk_the_files_config(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    p = tmp_path / "c.toml"
    p.write_text('mode = "impact"\n[control]\nincl_kp = 500.0\n')
    bases: list[RunConfig] = []

    def run_fn_factory(base: RunConfig, seed: int = 0) -> Any:
        bases.append(base)
        return lambda mode, height: {"fell": True, "joint_limit": False,
                                     "failure_joint": None, "max_abs_pitch_deg": 1.0}

    monkeypatch.setattr(scenarios, "platform_run_fn", run_fn_factory)
    argv = ["sweep", "--mode", "normal", "--stop", "0", "--workers", "1",
            "--out", str(tmp_path / "o"), "--config", str(p)]
    code, _, err = run_cli(argv, capsys)
    assert code == 0, err
    assert bases[0].control.incl_kp == 500.0 and bases[0].gait.n_steps == 9  # the protocol's

    settings: list[rep.ReproduceSettings] = []

    def fake_reproduce(s: rep.ReproduceSettings, progress: Any) -> Any:
        settings.append(s)
        return SimpleNamespace(sweeps={}, errors={}, walk_errors={}, report=s.out / "report.md",
                               wall_time_s=0.0)

    monkeypatch.setattr(rep, "reproduce", fake_reproduce)
    code, out, err = run_cli(["reproduce", "--out", str(tmp_path / "r"), "--workers", "1",
                              "--config", str(p)], capsys)
    assert code == 0, err
    assert settings[0].base.control.incl_kp == 500.0 and settings[0].base.gait.n_steps == 9
    assert f"--config {p}" in settings[0].command


def test_model_builds_the_files_robot(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    p = tmp_path / "c.toml"
    p.write_text("[robot]\nmass_thigh = 6.0\n")
    code, out, _ = run_cli(["model", "--out", str(tmp_path / "m.xml"), "--config", str(p)], capsys)
    assert code == 0 and "mass 62.4 kg" in out  # two thighs 1 kg heavier than 60.4 kg
    p.write_text("[robot]\nmass_thigh = 0.0\n")
    one_line_exit_2(["model", "--out", str(tmp_path / "n.xml"), "--config", str(p)], capsys,
                    "robot.mass_thigh = 0.0 is out of range [0.05, 100] kg")
    assert not (tmp_path / "n.xml").exists()
