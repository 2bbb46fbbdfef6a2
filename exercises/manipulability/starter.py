"""Exercise: manipulability and singularities of the 3-DOF arm (thesis section 4.5, corrected).

Complete the three functions.  Units: angles in rad, lengths in m, manipulability in m^3.
Arguments arrive as lists; return numbers, strings, lists or NumPy arrays.  You may use math and numpy.
"""
import math

import numpy as np


def manipulability(joint_angles, link_lengths):
    """Yoshikawa's manipulability w = sqrt(det(J J^T)) = |det J| [m^3], one number.

    joint_angles = [q1, q2, q3] [rad], link_lengths = [l1, l2, l3] [m];
    det J = -l2 l3 sin(q3) (l2 cos q2 + l3 cos(q2 + q3)).
    """
    raise NotImplementedError


def singularity(joint_angles, link_lengths, tolerance):
    """Which singularity the configuration is at: "none", "elbow", "shoulder" or "both".

    elbow: |sin q3| <= tolerance (arm stretched or folded);
    shoulder: |l2 cos q2 + l3 cos(q2 + q3)| <= tolerance * (l2 + l3) (end effector on the waist axis).
    """
    raise NotImplementedError


def max_manipulability(link_lengths):
    """[w_max, q2, q3]: the largest manipulability [m^3] and a configuration reaching it, 0 < q3 < pi [rad].

    For a fixed q3 the best q2 makes |l2 cos q2 + l3 cos(q2 + q3)| = sqrt(l2^2 + l3^2 + 2 l2 l3 cos q3);
    then maximise over cos q3.
    """
    raise NotImplementedError
