"""Reference solution: the constraint force of the tracked base (sources.html#constrained-model)."""
import math

import numpy as np


def base_mass_matrix(theta, params):
    m, inertia, d = params["m_base"], params["I_base"], params["arm_offset"]
    # the mass's Jacobian is J_c = [x_hat, y_hat, d n(theta)]: M = m_c J_c^T J_c + I_c in the theta-theta entry
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[m, 0.0, -m * d * s],
                     [0.0, m, m * d * c],
                     [-m * d * s, m * d * c, inertia + m * d * d]])


def constraint_rate_term(pose, pose_rate):
    # d/dt [-sin theta, cos theta] = -thetadot [cos theta, sin theta]
    theta = pose[2]
    xdot, ydot, thetadot = pose_rate[0], pose_rate[1], pose_rate[2]
    return -thetadot * (math.cos(theta) * xdot + math.sin(theta) * ydot)


def multiplier(mass_matrix, force, constraint_row, rate_term):
    mass = np.asarray(mass_matrix, dtype=float)
    a = np.asarray(constraint_row, dtype=float)
    # A M^-1 (kappa + A^T lambda) + Adot qdot = 0
    m_inv_f = np.linalg.solve(mass, np.asarray(force, dtype=float))
    m_inv_a = np.linalg.solve(mass, a)
    return -(a.dot(m_inv_f) + rate_term) / a.dot(m_inv_a)


def axle_force(nu, tau, params):
    m, inertia, d = params["m_base"], params["I_base"], params["arm_offset"]
    v, omega = nu
    moment = params["track_width"] * (tau[0] - tau[1]) / (2.0 * params["wheel_radius"])
    # across the heading: m_c (v omega + d omegadot) = lambda; about the mass: I_c omegadot = taubar_omega - d lambda
    return m * (inertia * v * omega + d * moment) / (inertia + m * d * d)
