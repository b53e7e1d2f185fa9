"""Progress and summaries of sweeps on a terminal or in a log.

:class:`SweepProgressPrinter` is the progress display of ``eventwalk sweep`` and
``eventwalk reproduce`` (a bar on a terminal, a plain line per finished run otherwise);
:func:`sweep_summary` is the one line that ends a sweep.
"""

from __future__ import annotations

import sys
from collections.abc import Mapping
from typing import Any, TextIO

from eventwalk.experiments.scenarios import fmt_cm
from eventwalk.experiments.sweep import SweepProgress, SweepResult


class SweepProgressPrinter:
    """A progress bar on a terminal, a plain line per finished run otherwise.

    Call it with each :class:`~eventwalk.experiments.sweep.SweepProgress`; call
    :meth:`finish` after each sweep (ends the bar's line).
    """

    def __init__(self, stream: TextIO, tty: bool | None = None, width: int = 28) -> None:
        self.stream = stream
        self.tty = stream.isatty() if tty is None else tty
        self.width = width
        self._open = False
        self._computed = 0
        self._cached = 0

    @staticmethod
    def _status(r: Mapping[str, Any]) -> str:
        if r.get("fell"):
            return "fell"
        if r.get("joint_limit"):
            return f"joint limit ({r.get('failure_joint') or '?'})"
        return "walked"

    def __call__(self, p: SweepProgress) -> None:
        if p.cached:
            self._cached += 1
        else:
            self._computed += 1
        status = self._status(p.result)
        if self.tty:
            filled = min(self.width, round(self.width * p.done / max(1, p.n_heights)))
            bar = "#" * filled + "." * (self.width - filled)
            line = (
                f"\r{p.mode:<12} [{bar}] {p.done}/{p.n_heights}  h={fmt_cm(p.height_m)} cm "
                f"{status}  ({self._computed} computed, {self._cached} stored)"
            )
            self.stream.write(line.ljust(110))
            self._open = True
        else:
            pitch = p.result.get("max_abs_pitch_deg")
            ptxt = "" if pitch is None else f" max|pitch|={float(pitch):.2f} deg"
            wall = p.result.get("wall_time_s")
            wtxt = "" if wall is None or p.cached else f" {float(wall):.1f} s"
            src = "stored" if p.cached else "computed"
            self.stream.write(
                f"sweep {p.mode} h={p.height_m:.4f} m: {status}{ptxt}{wtxt} ({src}) "
                f"[{p.done}/{p.n_heights}]\n"
            )
        self.stream.flush()

    def note(self, text: str) -> None:
        """A line of its own (ends an open bar first)."""
        self.finish()
        self.stream.write(text + "\n")
        self.stream.flush()

    def warn(self, text: str) -> None:
        """``eventwalk: warning: text`` on a line of its own."""
        self.note(f"eventwalk: warning: {text}")

    def finish(self) -> None:
        if self._open:
            self.stream.write("\n")
            self.stream.flush()
        self._open = False
        self._computed = self._cached = 0


def sweep_summary(res: SweepResult) -> str:
    """One line: the answer of a sweep and how many runs it computed."""
    if res.failure == "stop":
        what = f"no failure up to {fmt_cm(res.runs[-1]['height_m'] if res.runs else None)} cm"
    else:
        kind = "fall" if res.failure == "fall" else f"joint limit ({res.failure_joint})"
        what = f"{kind} at {fmt_cm(res.failure_height_m)} cm"
    return (
        f"{res.mode}: max height {fmt_cm(res.max_height_m)} cm ({what}); {len(res.runs)} runs, "
        f"{res.n_computed} computed, {res.n_cached} from the store"
    )


def stderr_progress() -> SweepProgressPrinter:
    """The progress display on ``sys.stderr`` (a bar on a terminal)."""
    return SweepProgressPrinter(sys.stderr)
