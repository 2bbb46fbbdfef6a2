"""Exercise: track rates and the pose rate of the tracked base.

Complete the four functions.  Units: rates in rad/s, lengths in m, speeds in m/s, angles in rad.
The right track runs track_width / 2 to the right of the axle midpoint, the left one as far to its
left.  You may use math and numpy.
"""
import math


def body_velocity(rate_right, rate_left, wheel_radius, track_width):
    """[v, omega] [m/s, rad/s] from the right and left sprocket rates.

    Each track's contact point moves forward at wheel_radius * rate; a point P of the rigid base moves at
    v u(theta) + omega z x OP (O the axle midpoint).  Solve for v and omega.
    """
    raise NotImplementedError


def track_rates(v, omega, wheel_radius, track_width):
    """[rate_right, rate_left] [rad/s] that give the forward speed v [m/s] and yaw rate omega [rad/s]."""
    raise NotImplementedError


def pose_rate(pose, v, omega):
    """[xdot, ydot, thetadot] for pose = [x, y, theta]: the midpoint moves at v along the heading, never sideways."""
    raise NotImplementedError


def turning_radius(rate_right, rate_left, wheel_radius, track_width):
    """The signed radius [m] of the circle the axle midpoint traces at these constant track rates.

    Positive with the centre on the base's left, negative on its right, 0 when it spins in place.
    """
    raise NotImplementedError
