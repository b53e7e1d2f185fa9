"""The list of responses beyond the paper and the paper's controller."""

from __future__ import annotations

import pytest

from eventwalk.config import RunConfig
from eventwalk.paper import BEYOND_PAPER, paper_config


def test_every_listed_switch_is_a_boolean_on_by_default() -> None:
    cfg = RunConfig()
    for dotted in BEYOND_PAPER:
        section, name = dotted.split(".")
        assert getattr(getattr(cfg, section), name) is True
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
