"""Exercise: the planar arm's kinematics and manipulability (the thesis's arm re-posed in the plane).

Complete the six functions.  Units: lengths in m, angles in rad, Jacobian entries in m/rad,
manipulability in m^2.  q_arm = [q1, q2]: q1 is link a's angle from the heading, q2 is link b's
angle relative to link a, both counter-clockwise seen from above.  Positions are in the arm base's
frame (x along the heading, y to its left).  Return numbers, lists or NumPy arrays.
You may use math and numpy.
"""
import math

import numpy as np


def arm_position(q_arm, l_a, l_b):
    """[p_x, p_y] [m]: the end effector in the arm base's frame."""
    raise NotImplementedError


def arm_jacobian(q_arm, l_a, l_b):
    """The 2x2 Jacobian J[i][j] = d p_i / d q_j [m/rad] of arm_position, derived by hand.

    Rows p_x, p_y; columns q1, q2.
    """
    raise NotImplementedError


def manipulability(q_arm, l_a, l_b):
    """w = |det J| [m^2], one number."""
    raise NotImplementedError


def link_frame_jacobian(q2, l_a, l_b):
    """K(q2), the 2x2 Jacobian written in link a's frame (x along link a): J(q1, q2) = R(q1) K(q2)."""
    raise NotImplementedError


def best_posture(l_a, l_b):
    """[q2, w_max]: an elbow angle q2 [rad] where w is largest, and that largest w [m^2]."""
    raise NotImplementedError


def lost_direction(q_arm, l_a, l_b):
    """[u_x, u_y]: the unit direction, in the arm base's frame, in which the end effector cannot move (J^T u = 0).

    The configuration is singular (w = 0).  Either sign.
    """
    raise NotImplementedError
