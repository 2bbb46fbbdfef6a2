"""Reference solution: arm forward kinematics and Jacobian (thesis 4.4 corrected, sources.html#arm-position)."""
import math

import numpy as np


def dh_transform(joint_angle, link_offset, link_length, link_twist):
    ct, st = math.cos(joint_angle), math.sin(joint_angle)
    ca, sa = math.cos(link_twist), math.sin(link_twist)
    return np.array([[ct, -st * ca, st * sa, link_length * ct],
                     [st, ct * ca, -ct * sa, link_length * st],
                     [0.0, sa, ca, link_offset],
                     [0.0, 0.0, 0.0, 1.0]])


def _reach_and_height(joint_angles, link_lengths):
    _, q2, q3 = joint_angles
    _, l2, l3 = link_lengths
    reach = l2 * math.cos(q2) + l3 * math.cos(q2 + q3)
    height = l2 * math.sin(q2) + l3 * math.sin(q2 + q3)
    return reach, height


def arm_position(joint_angles, link_lengths):
    q1 = joint_angles[0]
    reach, height = _reach_and_height(joint_angles, link_lengths)
    return [math.cos(q1) * reach, math.sin(q1) * reach, link_lengths[0] + height]


def arm_jacobian(joint_angles, link_lengths):
    q1, q2, q3 = joint_angles
    l3 = link_lengths[2]
    reach, height = _reach_and_height(joint_angles, link_lengths)
    c1, s1 = math.cos(q1), math.sin(q1)
    fore_height, fore_reach = l3 * math.sin(q2 + q3), l3 * math.cos(q2 + q3)
    return [[-s1 * reach, -c1 * height, -c1 * fore_height],
            [c1 * reach, -s1 * height, -s1 * fore_height],
            [0.0, reach, fore_reach]]


def stretched_null_rates(link_lengths):
    # stretched, the tip moves across the arm at (l2 + l3) dq2 + l3 dq3: that cancels for
    # (dq2, dq3) along (l3, -(l2 + l3)); the waist always moves it (the reach is not zero)
    _, l2, l3 = link_lengths
    size = math.hypot(l3, l2 + l3)
    return [0.0, l3 / size, -(l2 + l3) / size]
