"""Exercise: one step of delayed velocity consensus (paper 2, eq. 61, with a gain k_c).

Complete the three functions.  adjacency[i][j] = w_ij > 0 when robot i HEARS robot j (row i: whom robot i hears),
0 otherwise, 0 on the diagonal.  Velocities are pairs [V_x, V_y] [m/s] of the robots' look-ahead points; the gain
k_c is in 1/s, dt in s.  Return numbers, lists or NumPy arrays.  You may use math and numpy.
"""
import math

import numpy as np


def laplacian(adjacency):
    """L = D - A (N x N), D = diag(d_1, ..., d_N) with the in-degrees d_i = sum_j w_ij."""
    raise NotImplementedError


def consensus_acceleration(own_velocity, heard_velocities, weights, gain):
    """u_i = gain * sum_j (w_ij / d_i) (V_j - V_i) [m/s^2], a pair; (0, 0) for a robot that hears no one.

    own_velocity = V_i(t); heard_velocities = the neighbours' delayed V_j, one pair each; weights = their w_ij.
    """
    raise NotImplementedError


def consensus_step(velocities_history, adjacency, delay_steps, gain, dt):
    """Every robot's velocity one explicit Euler step of dt later: N pairs [m/s].

    velocities_history[i] = robot i's velocities sampled every dt, oldest first, newest (now) last; all robots
    have the same number of samples.  Robot i hears V_j as it was delay_steps samples before the newest; while
    the history is shorter than that, it hears the oldest sample, velocities_history[j][0].
    """
    raise NotImplementedError
