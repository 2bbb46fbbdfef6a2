"""The actuators: how the two track sprockets and the three joint motors drive the robot.

The one home of the actuator formulas (thesis sections 4.2 and 5.5, eq. 5.50 corrected; the
lab's corrections are in its sources chapter).  With nu = [v, omega, dq1, dq2, dq3] and
tau = [tau_R, tau_L, tau1, tau2, tau3] [N m]:

* the sprocket map ``u = T nu``: the tracks turn at ``(v +- (W/2) omega) / r``
  (:func:`mmlab.model.base.track_rates_from_body_velocity`), the joints at their rates;
* the reduced input matrix ``Ebar = T^T``: sprocket torques push along the heading with
  ``(tau_R + tau_L) / r`` and turn the base with ``W (tau_R - tau_L) / (2 r)``; power at the
  actuators equals power on the robot, ``tau . u = (Ebar tau) . nu``;
* on the full coordinates, ``E(q) = S(q) Ebar`` (S the null space of the no-slip constraint);
* friction at the actuators, ``tau_f = c_v u + c_c tanh(u / eps)``, seen by the reduced model
  as ``Fbar = Ebar tau_f(T nu)`` and by the constrained one as ``F = E tau_f(E^T qdot)``.

W is the full track width and r the sprocket radius.  Every function accepts leading batch
dimensions.

    >>> from mmlab.params import preset
    >>> p = preset("thesis")
    >>> actuator_rates([0.3, 0.0, 0.0, 0.0, 0.0], p)    # straight ahead at 0.3 m/s: both tracks at v / r
    array([5., 5., 0., 0., 0.])
"""
from __future__ import annotations

import numpy as np

from ._arrays import as_float_array
from .base import track_rates_from_body_velocity

N_Q, N_NU = 6, 5


def reduced_input_matrix(params):
    """Ebar = S^T E = [[1/r, 1/r, 0], [W/(2r), -W/(2r), 0], [0, 0, I_3]] (5x5, constant)."""
    r, w = params.wheel_radius, params.track_width
    e = np.eye(N_NU)
    e[0, 0] = e[0, 1] = 1.0 / r
    e[1, 0], e[1, 1] = w / (2.0 * r), -w / (2.0 * r)
    return e


def input_matrix_unchecked(q, params):
    r, w = params.wheel_radius, params.track_width
    e = np.zeros(q.shape[:-1] + (N_Q, N_NU))
    c, s = np.cos(q[..., 2]) / r, np.sin(q[..., 2]) / r
    e[..., 0, 0] = e[..., 0, 1] = c
    e[..., 1, 0] = e[..., 1, 1] = s
    e[..., 2, 0], e[..., 2, 1] = w / (2.0 * r), -w / (2.0 * r)
    e[..., 3, 2] = e[..., 4, 3] = e[..., 5, 4] = 1.0
    return e


def input_matrix(q, params):
    """E(q) = S(q) Ebar: actuator torques to generalized forces on q, (..., 6, 5) (eq. 5.50 corrected).

    The tracks push along the heading with (tau_R + tau_L)/r and turn the base with
    (W/2r)(tau_R - tau_L); the joint torques act on their joints.
    """
    return input_matrix_unchecked(as_float_array(q, "q", (N_Q,)), params)


def actuator_rates(nu, params):
    """Sprocket and joint rates u = T nu = [rate_R, rate_L, dq1, dq2, dq3] [rad/s]: (..., 5)."""
    nu = as_float_array(nu, "nu", (N_NU,))
    tracks = track_rates_from_body_velocity(nu[..., :2], params.wheel_radius, params.track_width)
    return np.concatenate((tracks, nu[..., 2:]), axis=-1)


def generalized_force(tau, params):
    """Ebar tau: the force along the heading [N], the yaw moment [N m] and the joint torques [N m]: (..., 5)."""
    tau = as_float_array(tau, "tau", (N_NU,))
    r, half = params.wheel_radius, 0.5 * params.track_width
    return np.concatenate((((tau[..., 0] + tau[..., 1]) / r)[..., np.newaxis],
                           (half * (tau[..., 0] - tau[..., 1]) / r)[..., np.newaxis], tau[..., 2:]), axis=-1)


def actuator_torques(force, params):
    """Ebar^-1: the actuator torques that give the generalized forces ``force`` (..., 5) [N, N m, N m x3]."""
    force = as_float_array(force, "force", (N_NU,))
    r, half = params.wheel_radius, 0.5 * params.track_width
    return np.concatenate(((0.5 * r * (force[..., 0] + force[..., 1] / half))[..., np.newaxis],
                           (0.5 * r * (force[..., 0] - force[..., 1] / half))[..., np.newaxis], force[..., 2:]), axis=-1)


def actuator_friction(rates, params):
    """Friction torques at the actuators, ``c_v u + c_c tanh(u / eps)`` [N m]: (..., 5)."""
    rates = as_float_array(rates, "rates", (N_NU,))
    viscous = np.array([params.track_viscous] * 2 + [params.joint_viscous] * 3)
    coulomb = np.array([params.track_coulomb] * 2 + [params.joint_coulomb] * 3)
    return viscous * rates + coulomb * np.tanh(rates / params.coulomb_smoothing)


def reduced_friction(nu, params):
    """Fbar = Ebar tau_f(T nu): the actuators' friction in the reduced coordinates, (..., 5)."""
    return generalized_force(actuator_friction(actuator_rates(nu, params), params), params)


def friction(q, qdot, params):
    """Generalized friction F = E tau_f(E^T qdot) on q: (..., 6); dissipative, qdot^T F >= 0."""
    e = input_matrix(q, params)
    qdot = as_float_array(qdot, "qdot", (N_Q,))
    rates = (np.swapaxes(e, -1, -2) @ qdot[..., np.newaxis])[..., 0]
    return (e @ actuator_friction(rates, params)[..., np.newaxis])[..., 0]


def sinusoidal_torques(t, amplitude, phase, angular_frequency):
    """Sinusoidal torques at the actuators, ``tau_d,i(t) = a_i sin(w t + phi_i)`` [N m]: (..., n).

    The form of the thesis's disturbances (sources.html#disturbances): t (...) [s]; amplitude a and
    phase phi (n,) per actuator [N m, rad]; one angular frequency w [rad/s] for all of them, so the
    phases say how the channels relate (on the tracks: equal phases push the base along its heading,
    through ``Ebar``, opposite phases turn it).
    """
    t = np.asarray(t, dtype=float)
    amplitude, phase = np.asarray(amplitude, dtype=float), np.asarray(phase, dtype=float)
    return amplitude * np.sin(float(angular_frequency) * t[..., np.newaxis] + phase)
