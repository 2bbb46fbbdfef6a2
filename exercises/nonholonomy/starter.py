"""Exercise: nonholonomy of the tracked base: the Lie bracket of the track fields, and parallel parking.

Complete the four functions.  Units: lengths in m, angles in rad, rates in rad/s, speeds in m/s, times in s.
Arguments arrive as lists and numbers; return lists or NumPy arrays.  You may use math and numpy.
"""
import math

import numpy as np


def track_fields(pose, wheel_radius, track_width):
    """[g_R, g_L] as the columns of a 3x2 matrix: the pose rate per rad/s of the right (left) sprocket alone.

    pose = [x, y, theta]; wheel_radius r [m]; track_width W [m], the full width.
    """
    raise NotImplementedError


def track_bracket(pose, wheel_radius, track_width):
    """The Lie bracket [g_R, g_L] = (d g_L / d q) g_R - (d g_R / d q) g_L at pose, three numbers."""
    raise NotImplementedError


def parking_manoeuvre(segment_time):
    """Four segments [[v, omega, duration], ...]: two pure drives (v = +-1 m/s, omega = 0) and two pure
    turns (v = 0, omega = +-1 rad/s), each held segment_time = t_s [s], that bring the heading back and
    move the base about t_s^2 [m] to its left."""
    raise NotImplementedError


def parking_step(pose, segment_time):
    """[dx, dy, dtheta]: the change of the pose your manoeuvre gives from pose, to second order in t_s."""
    raise NotImplementedError
