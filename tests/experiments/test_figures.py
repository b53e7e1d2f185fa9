"""The paper's figures module: drawn on Figure objects, the global backend left alone."""

from __future__ import annotations

from test_plots import keeps_backend


def test_import_leaves_the_backend() -> None:
    keeps_backend("eventwalk.experiments.figures")
