"""Every scenario kind's run, by name: ``run(scenario)`` and ``preflight(scenario)`` dispatch here.

A kind ``K`` has its format in ``mmlab.scenarios.K``, its run in ``mmlab.sim.K`` (``run`` and
``preflight``) and its page payload in ``mmlab.viz.K``; this module only lists them.  Every run uses
fixed steps and returns a :class:`~mmlab.sim.trace.Trace`, built whole; a run that diverges
(non-finite state, or an error beyond the scenario's bound) stops there and says when and why.

A kind's module is imported when a scenario of that kind first runs: a page that shows one kind
does not load the others (in the bundled Pyodide each module costs a few milliseconds).
"""
from __future__ import annotations

import importlib

KINDS = ("base_kinematic", "base_dynamic", "mm_dynamic", "mm_tracking", "arm_configuration", "mm_configuration",
         "pair_transport", "team_transport", "teleoperation")
KINDS += ("contact_estimation",)
SIMULATED = ("base_kinematic", "base_dynamic", "mm_dynamic", "mm_tracking",
             "pair_transport", "team_transport", "teleoperation")  # the others evaluate one configuration
SIMULATED += ("contact_estimation",)


def kind_module(kind):
    """The module ``mmlab.sim.<kind>``; ValueError for a kind the lab does not have."""
    if kind not in KINDS:
        raise ValueError("no scenario kind {!r}; known: {}".format(kind, ", ".join(KINDS)))
    return importlib.import_module("." + kind, __package__)


def run(scenario, progress=None):
    """Run (or evaluate) a validated scenario; a Trace with its warnings.

    ``progress(fraction)`` (optional) is called during the run by a kind whose module says it reports progress
    (``REPORTS_PROGRESS = True``: the kinds whose runs can take seconds); the others ignore it.
    """
    module = kind_module(scenario.kind)
    if progress is not None and getattr(module, "REPORTS_PROGRESS", False):
        return module.run(scenario, progress=progress)
    return module.run(scenario)


def preflight(scenario):
    """The modelling assumptions a validated scenario breaks: a list of Problems (warnings, not refusals)."""
    return kind_module(scenario.kind).preflight(scenario)
