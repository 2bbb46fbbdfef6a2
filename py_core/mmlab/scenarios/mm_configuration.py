"""The file format of an ``mm_configuration`` scenario: one configuration of the whole robot.

Evaluated by :mod:`mmlab.sim.mm_configuration`, shown by :mod:`mmlab.viz.mm_configuration`.
"""
from __future__ import annotations

from .common import ANGLE, ROBOT_PRESET, header, robot_problems
from .fields import Choice, Quantity, Section

SCHEMA = Section(dict(header(
    "mm_configuration", "One configuration of the whole robot: task Jacobian and redundancy.", robot=ROBOT_PRESET), **{
    "configuration": Section({
        "x": Quantity("m", "Axle midpoint x.", -10.0, 10.0, label="x", step=0.01),
        "y": Quantity("m", "Axle midpoint y.", -10.0, 10.0, label="y", step=0.01),
        "theta": Quantity("rad", "Heading.", label="theta heading", **ANGLE),
        "q1": Quantity("rad", "Waist angle.", label="q1 waist", tex="$q_1$ waist", **ANGLE),
        "q2": Quantity("rad", "Shoulder angle.", label="q2 shoulder", tex="$q_2$ shoulder", **ANGLE),
        "q3": Quantity("rad", "Elbow angle.", label="q3 elbow", tex="$q_3$ elbow", **ANGLE),
    }, "The configuration q."),
    "null_motion": Section({
        "direction": Choice(["drive", "turn"], "Which redundant motion to follow: the base drives and the arm "
                                               "takes it back, or the base turns and the arm turns back."),
        "amount": Quantity("m or rad", "How far the base drives (m) or turns (rad) along the null motion.",
                           -1.0, 1.0, label="null motion amount", step=0.01),
    }, "A motion in the null space of the task Jacobian: the end effector stays put."),
}), "A configuration of the whole robot.", optional=("description",))


def cross_checks(values):
    """A configuration scenario's robot must be a physical one (an arm with mass or not, it has lengths)."""
    return robot_problems(values)
