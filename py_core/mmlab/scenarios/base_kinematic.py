"""The file format of a ``base_kinematic`` scenario: a tracked base driven by commanded velocities.

Run by :mod:`mmlab.sim.base_kinematic`, shown by :mod:`mmlab.viz.base_kinematic`.
"""
from __future__ import annotations

from .common import INITIAL_OFFSET, KANAYAMA_GAINS, TRACKED_BASE, header, step_count
from .fields import Choice, Quantity, Section

SCHEMA = Section(dict(header(
    "base_kinematic", "A tracked base driven by commanded body velocities (no dynamics)."), **{
    "robot": TRACKED_BASE,
    "reference": Section({
        "type": Choice(["circle"], "Shape of the reference path."),
        "radius": Quantity("m", "Radius of the reference circle.", 0.2, 5.0, label="circle radius", step=0.05),
        "angular_rate": Quantity("rad/s", "Angular rate of the reference around the circle (counter-clockwise).",
                                 0.01, 2.0, label="reference angular rate", step=0.01),
    }, "The reference path (thesis eqs. 7.1-7.5)."),
    "initial_offset": INITIAL_OFFSET,
    "controller": Section({
        "type": Choice(["kanayama"], "The kinematic backstepping law of thesis eq. 7.7."),
        "gains": KANAYAMA_GAINS,
    }, "The controller."),
    "simulation": Section({
        "duration": Quantity("s", "Simulated time.", 0.0, 600.0, exclusive_minimum=True, label="duration"),
        "dt": Quantity("s", "Control period and integration step: the command is held over each step "
                            "(zero-order hold) while RK4 integrates the pose.", 0.0001, 0.5,
                       label="control period", step=0.001),
        "error_bound": Quantity("m", "A run whose position error exceeds this bound is stopped as diverged.",
                                0.0, 1000.0, exclusive_minimum=True, label="divergence bound"),
    }, "How the run is simulated."),
}), "A base-only kinematic tracking scenario.", optional=("description",))


def cross_checks(values):
    """Problems between fields of a base_kinematic scenario."""
    problems = []
    step_count(values, problems)
    return problems
