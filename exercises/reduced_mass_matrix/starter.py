"""Exercise: the reduced mass matrix Mbar = S^T M S of the mobile manipulator (thesis 5.4; sources.html#mass-model).

Complete the four functions.  q = [x, y, theta, q1, q2, q3] (m, m, rad, rad, rad, rad);
nu = [v, omega, dq1, dq2, dq3]; params is a dict of floats with keys such as "m_base", "m1", "m2", "m3",
"I_base", "I1", "I2", "I3", "arm_offset", "l2", "l3" (kg, kg m^2, m).
Arguments arrive as lists and dicts; return nested lists or NumPy arrays.  You may use math and numpy.
"""
import math

import numpy as np


def nullspace(q):
    """S(q), 6x5, with qdot = S(q) nu: xdot = v cos(theta), ydot = v sin(theta), thetadot = omega, joint rates as they are."""
    raise NotImplementedError


def mass_matrix(q, params):
    """M(q), 6x6: sum_i m_i J_i^T J_i + M_rot (point masses at the arm base, the elbow and the end effector).

    m_base and m1 sit at the arm base (arm_offset ahead of the axle midpoint), m2 at the elbow, m3 at
    the end effector; J_i = d p_i / dq (derive J_2 and J_3); M_rot, constant, from the rotational
    terms of the kinetic energy.  Units: kg, kg m, kg m^2.
    """
    raise NotImplementedError


def reduced_mass_matrix(q, params):
    """Mbar(q) = S(q)^T M(q) S(q), 5x5, eq. 5.13; the kinetic energy is nu^T Mbar nu / 2."""
    raise NotImplementedError


def turning_inertia(q, params):
    """Mbar[omega][omega] [kg m^2]: the inertia the robot shows turning in place with its joints held.

    From the horizontal distances of the masses from the axle midpoint and the inertias; one number.
    """
    raise NotImplementedError
