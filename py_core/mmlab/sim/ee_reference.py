"""End-effector reference trajectories for the mobile manipulator (thesis section 8.5, Cases I and II).

The thesis gives no formulas, only the start points and the character of the
paths; these are the lab's readings (sources.html#case-i-curve, #case-ii-reach).  Each
returns ``(position, velocity)``, arrays (..., 3) [m] and [m/s], from analytic
derivatives.
"""
from __future__ import annotations

import math

import numpy as np


def smooth_curve(t, start, forward_speed, sway, dip, period):
    """Case I (S8-3): a smooth 3-D curve from ``start`` that stays in the workspace.

    ``x_d = x0 + forward_speed t``, ``y_d = y0 + sway sin(2 pi t / T)``,
    ``z_d = z0 - dip (1 - cos(2 pi t / T))`` (Case I's values in its scenario file; sources.html#case-i-curve).
    """
    t = np.asarray(t, dtype=float)
    w = 2.0 * math.pi / period
    x0, y0, z0 = start
    position = np.stack((x0 + forward_speed * t, y0 + sway * np.sin(w * t), z0 - dip * (1.0 - np.cos(w * t))), axis=-1)
    velocity = np.stack((np.full_like(t, forward_speed), sway * w * np.cos(w * t), -dip * w * np.sin(w * t)), axis=-1)
    return position, velocity


def cornered_path(t, start, side, rise, leg_time):
    """Case II (S8-4): a square of ``side`` in x-y with sharp corners, the height zig-zagging by ``rise``.

    From ``start`` the legs run along +x, +y, -x, -y, each in ``leg_time`` at constant speed
    (the velocity jumps at each corner: a nonholonomic base cannot follow that exactly), while
    z climbs by ``rise`` over one leg and comes back over the next.  Then it repeats.
    """
    t = np.asarray(t, dtype=float)
    x0, y0, z0 = start
    legs = np.floor(t / leg_time)
    fraction = t / leg_time - legs
    leg = np.mod(legs, 4).astype(int)
    corners = np.array([[0.0, 0.0], [side, 0.0], [side, side], [0.0, side], [0.0, 0.0]])
    direction = corners[leg + 1] - corners[leg]
    planar = corners[leg] + fraction[..., np.newaxis] * direction
    up = np.mod(legs, 2) == 0
    z = np.where(up, z0 + rise * fraction, z0 + rise * (1.0 - fraction))
    position = np.stack((x0 + planar[..., 0], y0 + planar[..., 1], z), axis=-1)
    velocity = np.concatenate((direction / leg_time, np.where(up, rise, -rise)[..., np.newaxis] / leg_time), axis=-1)
    return position, velocity


def ee_reference(spec, t):
    """The scenario's end-effector reference at times t: (position, velocity)."""
    start = (spec["start"]["x"], spec["start"]["y"], spec["start"]["z"])
    if spec["type"] == "smooth_curve":
        return smooth_curve(t, start, spec["forward_speed"], spec["sway"], spec["dip"], spec["period"])
    if spec["type"] == "cornered_path":
        return cornered_path(t, start, spec["side"], spec["rise"], spec["leg_time"])
    raise ValueError("reference.type: unknown end-effector reference {!r}".format(spec["type"]))
