"""Reference solution: the damped pseudo-inverse and the null-space projection (sources.html#redundancy-resolution)."""
import math

import numpy as np


def damped_pseudo_inverse(jacobian, damping):
    # (J^T J + mu_d^2 I) nu = J^T pdot, and (J^T J + mu_d^2 I) J^T = J^T (J J^T + mu_d^2 I)
    jac = np.asarray(jacobian, dtype=float)
    gram = jac.dot(jac.T) + damping * damping * np.eye(jac.shape[0])
    return np.linalg.solve(gram, jac).T  # gram is symmetric: (gram^-1 J)^T = J^T gram^-1


def null_space_projector(jacobian, damping):
    jac = np.asarray(jacobian, dtype=float)
    return np.eye(jac.shape[1]) - damped_pseudo_inverse(jac, damping).dot(jac)


def singular_response(singular_value, damping):
    # Jbar* U_k = sigma / (sigma^2 + mu_d^2) V_k, and Jbar V_k = sigma U_k
    sigma, square = singular_value, singular_value * singular_value + damping * damping
    return [sigma / square, sigma * sigma / square]
