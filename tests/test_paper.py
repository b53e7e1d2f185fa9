"""The list of responses beyond the paper and the paper's controller."""

from __future__ import annotations

import dataclasses

import pytest

from eventwalk.config import RunConfig
from eventwalk.paper import BEYOND_PAPER, EXPERIMENTAL, paper_config


def test_every_listed_switch_is_a_boolean_on_by_default() -> None:
    cfg = RunConfig()
    for dotted in BEYOND_PAPER:
        section, name = dotted.split(".")
        assert getattr(getattr(cfg, section), name) is (dotted not in EXPERIMENTAL)
    off = paper_config(cfg)
    for dotted in BEYOND_PAPER:
        section, name = dotted.split(".")
        assert getattr(getattr(off, section), name) is False
    if not BEYOND_PAPER:  # today: the paper's controller is the default one
        assert off == cfg


def test_paper_config_turns_switches_off() -> None:
    cfg = RunConfig()
    off = paper_config(cfg, ("events.glide_lateral",))
    assert off.events.glide_lateral is False and cfg.events.glide_lateral is True
    assert off.replace(events=cfg.events) == cfg
    with pytest.raises(TypeError, match="events.energy_k is not a boolean switch"):
        paper_config(cfg, ("events.energy_k",))


def test_the_switches_of_issue_9_are_listed() -> None:
    on_by_default = {"events.capture_step", "events.stub_relift", "events.ankle_conform",
                     "events.glide_estimated_com", "events.edge_hold", "events.heel_lift",
                     "events.stance_hold", "events.dcm_feedback", "events.reglide",
                     "events.stop_at_contact"}
    assert set(BEYOND_PAPER) == on_by_default | {"events.partial_foothold",
                                                 "events.glide_deadband", "events.ft_inertia"}
    assert set(EXPERIMENTAL) <= set(BEYOND_PAPER)
    # the capture step, the stub response, the ankle conform, the glide from the estimated
    # CoM, the edge hold, the heel lift, the stance hold, the DCM feedback, the re-glide and
    # the stop at contact are on by default, the other three experimental
    assert set(BEYOND_PAPER) - set(EXPERIMENTAL) == on_by_default
    ev = RunConfig().events
    assert ev.capture_step and ev.stub_relift and ev.ankle_conform and ev.edge_hold
    assert ev.glide_estimated_com and ev.heel_lift and ev.dcm_feedback and ev.stance_hold
    assert ev.reglide and ev.stop_at_contact
    assert ev.glide_estimated_com
    assert not ev.partial_foothold and not ev.glide_deadband and not ev.ft_inertia
    paper = paper_config(RunConfig()).events
    assert not (paper.capture_step or paper.stub_relift or paper.ankle_conform
                or paper.edge_hold or paper.glide_estimated_com or paper.dcm_feedback
                or paper.reglide)
    assert paper_config(RunConfig()) != RunConfig()
    # a switch turned on in a config file is off again with --paper
    for name in ("capture_step", "stub_relift", "ankle_conform", "glide_estimated_com",
                 "edge_hold", "partial_foothold", "glide_deadband", "dcm_feedback", "reglide"):
        on = RunConfig().replace(events=dataclasses.replace(RunConfig().events, **{name: True}))
        assert getattr(paper_config(on).events, name) is False


def test_reproduces_walk_commands_name_the_papers_controller() -> None:
    # reproduce() runs paper_config(base); the walk command it prints for a figure says so
    from pathlib import Path

    from eventwalk.experiments.report_sections import walk_command as _walk_command
    from eventwalk.experiments.scenarios import PLATFORM_CONFIG, RunSpec

    spec = RunSpec("platform", "impact+glide", 0.05)
    events = dataclasses.replace(PLATFORM_CONFIG.events, glide_deadband=True)
    ours = PLATFORM_CONFIG.replace(events=events)  # a base with a switch on
    paper = _walk_command(spec, paper_config(ours), Path("p.png"))
    assert paper is not None and "--paper" in paper  # the default has the capture step on
    assert _walk_command(spec, paper_config(PLATFORM_CONFIG), Path("p.png")) == paper
