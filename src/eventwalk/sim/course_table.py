"""The ``[course]`` table of a terrain file: what a benchmark course adds to its boxes.

A course of ``eventwalk bench`` (:mod:`eventwalk.courses`) is a terrain plus the gait the
robot walks it with and the nuisances it meets: the seed of the sensor noise, the
friction of the ground and an error of the upper body's mass that the controller is not
told. ``eventwalk bench --export`` writes them into the terrain file::

    [course]
    family = "drop"             # which generator made it (informative)
    seed = 3                    # the course seed (informative)
    generator = 1               # the generator version (informative)
    difficulty_m = 0.046        # the family's main parameter [m] (informative)
    step_length = 0.27          # gait.step_length [m]
    step_time = 0.83            # gait.step_time [s]
    n_steps = 9                 # gait.n_steps
    stand_time = 1.0            # gait.stand_time [s]
    noise_seed = 12345          # seed of the sensor noise (walk --seed)
    friction = 0.8              # the ground plane's friction (the boxes carry their own)
    mass_error = 0.04           # the simulated upper body is 4 % heavier than planned for

and ``eventwalk walk --terrain FILE`` replays the course: :meth:`CourseTable.run_config`
puts the gait into the controller's configuration, :meth:`CourseTable.plant` gives the
simulated robot's parameters (the controller keeps the nominal ones).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

from eventwalk.config import ConfigError, RunConfig
from eventwalk.robot.params import RobotParams

MAX_MASS_ERROR = 0.5
"""Largest upper-body mass error a terrain file may give (a share of the nominal mass)."""
MAX_NOISE_SEED = 2**63 - 1
FRICTION_RANGE = (0.05, 3.0)
"""The friction a terrain file may give the ground (``RobotParams.friction``'s range)."""
GAIT_KEYS = ("step_length", "step_time", "n_steps", "stand_time")
INFO_KEYS = ("family", "seed", "generator", "difficulty_m")
NUISANCE_KEYS = ("noise_seed", "friction", "mass_error")
KEYS = INFO_KEYS + GAIT_KEYS + NUISANCE_KEYS


@dataclass(frozen=True)
class CourseTable:
    """The gait and nuisances of one course (the ``[course]`` table)."""

    family: str
    seed: int
    generator: int
    difficulty_m: float
    step_length: float
    step_time: float
    n_steps: int
    stand_time: float
    noise_seed: int
    friction: float
    """Sliding friction of the ground plane (and of every box of the course)."""
    mass_error: float
    """Relative error of the simulated upper body's mass: ``m = (1 + e) m_nominal``."""

    def run_config(self, base: RunConfig) -> RunConfig:
        """``base`` with this course's gait (validated)."""
        gait = dataclasses.replace(
            base.gait, step_length=self.step_length, step_time=self.step_time,
            n_steps=self.n_steps, stand_time=self.stand_time,
        )
        return base.replace(gait=gait).validate()

    def plant(self, nominal: RobotParams) -> RobotParams:
        """The simulated robot: ``nominal`` with this course's friction and mass error."""
        return dataclasses.replace(
            nominal, friction=self.friction,
            mass_upper_body=nominal.mass_upper_body * (1.0 + self.mass_error),
        )

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)

    def to_toml(self) -> str:
        """The ``[course]`` table as TOML text (floats in full precision)."""
        lines = ["[course]"]
        for k, v in self.to_dict().items():
            lines.append(f"{k} = {_toml_value(v)}")
        return "\n".join(lines) + "\n"


def _toml_value(v: object) -> str:
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, float):
        return repr(v)  # shortest round-tripping text
    return str(v)


def _number(where: str, key: str, v: object, lo: float, hi: float) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ConfigError(f"{where}: {key!r} must be a number in [{lo:g}, {hi:g}], got {v!r}")
    if not (math.isfinite(v) and lo <= v <= hi):
        raise ConfigError(f"{where}: {key!r} = {v!r} is out of range [{lo:g}, {hi:g}]")
    return float(v)


def _integer(where: str, key: str, v: object, lo: int, hi: int) -> int:
    if isinstance(v, bool) or not isinstance(v, int):
        raise ConfigError(f"{where}: {key!r} must be an integer in [{lo}, {hi}], got {v!r}")
    if not lo <= v <= hi:
        raise ConfigError(f"{where}: {key!r} = {v} is out of range [{lo}, {hi}]")
    return v


def parse_course_table(where: str, raw: object) -> CourseTable:
    """A validated :class:`CourseTable` from a terrain file's ``[course]`` table.

    Raises :class:`~eventwalk.config.ConfigError` with a one-line message naming the key
    and its range (``where`` names the file). The gait values are checked against the
    ranges of :class:`~eventwalk.config.GaitConfig`.
    """
    if not isinstance(raw, dict):
        raise ConfigError(f"{where}: must be a table with keys {', '.join(KEYS)}")
    for key in raw:
        if key not in KEYS:
            raise ConfigError(f"{where}: unknown key {key!r} (allowed: {', '.join(KEYS)})")
    missing = [k for k in KEYS if k not in raw]
    if missing:
        raise ConfigError(f"{where}: missing {', '.join(repr(k) for k in missing)}")
    family = raw["family"]
    if not isinstance(family, str) or not family:
        raise ConfigError(f"{where}: 'family' must be a non-empty string, got {family!r}")
    table = CourseTable(
        family=family,
        seed=_integer(where, "seed", raw["seed"], 0, MAX_NOISE_SEED),
        generator=_integer(where, "generator", raw["generator"], 1, 10**6),
        difficulty_m=_number(where, "difficulty_m", raw["difficulty_m"], 0.0, 1.0),
        step_length=_number(where, "step_length", raw["step_length"], -1e3, 1e3),
        step_time=_number(where, "step_time", raw["step_time"], 0.0, 1e3),
        n_steps=_integer(where, "n_steps", raw["n_steps"], 0, 10**6),
        stand_time=_number(where, "stand_time", raw["stand_time"], 0.0, 1e3),
        noise_seed=_integer(where, "noise_seed", raw["noise_seed"], 0, MAX_NOISE_SEED),
        friction=_number(where, "friction", raw["friction"], *FRICTION_RANGE),
        mass_error=_number(where, "mass_error", raw["mass_error"], -MAX_MASS_ERROR,
                           MAX_MASS_ERROR),
    )
    try:  # the gait against GaitConfig's own ranges
        table.run_config(RunConfig())
    except ConfigError as e:
        msg = str(e).replace("gait.", "", 1)
        raise ConfigError(f"{where}: {msg}") from None
    return table
