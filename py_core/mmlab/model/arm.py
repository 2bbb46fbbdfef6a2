"""Kinematics of the 3-DOF arm: Denavit-Hartenberg frames, position, Jacobian, manipulability.

Thesis sections 4.4-4.5, with the lab's corrections (sources.html#dh-twist, #arm-position,
#arm-jacobian, #manipulability).  Joint angles
``q_arm = [q1, q2, q3]`` (rad): q1 the waist (about the vertical axis), q2
the shoulder and q3 the elbow pitch; q2 = q3 = 0 is the arm stretched
forward, positive angles lift it.  Positions are in the arm-base frame {0}
(z0 up, on the waist axis at the arm base), in metres.

Standard (distal) DH parameters, Table 4.2 with alpha1 = pi/2:

    i  alpha_i  a_i  d_i  theta_i
    1  pi/2     0    l1   q1
    2  0        l2   0    q2
    3  0        l3   0    q3

Every function accepts leading batch dimensions.
"""
from __future__ import annotations

import math
from collections import namedtuple

import numpy as np

from ._arrays import as_float_array, stack_last

ArmGeometry = namedtuple("ArmGeometry", "c1 s1 c2 s2 c23 s23 rho2 zeta2 rho3 zeta3 sigma kappa")
ManipulabilityPeak = namedtuple("ManipulabilityPeak", "w q3 q2")
ManipulabilityPeak.__doc__ = """The arm's largest manipulability ``w`` [m^3] and where it is reached: elbow ``q3`` [rad] > 0
and shoulder ``q2`` [rad] (any waist angle)."""
ArmGeometry.__doc__ = """Trigonometry and lengths shared by the arm's kinematics and the dynamics.

rho2 = l2 c2 and zeta2 = l2 s2: horizontal reach and height of the elbow above the shoulder;
rho3 = l2 c2 + l3 c23 and zeta3 = l2 s2 + l3 s23: the same for the end effector;
sigma = l3 s23 and kappa = l3 c23: link 3's own height and reach (sources.html#mass-model)."""


def arm_geometry_unchecked(q_arm, l2, l3):
    """:class:`ArmGeometry` of joint angles (..., 3); no argument checks."""
    q1, q2, q3 = q_arm[..., 0], q_arm[..., 1], q_arm[..., 2]
    c1, s1 = np.cos(q1), np.sin(q1)
    c2, s2 = np.cos(q2), np.sin(q2)
    c23, s23 = np.cos(q2 + q3), np.sin(q2 + q3)
    sigma, kappa = l3 * s23, l3 * c23
    rho2, zeta2 = l2 * c2, l2 * s2
    return ArmGeometry(c1, s1, c2, s2, c23, s23, rho2, zeta2, rho2 + kappa, zeta2 + sigma, sigma, kappa)


def dh_transform(theta, d, a, alpha):
    """The standard DH transform of eq. 4.16: Rot_z(theta) Trans_z(d) Trans_x(a) Rot_x(alpha).

    ``[[c_t, -s_t c_a, s_t s_a, a c_t], [s_t, c_t c_a, -c_t s_a, a s_t], [0, s_a, c_a, d], [0, 0, 0, 1]]``.
    Arguments broadcast; returns (..., 4, 4).
    """
    theta, d, a, alpha = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (theta, d, a, alpha)))
    ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
    zero, one = np.zeros_like(theta), np.ones_like(theta)
    rows = (
        stack_last(ct, -st * ca, st * sa, a * ct),
        stack_last(st, ct * ca, -ct * sa, a * st),
        stack_last(zero, sa, ca, d),
        stack_last(zero, zero, zero, one),
    )
    return np.stack(rows, axis=-2)


def _lengths(params):
    return params.l1, params.l2, params.l3


