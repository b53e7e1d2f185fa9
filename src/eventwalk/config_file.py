"""Run configurations as TOML files: every tunable of :class:`~eventwalk.config.RunConfig`.

A file mirrors the records: top-level ``mode``, one table per section (``[gait]``,
``[collocation]``, ``[control]``, ``[events]``, ``[sim]``, ``[robot]``) and one per servo
class (``[robot.servo_knee]``...). :func:`dump_config` writes every field with its
docstring, unit, range and default as comments; :func:`load_config` reads a file that sets
any subset of them over a base configuration. Unknown keys, wrong types and out-of-range
values give a :class:`~eventwalk.checks.ConfigError` of one line naming the file, the
dotted key and its range; the result is validated as a whole (cross-field checks too).

The writer is a few lines of our own (the files are tables of numbers, booleans and
strings; ``repr`` of a float is its shortest round-tripping form, which TOML reads back
exactly); reading is the standard library's :mod:`tomllib`. So a dumped default file loads
to a configuration equal to the default, with the same digest (the store's key).
"""

from __future__ import annotations

import argparse
import ast
import dataclasses
import difflib
import inspect
import json
import sys
import textwrap
import tomllib
from pathlib import Path
from typing import Any

from eventwalk.checks import ConfigError, FieldSpec, check_field, field_specs, show
from eventwalk.config import RunConfig

MAX_CONFIG_BYTES = 1 << 20
"""Largest configuration file read [bytes]."""
WIDTH = 96

HEADER = """\
# eventwalk run configuration: every tunable with its default, unit and allowed range.
# A file may set any subset of these keys; the others keep their defaults. Use it with
#   eventwalk walk|sweep|reproduce --config FILE.toml
# Flags given on the command line (--mode, --steps, --step-length, --step-time) override
# the file. sweep and reproduce take their modes from --mode, not from this file's mode.
"""


_DOCS: dict[type, dict[str, str]] = {}


def field_docs(cls: type) -> dict[str, str]:
    """The attribute docstrings of a dataclass (the string below each field), by field."""
    if cls not in _DOCS:
        try:
            tree = ast.parse(inspect.getsource(sys.modules[cls.__module__]))
        except (OSError, TypeError, SyntaxError, KeyError):
            tree = ast.Module(body=[], type_ignores=[])
        for node in tree.body:  # every class of the module at once: one parse per module
            if isinstance(node, ast.ClassDef):
                owner = getattr(sys.modules[cls.__module__], node.name, None)
                if isinstance(owner, type):
                    _DOCS[owner] = _attribute_docs(node)
    return _DOCS.setdefault(cls, {})


def _attribute_docs(node: ast.ClassDef) -> dict[str, str]:
    docs: dict[str, str] = {}
    for stmt, nxt in zip(node.body, node.body[1:], strict=False):
        if (isinstance(stmt, ast.AnnAssign) and isinstance(stmt.target, ast.Name)
                and isinstance(nxt, ast.Expr) and isinstance(nxt.value, ast.Constant)
                and isinstance(nxt.value.value, str)):
            docs[stmt.target.id] = " ".join(nxt.value.value.split()).replace("``", "`")
    return docs


