"""Exercise: forward kinematics and Jacobian of the 3-DOF arm (thesis section 4.4).

Complete the four functions.  Units: angles in rad, lengths in m, Jacobian entries in m/rad.
Arguments arrive as lists; return lists or NumPy arrays.  You may use math and numpy.
"""
import math

import numpy as np


def dh_transform(joint_angle, link_offset, link_length, link_twist):
    """The standard Denavit-Hartenberg transform of eq. 4.16, a 4x4 matrix.

    Rot_z(vartheta) Trans_z(d) Trans_x(a) Rot_x(alpha), with vartheta = joint_angle [rad],
    d = link_offset [m], a = link_length [m] and alpha = link_twist [rad]; t = vartheta, al = alpha:

        [[cos t, -sin t cos al,  sin t sin al, a cos t],
         [sin t,  cos t cos al, -cos t sin al, a sin t],
         [0,      sin al,        cos al,       d      ],
         [0,      0,             0,            1      ]]
    """
    raise NotImplementedError


def arm_position(joint_angles, link_lengths):
    """End-effector position [px, py, pz] [m] in the arm-base frame {0}: the origin of 0T1 1T2 2T3 (Table 4.2).

    joint_angles = [q1, q2, q3] [rad], link_lengths = [l1, l2, l3] [m].
    """
    raise NotImplementedError


def arm_jacobian(joint_angles, link_lengths):
    """The 3x3 Jacobian J[i][j] = d p_i / d q_j [m/rad] of arm_position, derived by hand.

    Rows px, py, pz; columns q1, q2, q3.  Same arguments as arm_position.
    """
    raise NotImplementedError


def stretched_null_rates(link_lengths):
    """[dq1, dq2, dq3], a unit vector: joint rates that leave the end effector still when q3 = 0.

    link_lengths = [l1, l2, l3] [m].  The same vector must work for every q1 and q2 (q2 != +-pi/2).
    """
    raise NotImplementedError
