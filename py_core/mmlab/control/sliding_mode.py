"""Sliding-mode torque laws with a learned feed-forward and a robust term (thesis section 7.2-7.3).

As the lab reads the thesis's section 7 (sources.html#surface-reading and the entries after it):

* the surface (7.12/7.36) is ``s = Lambda e + e_dot``.  For the base's velocity
  loop the thesis's e is a velocity error, so ``e`` is read as the *integral*
  of the velocity error (sources.html#surface-reading): ``e_dot = v_c - v`` and
  ``s = Lambda int(v_c - v) dt + (v_c - v)``, a PI-type surface.  The plain
  Fierro-Lewis surface ``s = v_c - v`` is the option ``surface="plain"``.
* the torque (7.29/7.30 intent, sources.html#torque-law) is

      tau = Ebar^-1 [ f_hat + K_s s + d_max s / (||s|| + delta) ]

  with f_hat the feed-forward (the CMAC's output, eq. 7.21, or none, or the
  exact model for the computed-torque baseline), K_s s the sliding-mode
  feedback and the last term the robust one, its boundary layer delta >= 0
  against chattering (delta = 0 is the thesis's discontinuous s/||s||).
* the function the feed-forward stands for (sources.html#unknown-dynamics) is

      f = Mbar (v_c_dot + Lambda e_dot) + Cbar nu + Fbar + Gbar + Mbar_dot s / 2

  so that along the closed loop ``d/dt (s^T Mbar s / 2) = s^T (f - f_hat - tau_d)
  - s^T K_s s - d_max ||s||^2 / (||s|| + delta)`` (tau_d the disturbance in
  the same coordinates): negative whenever ||s|| is large enough against
  ||f - f_hat - tau_d|| (thesis 7.27-7.31; uniformly ultimately bounded, sources.html#stability-claim).
"""
from __future__ import annotations

import math

SURFACES = ("integral", "plain")


def sliding_surface(error, error_rate, slope, surface="integral"):
    """s = Lambda e + e_dot per channel (7.12/7.36), or s = e_dot (``plain``): a list.

    error, error_rate: per-channel sequences (for the base's velocity loop, e is the integral
    of the velocity error and e_dot the velocity error; for the MM, e is zeta_ref - zeta);
    slope: Lambda's diagonal [1/s].
    """
    if surface == "plain":
        return [float(e) for e in error_rate]
    return [lam * e + rate for lam, e, rate in zip(slope, error, error_rate)]


def robust_term(s, d_max, boundary):
    """d_max s / (||s|| + delta): the robust term with its boundary layer (0 at s = 0): a list."""
    norm = math.sqrt(sum(x * x for x in s))
    if norm == 0.0 or d_max == 0.0:
        return [0.0] * len(s)
    scale = d_max / (norm + boundary)
    return [scale * x for x in s]


def sliding_mode_force(feedforward, s, gains, d_max, boundary):
    """The generalized force ``f_hat + K_s s + d_max s/(||s|| + delta)`` (Ebar tau), and its parts.

    Returns (total, feedback) as lists; feedback = K_s s + robust term, the part the thesis's
    Fig. 8.8 calls the feedback torque (the feed-forward is the CMAC's).
    """
    robust = robust_term(s, d_max, boundary)
    feedback = [k * x + r for k, x, r in zip(gains, s, robust)]
    return [f + b for f, b in zip(feedforward, feedback)], feedback


def lyapunov_surface(s, mass_matrix):
    """V_s = s^T Mbar s / 2, the part of the thesis's V (7.14/7.38) one can compute without the ideal weights."""
    n = len(s)
    return 0.5 * sum(s[i] * mass_matrix[i][j] * s[j] for i in range(n) for j in range(n))


def ultimate_bound(uncertainty, gain_min, d_max, boundary):
    """The ||s|| beyond which V_s must decrease, for ||f - f_hat - tau_d|| <= uncertainty.

    V_s_dot <= ||s|| (uncertainty - K_min ||s|| - d_max ||s|| / (||s|| + delta)), negative once
    K_min ||s|| + d_max ||s||/(||s|| + delta) > uncertainty; solved for ||s|| (a quadratic).
    """
    if uncertainty <= 0.0:
        return 0.0
    # K x (x + delta) + d_max x - u (x + delta) = 0, x >= 0
    a = gain_min
    b = gain_min * boundary + d_max - uncertainty
    c = -uncertainty * boundary
    if a == 0.0:
        if b <= 0.0:
            return math.inf
        return -c / b
    return (-b + math.sqrt(b * b - 4.0 * a * c)) / (2.0 * a)
