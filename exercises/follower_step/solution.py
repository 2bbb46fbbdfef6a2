"""Reference solution: one step of the follower (sources.html#manipulability-split)."""
import math

import numpy as np


def _ee_angle(q):
    return q[2] + q[3] + q[4]


def world_wrench_change(q, reading, reading0):
    # the wrist frame is turned by phi_e from the world: world = R(phi_e) wrist
    fx, fy = reading[0] - reading0[0], reading[1] - reading0[1]
    c, s = math.cos(_ee_angle(q)), math.sin(_ee_angle(q))
    return [c * fx - s * fy, s * fx + c * fy, reading[2] - reading0[2]]


def arm_share(q, robot):
    l_a, l_b = robot["l_a"], robot["l_b"]
    return min(abs(l_a * l_b * math.sin(q[4])) / (l_a * l_b), 1.0)


def base_rates(q, planar_velocity, share, robot):
    # the arm base moves at [[c, -d s], [s, d c]] [v, omega]; its inverse is [[c, s], [-s / d, c / d]]
    c, s, d = math.cos(q[2]), math.sin(q[2]), robot["arm_offset"]
    ux, uy = (1.0 - share) * planar_velocity[0], (1.0 - share) * planar_velocity[1]
    return [c * ux + s * uy, (-s * ux + c * uy) / d]


def _task_jacobian(q, robot):
    """Rows x_e, y_e, phi_e; columns v, omega, dq1, dq2."""
    x, y, theta, q1, q2 = q
    d, l_a, l_b = robot["arm_offset"], robot["l_a"], robot["l_b"]
    base_x, base_y = x + d * math.cos(theta), y + d * math.sin(theta)
    joint2_x, joint2_y = base_x + l_a * math.cos(theta + q1), base_y + l_a * math.sin(theta + q1)
    ee_x, ee_y = joint2_x + l_b * math.cos(_ee_angle(q)), joint2_y + l_b * math.sin(_ee_angle(q))
    # each rotation swings the end effector about its own centre: (-dy, dx) from that centre
    return np.array([[math.cos(theta), -(ee_y - y), -(ee_y - base_y), -(ee_y - joint2_y)],
                     [math.sin(theta), ee_x - x, ee_x - base_x, ee_x - joint2_x],
                     [0.0, 1.0, 1.0, 1.0]])


def follower_step(q, reading, reading0, gains, robot):
    change = world_wrench_change(q, reading, reading0)
    twist = np.array([gains["K_F"] * change[0], gains["K_F"] * change[1], gains["K_M"] * change[2]])
    share = arm_share(q, robot)
    base = np.array(base_rates(q, twist[:2], share, robot))
    jac = _task_jacobian(q, robot)
    rest = twist - jac[:, :2].dot(base)
    arm_jac, damping = jac[:, 2:], gains["damping"]
    # (J^T J + mu_d^2 I) J^T = J^T (J J^T + mu_d^2 I): the 2x2 form of the damped inverse
    arm = np.linalg.solve(arm_jac.T.dot(arm_jac) + damping * damping * np.eye(2), arm_jac.T.dot(rest))
    return [float(base[0]), float(base[1]), float(arm[0]), float(arm[1])]
