"""Every scenario kind's page payload, by name: ``PAYLOADS[kind](scenario, trace)``.

A builder returns ``{"series", "units", "meshcat", "metrics", "status", "views", "default_views"}``
(and ``notes`` for the controller kinds); ``views`` maps a name (what a page's widget block lists)
to a view spec (:mod:`mmlab.viz.views`).  A kind ``K`` has its builder in ``mmlab.viz.K``.
"""
from __future__ import annotations

from . import arm_configuration, base_dynamic, base_kinematic, mm_configuration, mm_dynamic, mm_tracking

KINDS = {"base_kinematic": base_kinematic, "base_dynamic": base_dynamic, "mm_dynamic": mm_dynamic,
         "mm_tracking": mm_tracking, "arm_configuration": arm_configuration, "mm_configuration": mm_configuration}
PAYLOADS = {kind: module.payload for kind, module in KINDS.items()}
METRIC_LABELS = {}
for _module in KINDS.values():
    METRIC_LABELS.update(getattr(_module, "METRIC_LABELS", {}))
