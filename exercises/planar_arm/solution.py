"""Reference solution: the planar arm's kinematics and manipulability (sources.html#manipulability-split)."""
import math

import numpy as np


def arm_position(q_arm, l_a, l_b):
    q1, q12 = q_arm[0], q_arm[0] + q_arm[1]
    return [l_a * math.cos(q1) + l_b * math.cos(q12), l_a * math.sin(q1) + l_b * math.sin(q12)]


def arm_jacobian(q_arm, l_a, l_b):
    # column 1: the whole arm swung about joint 1 (p turned a quarter left); column 2: link b swung about joint 2
    q1, q12 = q_arm[0], q_arm[0] + q_arm[1]
    s1, c1, s12, c12 = math.sin(q1), math.cos(q1), math.sin(q12), math.cos(q12)
    return [[-l_a * s1 - l_b * s12, -l_b * s12],
            [l_a * c1 + l_b * c12, l_b * c12]]


def manipulability(q_arm, l_a, l_b):
    # det J = (-l_a s1 - l_b s12) l_b c12 + l_b s12 (l_a c1 + l_b c12) = l_a l_b (s12 c1 - c12 s1) = l_a l_b sin q2
    return abs(l_a * l_b * math.sin(q_arm[1]))


def link_frame_jacobian(q2, l_a, l_b):
    # J(q1, q2) = R(q1) J(0, q2): joint 1 turns the whole arm, so its Jacobian turns with it
    return arm_jacobian([0.0, q2], l_a, l_b)


def best_posture(l_a, l_b):
    # |sin q2| <= 1: the links at a right angle make the parallelogram of J's columns a rectangle
    return [math.pi / 2, l_a * l_b]


def lost_direction(q_arm, l_a, l_b):
    # stretched or folded, both columns are perpendicular to link a: the end effector cannot move along it
    return [math.cos(q_arm[0]), math.sin(q_arm[0])]
