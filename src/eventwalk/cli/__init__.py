"""The ``eventwalk`` command line.

Exit status: 0 done; 2 bad input (a flag, a config field, a terrain file, a path, a results
store: one line naming it and its allowed range, never a traceback); 3 the simulation
diverged or a sweep failed (one line); 130 Ctrl-C (SIGINT), 143 SIGTERM. Every path is
checked before any work (:mod:`eventwalk.cli.paths`); an interrupted or failed sweep keeps its
finished runs in the store. One module per command.
"""

from __future__ import annotations

import argparse
import signal
import sys
import threading
from collections.abc import Callable, Sequence

from eventwalk.cli.bench import add_bench_command, cmd_bench
from eventwalk.cli.config import add_config_command, cmd_config
from eventwalk.cli.errors import (
    EXIT_BAD_INPUT,
    EXIT_FAILED,
    EXIT_OK,
    EXIT_SIGINT,
    EXIT_SIGTERM,
    RunFailed,
    Terminated,
    UsageError,
    on_sigterm,
)
from eventwalk.cli.flags import Parser
from eventwalk.cli.model import add_model_command, cmd_model
from eventwalk.cli.reproduce import add_reproduce_command, cmd_reproduce
from eventwalk.cli.sweep import add_sweep_command, cmd_sweep
from eventwalk.cli.walk import add_walk_command, cmd_walk
from eventwalk.config import ConfigError

COMMANDS: dict[str, Callable[[argparse.Namespace], int]] = {
    "walk": cmd_walk, "model": cmd_model, "sweep": cmd_sweep, "bench": cmd_bench,
    "reproduce": cmd_reproduce, "config": cmd_config,
}


def build_parser() -> argparse.ArgumentParser:
    parser = Parser(prog="eventwalk", description=__doc__.splitlines()[0] if __doc__ else None)
    sub = parser.add_subparsers(dest="command", required=True, parser_class=Parser)
    add_walk_command(sub)
    add_model_command(sub)
    add_sweep_command(sub)
    add_bench_command(sub)
    add_reproduce_command(sub)
    add_config_command(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    in_main = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGTERM, on_sigterm) if in_main else None
    try:
        args = parser.parse_args(argv)
        command = COMMANDS.get(args.command)
        if command is None:
            raise UsageError(f"unknown command {args.command}")
        return command(args)
    except (UsageError, ConfigError) as e:  # ConfigError: a --config file, named in it
        print(f"eventwalk: error: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except RunFailed as e:
        print(f"eventwalk: error: {e}", file=sys.stderr)
        return EXIT_FAILED
    except Terminated:
        print("eventwalk: terminated (SIGTERM)", file=sys.stderr)
        return EXIT_SIGTERM
    except KeyboardInterrupt:
        print("eventwalk: interrupted", file=sys.stderr)
        return EXIT_SIGINT
    except BrokenPipeError:  # output piped into e.g. head
        return EXIT_OK
    finally:
        if in_main:
            signal.signal(signal.SIGTERM, previous)
