"""Kinematics of the whole mobile manipulator: end effector in the world, its Jacobians, frames.

Thesis section 4.6 (sources.html#world-kinematics).  Generalized
coordinates ``q = [x, y, theta, q1, q2, q3]`` (m, m, rad, rad, rad, rad):
(x, y) the axle midpoint, theta the heading, then the arm joints.  Reduced
velocities ``nu = [v, omega, dq1, dq2, dq3]`` with ``qdot = S(q) nu``.
With phi = theta + q1 (the arm's azimuth in the world) and the arm
geometry of :mod:`mmlab.model.arm`:

    x_e = x + d cos(theta) + rho3 cos(phi)
    y_e = y + d sin(theta) + rho3 sin(phi)          (eq. 4.26)
    z_e = h + l1 + zeta3

d = ``arm_offset``, h = ``platform_height``.  Every function accepts leading
batch dimensions.

    >>> from mmlab.params import preset
    >>> ee_position([0.0, 0.0, 0.0, 0.0, 0.0, 0.0], preset("thesis"))   # arm stretched forward
    array([0.6 , 0.  , 0.66])
"""
from __future__ import annotations

from collections import namedtuple

import numpy as np

from ._arrays import as_float_array, stack_last
from .arm import arm_geometry_unchecked, arm_transforms

MobileGeometry = namedtuple("MobileGeometry", "ct st cp sp arm")
MobileGeometry.__doc__ = """cos/sin of theta and of phi = theta + q1, and the :class:`~mmlab.model.arm.ArmGeometry`."""


def check_q(q):
    """q as a float array of shape (..., 6); ValueError naming it otherwise."""
    return as_float_array(q, "q", (6,))


def mobile_geometry_unchecked(q, params):
    theta = q[..., 2]
    phi = theta + q[..., 3]
    return MobileGeometry(np.cos(theta), np.sin(theta), np.cos(phi), np.sin(phi),
                          arm_geometry_unchecked(q[..., 3:6], params.l2, params.l3))


def ee_position_unchecked(q, params, geometry=None):
    g = geometry or mobile_geometry_unchecked(q, params)
    d = params.arm_offset
    return stack_last(q[..., 0] + d * g.ct + g.arm.rho3 * g.cp,
                      q[..., 1] + d * g.st + g.arm.rho3 * g.sp,
                      params.platform_height + params.l1 + g.arm.zeta3)


def ee_position(q, params):
    """End-effector position in the world, eq. 4.26: (..., 3) [m]."""
    return ee_position_unchecked(check_q(q), params)


def ee_jacobian_unchecked(q, params, geometry=None):
    g = geometry or mobile_geometry_unchecked(q, params)
    a, d = g.arm, params.arm_offset
    zero, one = np.zeros_like(a.rho3), np.ones_like(a.rho3)
    rows = (
        stack_last(one, zero, -d * g.st - a.rho3 * g.sp, -a.rho3 * g.sp, -a.zeta3 * g.cp, -a.sigma * g.cp),
        stack_last(zero, one, d * g.ct + a.rho3 * g.cp, a.rho3 * g.cp, -a.zeta3 * g.sp, -a.sigma * g.sp),
        stack_last(zero, zero, zero, zero, a.rho3, a.kappa),
    )
    return np.stack(rows, axis=-2)


def ee_jacobian(q, params):
    """J_v = d(ee_position)/dq, eq. 4.27: (..., 3, 6), columns x, y, theta, q1, q2, q3.

    ``row x: [1, 0, -d s_t - rho3 s_p, -rho3 s_p, -zeta3 c_p, -l3 s23 c_p]``,
    ``row y: [0, 1, d c_t + rho3 c_p, rho3 c_p, -zeta3 s_p, -l3 s23 s_p]``,
    ``row z: [0, 0, 0, 0, rho3, l3 c23]``: the base cannot move the end effector vertically.
    """
    return ee_jacobian_unchecked(check_q(q), params)


def task_jacobian_unchecked(q, params, geometry=None):
    g = geometry or mobile_geometry_unchecked(q, params)
    jac = ee_jacobian_unchecked(q, params, g)
    drive = stack_last(g.ct, g.st, np.zeros_like(g.ct))
    return np.concatenate((drive[..., np.newaxis], jac[..., 2:]), axis=-1)


def task_jacobian(q, params):
    """The end-effector Jacobian in reduced velocities, ``J_v S``: (..., 3, 5) [m per (m, rad)].

    ``pdot_e = J_v S nu`` (not written in the thesis; sources.html#task-jacobian).  Its v column
    is [cos theta, sin theta, 0]; its omega column is J_v's theta column; the
    joint columns are J_v's.  Three rows, five columns: two redundant directions.
    """
    return task_jacobian_unchecked(check_q(q), params)


def base_transform(q):
    """^W T_B: the base frame (axle midpoint, x forward, z up) in the world, eq. 4.25. (..., 4, 4)."""
    q = check_q(q)
    ct, st = np.cos(q[..., 2]), np.sin(q[..., 2])
    zero, one = np.zeros_like(ct), np.ones_like(ct)
    rows = (stack_last(ct, -st, zero, q[..., 0]), stack_last(st, ct, zero, q[..., 1]),
            stack_last(zero, zero, one, zero), stack_last(zero, zero, zero, one))
    return np.stack(rows, axis=-2)


def world_frames(q, params):
    """Frames for drawing and checking: [base, arm base {0}, link 1, link 2, link 3 (end effector)] in the world.

    ^W T_0 = ^W T_B Trans(arm_offset, 0, platform_height); ^W T_i = ^W T_0 0T_i
    (eq. 4.25).  Returns (..., 5, 4, 4).
    """
    q = check_q(q)
    world_base = base_transform(q)
    mount = np.eye(4)
    mount[0, 3], mount[2, 3] = params.arm_offset, params.platform_height
    world_arm = world_base @ mount
    links = world_arm[..., np.newaxis, :, :] @ arm_transforms(q[..., 3:6], params)
    return np.concatenate((world_base[..., np.newaxis, :, :], world_arm[..., np.newaxis, :, :], links), axis=-3)
