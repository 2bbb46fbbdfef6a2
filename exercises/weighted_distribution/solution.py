"""Reference solution: the weighted pseudo-inverse and its null space (sources.html#team-transport)."""
import math

import numpy as np


def _offsets(phi_o, points):
    # r_k = R(phi_o) (a_k, b_k): the grasp points' offsets from the payload centre, in world axes
    c, s = math.cos(phi_o), math.sin(phi_o)
    return np.array([[c * a - s * b, s * a + c * b] for a, b in points])


def grasp_map(phi_o, points):
    # block k maps u_k to [u_kx, u_ky, r_k x u_k] with r_k x u_k = r_kx u_ky - r_ky u_kx
    offsets = _offsets(phi_o, points)
    grasp = np.zeros((3, 2 * len(offsets)))
    for k, (rx, ry) in enumerate(offsets):
        grasp[:, 2 * k:2 * k + 2] = [[1.0, 0.0], [0.0, 1.0], [-ry, rx]]
    return grasp


def weighted_pseudo_inverse(grasp, weights):
    # Q^-1 = diag(1/w_1, 1/w_1, ..., 1/w_N, 1/w_N): each robot's weight on both of its force components
    grasp = np.asarray(grasp, dtype=float)
    q_inv = np.repeat(1.0 / np.asarray(weights, dtype=float), 2)
    a_q = grasp * q_inv                                   # A Q^-1 (scales column j by 1/w)
    return a_q.T.dot(np.linalg.inv(a_q.dot(grasp.T)))     # Q^-1 A^T (A Q^-1 A^T)^-1


def internal_projector(grasp, weights):
    grasp = np.asarray(grasp, dtype=float)
    return np.eye(grasp.shape[1]) - weighted_pseudo_inverse(grasp, weights).dot(grasp)


def distribute(wrench, phi_o, points, weights, squeeze):
    grasp = grasp_map(phi_o, points)
    forces = weighted_pseudo_inverse(grasp, weights).dot(np.asarray(wrench, dtype=float))
    if squeeze != 0.0:
        offsets = _offsets(phi_o, points)
        inward = offsets.mean(axis=0) - offsets           # from each grasp towards the grasps' centroid
        lengths = np.sqrt((inward ** 2).sum(axis=1))
        lengths[lengths == 0.0] = 1.0                     # a grasp on the centroid is pushed nowhere
        raw = (squeeze * inward / lengths[:, np.newaxis]).reshape(-1)
        forces = forces + internal_projector(grasp, weights).dot(raw)
    return forces.reshape(-1, 2)
