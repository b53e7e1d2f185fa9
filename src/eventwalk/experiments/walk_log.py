"""The per-cycle log of a walk (``walk --log PATH.csv``): one row per 1 ms control cycle.

Columns (:data:`LOG_COLUMNS`, world frame, SI units; the first is the time ``t`` [s]):

* the controller's view (:class:`~eventwalk.walking.telemetry.Telemetry`): ``phase``,
  ``step``, ZMP reference and measured (``zmp_ref_x/y``, ``zmp_x/y``, from the F/T sensors),
  CoG reference and estimate (``cog_ref_x/y/z``, ``cog_x/y/z``), the IMU inclination
  (``pitch_deg``, ``roll_deg``), contact flags, each foot's world normal force
  (``left_fz``, ``right_fz``) and centre of pressure (``cop_left_x/y``, ``cop_right_x/y``,
  empty when the foot carries no load), the swing-foot references (``foot_ref_left_x/y/z``,
  ``foot_ref_right_x/y/z``: the commanded ankle ground points, stabilizer offsets included)
  and ``joint_limit``;
* the feet by the controller's kinematics (``foot_left_x/y/z``, ``foot_right_x/y/z``: ankle
  ground points);
* ground truth (``true_pitch_deg``, ``true_roll_deg``, ``true_com_x/y/z``);
* per joint of :data:`~eventwalk.robot.params.JOINT_NAMES`: the command ``q_des_<joint>``
  (:class:`~eventwalk.records.CommandRecord`), the encoder ``q_<joint>``
  (:class:`~eventwalk.records.SensorRecord`) [rad] and the actuators' torque
  ``tau_<joint>`` [N m] (the simulator's ``qfrc_actuator``);
* ``event``: empty, or at the cycle a step's touchdown was recorded its kind
  (``nominal``, ``early`` or ``late``).

In memory the log is one float64 array allocated once for the longest walk the run can
make (:class:`LogRecorder`); texts (``phase``, ``event``) are stored as codes.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from eventwalk.records import CommandRecord, FloatArray, SensorRecord
from eventwalk.robot.params import JOINT_NAMES
from eventwalk.types import Touchdown

if TYPE_CHECKING:
    from eventwalk.walking.telemetry import Telemetry

PHASES = ("DSP", "SSP", "impact", "glide")
EVENT_KINDS = ("", *(k.value for k in Touchdown))
"""``event`` column codes: 0 no event in that cycle, else the touchdown's kind."""
_BASE = (
    "t", "phase", "step", "zmp_ref_x", "zmp_ref_y", "zmp_x", "zmp_y",
    "cog_ref_x", "cog_ref_y", "cog_ref_z", "cog_x", "cog_y", "cog_z",
    "pitch_deg", "roll_deg", "left_contact", "right_contact", "left_fz", "right_fz",
    "foot_left_x", "foot_left_y", "foot_left_z", "foot_right_x", "foot_right_y",
    "foot_right_z", "true_pitch_deg", "true_roll_deg", "true_com_x", "true_com_y",
    "true_com_z", "joint_limit",
    "cop_left_x", "cop_left_y", "cop_right_x", "cop_right_y",
    "foot_ref_left_x", "foot_ref_left_y", "foot_ref_left_z",
    "foot_ref_right_x", "foot_ref_right_y", "foot_ref_right_z",
)  # fmt: skip
LOG_COLUMNS = (
    *_BASE,
    *(f"q_des_{j}" for j in JOINT_NAMES),
    *(f"q_{j}" for j in JOINT_NAMES),
    *(f"tau_{j}" for j in JOINT_NAMES),
    "event",
)
COLUMN_INDEX = {name: i for i, name in enumerate(LOG_COLUMNS)}
_NJ = len(JOINT_NAMES)
_Q_DES = slice(len(_BASE), len(_BASE) + _NJ)
_Q = slice(_Q_DES.stop, _Q_DES.stop + _NJ)
_TAU = slice(_Q.stop, _Q.stop + _NJ)
_EVENT = COLUMN_INDEX["event"]
_INT_COLUMNS = ("step", "left_contact", "right_contact", "joint_limit")
_PHASE_CODE = {p: float(i) for i, p in enumerate(PHASES)}
_EVENT_CODE = {k: float(i) for i, k in enumerate(EVENT_KINDS)}


