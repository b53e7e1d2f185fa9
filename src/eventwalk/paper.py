"""The one list of eventwalk's responses beyond the paper, and the paper's controller.

Every response eventwalk adds to the paper's controller (Wahrmann et al.) is a boolean
switch of :class:`~eventwalk.config.RunConfig`, on by default, named here by its dotted
field name. :func:`paper_config` turns them all off: the ``--paper`` flag of ``walk``,
``sweep`` and ``bench``.

Today the list is empty: the controller is the paper's (with the reproduction's own
engineering choices, e.g. ``events.glide_lateral``, which applies the paper's own
frontal-plane statement), so ``--paper`` changes nothing yet. Issue 9, part 2 adds the
switches.
"""

from __future__ import annotations

import dataclasses

from eventwalk.config import RunConfig

BEYOND_PAPER: tuple[str, ...] = ()
"""Dotted :class:`RunConfig` field names (``section.field``) of the responses beyond the
paper; each is a ``bool``, ``True`` by default."""


def paper_config(cfg: RunConfig, switches: tuple[str, ...] | None = None) -> RunConfig:
    """``cfg`` with every switch of ``switches`` (default :data:`BEYOND_PAPER`) off."""
    for dotted in BEYOND_PAPER if switches is None else switches:
        section_name, field_name = dotted.split(".")
        section = getattr(cfg, section_name)
        if not isinstance(getattr(section, field_name), bool):
            raise TypeError(f"{dotted} is not a boolean switch")
        section = dataclasses.replace(section, **{field_name: False})
        cfg = cfg.replace(**{section_name: section})
    return cfg
