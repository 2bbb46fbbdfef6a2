"""Exercise: the weighted pseudo-inverse and its null space (paper 2, eq. 72): sharing a payload wrench among N robots.

Complete the four functions.  N robots (2 to 6) are pinned to a rigid plate; robot k at the point
points[k] = (a_k, b_k) [m] of the plate's frame.  phi_o [rad] is the plate's heading.  u_k [N] is the force
robot k applies to the plate at its grasp point, in world axes; U = [u_1x, u_1y, u_2x, u_2y, ...] (2N).
weights = [w_1, ..., w_N] (> 0); the wrench is [F_x, F_y, M_z] [N, N, N m], the moment about the plate's centre.
Return numbers, lists or NumPy arrays.  You may use math and numpy.
"""
import math

import numpy as np


def grasp_map(phi_o, points):
    """A (3 x 2N): the plate's wrench [F_x, F_y, M_z] = A U."""
    raise NotImplementedError


def weighted_pseudo_inverse(grasp, weights):
    """A_sharp (2N x 3) = Q^-1 A^T (A Q^-1 A^T)^-1, Q = diag(w_1, w_1, ..., w_N, w_N); grasp is A (3 x 2N)."""
    raise NotImplementedError


def internal_projector(grasp, weights):
    """P (2N x 2N) = I - A_sharp A: the part of any U that does not move the plate."""
    raise NotImplementedError


def distribute(wrench, phi_o, points, weights, squeeze):
    """The robots' forces for the wrench command u_S with the squeeze f_d [N]: N rows [u_kx, u_ky] [N].

    U = A_sharp u_S + F_int; F_int = P f_raw, where f_raw pushes each grasp with f_d towards the grasps' centroid.
    """
    raise NotImplementedError
