"""Exercise: the constraint force (Lagrange multiplier) of the tracked base (thesis eq. 5.45; chapter 4).

Complete the four functions.  Units: m, rad, kg, kg m^2, N, N m, s.  params is a dict of floats with the
keys "m_base" (m_c), "I_base" (I_c, about the mass), "arm_offset" (d: the mass ahead of the axle
midpoint), "wheel_radius" (r) and "track_width" (W).  Arguments arrive as lists, NumPy arrays and
dicts; return numbers, lists or NumPy arrays.  You may use math and numpy.
"""
import math

import numpy as np


def base_mass_matrix(theta, params):
    """M(theta), 3x3 (rows and columns x, y, theta): T = qdot^T M qdot / 2 for the mass m_c at
    p_1 = (x + d cos theta, y + d sin theta) with the yaw inertia I_c.  Derive it."""
    raise NotImplementedError


def constraint_rate_term(pose, pose_rate):
    """Adot qdot [m/s^2] for A(q) = [-sin theta, cos theta, 0, ...]: one number.

    pose = [x, y, theta, ...], pose_rate = [xdot, ydot, thetadot, ...] (further entries do not enter).
    """
    raise NotImplementedError


def multiplier(mass_matrix, force, constraint_row, rate_term):
    """lambda [N] of M qddot = kappa + A^T lambda with A qddot + Adot qdot = 0.

    mass_matrix: M (n x n); force: kappa (n,), every force but the constraint's; constraint_row: A (n,);
    rate_term: Adot qdot.  One number.
    """
    raise NotImplementedError


def axle_force(nu, tau, params):
    """lambda [N] of the bare base in closed form: nu = [v, omega] [m/s, rad/s], tau = [tau_R, tau_L] [N m]."""
    raise NotImplementedError
