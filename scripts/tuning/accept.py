# ruff: noqa: E501
"""The lead's scripts/acceptance.py table, optionally with the tuning-only controller patches.

Usage: .venv/bin/python scripts/tuning/accept.py [PATCH_SPEC]   e.g. 'ff=split off=0 rp=x'
"""

from __future__ import annotations

import runpy
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

HERE = Path(__file__).parent
sys.path.insert(0, str(HERE))
SPEC = sys.argv[1] if len(sys.argv) > 1 else ""


def _init(spec: str) -> None:
    sys.path.insert(0, str(HERE))
    from sweep import apply_patches

    apply_patches(spec)


class _Pool(ProcessPoolExecutor):
    def __init__(self, workers: int) -> None:
        super().__init__(workers, initializer=_init, initargs=(SPEC,))


if __name__ == "__main__":
    import concurrent.futures

    concurrent.futures.ProcessPoolExecutor = _Pool  # type: ignore[misc]
    sys.argv = [sys.argv[0]]
    runpy.run_path(str(HERE.parent / "acceptance.py"), run_name="__main__")
