"""How ``sweep`` and ``bench`` run on a results store: open the ``--db`` store and the
executor, and turn Ctrl-C, SIGTERM, a bad setting or a failed run into the command line's
messages and exit statuses (the finished runs stay in the store)."""

from __future__ import annotations

import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any, TypeVar

from eventwalk.checks import ConfigError
from eventwalk.cli.errors import EXIT_SIGINT, EXIT_SIGTERM, RunFailed, Terminated, UsageError

T = TypeVar("T")


def _open_store(flag: str, db: Path, warn: Callable[[str], None]) -> Any:
    from eventwalk.experiments.store import RunStore, StoreError

    try:
        return RunStore(db, on_warning=warn)
    except StoreError as e:
        raise UsageError(f"{flag} {e}") from None


def run_on_store(
    db: Path,
    pool: tuple[str, int | None],
    address: str | None,
    progress: Any,
    work: Callable[[Any, Any], T],
) -> tuple[T, int] | int:
    """``work(executor, store)`` on the ``--db`` store and a new executor, the way every
    stored command runs: ``(its result, the executor's worker count)``, or the exit code
    after Ctrl-C or SIGTERM (the finished runs stay in the store). A run that raises is
    :class:`RunFailed`, a bad setting :class:`UsageError`."""
    from eventwalk.experiments.executors import make_executor

    store = _open_store("--db", db, progress.warn)
    try:
        executor = make_executor(pool[0], pool[1], address)
    except ConfigError as e:
        store.close()
        raise UsageError(str(e)) from None
    try:
        with store:
            return work(executor, store), executor.workers
    except KeyboardInterrupt as e:
        progress.finish()
        what = "terminated (SIGTERM)" if isinstance(e, Terminated) else "interrupted"
        print(f"eventwalk: {what}; the finished runs are stored in {db} (a rerun "
              "resumes)", file=sys.stderr)
        return EXIT_SIGTERM if isinstance(e, Terminated) else EXIT_SIGINT
    except ConfigError as e:
        progress.finish()
        raise UsageError(str(e)) from None
    except Exception as e:
        progress.finish()
        from eventwalk.experiments.scenarios import one_line

        raise RunFailed(f"a run failed: {one_line(e)} (finished runs are stored in {db}; a "
                        "rerun resumes)") from None
    finally:
        executor.close()
