"""Runs: a scenario's values assembled into a plant and a controller, run with fixed steps.

``run(scenario)`` returns a :class:`~mmlab.sim.trace.Trace`; ``preflight(scenario)`` the modelling
assumptions the scenario breaks.  One module per scenario kind (``mmlab.sim.base_dynamic`` ...),
the registry that names them (:mod:`.registry`), the assembly of robots and plants
(:mod:`.plant`), the shared checks before a run (:mod:`.assumptions`), integrators, references,
and the float twins of the model for the inner loops (:mod:`._kernel`).
"""
from .registry import preflight, run  # noqa: F401

__all__ = ["run", "preflight"]
