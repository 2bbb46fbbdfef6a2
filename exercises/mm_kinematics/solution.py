"""Reference solution: the mobile manipulator's end effector and task Jacobian (sources.html#task-jacobian)."""
import math

import numpy as np


def _arm(q, geometry):
    """(reach, height above the shoulder, forearm reach, forearm height) of the arm [m]."""
    q2, q3 = q[4], q[5]
    l2, l3 = geometry["l2"], geometry["l3"]
    fore_reach, fore_height = l3 * math.cos(q2 + q3), l3 * math.sin(q2 + q3)
    return l2 * math.cos(q2) + fore_reach, l2 * math.sin(q2) + fore_height, fore_reach, fore_height


def ee_position(q, geometry):
    x, y, theta, q1 = q[0], q[1], q[2], q[3]
    d = geometry["arm_offset"]
    reach, height, _, _ = _arm(q, geometry)
    azimuth = theta + q1
    return np.array([x + d * math.cos(theta) + reach * math.cos(azimuth),
                     y + d * math.sin(theta) + reach * math.sin(azimuth),
                     geometry["platform_height"] + geometry["l1"] + height])


def ee_jacobian(q, geometry):
    theta, azimuth = q[2], q[2] + q[3]
    d = geometry["arm_offset"]
    reach, height, fore_reach, fore_height = _arm(q, geometry)
    ca, sa = math.cos(azimuth), math.sin(azimuth)
    # d/dq1 turns the arm's horizontal reach; d/dtheta turns the arm base about the axle midpoint as well
    swing_arm = np.array([-reach * sa, reach * ca, 0.0])
    swing_base = swing_arm + d * np.array([-math.sin(theta), math.cos(theta), 0.0])
    shoulder = np.array([-height * ca, -height * sa, reach])
    elbow = np.array([-fore_height * ca, -fore_height * sa, fore_reach])
    return np.column_stack([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], swing_base, swing_arm, shoulder, elbow])


def task_jacobian(q, geometry):
    theta = q[2]
    nullspace = np.zeros((6, 5))
    nullspace[0, 0], nullspace[1, 0] = math.cos(theta), math.sin(theta)
    nullspace[2:, 1:] = np.eye(4)
    return ee_jacobian(q, geometry) @ nullspace


def drive_null_motion(q, geometry):
    # J_a (dq1, dq2, dq3) = -(the end effector's velocity when the base drives at 1 m/s) = -u(theta)
    jac = task_jacobian(q, geometry)
    return np.concatenate(([1.0, 0.0], np.linalg.solve(jac[:, 2:], -jac[:, 0])))
