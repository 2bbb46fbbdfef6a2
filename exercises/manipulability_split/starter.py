"""Exercise: the manipulability split between the base and the arm (thesis sections 4.5 and 6.2).

Complete the five functions.  Units: lengths in m, angles in rad, velocities in m/s and rad/s,
manipulability in m^3.  Arguments arrive as numbers, lists (the Jacobian as a list of 3 rows)
and dicts; return a number, a list or a NumPy array.  You may use math and numpy.
"""
import math

import numpy as np


def arm_manipulability(q2, q3, arm):
    """w = |det J_arm| [m^3] (chapter 2), with arm = {"l2": ..., "l3": ...} [m]."""
    raise NotImplementedError


def arm_share(q2, q3, arm, w_max):
    """mu = min(w / w_max, 1): the fraction of the planar velocity the arm takes (w_max [m^3] > 0)."""
    raise NotImplementedError


def base_rates(theta, planar_velocity, share, arm_offset):
    """[v, omega] [m/s, rad/s] that move the arm's mount point at (1 - share) * planar_velocity.

    The mount point is arm_offset = d [m] ahead of the axle midpoint on the heading line; theta [rad]
    is the heading; planar_velocity = [xdot_c, ydot_c] [m/s].  Derive the mount point's velocity and invert it.
    """
    raise NotImplementedError


def split_rates(q, jacobian, velocity, share, damping, arm_offset):
    """[v, omega, dq1, dq2, dq3]: the base takes (1 - share) of the planar velocity, the arm the rest.

    q = [x, y, theta, q1, q2, q3]; jacobian: the 3 x 5 task Jacobian Jbar (rows x, y, z; columns
    v, omega, dq1, dq2, dq3); velocity = pdot_c = [xdot_c, ydot_c, zdot_c] [m/s]; share = mu;
    damping = mu_d; arm_offset = d [m].  The arm's rates: the damped least-squares inverse of
    Jbar[:, 2:] applied to what the base's rates leave of the velocity.
    """
    raise NotImplementedError


def base_ee_velocity(q, v, omega, geometry):
    """[xdot, ydot, zdot] [m/s]: the end effector's velocity when only the base moves (the arm held).

    q = [x, y, theta, q1, q2, q3]; v [m/s], omega [rad/s]; geometry = {"arm_offset": d, "l2": ..., "l3": ...} [m].
    """
    raise NotImplementedError
