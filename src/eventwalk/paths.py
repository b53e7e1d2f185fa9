"""The files a command reads and writes, checked before any work starts.

A command lists its paths as :class:`Output` (a file or a folder to write) and
:class:`Input` (a file to read) and calls :func:`check_paths` once, before it simulates
anything. Every problem is a :class:`PathError` (a :class:`~eventwalk.config.ConfigError`,
one line naming the flag):

* an output file: not a folder, not a special file (FIFO, device), its extension one of
  the kinds the flag writes, its parent an existing folder, nothing on its way a file, not
  under ``/proc``, ``/sys`` or ``/dev``, and its folder writable (tried by creating and
  removing a temporary file there);
* an output folder: not a file, nothing on its way a file, not under those trees, and the
  nearest existing folder on its way writable (the missing part is created later);
* an input file: exists, is a regular file (a FIFO would block, ``/dev/zero`` never ends)
  of at most ``max_bytes``;
* no output is an input (``--json`` equal to ``--terrain`` would overwrite the terrain) or
  another output (``--json`` equal to ``--log``), compared as resolved paths and, where
  both exist, as the same file (hard links).

:func:`read_bounded` reads an input file with the same checks, for library callers.
"""

from __future__ import annotations

import os
import stat
import tempfile
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from eventwalk.config import ConfigError

SYSTEM_TREES = (Path("/proc"), Path("/sys"), Path("/dev"))
"""Trees no output may go into."""
MAX_INPUT_BYTES = 1_000_000
"""Largest input text file (terrain, config) accepted [bytes]."""


class PathError(ConfigError):
    """A bad input or output path (one-line message naming the flag)."""


@dataclass(frozen=True)
class Output:
    """A path a command writes: a file with one of ``suffixes``, or a folder (``folder``).

    ``suffixes`` empty: any extension.
    """

    flag: str
    path: Path
    suffixes: tuple[str, ...] = ()
    folder: bool = False


@dataclass(frozen=True)
class Input:
    """A file a command reads (``max_bytes`` ``None``: any size, e.g. a results store)."""

    flag: str
    path: Path
    max_bytes: int | None = MAX_INPUT_BYTES
    must_exist: bool = True


def _under_system_tree(p: Path) -> Path | None:
    for tree in SYSTEM_TREES:
        if p == tree or tree in p.parents:
            return tree
    return None


def _absolute(p: Path) -> Path:
    """``p`` made absolute with ``..`` and symlinks resolved as far as they exist."""
    return Path(os.path.realpath(os.path.abspath(os.path.expanduser(str(p)))))


def _first_file_on_the_way(p: Path) -> Path | None:
    """The first ancestor of ``p`` that exists and is not a folder (``None``: none)."""
    for anc in reversed(p.parents):
        if anc.exists() and not anc.is_dir():
            return anc
    return None


def _nearest_existing(p: Path) -> Path:
    for anc in (p, *p.parents):
        if anc.exists():
            return anc
    return Path("/")


def _check_can_create_in(flag: str, shown: Path, folder: Path) -> None:
    try:
        fd, name = tempfile.mkstemp(prefix=".eventwalk-probe-", dir=folder)
    except OSError as e:
        raise PathError(
            f"{flag} {shown}: folder {folder} is not writable ({e.strerror or e})"
        ) from None
    os.close(fd)
    os.unlink(name)


def _check_common(flag: str, shown: Path, p: Path) -> None:
    if str(shown) == "":
        raise PathError(f"{flag}: empty path")
    tree = _under_system_tree(p)
    if tree is not None:
        raise PathError(f"{flag} {shown}: lies under {tree}, not a place for outputs")
    blocker = _first_file_on_the_way(p)
    if blocker is not None:
        raise PathError(f"{flag} {shown}: {blocker} is a file, not a folder")


