"""Reference trajectories for the base, with velocities from analytic derivatives.

A reference gives, at each time t, the pose ``[x_r, y_r, theta_r]``, the
body velocity ``[v_r, omega_r]`` that a unicycle needs to follow it
(thesis eqs. 7.1-7.5), and its rate ``[vdot_r, omegadot_r]`` (for the
dynamic controllers' feed-forward).

    >>> ref = circle([0.0, 2.0], 1.0, 0.25)     # R = 1 m at 0.25 rad/s: v_r = 0.25 m/s
    >>> ref.velocity[0], round(float(ref.pose[1, 2]), 3)
    (array([0.25, 0.25]), 0.5)
"""
from __future__ import annotations

from collections import namedtuple

import numpy as np

BaseReference = namedtuple("BaseReference", ["pose", "velocity", "acceleration"])
BaseReference.__doc__ = """Reference samples: pose (..., 3) [m, m, rad], velocity (..., 2) [m/s, rad/s],
acceleration (..., 2) [m/s^2, rad/s^2]."""


def circle(t, radius, angular_rate):
    """A circle started at the origin heading +x, counter-clockwise for angular_rate > 0.

    The lab's reading of S8-1 (sources.html#circle-reference; the thesis gives no
    formula): centre (0, radius),
    ``x_r = R sin(w t)``, ``y_r = R (1 - cos(w t))``, ``theta_r = w t``.
    The derivatives give ``xdot_r = R w cos(w t)``, ``ydot_r = R w sin(w t)``,
    so ``v_r = sqrt(xdot_r^2 + ydot_r^2) = R |w|`` and
    ``omega_r = dtheta_r/dt = w`` (for w < 0 the path runs clockwise and
    v_r stays positive).

    t: (...,) [s]; radius R > 0 [m]; angular_rate w [rad/s].
    """
    t = np.asarray(t, dtype=float)
    radius = float(radius)
    w = float(angular_rate)
    if not radius > 0.0:
        raise ValueError("radius: must be > 0 m, got {!r}".format(radius))
    if w == 0.0:
        raise ValueError("angular_rate: must be non-zero, got 0")
    phase = w * t
    sign = 1.0 if w > 0 else -1.0
    x = radius * np.sin(abs(w) * t)
    y = sign * radius * (1.0 - np.cos(abs(w) * t))
    pose = np.stack((x, y, phase), axis=-1)
    velocity = np.stack(np.broadcast_arrays(np.full_like(t, radius * abs(w)), np.full_like(t, w)), axis=-1)
    return BaseReference(pose, velocity, np.zeros_like(velocity))


def spiral(t, pitch, angle_rate):
    """An Archimedean spiral from the origin, heading +x at the start, turning counter-clockwise.

    The lab's reading of S8-2 (sources.html#spiral-reference; the thesis gives no
    formula): ``x_r = c phi cos(phi)``, ``y_r = c phi sin(phi)`` with the spiral
    angle ``phi = a t`` growing at the constant rate a (so the speed grows with
    the radius).  With ``P = 1 + phi^2``, the analytic derivatives give

        theta_r = phi + atan(phi)              (unwrapped; 0 at the start)
        v_r = c a sqrt(P)                      vdot_r = c a^2 phi / sqrt(P)
        omega_r = a (1 + 1/P)                  omegadot_r = -2 a^2 phi / P^2

    c = 0.462 m/rad and a phi_end = 4.467 rad (pi + atan 4) end at (-0.500, -2.002),
    the thesis's stated final point (sources.html#spiral-reference).
    t: (...,) [s]; pitch c > 0 [m/rad]; angle_rate a > 0 [rad/s].
    """
    t = np.asarray(t, dtype=float)
    c, a = float(pitch), float(angle_rate)
    if not c > 0.0:
        raise ValueError("pitch: must be > 0 m/rad, got {!r}".format(c))
    if not a > 0.0:
        raise ValueError("angle_rate: must be > 0 rad/s, got {!r}".format(a))
    phi = a * t
    p = 1.0 + phi * phi
    pose = np.stack((c * phi * np.cos(phi), c * phi * np.sin(phi), phi + np.arctan(phi)), axis=-1)
    velocity = np.stack((c * a * np.sqrt(p), a * (1.0 + 1.0 / p)), axis=-1)
    acceleration = np.stack((c * a * a * phi / np.sqrt(p), -2.0 * a * a * phi / (p * p)), axis=-1)
    return BaseReference(pose, velocity, acceleration)


def base_reference(spec, t):
    """The reference a scenario's ``reference`` section describes, sampled at times t (a BaseReference)."""
    if spec["type"] == "circle":
        return circle(t, spec["radius"], spec["angular_rate"])
    if spec["type"] == "spiral":
        return spiral(t, spec["pitch"], spec["angle_rate"])
    raise ValueError("reference.type: unknown reference {!r}".format(spec["type"]))


def time_grid(simulation):
    """(dt, steps, t) of a scenario's ``simulation`` section: fixed steps of dt over its duration."""
    dt = simulation["dt"]
    steps = int(round(simulation["duration"] / dt))
    return dt, steps, np.arange(steps + 1) * dt
