"""What :mod:`eventwalk.paths` accepts (the refusals are in ``test_bad_inputs.py``)."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from eventwalk.paths import Input, Output, PathError, check_paths, read_bounded


def test_good_outputs_and_inputs_pass_and_leave_no_probe(tmp_path: Path) -> None:
    (tmp_path / "old.json").write_text("{}")
    (tmp_path / "in.toml").write_text("x = 1\n")
    check_paths(
        [Output("--json", tmp_path / "old.json", (".json",)),  # replaced later: allowed
         Output("--plot", tmp_path / "new.PNG", (".png",)),  # the extension's case is free
         Output("--out", tmp_path / "a" / "b", folder=True),  # made later
         Output("--out2", tmp_path, folder=True)],
        [Input("--terrain", tmp_path / "in.toml"),
         Input("--db", tmp_path / "none.sqlite", max_bytes=None, must_exist=False)],
    )
    assert sorted(p.name for p in tmp_path.iterdir()) == ["in.toml", "old.json"]


def test_an_output_inside_an_output_folder_is_not_a_collision(tmp_path: Path) -> None:
    check_paths([Output("--out", tmp_path, folder=True),
                 Output("--json", tmp_path / "r.json", (".json",))])


def test_read_bounded(tmp_path: Path) -> None:
    p = tmp_path / "t.toml"
    p.write_bytes(b"abc")
    assert read_bounded("--terrain", p, 3) == b"abc"
    with pytest.raises(PathError, match="3 bytes, larger than the 2 allowed"):
        read_bounded("--terrain", p, 2)
    os.mkfifo(tmp_path / "f.toml")
    with pytest.raises(PathError, match="is not a regular file"):
        read_bounded("--terrain", tmp_path / "f.toml")  # at once, not blocking
