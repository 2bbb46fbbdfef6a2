"""Exercise: Kanayama backstepping on a circle (thesis eqs. 7.6-7.7).

Complete the three functions.  Units: lengths in m, angles in rad, speeds in m/s and rad/s.
Arguments arrive as lists of floats (gains as a dict); return a list or a NumPy array.
You may use math and numpy.
"""
import math


def tracking_error(pose, reference_pose):
    """[e1, e2, e3]: the pose error in the robot frame, eq. 7.6.

    pose = [x, y, theta], reference_pose = [x_r, y_r, theta_r]  [m, m, rad].
        e1: how far the reference is ahead of the robot, along its heading   [m]  (ahead: e1 > 0)
        e2: how far it is to the robot's left                              [m]  (left: e2 > 0)
        e3: theta_r - theta, wrapped to [-pi, pi]                          [rad]
    """
    raise NotImplementedError


def kanayama_command(error, reference_velocity, gains):
    """[v_c, omega_c]: the commanded body velocity of the backstepping law, eq. 7.7.

    error = [e1, e2, e3] [m, m, rad]; reference_velocity = [v_r, omega_r] [m/s, rad/s];
    gains = {"K1": [1/s], "K2": [1/m^2], "K3": [1/m]}, all > 0.
        v_c     = v_r cos(e3) + K1 e1                           [m/s]
        omega_c = omega_r + K2 v_r e2 + K3 v_r sin(e3)          [rad/s]
    """
    raise NotImplementedError


def steady_lateral_error(yaw_bias, reference_velocity, gains):
    """The steady lateral error e2 [m] when the base turns at omega_c + yaw_bias [rad/s] (and v = v_c).

    reference_velocity = [v_r, omega_r], constant, v_r > 0; gains as in kanayama_command.  One number.
    """
    raise NotImplementedError
