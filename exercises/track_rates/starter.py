"""Exercise: track rates and the pose rate of the tracked base.

Complete the three functions.  Units: rates in rad/s, lengths in m, speeds in m/s, angles in rad.
You may use math and numpy.
"""
import math


def body_velocity(rate_right, rate_left, wheel_radius, track_width):
    """[v, omega] from the right and left sprocket rates.

    v = r (rate_right + rate_left) / 2 [m/s];  omega = r (rate_right - rate_left) / W [rad/s],
    with r = wheel_radius and W = track_width (the full distance between the tracks).
    """
    raise NotImplementedError


def track_rates(v, omega, wheel_radius, track_width):
    """[rate_right, rate_left] [rad/s] that give the forward speed v [m/s] and yaw rate omega [rad/s]."""
    raise NotImplementedError


def pose_rate(pose, v, omega):
    """[xdot, ydot, thetadot] for pose = [x, y, theta]: the base moves along its heading and turns at omega."""
    raise NotImplementedError
