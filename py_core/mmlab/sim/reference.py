"""Reference trajectories for the base, with velocities from analytic derivatives.

A reference gives, at each time t, the pose ``[x_r, y_r, theta_r]`` and the
body velocity ``[v_r, omega_r]`` that a unicycle needs to follow it
(thesis eqs. 7.1-7.5).
"""
from __future__ import annotations

from collections import namedtuple

import numpy as np

BaseReference = namedtuple("BaseReference", ["pose", "velocity"])
BaseReference.__doc__ = """Reference samples: pose (..., 3) [m, m, rad] and velocity (..., 2) [m/s, rad/s]."""


def circle(t, radius, angular_rate):
    """A circle started at the origin heading +x, counter-clockwise for angular_rate > 0.

    Digest ``seed_thesis_control.md`` section 5.3 (S8-1; the thesis gives no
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
    return BaseReference(pose, velocity)
