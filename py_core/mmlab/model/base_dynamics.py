"""The tracked base's reduced dynamics with the arm locked, in floats: the plant of the base controllers.

With the arm joints held (dq1 = dq2 = dq3 = 0) the first two rows of the
reduced model (eq. 5.53) govern nu = [v, omega]:

    Mbar nu_dot + hbar(nu) + Fbar(nu) + Ebar tau_d = Ebar tau,     tau = [tau_R, tau_L]

where, for the locked arm, Mbar (2x2) is constant and hbar is a quadratic form
in (v, omega) (centripetal and Coriolis terms of the offset masses; no gravity
on flat ground).  For the bare base (digest ``seed_thesis_control.md`` 1.1)
with its mass m a distance d ahead of the axle,

    Mbar = [[m, 0], [0, I + m d^2]],    hbar = [-m d omega^2, m d v omega].

:func:`locked_base` takes Mbar and the quadratic form's coefficients from
:func:`mmlab.model.reduced_scalar.reduced_floats` at four velocities
(polarisation), so it is exact for any preset and arm pose; the tests hold it
to the full model.  ``Ebar = (1/r) [[1, 1], [W/2, -W/2]]`` (DESIGN.md).
"""
from __future__ import annotations

import math
from collections import namedtuple

from .reduced_scalar import reduced_floats

LockedBase = namedtuple("LockedBase", [
    "mass_matrix", "bias_vv", "bias_vw", "bias_ww", "bias_0", "wheel_radius", "track_width",
    "track_viscous", "track_coulomb", "coulomb_smoothing"])
LockedBase.__doc__ = """The locked-arm base model: Mbar (2x2 tuple of tuples), and for each row i
``hbar_i = bias_vv[i] v^2 + bias_vw[i] v omega + bias_ww[i] omega^2 + bias_0[i]``, with the
actuator parameters (r, W [m], sprocket friction)."""


def locked_base(params, arm_angles=(0.0, 0.0, 0.0)):
    """The base model of ``params`` with the arm locked at ``arm_angles`` (q1, q2, q3) [rad]."""
    q = (0.0, 0.0, 0.0) + tuple(float(a) for a in arm_angles)

    def h(v, omega):
        mbar, hbar = reduced_floats(q, (v, omega, 0.0, 0.0, 0.0), params)
        return mbar, hbar[:2]

    mbar, h00 = h(0.0, 0.0)
    _, h10 = h(1.0, 0.0)
    _, h01 = h(0.0, 1.0)
    _, h11 = h(1.0, 1.0)
    vv = tuple(h10[i] - h00[i] for i in range(2))
    ww = tuple(h01[i] - h00[i] for i in range(2))
    vw = tuple(h11[i] - h10[i] - h01[i] + h00[i] for i in range(2))
    return LockedBase(((mbar[0][0], mbar[0][1]), (mbar[1][0], mbar[1][1])), vv, vw, ww, tuple(h00),
                      params.wheel_radius, params.track_width, params.track_viscous, params.track_coulomb,
                      params.coulomb_smoothing)


def base_bias(model, v, omega):
    """hbar(nu) = Cbar nu (+ Gbar) of the locked base: (h_v [N], h_omega [N m])."""
    return tuple(model.bias_vv[i] * v * v + model.bias_vw[i] * v * omega + model.bias_ww[i] * omega * omega
                 + model.bias_0[i] for i in range(2))


def sprocket_rates(model, v, omega):
    """Right and left sprocket rates [rad/s], ``r u_R = v + (W/2) omega``, ``r u_L = v - (W/2) omega`` (eq. 4.15)."""
    half = 0.5 * model.track_width
    return (v + half * omega) / model.wheel_radius, (v - half * omega) / model.wheel_radius


def base_friction(model, v, omega):
    """Fbar = Ebar tau_f(u): the sprockets' viscous and smooth Coulomb friction in (v, omega) [N, N m]."""
    if not (model.track_viscous or model.track_coulomb):
        return 0.0, 0.0
    right, left = (model.track_viscous * u + model.track_coulomb * math.tanh(u / model.coulomb_smoothing)
                   for u in sprocket_rates(model, v, omega))
    return generalized_force(model, right, left)


def generalized_force(model, tau_right, tau_left):
    """Ebar tau: sprocket torques [N m] as the force along the heading [N] and the yaw moment [N m]."""
    r = model.wheel_radius
    return (tau_right + tau_left) / r, 0.5 * model.track_width * (tau_right - tau_left) / r


def sprocket_torques(model, force, moment):
    """Ebar^-1: the sprocket torques [N m] that give ``force`` [N] along the heading and ``moment`` [N m]."""
    r, half = model.wheel_radius, 0.5 * model.track_width
    return 0.5 * r * (force + moment / half), 0.5 * r * (force - moment / half)


def closed_form_rate(model, amplitude=0.0, frequency=0.0):
    """The plant's state rate as a fast function ``rate(t, x, tau) -> xdot`` of floats.

    x = [x, y, theta, v, omega]; tau = (tau_R, tau_L) [N m] plus the disturbance
    ``amplitude sin(frequency t)`` on each sprocket.  The same as :func:`base_acceleration`
    (the tests hold them equal) with the model's numbers bound once.
    """
    (m00, m01), (m10, m11) = model.mass_matrix
    det = m00 * m11 - m01 * m10
    i00, i01, i10, i11 = m11 / det, -m01 / det, -m10 / det, m00 / det
    (avv0, avv1), (avw0, avw1), (aww0, aww1), (a00, a01) = model.bias_vv, model.bias_vw, model.bias_ww, model.bias_0
    r, half = model.wheel_radius, 0.5 * model.track_width
    viscous, coulomb, smoothing = model.track_viscous, model.track_coulomb, model.coulomb_smoothing
    sin, cos, tanh = math.sin, math.cos, math.tanh

    def rate(t, x, tau):
        theta, v, omega = x[2], x[3], x[4]
        d = amplitude * sin(frequency * t) if amplitude else 0.0
        right, left = tau[0] + d, tau[1] + d
        if viscous or coulomb:
            u_r, u_l = (v + half * omega) / r, (v - half * omega) / r
            right -= viscous * u_r + coulomb * tanh(u_r / smoothing)
            left -= viscous * u_l + coulomb * tanh(u_l / smoothing)
        rhs0 = (right + left) / r - (avv0 * v * v + avw0 * v * omega + aww0 * omega * omega + a00)
        rhs1 = half * (right - left) / r - (avv1 * v * v + avw1 * v * omega + aww1 * omega * omega + a01)
        return (v * cos(theta), v * sin(theta), omega, i00 * rhs0 + i01 * rhs1, i10 * rhs0 + i11 * rhs1)

    return rate


def base_acceleration(model, v, omega, tau_right, tau_left):
    """nu_dot = Mbar^-1 (Ebar tau - hbar - Fbar) of the locked base: (vdot [m/s^2], omegadot [rad/s^2])."""
    force, moment = generalized_force(model, tau_right, tau_left)
    h = base_bias(model, v, omega)
    f = base_friction(model, v, omega)
    rhs0, rhs1 = force - h[0] - f[0], moment - h[1] - f[1]
    (a, b), (c, d) = model.mass_matrix
    det = a * d - b * c
    return (d * rhs0 - b * rhs1) / det, (a * rhs1 - c * rhs0) / det
