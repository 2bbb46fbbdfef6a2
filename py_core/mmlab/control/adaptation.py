"""Adaptive robust control's two parts (paper 2 eqs. 26-28 and 66-68; lab issue 13, reused by teleoperation).

**Projection adaptation** (eq. 27).  An estimate theta_hat of parameters known to lie in a box
``lower <= theta <= upper`` is updated by ``theta_hat' = Proj(Gamma gamma)``: the plain gradient step while the
estimate is inside the box or the step points inwards, the step with its outward part removed on the boundary.
For a diagonal Gamma and a box the outward normal of each active face is a unit axis, so the projection zeroes
each component that sits on its bound and pushes out of it (:func:`projected_rate`); the estimate then never
leaves the box (paper 2's Property 4), which :func:`adapt` also enforces against the step's discretisation
error by clipping.

**The robust term** (Yao's smooth choice; paper 2 states only its two conditions, eq. 68):
``u_r = -(h^2 / (4 sigma)) s`` with ``h >= ||theta_max - theta_min|| ||phi||``.  It satisfies
``s^T u_r <= 0`` and ``s^T (u_r + phi^T theta_tilde) <= sigma`` (complete the square), which bounds the
tracking error by the Lyapunov argument of paper 2's Theorem 3 (:func:`robust_gain`).

Plain lists of floats.
"""
from __future__ import annotations

import math


def check_box(initial, lower, upper, name="adaptation"):
    """ValueError naming the first component whose bounds are reversed or whose initial value is outside them."""
    if not (len(initial) == len(lower) == len(upper)):
        raise ValueError("{}: initial, min and max need the same length ({}, {}, {})".format(
            name, len(initial), len(lower), len(upper)))
    for k, (x, lo, hi) in enumerate(zip(initial, lower, upper)):
        if not (lo <= hi):
            raise ValueError("{}.min[{}] = {!r} is above max[{}] = {!r}".format(name, k, lo, k, hi))
        if not (lo <= x <= hi):
            raise ValueError("{}.initial[{}] = {!r} is outside [{!r}, {!r}] (an estimate starts inside its bounds)"
                             .format(name, k, x, lo, hi))


def projected_rate(estimate, rate, lower, upper):
    """Eq. 27 for a diagonal gain and a box: ``rate`` with each component zeroed that would push ``estimate`` out
    through a bound it sits on.

        >>> projected_rate([0.0, 1.0, 2.0], [-1.0, 1.0, -1.0], [0.0, 0.0, 0.0], [2.0, 2.0, 2.0])
        [0.0, 1.0, -1.0]
    """
    out = []
    for x, r, lo, hi in zip(estimate, rate, lower, upper):
        if (x <= lo and r < 0.0) or (x >= hi and r > 0.0):
            out.append(0.0)
        else:
            out.append(r)
    return out


def adapt(estimate, gains, adaptation_function, lower, upper, dt):
    """One step of ``theta_hat' = Proj(Gamma gamma)`` (explicit Euler over ``dt`` [s], then clipped into the box):
    ``gains`` the diagonal of Gamma, ``adaptation_function`` gamma.  Returns the new estimate (a list).

        >>> adapt([1.0, 1.0], [10.0, 10.0], [1.0, -1.0], [0.0, 0.0], [1.05, 2.0], 0.01)
        [1.05, 0.9]
    """
    rate = projected_rate(estimate, [g * a for g, a in zip(gains, adaptation_function)], lower, upper)
    return [min(max(x + dt * r, lo), hi) for x, r, lo, hi in zip(estimate, rate, lower, upper)]


def robust_gain(lower, upper, regressor_norm, sigma):
    """The smooth robust term's gain ``h^2 / (4 sigma)`` [in units of the controlled force per unit of s], with
    ``h = ||theta_max - theta_min|| regressor_norm``.  ``sigma`` > 0 trades the error bound against the gain."""
    if not sigma > 0.0:
        raise ValueError("sigma: must be > 0, got {!r}".format(sigma))
    width = math.sqrt(sum((hi - lo) ** 2 for lo, hi in zip(lower, upper)))
    h = width * regressor_norm
    return h * h / (4.0 * sigma)