@dataclass
class WalkLog:
    """The per-cycle time series of a walk (an ``(n, len(LOG_COLUMNS))`` array)."""

    data: FloatArray

    def column(self, name: str) -> FloatArray:
        return self.data[:, COLUMN_INDEX[name]]

    @property
    def phases(self) -> list[str]:
        return [PHASES[int(c)] for c in self.column("phase")]

    @property
    def events(self) -> list[str]:
        """The ``event`` column as texts (``""`` in the cycles without a touchdown)."""
        return [EVENT_KINDS[int(c)] for c in self.column("event")]

    def write_csv(self, path: str | Path) -> None:
        """Write the CSV: a plain header of :data:`LOG_COLUMNS`, then one row per cycle.

        Numbers with 6 significant digits (integers as such), ``phase`` and ``event`` as
        texts, values not defined in a cycle (a CoP of an unloaded foot) as empty fields.
        """
        ip, ie = COLUMN_INDEX["phase"], _EVENT
        ints = {COLUMN_INDEX[c] for c in _INT_COLUMNS}
        with open(path, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(LOG_COLUMNS)
            for row in self.data.tolist():
                out: list[str] = []
                for i, v in enumerate(row):
                    if i == ip:
                        out.append(PHASES[int(v)])
                    elif i == ie:
                        out.append(EVENT_KINDS[int(v)])
                    elif v != v:  # NaN
                        out.append("")
                    elif i in ints:
                        out.append(str(int(v)))
                    else:
                        out.append(f"{v:.6g}")
                w.writerow(out)


class LogRecorder:
    """Fills a :class:`WalkLog` row by row, in an array allocated once for ``capacity``
    cycles (``record`` past it raises IndexError)."""

    def __init__(self, capacity: int, ankle_height: float) -> None:
        self._data = np.full((max(0, capacity), len(LOG_COLUMNS)), np.nan)
        self._n = 0
        self._ankle_h = ankle_height

    def record(
        self,
        tel: Telemetry,
        sensors: SensorRecord,
        cmd: CommandRecord,
        torques: FloatArray,
        feet: tuple[Sequence[float], Sequence[float]],
        truth: tuple[float, float, FloatArray],
        event: str = "",
    ) -> None:
        """One cycle: the telemetry, the sensors' encoders, the command, the joint torques,
        the estimated ankle points ``feet`` (left, right) and the ground truth
        ``(pitch, roll, com)`` [rad, rad, m]; ``event`` a touchdown kind or ``""``."""
        row = self._data[self._n]
        h = self._ankle_h
        al, ar = feet
        pitch, roll, com = truth
        zr, zm, cr, cg = tel.zmp_ref, tel.zmp, tel.cog_ref, tel.cog
        cl, cp, fl, fr = tel.cop_left, tel.cop_right, tel.foot_ref_left, tel.foot_ref_right
        com0, com1, com2 = com.tolist()
        row[: len(_BASE)] = (
            tel.t, _PHASE_CODE[tel.phase], tel.step, zr[0], zr[1], zm[0], zm[1],
            cr[0], cr[1], cr[2], cg[0], cg[1], cg[2], tel.pitch_deg, tel.roll_deg,
            tel.contact_left, tel.contact_right, tel.fz_left, tel.fz_right,
            al[0], al[1], al[2] - h, ar[0], ar[1], ar[2] - h,
            math.degrees(pitch), math.degrees(roll), com0, com1, com2, tel.joint_limit,
            cl[0], cl[1], cp[0], cp[1], fl[0], fl[1], fl[2], fr[0], fr[1], fr[2],
        )  # fmt: skip
        row[_Q_DES] = cmd.q_des
        row[_Q] = sensors.q
        row[_TAU] = torques
        row[_EVENT] = _EVENT_CODE[event]
        self._n += 1

    def log(self) -> WalkLog:
        """The rows recorded so far (the array itself when full, else a trimmed copy)."""
        n = self._n
        return WalkLog(self._data if n == len(self._data) else self._data[:n].copy())
