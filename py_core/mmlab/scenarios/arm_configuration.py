"""The file format of an ``arm_configuration`` scenario: one configuration of the arm.

Evaluated by :mod:`mmlab.sim.arm_configuration`, shown by :mod:`mmlab.viz.arm_configuration`.
"""
from __future__ import annotations

from .common import ROBOT_PRESET, arm_angles, header, robot_problems
from .fields import Section

SCHEMA = Section(dict(header(
    "arm_configuration", "One configuration of the arm: its kinematics and manipulability.", robot=ROBOT_PRESET), **{
    "configuration": arm_angles(("Waist angle (about the vertical axis).", "Shoulder angle (positive lifts the arm).",
                                  "Elbow angle (positive lifts the forearm)."), ("q1 waist", "q2 shoulder", "q3 elbow"),
                                 "The joint angles."),
}), "An arm configuration.", optional=("description",))


def cross_checks(values):
    """A configuration scenario's robot must be a physical one (an arm with mass or not, it has lengths)."""
    return robot_problems(values)
