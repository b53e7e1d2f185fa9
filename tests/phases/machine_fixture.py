"""The phase machine the phase tests drive: a straight walk planned from standing at x = 0."""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from eventwalk.config import GaitConfig, RunConfig
from eventwalk.paper import paper_config
from eventwalk.phases.machine import PhaseMachine
from eventwalk.planning.footsteps import plan_straight
from eventwalk.planning.pattern import PatternGenerator
from eventwalk.planning.three_mass import ThreeMassParams


def make_machine(
    mode: str = "impact+glide", *, paper: bool = False, n_steps: int = 4, **events: Any
) -> PhaseMachine:
    """A machine of ``mode`` over ``n_steps`` steps with ``events`` overriding the event
    config; ``paper``: every switch beyond the paper off after that."""
    cfg = RunConfig(mode=mode, gait=dataclasses.replace(GaitConfig(), n_steps=n_steps))
    cfg = cfg.replace(events=dataclasses.replace(cfg.events, **events))
    cfg = paper_config(cfg) if paper else cfg
    left0, right0 = np.array([0.0, 0.095, 0.0]), np.array([0.0, -0.095, 0.0])
    masses = ThreeMassParams(m_body=51.0, m_foot=4.6, foot_height=0.26)
    pattern = PatternGenerator(cfg.gait, cfg.collocation, masses,
                               plan_straight(cfg.gait, left0, right0), left0=left0, right0=right0)
    pattern.start()
    return PhaseMachine(cfg, pattern)


def compress(seq: list[Any]) -> list[Any]:
    """``seq`` with each run of equal items (a phase held over cycles) kept once."""
    out: list[Any] = []
    for p in seq:
        if not out or out[-1] != p:
            out.append(p)
    return out
