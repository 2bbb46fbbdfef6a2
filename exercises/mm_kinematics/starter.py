"""Exercise: end-effector position and task Jacobian of the mobile manipulator (thesis section 4.6).

Complete the four functions.  q = [x, y, theta, q1, q2, q3] (m, m, rad, rad, rad, rad);
geometry = {"arm_offset": d, "platform_height": h, "l1": l1, "l2": l2, "l3": l3} (m).
Arguments arrive as lists and dicts; return lists or NumPy arrays.  You may use math and numpy.
"""
import math

import numpy as np


def ee_position(q, geometry):
    """End-effector position [x_e, y_e, z_e] [m] in the world, eq. 4.26.

    With psi = theta + q1, rho = l2 cos q2 + l3 cos(q2 + q3), eta = l2 sin q2 + l3 sin(q2 + q3):
    x_e = x + d cos(theta) + rho cos(psi), y_e = y + d sin(theta) + rho sin(psi), z_e = h + l1 + eta.
    """
    raise NotImplementedError


def ee_jacobian(q, geometry):
    """J_v = d(ee_position)/dq, 3x6, derived by hand: rows x_e, y_e, z_e; columns x, y, theta, q1, q2, q3."""
    raise NotImplementedError


def task_jacobian(q, geometry):
    """Jbar = J_v S, 3x5: the end-effector velocity per reduced velocity nu = [v, omega, dq1, dq2, dq3].

    S(q), 6x5, maps nu to the admissible qdot (no sideways slip of the axle midpoint): derive it.
    """
    raise NotImplementedError


def drive_null_motion(q, geometry):
    """nu = [1, 0, dq1, dq2, dq3]: the base drives forward at 1 m/s, and the arm holds the end effector still."""
    raise NotImplementedError
