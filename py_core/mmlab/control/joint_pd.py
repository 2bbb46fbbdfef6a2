"""Joint-space PD control with gravity compensation, in the reduced coordinates.

The reduced coordinates are ``zeta = [s, theta, q1, q2, q3]``: the distance the
base has driven (``ds/dt = v``), its heading, and the joint angles, so that
``dzeta/dt = nu``.  The law asks for the generalized forces

    f = Kp (zeta_d - zeta) - Kd nu + Gbar(q)

and turns them into actuator torques with ``tau = Ebar^-1 f`` (Ebar constant,
sources.html#input-matrix).  With exact gravity compensation the closed loop is
``Mbar nu_dot + Cbar nu + Kd nu = Kp e``; V = nu^T Mbar nu / 2 + e^T Kp e / 2
has ``Vdot = -nu^T Kd nu <= 0`` (Mbar_dot - 2 Cbar skew), so the robot settles
at the setpoint (Takegaki-Arimoto; not in the thesis, which uses sliding mode).
"""
from __future__ import annotations

import numpy as np

from .backstepping import wrap_angle


def setpoint_error(zeta, setpoint):
    """zeta_d - zeta with the heading difference wrapped to [-pi, pi]: (..., 5)."""
    error = np.asarray(setpoint, dtype=float) - np.asarray(zeta, dtype=float)
    error[..., 1] = wrap_angle(error[..., 1])
    return error


def pd_gravity_torques(zeta, nu, setpoint, kp, kd, gravity_reduced, ebar_inverse):
    """Actuator torques of the PD law: ``Ebar^-1 (Kp (zeta_d - zeta) - Kd nu + Gbar)``: (..., 5) [N m].

    kp, kd: (5,) diagonal gains [N/m, N m/rad, N m/rad x3] and [N s/m, N m s/rad x4];
    gravity_reduced: Gbar(q) (..., 5), or zeros for no compensation.
    """
    force = kp * setpoint_error(zeta, setpoint) - kd * np.asarray(nu, dtype=float) + gravity_reduced
    return force @ ebar_inverse.T