def check_output(out: Output) -> Path:
    """Check one output (module doc); returns its absolute path."""
    flag, shown = out.flag, out.path
    p = _absolute(shown)
    _check_common(flag, shown, p)
    if out.folder:
        if p.exists() and not p.is_dir():
            raise PathError(f"{flag} {shown}: is a file, expected a folder")
        _check_can_create_in(flag, shown, _nearest_existing(p))
        return p
    if p.is_dir():
        raise PathError(f"{flag} {shown}: is a folder, expected a file")
    if p.exists() and not p.is_file():
        raise PathError(f"{flag} {shown}: is not a regular file (a FIFO or a device)")
    suffix = shown.suffix.lower()  # of the name given (a link's target may differ)
    if out.suffixes and suffix not in out.suffixes:
        raise PathError(
            f"{flag} {shown}: unknown extension {shown.suffix or '(none)'!r}, expected "
            f"{' or '.join(out.suffixes)}"
        )
    if not p.parent.is_dir():
        raise PathError(f"{flag} {shown}: folder {p.parent} does not exist")
    if p.exists() and not os.access(p, os.W_OK):
        raise PathError(f"{flag} {shown}: is not writable")
    _check_can_create_in(flag, shown, p.parent)
    return p


def check_input(inp: Input) -> Path:
    """Check one input file (module doc); returns its absolute path."""
    flag, shown = inp.flag, inp.path
    if str(shown) == "":
        raise PathError(f"{flag}: empty path")
    p = _absolute(shown)
    try:
        st = os.stat(p)
    except (FileNotFoundError, NotADirectoryError):
        blocker = _first_file_on_the_way(p)
        if blocker is not None:
            raise PathError(f"{flag} {shown}: {blocker} is a file, not a folder") from None
        if not inp.must_exist:
            return p
        raise PathError(f"{flag} {shown}: not found") from None
    except OSError as e:
        raise PathError(f"{flag} {shown}: cannot read ({e.strerror or e})") from None
    if stat.S_ISDIR(st.st_mode):
        raise PathError(f"{flag} {shown}: is a folder, expected a file")
    if not stat.S_ISREG(st.st_mode):
        raise PathError(f"{flag} {shown}: is not a regular file (a FIFO or a device)")
    if inp.max_bytes is not None and st.st_size > inp.max_bytes:
        raise PathError(
            f"{flag} {shown}: {st.st_size} bytes, larger than the {inp.max_bytes} allowed"
        )
    if not os.access(p, os.R_OK):
        raise PathError(f"{flag} {shown}: is not readable")
    return p


def _same(a: Path, b: Path) -> bool:
    if a == b:
        return True
    try:
        return a.exists() and b.exists() and os.path.samefile(a, b)
    except OSError:
        return False


def check_paths(outputs: Sequence[Output], inputs: Sequence[Input] = ()) -> None:
    """Check every output and input, then that no output is an input or another output.

    A file that is both read and updated (the results store) is listed once, as an input.
    """
    ins = [(i.flag, i.path, check_input(i)) for i in inputs]
    outs = [(o.flag, o.path, check_output(o)) for o in outputs]
    for k, (flag, shown, p) in enumerate(outs):
        for iflag, ishown, ip in ins:
            if _same(p, ip):
                raise PathError(f"{flag} {shown}: is the same file as {iflag} {ishown}")
        for oflag, oshown, op in outs[:k]:
            if _same(p, op):
                raise PathError(f"{flag} {shown}: is the same file as {oflag} {oshown}")


def read_bounded(flag: str, path: str | Path, max_bytes: int = MAX_INPUT_BYTES) -> bytes:
    """The bytes of an input file, checked by :func:`check_input` (never blocks on a FIFO,
    never reads more than ``max_bytes + 1`` bytes)."""
    p = check_input(Input(flag, Path(path), max_bytes))
    fd = os.open(p, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    try:
        if not stat.S_ISREG(os.fstat(fd).st_mode):  # replaced since the check
            raise PathError(f"{flag} {path}: is not a regular file (a FIFO or a device)")
        with os.fdopen(fd, "rb", closefd=False) as f:
            data = f.read(max_bytes + 1)
    finally:
        os.close(fd)
    if len(data) > max_bytes:
        raise PathError(f"{flag} {path}: larger than the {max_bytes} bytes allowed")
    return data
