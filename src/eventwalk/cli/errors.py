"""The command line's exit statuses and the exceptions that map to them.

0 done; 2 bad input (:class:`UsageError`, or a :class:`~eventwalk.checks.ConfigError`);
3 the work failed (:class:`RunFailed`); 130 Ctrl-C (SIGINT), 143 SIGTERM (:class:`Terminated`).
"""

from __future__ import annotations

EXIT_OK = 0
EXIT_BAD_INPUT = 2
EXIT_FAILED = 3
"""The simulation diverged, a run raised or a sweep failed."""
EXIT_SIGINT = 130
EXIT_SIGTERM = 143


class UsageError(Exception):
    """A one-line user error (exit status 2; so is a :class:`ConfigError`, a bad path
    among them)."""


class RunFailed(Exception):
    """A one-line failure of the work itself (exit status 3)."""


class Terminated(KeyboardInterrupt):
    """SIGTERM, handled like Ctrl-C (the same cleanup), exit status 143."""


def on_sigterm(signum: int, frame: object) -> None:
    """The SIGTERM handler while a command runs: raise :class:`Terminated`."""
    raise Terminated
