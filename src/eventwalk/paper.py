"""The one list of eventwalk's responses beyond the paper, and the paper's controller.

Every response eventwalk adds to the paper's controller (Wahrmann et al.) is a boolean
switch of :class:`~eventwalk.config.RunConfig`, on by default, named here by its dotted
field name. :func:`paper_config` turns them all off: the ``--paper`` flag of ``walk``,
``sweep`` and ``bench``.

The switches (issue 9, part 2; docs/robustness.md): on by default ``events.capture_step``
(footholds follow the measured DCM), ``events.stub_relift`` (a stubbed swing foot lifted
over what it touched), ``events.ankle_conform`` (a standing foot keeps the tilt its ankle
admittance finds on tilted support), ``events.glide_estimated_com`` (the glide's foothold
rule takes the estimated CoG, eq. 8a), ``events.edge_hold`` (after an early touchdown on
the front of a sole, the ZMP kept there and the DSP extended), ``events.heel_lift`` (a
leg out of reach stands on its toe), ``events.stance_hold`` (a stance ankle the plan would
flex past its range holds the body back, eq. H2), ``events.dcm_feedback`` (the
stabilizer's ZMP follows the measured DCM) and ``events.reglide`` (an early touchdown whose
foot has lost its contact by the planned DSP goes on as a glide, eq. RG1); experimental
and off by default until the benchmark shows them better than the paper on today's controller:
``events.glide_deadband`` (the glide's foothold response weighted by the descent found),
``events.partial_foothold`` (the ZMP kept on the part of a sole that carries load) and
``events.ft_inertia`` (the F/T force without the foot's inertia, eq. F1).
The reproduction's own engineering choices (e.g. ``events.glide_lateral``, which applies
the paper's own frontal-plane statement) are not on the list: they are part of the paper's
controller here.
``eventwalk reproduce`` runs :func:`paper_config` of its base configuration.
"""

from __future__ import annotations

import dataclasses

from eventwalk.config import RunConfig

BEYOND_PAPER: tuple[str, ...] = (
    "events.capture_step",
    "events.stub_relift",
    "events.ankle_conform",
    "events.glide_estimated_com",
    "events.edge_hold",
    "events.heel_lift",
    "events.stance_hold",
    "events.ft_inertia",
    "events.partial_foothold",
    "events.glide_deadband",
    "events.dcm_feedback",
    "events.reglide",
    "events.stop_at_contact",
)
"""Dotted :class:`RunConfig` field names (``section.field``) of the responses beyond the
paper; each is a ``bool``, ``True`` by default unless it is in :data:`EXPERIMENTAL`."""

EXPERIMENTAL: tuple[str, ...] = (
    "events.partial_foothold", "events.glide_deadband", "events.ft_inertia",
)
"""Switches of :data:`BEYOND_PAPER` that are off by default: measured worse than the paper
somewhere (docs/results.md); ``--paper`` still turns them off if a config file set them."""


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
