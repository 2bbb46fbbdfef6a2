"""Exercise: the manipulability split between the base and the arm (thesis sections 4.5 and 6.2).

Complete the four functions.  Units: lengths in m, angles in rad, velocities in m/s and rad/s,
manipulability in m^3.  Arguments arrive as numbers, lists (the Jacobian as a list of 3 rows)
and dicts; return a number, a list or a NumPy array.  You may use math and numpy.
"""
import math

import numpy as np


def arm_manipulability(q2, q3, arm):
    """w = l2 l3 |sin q3| |l2 cos q2 + l3 cos(q2 + q3)| [m^3], with arm = {"l2": ..., "l3": ...} [m]."""
    raise NotImplementedError


def arm_share(q2, q3, arm, w_max):
    """mu = min(w / w_max, 1): the fraction of the planar velocity the arm takes (w_max [m^3] > 0)."""
    raise NotImplementedError


def base_rates(theta, planar_velocity, share, arm_offset):
    """[v, omega] [m/s, rad/s] that move the arm's mount point at (1 - share) * planar_velocity.

    The mount point, arm_offset = a [m] ahead of the axle, moves at
        [xdot_m, ydot_m] = [[cos theta, -a sin theta], [sin theta, a cos theta]] [v, omega];
    planar_velocity = [xdot, ydot] [m/s]; theta [rad] the heading.
    """
    raise NotImplementedError


def split_rates(q, jacobian, velocity, share, damping, arm_offset):
    """[v, omega, dq1, dq2, dq3]: the base takes (1 - share) of the planar velocity, the arm the rest.

    q = [x, y, theta, q1, q2, q3]; jacobian: the 3 x 5 task Jacobian J (rows x, y, z; columns
    v, omega, dq1, dq2, dq3); velocity = [xdot, ydot, zdot] [m/s]; share = mu; damping = lambda;
    arm_offset = a [m].
        [v, omega] = base_rates(theta, velocity[:2], share, a)
        rest       = velocity - J[:, :2] [v, omega]
        dq_arm     = J_a^T (J_a J_a^T + lambda^2 I)^-1 rest,   J_a = J[:, 2:]
    """
    raise NotImplementedError
