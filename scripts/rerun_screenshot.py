"""Render a screenshot of a walk's Rerun recording headless (the README's picture).

Needs the ``rerun`` extra and a Vulkan driver (on Debian a software one:
``apt-get install mesa-vulkan-drivers``). The viewer runs headless, listens on loopback
only, opens the recording, is paused at ``--time`` and saves the whole window.

    python scripts/rerun_screenshot.py walk.rrd docs/img/rerun_walk.png --time 4.2
"""

from __future__ import annotations

import argparse
import shutil
import sys
import time
from pathlib import Path

import rerun as rr

from eventwalk.experiments.rerun_recording import TIMELINE


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("rrd", type=Path)
    ap.add_argument("png", type=Path)
    ap.add_argument("--time", type=float, default=4.0, help="simulated time shown [s]")
    ap.add_argument("--size", default="1600x900", help="window size in points")
    ap.add_argument("--port", type=int, default=9899)
    args = ap.parse_args()
    beside = Path(sys.executable).parent / "rerun"  # the venv's viewer, also off PATH
    exe = str(beside) if beside.exists() else shutil.which("rerun")
    viewer = rr.Viewer.spawn(
        headless=True, executable_path=exe, port=args.port, hide_welcome_screen=True,
        detach_process=False,
        extra_args=["--bind", "127.0.0.1", "--renderer", "vulkan", "--window-size", args.size],
    )
    try:
        viewer.open(str(args.rrd.resolve()))
        deadline = time.monotonic() + 60.0
        while viewer.get_state().loading and time.monotonic() < deadline:
            time.sleep(0.5)
        viewer.set_time(TIMELINE, duration=args.time, play_state="paused")
        time.sleep(3.0)  # let the software renderer draw the paused frame
        viewer.save_screenshot(str(args.png.resolve()))
    finally:
        viewer.quit()
    print(f"wrote {args.png}")


if __name__ == "__main__":
    main()
