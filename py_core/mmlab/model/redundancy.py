"""Redundancy of the mobile manipulator: the task Jacobian's null space, and motion along it.

The end effector's velocity is ``pdot_e = Jbar nu`` with the 3x5 task Jacobian
``Jbar = J_v S`` (:func:`mmlab.model.kinematics.task_jacobian`).  Five
velocities, three task coordinates: away from singularities the null space
of Jbar has two dimensions, and motion along it moves the robot while the end
effector stays put.  Its projector is ``P = I - Jbar^+ Jbar``.

Two directions in it have a physical meaning and vary smoothly with q:
``drive`` (P e_v: the base drives, the arm takes the motion back) and
``turn`` (P e_omega: the base turns, the arm turns back).  They are scaled so
that the base drives 1 m (turns 1 rad) per unit of the motion parameter.
Thesis chapters 3 and 6 resolve this redundancy by the pseudo-inverse and a
manipulability split.
"""
from __future__ import annotations

import numpy as np

from .dynamics import nullspace_unchecked
from .kinematics import task_jacobian_unchecked

DIRECTIONS = {"drive": 0, "turn": 1}
MIN_COMPENSATION = 1e-6  # below this share of the seed in the null space, the arm cannot take the motion back


def null_space_projector(jacobian):
    """P = I - J^+ J (..., n, n) for Jacobians (..., m, n): the projector onto J's null space."""
    jacobian = np.asarray(jacobian, dtype=float)
    n = jacobian.shape[-1]
    return np.eye(n) - np.linalg.pinv(jacobian) @ jacobian


def null_space_basis(jacobian, tolerance=1e-9):
    """An orthonormal basis of J's null space from its SVD: (n, k) columns, k = n - rank. One Jacobian (m, n)."""
    jacobian = np.asarray(jacobian, dtype=float)
    _, singular, vt = np.linalg.svd(jacobian)
    rank = int(np.sum(singular > tolerance * max(singular.max(), 1.0)))
    return vt[rank:].T


def null_direction(q, params, direction):
    """The reduced velocity of a unit null motion: (5,), scaled so its drive (turn) component is 1.

    Raises ValueError when the arm cannot take the base motion back at q (the seed is nearly
    orthogonal to the null space, e.g. with the arm stretched).
    """
    if direction not in DIRECTIONS:
        raise ValueError("direction: {!r}; allowed: {}".format(direction, ", ".join(DIRECTIONS)))
    seed = DIRECTIONS[direction]
    projector = null_space_projector(task_jacobian_unchecked(q, params))
    share = projector[seed, seed]
    if share < MIN_COMPENSATION:
        raise ValueError("at this configuration the arm cannot compensate the base's {} (null-space share {:.2g})"
                         .format("driving" if direction == "drive" else "turning", share))
    return projector[:, seed] / share


def null_motion_rate(q, params, direction):
    """qdot = S(q) nu_null of the unit null motion at q: (6,); integrated by :func:`mmlab.sim.mm_configuration.null_motion`."""
    return nullspace_unchecked(q) @ null_direction(q, params, direction)
