"""Walk plots: drawn on Figure objects, the global matplotlib backend left alone."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np

from eventwalk.experiments.walk import LOG_COLUMNS, PHASES, WalkLog, WalkResult

_KEEPS_BACKEND = """
import sys
import matplotlib
matplotlib.use("svg")
import {module}
assert matplotlib.get_backend() == "svg", matplotlib.get_backend()
assert "matplotlib.pyplot" not in sys.modules
"""


def keeps_backend(module: str) -> None:
    """Importing ``module`` in a fresh interpreter leaves the chosen backend and pyplot."""
    code = _KEEPS_BACKEND.format(module=module)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr


def test_import_leaves_the_backend() -> None:
    keeps_backend("eventwalk.experiments.plots")


def _result() -> WalkResult:
    return WalkResult(mode="normal", terrain="flat", fell=False, joint_limit=False,
                      steps_completed=3, distance_m=0.5, max_abs_pitch_deg=1.0,
                      max_abs_roll_deg=0.5, sim_time_s=2.0, wall_time_s=0.5,
                      realtime_factor=4.0, events=[])


def test_plot_walk_writes_a_png_whatever_the_backend(tmp_path: Path) -> None:
    import matplotlib

    from eventwalk.experiments.plots import plot_walk

    col = {c: i for i, c in enumerate(LOG_COLUMNS)}
    t = np.arange(0.0, 2.0, 0.001)
    data = np.zeros((len(t), len(LOG_COLUMNS)))
    data[:, col["t"]] = t
    data[:, col["phase"]] = np.where(t < 1.0, PHASES.index("DSP"), PHASES.index("SSP"))
    data[:, col["pitch_deg"]] = np.sin(t)
    before = matplotlib.get_backend()
    plot_walk(WalkLog(data), _result(), tmp_path / "w.png")
    assert matplotlib.get_backend() == before
    png = (tmp_path / "w.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 10_000