def arm_transforms(q_arm, params):
    """The frames of links 1, 2 and 3 in {0}: ``[0T1, 0T2, 0T3]`` (..., 3, 4, 4), eqs. 4.17-4.19.

    0T3 is eq. 4.19: rotation ``[[c1 c23, -c1 s23, s1], [s1 c23, -s1 s23, -c1], [s23, c23, 0]]``,
    origin the end effector.
    """
    q_arm = as_float_array(q_arm, "q_arm", (3,))
    l1, l2, l3 = _lengths(params)
    t01 = dh_transform(q_arm[..., 0], l1, 0.0, math.pi / 2)
    t12 = dh_transform(q_arm[..., 1], 0.0, l2, 0.0)
    t23 = dh_transform(q_arm[..., 2], 0.0, l3, 0.0)
    t02 = t01 @ t12
    return np.stack((t01, t02, t02 @ t23), axis=-3)


def arm_position(q_arm, params):
    """End-effector position in {0}, eq. 4.20 corrected (sources.html#arm-position): (..., 3) [m].

    ``p = [c1 (l2 c2 + l3 c23), s1 (l2 c2 + l3 c23), l1 + l2 s2 + l3 s23]``; the thesis
    prints cos(q3) where cos(q2 + q3) is meant.
    """
    q_arm = as_float_array(q_arm, "q_arm", (3,))
    g = arm_geometry_unchecked(q_arm, params.l2, params.l3)
    return stack_last(g.c1 * g.rho3, g.s1 * g.rho3, params.l1 + g.zeta3)


def arm_jacobian_unchecked(g):
    """The arm Jacobian from an :class:`ArmGeometry`; see :func:`arm_jacobian`."""
    rows = (
        stack_last(-g.s1 * g.rho3, -g.c1 * g.zeta3, -g.c1 * g.sigma),
        stack_last(g.c1 * g.rho3, -g.s1 * g.zeta3, -g.s1 * g.sigma),
        stack_last(np.zeros_like(g.rho3), g.rho3, g.kappa),
    )
    return np.stack(rows, axis=-2)


def arm_jacobian(q_arm, params):
    """dp/dq_arm, eq. 4.22 corrected (sources.html#arm-jacobian): (..., 3, 3) [m/rad].

    ``[[-s1 rho3, -c1 zeta3, -c1 l3 s23], [c1 rho3, -s1 zeta3, -s1 l3 s23], [0, rho3, l3 c23]]``
    with rho3 = l2 c2 + l3 c23 and zeta3 = l2 s2 + l3 s23; the thesis prints
    (l2 s2 - l3 s23) in the second column.
    """
    q_arm = as_float_array(q_arm, "q_arm", (3,))
    return arm_jacobian_unchecked(arm_geometry_unchecked(q_arm, params.l2, params.l3))


def arm_jacobian_determinant(q_arm, params):
    """det J = -l2 l3 sin(q3) (l2 c2 + l3 c23) [m^3] (section 4.5 corrected, sources.html#manipulability). (...,)."""
    q_arm = as_float_array(q_arm, "q_arm", (3,))
    g = arm_geometry_unchecked(q_arm, params.l2, params.l3)
    return -params.l2 * params.l3 * np.sin(q_arm[..., 2]) * g.rho3


MANIPULABILITY_METHODS = ("determinant", "yoshikawa", "thesis_printed")


def manipulability(q_arm, params, method="determinant"):
    """The arm's manipulability w [m^3] at q_arm (..., 3): (...,).

    method:

    * ``"determinant"``: ``w = |det J| = l2 l3 |sin q3| |l2 c2 + l3 c23|`` (section 4.5 corrected).
      It vanishes at the elbow singularity (sin q3 = 0: arm stretched or folded) and at the
      shoulder singularity (l2 c2 + l3 c23 = 0: the end effector on the waist axis).  The thesis
      names only the second.
    * ``"yoshikawa"``: Yoshikawa's ``sqrt(det(J J^T))`` computed from the Jacobian itself; equal to
      |det J| for this square J, and the definition that carries over to non-square Jacobians.
    * ``"thesis_printed"``: the formula as printed in the thesis, ``l3 l2 (l2 c2 + l3 c23)(-cos q3)``
      (signed), kept to show why it is wrong: it vanishes at q3 = pi/2, where the arm is well
      conditioned, and not at q3 = 0, where the arm is stretched and singular.

        >>> from mmlab.params import preset
        >>> p = preset("thesis")                                  # l2 = l3 = 0.2 m
        >>> round(float(manipulability([0.0, -0.6155, 1.2310], p)), 6)  # near the best posture
        0.012317
        >>> float(manipulability([0.0, 0.3, 0.0], p))               # stretched: singular
        0.0
    """
    if method == "determinant":
        return np.abs(arm_jacobian_determinant(q_arm, params))
    if method == "yoshikawa":
        jac = arm_jacobian(q_arm, params)
        return np.sqrt(np.abs(np.linalg.det(jac @ np.swapaxes(jac, -1, -2))))
    if method == "thesis_printed":
        q_arm = as_float_array(q_arm, "q_arm", (3,))
        g = arm_geometry_unchecked(q_arm, params.l2, params.l3)
        return params.l3 * params.l2 * g.rho3 * (-np.cos(q_arm[..., 2]))
    raise ValueError("method: {!r} is not one of {}".format(method, ", ".join(MANIPULABILITY_METHODS)))


