"""Reference solution: the chapter-6 manipulability split (sources.html#manipulability-split)."""
import math

import numpy as np


def arm_manipulability(q2, q3, arm):
    l2, l3 = arm["l2"], arm["l3"]
    reach = l2 * math.cos(q2) + l3 * math.cos(q2 + q3)
    return abs(l2 * l3 * math.sin(q3) * reach)


def arm_share(q2, q3, arm, w_max):
    return min(arm_manipulability(q2, q3, arm) / w_max, 1.0)


def base_rates(theta, planar_velocity, share, arm_offset):
    c, s = math.cos(theta), math.sin(theta)
    ux, uy = (1.0 - share) * planar_velocity[0], (1.0 - share) * planar_velocity[1]
    # the mount point moves at [[c, -d s], [s, d c]] [v, omega]; its inverse is [[c, s], [-s / d, c / d]]
    return [c * ux + s * uy, (-s * ux + c * uy) / arm_offset]


def split_rates(q, jacobian, velocity, share, damping, arm_offset):
    jac = np.asarray(jacobian, dtype=float)
    base = np.array(base_rates(q[2], velocity[:2], share, arm_offset))
    rest = np.asarray(velocity, dtype=float) - jac[:, :2].dot(base)
    arm_jac = jac[:, 2:]
    gram = arm_jac.dot(arm_jac.T) + damping * damping * np.eye(3)
    arm = arm_jac.T.dot(np.linalg.solve(gram, rest))
    return np.concatenate((base, arm))


def base_ee_velocity(q, v, omega, geometry):
    theta, azimuth, q2, q3 = q[2], q[2] + q[3], q[4], q[5]
    d, l2, l3 = geometry["arm_offset"], geometry["l2"], geometry["l3"]
    reach = l2 * math.cos(q2) + l3 * math.cos(q2 + q3)
    # the horizontal lever from the axle midpoint to the end effector, turned a quarter left (omega x lever)
    lever = [d * math.cos(theta) + reach * math.cos(azimuth), d * math.sin(theta) + reach * math.sin(azimuth)]
    return [v * math.cos(theta) - omega * lever[1], v * math.sin(theta) + omega * lever[0], 0.0]
