"""How a walk's Rerun recording is laid out: which log columns share a plot, and the
default view (the 3-D scene beside the ZMP, CoG, foot forces and inclination plots)."""

from __future__ import annotations

from typing import Any

from eventwalk.experiments.walk_log import LOG_COLUMNS
from eventwalk.robot.params import JOINT_NAMES


def series_entity(column: str) -> str:
    """The entity of a log column's time series: one plot per entity, the columns of an
    entity its named lines (a joint's ``q_des`` and ``q``; all joint torques; the ZMP...)."""
    for prefix in ("q_des_", "q_"):
        joint = column[len(prefix):]
        if column.startswith(prefix) and joint in JOINT_NAMES:
            return f"series/joints/{joint}"
    if column.startswith("tau_") and column[4:] in JOINT_NAMES:
        return "series/torque"
    for start, group in (("zmp", "zmp"), ("cog", "cog"), ("true_com", "cog"), ("cop", "cop"),
                         ("foot", "feet")):
        if column.startswith(start):
            return f"series/{group}"
    if column.endswith("_fz"):
        return "series/force"
    if column.endswith("_contact"):
        return "series/contact"
    if column.endswith("_deg"):
        return "series/inclination"
    return "series/state"


def series_groups() -> dict[str, list[str]]:
    """Entity -> the log columns it plots (every column but ``t``, once)."""
    groups: dict[str, list[str]] = {}
    for name in LOG_COLUMNS[1:]:
        groups.setdefault(series_entity(name), []).append(name)
    return groups


def blueprint() -> Any:
    """The default layout: the 3-D scene, tracking the robot, beside ZMP, CoG, foot forces
    and inclination (a ``rerun.blueprint.Blueprint``; needs the ``rerun`` extra)."""
    import rerun.blueprint as rrb

    plots = [rrb.TimeSeriesView(origin=f"series/{g}", name=name) for g, name in (
        ("zmp", "ZMP"), ("cog", "CoG"), ("force", "foot forces"), ("inclination", "upper body"),
    )]  # fmt: skip
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Spatial3DView(origin="world", name="robot", eye_controls=rrb.EyeControls3D(
                position=(1.8, -2.6, 1.5), look_target=(0.3, 0.0, 0.6), eye_up=(0, 0, 1),
                tracking_entity="world/robot/upper_body")),
            rrb.Vertical(*plots),
            column_shares=[3, 2],
        ),
        collapse_panels=True,
    )
