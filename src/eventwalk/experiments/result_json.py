"""A run's result as the results store keeps it: JSON text without NaN, and back.

:func:`encode_result` turns numpy scalars and arrays into plain values and every
non-finite float into ``null``, noting its place (a list of ``[path, "nan" | "inf" |
"-inf"]``), so the stored text is valid JSON that SQLite's ``json_extract`` reads;
:func:`decode_result` puts the values back and checks that ``fell`` and ``joint_limit``
are bools (a row that fails is not trusted as a walk).
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any


def _json_default(obj: Any) -> Any:
    # numpy scalars and arrays, without importing numpy here
    if hasattr(obj, "tolist"):
        return obj.tolist()
    if hasattr(obj, "item"):
        return obj.item()
    if isinstance(obj, (set, frozenset)):
        return list(obj)
    if isinstance(obj, Path):
        return str(obj)
    raise TypeError(f"result value of type {type(obj).__name__} is not JSON serialisable")


def _plain(obj: Any, path: list[Any], nonfinite: list[list[Any]]) -> Any:
    """``obj`` as JSON values, non-finite floats replaced by ``None`` (places noted)."""
    if isinstance(obj, Mapping):
        return {str(k): _plain(v, [*path, str(k)], nonfinite) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_plain(v, [*path, i], nonfinite) for i, v in enumerate(obj)]
    if isinstance(obj, (bool, int, str)) or obj is None:
        return obj
    if isinstance(obj, float):
        if math.isfinite(obj):
            return obj
        nonfinite.append([path, "nan" if math.isnan(obj) else ("inf" if obj > 0 else "-inf")])
        return None
    return _plain(_json_default(obj), path, nonfinite)


def encode_result(result: Mapping[str, Any]) -> tuple[str, str | None]:
    """The result's JSON text (no NaN) and the JSON list of its non-finite places."""
    nonfinite: list[list[Any]] = []
    plain = _plain(dict(result), [], nonfinite)
    text = json.dumps(plain, sort_keys=True, allow_nan=False)
    return text, (json.dumps(nonfinite) if nonfinite else None)


def decode_result(text: str, nonfinite: str | None) -> dict[str, Any]:
    """The inverse of :func:`encode_result`; :class:`ValueError` if the row is not valid."""
    result = json.loads(text)
    if not isinstance(result, dict):
        raise ValueError("not a JSON object")
    for path, value in json.loads(nonfinite) if nonfinite else []:
        node: Any = result
        for part in path[:-1]:
            node = node[part]
        node[path[-1]] = float(value)
    for name in ("fell", "joint_limit"):
        if not isinstance(result.get(name), bool):
            raise ValueError(f"{name!r} is {result.get(name)!r}, not a bool")
    return result


def opt_float(v: Any) -> float | None:
    if v is None or isinstance(v, bool):
        return None
    try:
        f = float(v)
    except (TypeError, ValueError):
        return None
    return f if math.isfinite(f) else None


def opt_bool(v: Any) -> int | None:
    return None if v is None else int(bool(v))
