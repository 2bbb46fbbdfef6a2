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
    # the inverse of [[c, -a s], [s, a c]] is [[c, s], [-s / a, c / a]]
    return [c * ux + s * uy, (-s * ux + c * uy) / arm_offset]


def split_rates(q, jacobian, velocity, share, damping, arm_offset):
    jac = np.asarray(jacobian, dtype=float)
    base = np.array(base_rates(q[2], velocity[:2], share, arm_offset))
    rest = np.asarray(velocity, dtype=float) - jac[:, :2].dot(base)
    arm_jac = jac[:, 2:]
    gram = arm_jac.dot(arm_jac.T) + damping * damping * np.eye(3)
    arm = arm_jac.T.dot(np.linalg.solve(gram, rest))
    return np.concatenate((base, arm))
