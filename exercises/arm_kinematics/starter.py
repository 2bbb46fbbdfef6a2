"""Exercise: forward kinematics and Jacobian of the 3-DOF arm (thesis section 4.4).

Complete the three functions.  Units: angles in rad, lengths in m, Jacobian entries in m/rad.
Arguments arrive as lists; return lists or NumPy arrays.  You may use math and numpy.
"""
import math

import numpy as np


def dh_transform(joint_angle, link_offset, link_length, link_twist):
    """The standard Denavit-Hartenberg transform of eq. 4.16, a 4x4 matrix.

    Rot_z(theta) Trans_z(d) Trans_x(a) Rot_x(alpha), with theta = joint_angle [rad],
    d = link_offset [m], a = link_length [m] and alpha = link_twist [rad]:

        [[cos t, -sin t cos al,  sin t sin al, a cos t],
         [sin t,  cos t cos al, -cos t sin al, a sin t],
         [0,      sin al,        cos al,       d      ],
         [0,      0,             0,            1      ]]
    """
    raise NotImplementedError


def arm_position(joint_angles, link_lengths):
    """End-effector position [px, py, pz] [m] in the arm-base frame {0}, eq. 4.20 corrected.

    joint_angles = [q1, q2, q3] [rad], link_lengths = [l1, l2, l3] [m].
    With the reach rho = l2 cos q2 + l3 cos(q2 + q3):
    px = cos q1 rho, py = sin q1 rho, pz = l1 + l2 sin q2 + l3 sin(q2 + q3).
    """
    raise NotImplementedError


def arm_jacobian(joint_angles, link_lengths):
    """The 3x3 Jacobian J[i][j] = d p_i / d q_j [m/rad] of arm_position, eq. 4.22 corrected.

    Rows px, py, pz; columns q1, q2, q3.  Same arguments as arm_position.
    """
    raise NotImplementedError
