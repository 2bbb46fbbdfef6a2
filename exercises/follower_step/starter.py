"""Exercise: one step of the follower (thesis section 6.2, Fig. 6.3), from a wrist reading to the robot's rates.

Complete the four functions.  q = [x, y, theta, q1, q2] [m, m, rad, rad, rad]; readings [F_x, F_y, M_z]
[N, N, N m] in the wrist frame (x_w along link b, y_w to its left); robot = {"arm_offset": d, "l_a": ...,
"l_b": ...} [m]; gains = {"K_F": [m/(N s)], "K_M": [rad/(N m s)], "damping": mu_d}.  Return numbers, lists
or NumPy arrays.  You may use math and numpy.
"""
import math

import numpy as np


def world_wrench_change(q, reading, reading0):
    """[dF_x, dF_y, dM_z] [N, N, N m]: the change F - F0 with its force in world axes."""
    raise NotImplementedError


def arm_share(q, robot):
    """mu = min(w / w_max, 1), w = l_a l_b |sin q2|, w_max = l_a l_b."""
    raise NotImplementedError


def base_rates(q, planar_velocity, share, robot):
    """[v, omega] [m/s, rad/s] that move the arm base (d ahead of the axle) at (1 - share) * planar_velocity.

    planar_velocity = [xdot_c, ydot_c] [m/s] in the world.
    """
    raise NotImplementedError


def follower_step(q, reading, reading0, gains, robot):
    """nu_ref = [v, omega, dq1, dq2]: the base takes (1 - mu) of the planar velocity at the arm base, and the arm
    does the rest of the desired twist [K_F dF_x, K_F dF_y, K_M dM_z] by damped least squares."""
    raise NotImplementedError
