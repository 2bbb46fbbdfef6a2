"""Kinematic backstepping for the tracked base (Kanayama form).

Thesis eqs. 7.6-7.7, as the lab reads them (sources.html#kanayama-law).  The
reference robot moves as ``xdot_r = v_r cos(theta_r)``, ``ydot_r = v_r
sin(theta_r)``, ``thetadot_r = omega_r`` (7.1-7.3).  The pose error is
expressed in the robot frame (7.6) and the commanded body velocity (7.7) is

    v_c     = v_r cos(e3) + K1 e1
    omega_c = omega_r + K2 v_r e2 + K3 v_r sin(e3)

with K1 > 0 [1/s], K2 > 0 [1/m^2], K3 > 0 [1/m] (the thesis gives no values).
With perfect velocity tracking, Kanayama's function
``V = (e1^2 + e2^2)/2 + (1 - cos e3)/K2`` has
``Vdot = -K1 e1^2 - (K3/K2) v_r sin(e3)^2 <= 0`` for v_r > 0 (sources.html#kanayama-law,
not in the thesis).

    >>> kanayama_command([0.1, 0.0, 0.0], [0.5, 0.2], (2.0, 4.0, 4.0))   # 10 cm behind: speed up
    array([0.7, 0.2])
"""
from __future__ import annotations


import numpy as np

from ..model._arrays import as_float_array, stack_last


def wrap_angle(angle):
    """Angle(s) wrapped to [-pi, pi] [rad] (both ends possible; the value is exact to rounding)."""
    return np.arctan2(np.sin(angle), np.cos(angle))


def tracking_error(pose, reference_pose):
    """Pose error in the robot frame, eq. 7.6: ``e = T_e(theta) (q_r - q)``.

    ``e1 = cos(theta) (x_r - x) + sin(theta) (y_r - y)`` (along the heading, m),
    ``e2 = -sin(theta) (x_r - x) + cos(theta) (y_r - y)`` (to the left, m),
    ``e3 = theta_r - theta`` wrapped to [-pi, pi] (rad; see :func:`wrap_angle`).
    pose, reference_pose: (..., 3).  Returns (..., 3).
    """
    return tracking_error_unchecked(as_float_array(pose, "pose", (3,)),
                                    as_float_array(reference_pose, "reference_pose", (3,)))


def tracking_error_unchecked(pose, reference_pose):
    """:func:`tracking_error` without argument checks, for simulation inner loops (float arrays only)."""
    dx = reference_pose[..., 0] - pose[..., 0]
    dy = reference_pose[..., 1] - pose[..., 1]
    c, s = np.cos(pose[..., 2]), np.sin(pose[..., 2])
    e3 = wrap_angle(reference_pose[..., 2] - pose[..., 2])
    return stack_last(c * dx + s * dy, -s * dx + c * dy, e3)


def kanayama_command(error, reference_velocity, gains):
    """Commanded body velocity [v_c, omega_c] from the backstepping law, eq. 7.7.

    error: (..., 3) robot-frame pose error [m, m, rad] from :func:`tracking_error`;
    reference_velocity: (..., 2) [v_r (m/s), omega_r (rad/s)];
    gains: (K1 [1/s], K2 [1/m^2], K3 [1/m]), each > 0.
    Returns (..., 2) [m/s, rad/s].
    """
    return kanayama_command_unchecked(as_float_array(error, "error", (3,)),
                                      as_float_array(reference_velocity, "reference_velocity", (2,)),
                                      tuple(float(k) for k in gains))


def kanayama_command_unchecked(error, reference_velocity, gains):
    """:func:`kanayama_command` without argument checks, for simulation inner loops (float arrays only)."""
    k1, k2, k3 = gains
    e1, e2, e3 = error[..., 0], error[..., 1], error[..., 2]
    v_r, omega_r = reference_velocity[..., 0], reference_velocity[..., 1]
    v_c = v_r * np.cos(e3) + k1 * e1
    omega_c = omega_r + k2 * v_r * e2 + k3 * v_r * np.sin(e3)
    return stack_last(v_c, omega_c)


def error_rate_unchecked(error, velocity, reference_velocity):
    """Rate of the robot-frame error (Kanayama 1990): (..., 3) [m/s, m/s, rad/s].

    ``e1dot = omega e2 - v + v_r cos e3``, ``e2dot = -omega e1 + v_r sin e3``,
    ``e3dot = omega_r - omega``, for the base's actual velocity [v, omega].
    """
    e1, e2, e3 = error[..., 0], error[..., 1], error[..., 2]
    v, omega = velocity[..., 0], velocity[..., 1]
    v_r, omega_r = reference_velocity[..., 0], reference_velocity[..., 1]
    return stack_last(omega * e2 - v + v_r * np.cos(e3), -omega * e1 + v_r * np.sin(e3), omega_r - omega)


def kanayama_command_rate_unchecked(error, velocity, reference_velocity, reference_acceleration, gains):
    """Time derivative of the command of eq. 7.7 along the motion: (..., 2) [m/s^2, rad/s^2].

    The dynamic controllers need ``v_c_dot`` (analytic, not filtered: sources.html#command-rate):

        vdot_c     = vdot_r cos e3 - v_r sin(e3) e3dot + K1 e1dot
        omegadot_c = omegadot_r + K2 (vdot_r e2 + v_r e2dot) + K3 (vdot_r sin e3 + v_r cos(e3) e3dot)

    with the error rate of :func:`error_rate_unchecked` at the actual velocity.
    """
    k1, k2, k3 = gains
    rate = error_rate_unchecked(error, velocity, reference_velocity)
    e2, e3 = error[..., 1], error[..., 2]
    v_r = reference_velocity[..., 0]
    a_v, a_omega = reference_acceleration[..., 0], reference_acceleration[..., 1]
    sin3, cos3 = np.sin(e3), np.cos(e3)
    vdot_c = a_v * cos3 - v_r * sin3 * rate[..., 2] + k1 * rate[..., 0]
    omegadot_c = (a_omega + k2 * (a_v * e2 + v_r * rate[..., 1])
                  + k3 * (a_v * sin3 + v_r * cos3 * rate[..., 2]))
    return stack_last(vdot_c, omegadot_c)


def kanayama_lyapunov(error, gains):
    """Kanayama's Lyapunov function ``V = (e1^2 + e2^2)/2 + (1 - cos e3)/K2`` [m^2].

    error: (..., 3); gains: (K1, K2, K3).  Returns (...,).
    """
    error = as_float_array(error, "error", (3,))
    k2 = float(gains[1])
    return 0.5 * (error[..., 0] ** 2 + error[..., 1] ** 2) + (1.0 - np.cos(error[..., 2])) / k2
