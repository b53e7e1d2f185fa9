"""``eventwalk model``: write the generated MJCF, the robot standing on the ground plane."""

from __future__ import annotations

import argparse
from typing import Any

from eventwalk.cli.errors import EXIT_OK
from eventwalk.cli.flags import path_arg
from eventwalk.cli.paths import check_model_paths
from eventwalk.config import RunConfig
from eventwalk.config_file import add_config_argument, config_of_args


def add_model_command(sub: Any) -> None:
    """Add the ``model`` subcommand to an argparse subparsers object."""
    model = sub.add_parser("model", help="write the generated MuJoCo model (MJCF)")
    model.add_argument("--out", type=path_arg, required=True, help="the MJCF file to write")
    add_config_argument(model)  # its [robot] tables


def cmd_model(args: argparse.Namespace) -> int:
    from eventwalk.robot.model import compile_model, describe
    from eventwalk.sim.scene import build_scene

    check_model_paths(args)
    cfg = config_of_args(args, RunConfig())
    params = cfg.robot
    # the robot on the ground plane, as a viewer loads it, standing
    args.out.write_text(with_stand_keyframe(build_scene(params), cfg))
    info = describe(compile_model(params))
    print(f"wrote {args.out}")
    print(f"mass {info['total_mass_kg']:.1f} kg, height {info['height_m']:.2f} m, "
          f"{len(info['joints'])} joints:")
    for j in info["joints"]:
        print(f"  {j['name']:<18} [{j['range_deg'][0]:7.1f}, {j['range_deg'][1]:7.1f}] deg")
    return EXIT_OK


def with_stand_keyframe(xml: str, cfg: RunConfig | None = None) -> str:
    """The MJCF ``xml`` with a keyframe ``stand``: the walk's start pose (base, joints, the
    servos' commands and motor states holding it), so a viewer opens the robot standing
    (MuJoCo's simulate/viewer: load key 0)."""
    import xml.etree.ElementTree as ET

    from eventwalk.sim.simulator import Simulator
    from eventwalk.walking.controller import WalkingController

    cfg = cfg or RunConfig()
    sim = Simulator(cfg.robot, cfg.sim)
    sim.reset(*WalkingController(cfg).initial_pose())
    d = sim.data

    def text(values: Any) -> str:
        return " ".join(f"{float(v):.9g}" for v in values)

    root = ET.fromstring(xml)
    key = ET.SubElement(ET.SubElement(root, "keyframe"), "key", name="stand")
    key.set("qpos", text(d.qpos))
    key.set("ctrl", text(d.ctrl))
    if len(d.act):
        key.set("act", text(d.act))
    ET.indent(root)
    return ET.tostring(root, encoding="unicode")
