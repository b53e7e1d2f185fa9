"""impact+glide+height: the glide that lowers the body (G1), against impact+glide."""

from __future__ import annotations

import dataclasses

import pytest

from eventwalk.config import GaitConfig, RunConfig
from eventwalk.experiments.walk import run_walk
from eventwalk.phases.glide import Glide
from eventwalk.phases.glide_height import HeightGlide
from eventwalk.phases.machine import PhaseMachine
from eventwalk.planning.height_plan import HeightPlan
from eventwalk.sim.terrain import flat, platform
from eventwalk.types import PhaseName
from eventwalk.walking.controller import WalkingController

SHORT = dataclasses.replace(GaitConfig(), n_steps=3)


def test_the_mode_has_the_glide_transitions_and_the_height_glide() -> None:
    cfg = RunConfig(mode="impact+glide+height").validate()
    assert cfg.impact_enabled and cfg.glide_enabled and cfg.height_enabled
    ctl = WalkingController(cfg)
    assert isinstance(ctl.machine.phases[PhaseName.GLIDE], HeightGlide)
    assert isinstance(ctl.pattern.height_plan, HeightPlan)
    paper = WalkingController(RunConfig(mode="impact+glide"))
    glide = paper.machine.phases[PhaseName.GLIDE]
    assert type(glide) is Glide and paper.pattern.height_plan is None
    assert isinstance(PhaseMachine(cfg, ctl.pattern).phases[PhaseName.GLIDE], HeightGlide)


def test_on_flat_ground_its_figures_are_impact_glides() -> None:
    """Required (issue 10): on flat ground it walks as impact+glide. The only glide there is
    one of 4 ms at the first step's touchdown, in which this mode lowers the foot without the
    fixed body share: distance and ZMP RMS to 0.02 mm (measured: 5 and 10 um), pitch and
    roll to 0.001 deg, the steps' events in kind and to 2 ms in time (measured: equal)."""
    res = {}
    for mode in ("impact+glide", "impact+glide+height"):
        # the height mode's glide takes eq. (8) from the command (glide_estimated_com is
        # impact+glide's, phases/glide.py eq. 8a): compare it with that rule
        cfg = RunConfig(mode=mode, gait=SHORT)
        cfg = cfg.replace(events=dataclasses.replace(cfg.events, glide_estimated_com=False))
        result, _ = run_walk(cfg, flat(), keep_log=True)
        res[mode] = result.to_dict()
    a, b = res["impact+glide"], res["impact+glide+height"]
    assert not a["fell"] and not b["fell"] and not a["joint_limit"] and not b["joint_limit"]
    assert [e["kind"] for e in a["events"]] == [e["kind"] for e in b["events"]]
    for ea, eb in zip(a["events"], b["events"], strict=True):
        assert abs(ea["t_s"] - eb["t_s"]) <= 2e-3 and abs(ea["glide_s"] - eb["glide_s"]) <= 2e-3
    assert a["steps_completed"] == b["steps_completed"]
    assert b["distance_m"] == pytest.approx(a["distance_m"], abs=2e-5)
    for k in ("max_abs_pitch_deg", "max_abs_roll_deg"):
        assert b[k] == pytest.approx(a[k], abs=1e-3)
    for k in ("zmp_rms_x_m", "zmp_rms_y_m"):
        assert b[k] == pytest.approx(a[k], abs=2e-5)


def test_a_deep_drop_lowers_the_body_and_returns_it() -> None:
    """A 10 cm drop (the paper's mode falls beyond 8.7): the body sinks into the glide and is
    back at the nominal height above the new ground two steps later."""
    cfg = RunConfig(mode="impact+glide+height", gait=dataclasses.replace(GaitConfig(), n_steps=5))
    result, log = run_walk(cfg, platform(0.10), keep_log=True)
    assert not result.fell and not result.joint_limit
    late = [e for e in result.events if e["kind"] == "late"]
    assert late and late[0]["glide_s"] > 0.1
    assert log is not None
    z = log.column("cog_ref_z")
    glide = [i for i, p in enumerate(log.phases) if p == PhaseName.GLIDE]
    sunk = z[glide[0]] - min(z[i] for i in glide)
    assert sunk > 0.04
    assert abs(z[-1] - (z[0] - 0.10)) < 0.01  # nominal above the new ground at the end
