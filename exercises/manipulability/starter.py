"""Exercise: manipulability and singularities of the 3-DOF arm (thesis section 4.5, corrected).

Complete the four functions.  Units: angles in rad, lengths in m, manipulability in m^3.
Arguments arrive as lists; return numbers, strings, lists or NumPy arrays.  You may use math and numpy.
"""
import math

import numpy as np


def manipulability(joint_angles, link_lengths):
    """Yoshikawa's manipulability w = sqrt(det(J J^T)) = |det J| [m^3], one number.

    joint_angles = [q1, q2, q3] [rad], link_lengths = [l1, l2, l3] [m]; det J in closed form, derived by hand.
    """
    raise NotImplementedError


def singularity(joint_angles, link_lengths, tolerance):
    """Which singularity the configuration is at: "none", "elbow", "shoulder" or "both".

    elbow: |sin q3| <= tolerance (arm stretched or folded);
    shoulder: the end effector within tolerance * (l2 + l3) of the waist axis.
    """
    raise NotImplementedError


def max_manipulability(link_lengths):
    """[w_max, q2, q3]: the largest manipulability [m^3] and a configuration reaching it, 0 < q3 < pi [rad]."""
    raise NotImplementedError


def lost_direction(joint_angles, link_lengths):
    """[ux, uy, uz]: the unit direction the end effector cannot move in (J^T u = 0), in the frame {0}.

    The configuration is on exactly one singular set: stretched or folded (sin q3 = 0), or the end
    effector on the waist axis.  Either sign.
    """
    raise NotImplementedError
