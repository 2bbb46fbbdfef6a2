"""Reference solution: the reduced mass matrix of the mobile manipulator (thesis 5.4; sources.html#mass-model)."""
import math

import numpy as np


def nullspace(q):
    theta = q[2]
    s = np.zeros((6, 5))
    s[0, 0], s[1, 0] = math.cos(theta), math.sin(theta)
    s[2:, 1:] = np.eye(4)
    return s


def _point_jacobians(q, p):
    """The 3x6 Jacobians of the point masses: [arm base (base and link 1), elbow, end effector]."""
    theta, azimuth, q2, q3 = q[2], q[2] + q[3], q[4], q[5]
    d, l2, l3 = p["arm_offset"], p["l2"], p["l3"]
    along = np.array([math.cos(azimuth), math.sin(azimuth), 0.0])  # u(phi)
    across = np.array([-math.sin(azimuth), math.cos(azimuth), 0.0])  # n(phi)
    up = np.array([0.0, 0.0, 1.0])
    mount = np.zeros((3, 6))
    mount[0, 0] = mount[1, 1] = 1.0
    mount[:, 2] = d * np.array([-math.sin(theta), math.cos(theta), 0.0])

    def on_arm(reach, height):
        jac = mount.copy()
        jac[:, 2] += reach * across
        jac[:, 3] = reach * across
        jac[:, 4] = -height * along + reach * up
        return jac

    elbow = on_arm(l2 * math.cos(q2), l2 * math.sin(q2))
    fore_reach, fore_height = l3 * math.cos(q2 + q3), l3 * math.sin(q2 + q3)
    tip = on_arm(l2 * math.cos(q2) + fore_reach, l2 * math.sin(q2) + fore_height)
    tip[:, 5] = -fore_height * along + fore_reach * up
    return mount, elbow, tip


def mass_matrix(q, params):
    p = params
    mount, elbow, tip = _point_jacobians(q, p)
    m = ((p["m_base"] + p["m1"]) * mount.T @ mount + p["m2"] * elbow.T @ elbow + p["m3"] * tip.T @ tip)
    # the rotational inertias: angular velocities theta_dot (base), phi_dot (all links), q2_dot and q2_dot + q3_dot
    yaw_links = p["I1"] + p["I2"] + p["I3"]
    m[2, 2] += p["I_base"] + yaw_links
    m[2, 3] += yaw_links
    m[3, 2] += yaw_links
    m[3, 3] += yaw_links
    m[4, 4] += p["I2"] + p["I3"]
    m[4, 5] += p["I3"]
    m[5, 4] += p["I3"]
    m[5, 5] += p["I3"]
    return m


def reduced_mass_matrix(q, params):
    s = nullspace(q)
    return s.T @ mass_matrix(q, params) @ s


def turning_inertia(q, params):
    # turning in place at omega, each mass runs on a circle about the axle midpoint and every body yaws at omega
    p = params
    theta, azimuth, q2, q3 = q[2], q[2] + q[3], q[4], q[5]
    d, l2, l3 = p["arm_offset"], p["l2"], p["l3"]
    mount = np.array([d * math.cos(theta), d * math.sin(theta)])
    along = np.array([math.cos(azimuth), math.sin(azimuth)])
    elbow = mount + l2 * math.cos(q2) * along
    tip = mount + (l2 * math.cos(q2) + l3 * math.cos(q2 + q3)) * along
    return ((p["m_base"] + p["m1"]) * mount.dot(mount) + p["m2"] * elbow.dot(elbow) + p["m3"] * tip.dot(tip)
            + p["I_base"] + p["I1"] + p["I2"] + p["I3"])
