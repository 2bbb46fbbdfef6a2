"""The file format of a ``base_kinematic`` scenario: a tracked base driven by commanded velocities.

Two controllers share the kinematic plant (the pose integrated from ``qdot = S(q) nu``, no dynamics):

* ``kanayama``: backstepping onto a reference path (thesis eq. 7.7); needs ``reference``,
  ``initial_offset``, ``controller.gains`` and ``simulation.error_bound``;
* ``track_rates``: open loop, the two sprockets held at constant rates (eqs. 4.4-4.8); the base
  starts at the world origin heading along +x, follows no path and has no error to bound, so it
  takes ``controller.rate_right`` and ``controller.rate_left`` and none of the fields above.

Run by :mod:`mmlab.sim.base_kinematic`, shown by :mod:`mmlab.viz.base_kinematic`.
"""
from __future__ import annotations

from .common import INITIAL_OFFSET, KANAYAMA_GAINS, TRACKED_BASE, header, step_count
from .fields import Choice, Problem, Quantity, Section

RATE_LIMIT = 50.0  # rad/s: 3 m/s of track speed with the thesis's 0.06 m sprockets (the preflight warns past 5 km/h)

SCHEMA = Section(dict(header(
    "base_kinematic", "A tracked base driven by commanded body velocities (no dynamics)."), **{
    "robot": TRACKED_BASE,
    "reference": Section({
        "type": Choice(["circle"], "Shape of the reference path."),
        "radius": Quantity("m", "Radius of the reference circle.", 0.2, 5.0, label="circle radius", step=0.05),
        "angular_rate": Quantity("rad/s", "Angular rate of the reference around the circle (counter-clockwise).",
                                 0.01, 2.0, label="reference angular rate", step=0.01),
    }, "The reference path (thesis eqs. 7.1-7.5); only with the kanayama controller."),
    "initial_offset": INITIAL_OFFSET,
    "controller": Section({
        "type": Choice(["kanayama", "track_rates"],
                       "kanayama: the kinematic backstepping law of thesis eq. 7.7, onto the reference; "
                       "track_rates: open loop, both sprockets held at constant rates (no reference, no feedback)."),
        "gains": KANAYAMA_GAINS,
        "rate_right": Quantity("rad/s", "Right sprocket rate phi-dot_R, held for the whole run (track_rates).",
                               -RATE_LIMIT, RATE_LIMIT, label="right sprocket rate", step=0.1),
        "rate_left": Quantity("rad/s", "Left sprocket rate phi-dot_L, held for the whole run (track_rates).",
                              -RATE_LIMIT, RATE_LIMIT, label="left sprocket rate", step=0.1),
    }, "The controller.", optional=("gains", "rate_right", "rate_left")),
    "simulation": Section({
        "duration": Quantity("s", "Simulated time.", 0.0, 600.0, exclusive_minimum=True, label="duration"),
        "dt": Quantity("s", "Control period and integration step: the command is held over each step "
                            "(zero-order hold) while RK4 integrates the pose.", 0.0001, 0.5,
                       label="control period", step=0.001),
        "error_bound": Quantity("m", "A run whose position error exceeds this bound is stopped as diverged "
                                     "(kanayama only).",
                                0.0, 1000.0, exclusive_minimum=True, label="divergence bound"),
    }, "How the run is simulated.", optional=("error_bound",)),
}), "A base-only kinematic scenario: tracking a reference, or driven open loop by its sprocket rates.",
    optional=("description", "reference", "initial_offset"))

# what each controller needs, and why (the sentence of a problem)
NEEDS = {
    "kanayama": {
        "reference": "the path the backstepping law tracks",
        "initial_offset": "where the base starts, relative to the reference's start",
        "controller.gains": "the law's gains K1, K2, K3",
        "simulation.error_bound": "the bound on the tracking error that stops a diverging run",
    },
    "track_rates": {
        "controller.rate_right": "the right sprocket's constant rate",
        "controller.rate_left": "the left sprocket's constant rate",
    },
}


def _present(values, path):
    node = values
    for part in path.split("."):
        if not isinstance(node, dict) or part not in node:
            return False
        node = node[part]
    return True


def _value(values, path):
    node = values
    for part in path.split("."):
        node = node[part]
    return node


def cross_checks(values):
    """Problems between fields of a base_kinematic scenario: each controller takes its own fields only."""
    problems = []
    step_count(values, problems)
    kind = values["controller"]["type"]
    other = "track_rates" if kind == "kanayama" else "kanayama"
    for path, what in sorted(NEEDS[kind].items()):
        if not _present(values, path):
            problems.append(Problem(path, None, "needed by a {} controller: {}".format(kind, what), missing=True))
    for path, what in sorted(NEEDS[other].items()):
        if _present(values, path):
            problems.append(Problem(path, _value(values, path), (
                "not used by a {} controller ({}); remove it, or set controller.type to {}. A {} controller "
                "takes: {}").format(kind, "it drives open loop, from the world origin along +x" if kind == "track_rates"
                                    else "it computes its own command from the reference", other, kind,
                                    ", ".join(sorted(NEEDS[kind])))))
    return problems