def manipulability_max(l2, l3):
    """The largest manipulability over all configurations and where it is reached.

    w = l2 l3 |s3| |l2 c2 + l3 c23|; for a fixed q3 the reach term is largest,
    sqrt(l2^2 + l3^2 + 2 l2 l3 c3), for a suitable q2.  With A = l2^2 + l3^2
    and B = 2 l2 l3, (1 - c^2)(A + B c) is largest at
    c = (sqrt(A^2 + 3 B^2) - A) / (3 B).  For l2 = l3 = l this is c3 = 1/3
    (q3 = 70.53 deg) and w_max = 8 l^3 / (3 sqrt 3) = 0.0123168 m^3 at l = 0.2 m.

    Returns a :data:`ManipulabilityPeak` (w [m^3], q3 [rad] > 0, q2 [rad]) with q2 the
    shoulder angle that puts the reach at its largest (the end effector level with the
    shoulder when l2 = l3).

        >>> peak = manipulability_max(0.2, 0.2)
        >>> round(peak.w, 7), round(math.degrees(peak.q3), 2)
        (0.0123168, 70.53)
    """
    l2, l3 = float(l2), float(l3)
    if not (l2 > 0 and l3 > 0):
        raise ValueError("l2, l3: must be > 0 m, got {!r}, {!r}".format(l2, l3))
    a, b = l2 * l2 + l3 * l3, 2.0 * l2 * l3
    c = (math.sqrt(a * a + 3.0 * b * b) - a) / (3.0 * b)
    q3 = math.acos(c)
    w_max = l2 * l3 * math.sqrt((1.0 - c * c) * (a + b * c))
    q2 = -math.atan2(l3 * math.sin(q3), l2 + l3 * math.cos(q3))
    return ManipulabilityPeak(w_max, q3, q2)


def arm_singularity_margins(q_arm, params):
    """How far a configuration is from each singularity: (elbow |sin q3|, shoulder |l2 c2 + l3 c23| [m]).

    The elbow singularity is sin q3 = 0 (stretched or folded); the shoulder one
    is the end effector on the waist axis, l2 c2 + l3 c23 = 0.  Returns two (...,) arrays.
    """
    q_arm = as_float_array(q_arm, "q_arm", (3,))
    g = arm_geometry_unchecked(q_arm, params.l2, params.l3)
    return np.abs(np.sin(q_arm[..., 2])), np.abs(g.rho3)


def arm_joint_rates(q_arm, ee_velocity, params):
    """Joint rates for an end-effector velocity in {0}, eq. 4.23: solve ``J qdot = pdot``. (..., 3) [rad/s].

    Raises numpy.linalg.LinAlgError at an exact singularity; near one the rates grow without bound.
    """
    jac = arm_jacobian(q_arm, params)
    ee_velocity = as_float_array(ee_velocity, "ee_velocity", (3,))
    return np.linalg.solve(jac, ee_velocity[..., np.newaxis])[..., 0]


def arm_joint_torques(q_arm, ee_force, params):
    """Joint torques that balance a force at the end effector (in {0}), eq. 4.24: ``tau = J^T F``. (..., 3) [N m]."""
    jac = arm_jacobian(q_arm, params)
    ee_force = as_float_array(ee_force, "ee_force", (3,))
    return (np.swapaxes(jac, -1, -2) @ ee_force[..., np.newaxis])[..., 0]
