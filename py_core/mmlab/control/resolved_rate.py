"""Redundancy resolution for the mobile manipulator: from an end-effector velocity to the five rates nu.

The thesis's section 7.3 never says how the 3-D end-effector reference becomes
the 5-D joint reference (sources.html#redundancy-resolution); chapters 3, 6 and 9 name the
pseudo-inverse Jacobian and manipulability.  Two ways, both closed on the
end-effector position (the correction K_p (x_d - x_e) keeps x-y from drifting,
sources.html#redundancy-resolution):

* ``pseudo_inverse``: ``nu_ref = J^+ xdot_c + (I - J^+ J) z`` with J = J_v S
  the 3x5 task Jacobian (sources.html#task-jacobian), J^+ its damped least-squares inverse
  ``J^T (J J^T + mu_d^2 I)^-1`` (bounded near singularities), and z an optional
  null-space motion ``k_m grad w`` that raises the arm's manipulability w;
* ``manipulability_split`` (thesis chapter 6): mu = w / w_max shares the planar
  velocity; the base takes (1 - mu) of it at the arm's mount point, the arm the
  rest, and the arm alone the vertical (the base cannot lift the end effector).

with ``xdot_c = xdot_d + K_p (x_d - x_e)``.  Floats throughout: these run once
per control step.
"""
from __future__ import annotations

import math

MODES = ("pseudo_inverse", "manipulability_split")


def _solve3(a, b):
    """Solve the 3x3 system a x = b (Cramer's rule; a symmetric positive definite here)."""
    (a00, a01, a02), (a10, a11, a12), (a20, a21, a22) = a
    c00 = a11 * a22 - a12 * a21
    c01 = a12 * a20 - a10 * a22
    c02 = a10 * a21 - a11 * a20
    det = a00 * c00 + a01 * c01 + a02 * c02
    b0, b1, b2 = b
    return ((c00 * b0 + (a02 * a21 - a01 * a22) * b1 + (a01 * a12 - a02 * a11) * b2) / det,
            (c01 * b0 + (a00 * a22 - a02 * a20) * b1 + (a02 * a10 - a00 * a12) * b2) / det,
            (c02 * b0 + (a01 * a20 - a00 * a21) * b1 + (a00 * a11 - a01 * a10) * b2) / det)


def _dot(a, b):
    total = 0.0
    for x, y in zip(a, b):
        total += x * y
    return total


def dls_rates(jac, velocity, damping):
    """Damped least squares: ``J^T (J J^T + damping^2 I)^-1 velocity`` for J with 3 rows (a tuple)."""
    if len(jac) != 3:
        raise ValueError("jac: expected 3 rows, got {}".format(len(jac)))
    r0, r1, r2 = jac
    d2 = damping * damping
    g00 = _dot(r0, r0) + d2
    g11 = _dot(r1, r1) + d2
    g22 = _dot(r2, r2) + d2
    g01 = _dot(r0, r1)
    g02 = _dot(r0, r2)
    g12 = _dot(r1, r2)
    y0, y1, y2 = _solve3(((g00, g01, g02), (g01, g11, g12), (g02, g12, g22)), velocity)
    return tuple(a * y0 + b * y1 + c * y2 for a, b, c in zip(r0, r1, r2))


def null_space_motion(jac, z, damping):
    """(I - J^+ J) z with J^+ the damped inverse: the part of z that (nearly) does not move the end effector."""
    moved = tuple(sum(row[k] * z[k] for k in range(len(z))) for row in jac)
    back = dls_rates(jac, moved, damping)
    return tuple(zk - bk for zk, bk in zip(z, back))


def pseudo_inverse_rates(jac, velocity, damping, null_gain=0.0, gradient=(0.0, 0.0)):
    """nu_ref = J^+ velocity + (I - J^+ J) k_m grad w (grad w in the dq2, dq3 slots)."""
    rates = dls_rates(jac, velocity, damping)
    if null_gain:
        z = (0.0, 0.0, 0.0, null_gain * gradient[0], null_gain * gradient[1])
        rates = tuple(r + n for r, n in zip(rates, null_space_motion(jac, z, damping)))
    return rates


def split_rates(q, jac, velocity, share, damping, arm_offset):
    """The chapter-6 split: the base moves the arm's mount at (1 - share) of the planar velocity, the arm the rest.

    The mount point (arm_offset ahead of the axle) moves at ``[[c, -d s], [s, d c]] [v, omega]``, which
    is inverted for the base's (v, omega); the arm's rates solve ``J_arm qdot = velocity - J_base [v, omega]``
    by damped least squares, so the end effector still gets the whole velocity, z included.
    """
    if not arm_offset > 0.0:
        raise ValueError("the manipulability split needs the arm mounted ahead of the axle (arm_offset > 0, got "
                         "{!r}): a mount on the axle cannot move sideways, so the base cannot take a share".format(
                             arm_offset))
    theta = float(q[2])
    c, s = math.cos(theta), math.sin(theta)
    ux, uy = (1.0 - share) * velocity[0], (1.0 - share) * velocity[1]
    v = c * ux + s * uy
    omega = (-s * ux + c * uy) / arm_offset
    rest = tuple(velocity[i] - jac[i][0] * v - jac[i][1] * omega for i in range(3))
    arm = dls_rates(tuple(row[2:] for row in jac), rest, damping)
    return (v, omega) + arm
