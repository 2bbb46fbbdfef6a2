"""Every scenario kind's page payload, by name: ``payload_builder(kind)(scenario, trace)``.

A builder returns ``{"series", "units", "meshcat", "metrics", "status", "views", "default_views"}``
(and ``notes`` for the controller kinds); ``views`` maps a name (what a page's widget block lists)
to a view spec (:mod:`mmlab.viz.views`).  A kind ``K`` has its builder in ``mmlab.viz.K``, imported
when it is first needed (as :mod:`mmlab.sim.registry` does).
"""
from __future__ import annotations

import importlib

KINDS = ("base_kinematic", "base_dynamic", "mm_dynamic", "mm_tracking", "arm_configuration", "mm_configuration",
         "pair_transport", "team_transport", "teleoperation")
KINDS += ("contact_estimation",)


def kind_module(kind):
    """The module ``mmlab.viz.<kind>``; ValueError for a kind the lab does not have."""
    if kind not in KINDS:
        raise ValueError("no scenario kind {!r}; known: {}".format(kind, ", ".join(KINDS)))
    return importlib.import_module("." + kind, __package__)


def payload_builder(kind):
    """The function ``payload(scenario, trace, export_scene=scene_to_meshcat)`` of the kind's module.

    ``export_scene`` turns the run's backend-neutral 3D scene (:mod:`mmlab.viz.scene`) into the payload's
    ``meshcat`` entry: the pages' meshcat commands by default; the local viewer (:mod:`mmlab.viewer`) passes a
    function that keeps the scene itself.  A kind without a 3D view ignores it (its ``meshcat`` is None).
    """
    return kind_module(kind).payload


def metric_labels():
    """Every kind's metric labels: key -> (label, unit), for the results chapter's tables."""
    labels = {}
    for kind in KINDS:
        labels.update(getattr(kind_module(kind), "METRIC_LABELS", {}))
    return labels