def toml_value(value: Any) -> str:
    """One TOML value (numbers, booleans, strings, lists of them)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, (tuple, list)):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    raise TypeError(f"no TOML form for {value!r}")


def _dump_record(record: Any, default: Any, path: str, out: list[str]) -> None:
    specs = field_specs(type(record))
    docs = field_docs(type(record))
    if path:
        out += ["", f"[{path}]"]
        doc = (type(record).__doc__ or "").strip().splitlines()
        if doc:
            out.append("# " + doc[0])
    for spec in specs:
        if spec.nested:
            continue
        if spec.name in docs:
            out += textwrap.wrap(docs[spec.name], WIDTH - 2, initial_indent="# ",
                                 subsequent_indent="# ")
        value = getattr(record, spec.name)
        meta = f"{spec.describe()}; default {toml_value(getattr(default, spec.name))}"
        out.append(f"{spec.name} = {toml_value(value)}  # {meta}")
    for spec in specs:
        if spec.nested:
            sub = f"{path}.{spec.name}" if path else spec.name
            _dump_record(getattr(record, spec.name), getattr(default, spec.name), sub, out)


def dump_config(cfg: RunConfig | None = None, default: RunConfig | None = None) -> str:
    """The TOML text of ``cfg`` (default: Lola's defaults), every field commented with its
    description, allowed values and the value in ``default``."""
    cfg = cfg if cfg is not None else RunConfig()
    lines: list[str] = [HEADER]
    _dump_record(cfg, default if default is not None else RunConfig(), "", lines)
    return "\n".join(lines) + "\n"


def read_toml(path: Path) -> dict[str, Any]:
    """The table of a TOML file, or a one-line :class:`ConfigError` naming the file."""
    if not path.exists():
        raise ConfigError(f"{path}: no such file")
    if path.is_dir():
        raise ConfigError(f"{path}: a folder, expected a TOML file")
    if not path.is_file():
        raise ConfigError(f"{path}: not a regular file")
    size = path.stat().st_size
    if size > MAX_CONFIG_BYTES:
        raise ConfigError(f"{path}: {size} bytes, more than a config file's "
                          f"{MAX_CONFIG_BYTES} bytes")
    try:
        return tomllib.loads(path.read_bytes().decode("utf-8"))
    except UnicodeDecodeError:
        raise ConfigError(f"{path}: not UTF-8 text") from None
    except tomllib.TOMLDecodeError as e:
        raise ConfigError(f"{path}: not valid TOML: {e}") from None
    except ValueError:  # Python's limit on the digits of an integer
        raise ConfigError(f"{path}: not valid TOML: a number of over 4300 digits") from None
    except OSError as e:
        raise ConfigError(f"{path}: cannot read: {e.strerror or e}") from None


def _unknown(name: str, known: list[str], where: str) -> ConfigError:
    parent, _, key = name.rpartition(".")
    close = difflib.get_close_matches(key, known, n=1)
    if close:
        hint = f" (did you mean {parent + '.' if parent else ''}{close[0]}?)"
    else:
        hint = f" (known{where}: {', '.join(known)})"
    return ConfigError(f"unknown key {name}{hint}")


def _normalised(value: Any, spec: FieldSpec) -> Any:
    if spec.elementwise:
        return tuple(float(v) if spec.kind is float else v for v in value)
    return float(value) if spec.kind is float else value


def apply_table(record: Any, table: dict[str, Any], prefix: str = "") -> Any:
    """``record`` with the values of a parsed TOML ``table`` (recursively), each checked
    against its field's declaration."""
    specs = {s.name: s for s in field_specs(type(record))}
    changes: dict[str, Any] = {}
    for key, value in table.items():
        name = f"{prefix}.{key}" if prefix else key
        spec = specs.get(key)
        if spec is None:
            raise _unknown(name, list(specs), f" in [{prefix}]" if prefix else "")
        if spec.nested:
            if not isinstance(value, dict):
                raise ConfigError(f"{name} must be a table [{name}], got {show(value)}")
            changes[key] = apply_table(getattr(record, key), value, name)
            continue
        if isinstance(value, dict):
            raise ConfigError(f"{name} must be {spec.describe()}, got a table")
        check_field(name, value, spec)
        changes[key] = _normalised(value, spec)
    return dataclasses.replace(record, **changes)


def load_config(path: Path | str, base: RunConfig | None = None) -> RunConfig:
    """The configuration of a TOML file: ``base`` (default :class:`RunConfig()`) with the
    file's keys set, validated. Errors: :class:`ConfigError`, one line naming the file."""
    path = Path(path)
    table = read_toml(path)
    try:
        cfg = apply_table(base if base is not None else RunConfig(), table)
        return cfg.validate()
    except ConfigError as e:
        raise ConfigError(f"{path}: {e}") from None


def add_config_argument(parser: argparse.ArgumentParser) -> None:
    """Add ``--config PATH.toml`` to a subcommand (read it with :func:`config_of_args`)."""
    parser.add_argument(
        "--config", type=Path, default=None, metavar="PATH.toml",
        help="run configuration file (eventwalk config --dump writes one); flags override it",
    )


def config_of_args(args: argparse.Namespace, default: RunConfig) -> RunConfig:
    """The configuration ``--config`` names, over ``default``; ``default`` without it."""
    path = getattr(args, "config", None)
    return default.validate() if path is None else load_config(path, default)
