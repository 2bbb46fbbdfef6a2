"""Every scenario kind's run, by name: ``run(scenario)`` and ``preflight(scenario)`` dispatch here.

A kind ``K`` has its format in ``mmlab.scenarios.K``, its run in ``mmlab.sim.K`` (``run`` and
``preflight``) and its page payload in ``mmlab.viz.K``; this module only lists them.  Every run uses
fixed steps and returns a :class:`~mmlab.sim.trace.Trace`, built whole; a run that diverges
(non-finite state, or an error beyond the scenario's bound) stops there and says when and why.
"""
from __future__ import annotations

from . import arm_configuration, base_dynamic, base_kinematic, mm_configuration, mm_dynamic, mm_tracking

KINDS = {"base_kinematic": base_kinematic, "base_dynamic": base_dynamic, "mm_dynamic": mm_dynamic,
         "mm_tracking": mm_tracking, "arm_configuration": arm_configuration, "mm_configuration": mm_configuration}
SIMULATED = ("base_kinematic", "base_dynamic", "mm_dynamic", "mm_tracking")  # the others evaluate one configuration


def run(scenario):
    """Run (or evaluate) a validated scenario; a Trace with its warnings."""
    return KINDS[scenario.kind].run(scenario)


def preflight(scenario):
    """The modelling assumptions a validated scenario breaks: a list of Problems (warnings, not refusals)."""
    return KINDS[scenario.kind].preflight(scenario)
