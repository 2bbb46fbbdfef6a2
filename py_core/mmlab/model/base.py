"""Kinematics of the tracked base, modelled as a differential drive.

The tracks are treated as rigid wheels of radius ``wheel_radius``, each touching the ground at one
point under its sprocket axis, the two ``track_width`` apart (thesis section 4.2; sources.html#track-width).  The pose is ``q = [x, y, theta]``:
(x, y) the midpoint of the track axle in the world frame (m), theta the
heading, counter-clockwise from the world x axis (rad).  The body velocity is
``nu = [v, omega]``: forward speed (m/s) and yaw rate (rad/s).  Track rates are
``[right, left]`` sprocket angular rates (rad/s).

Every function accepts leading batch dimensions: a pose of shape (..., 3)
gives results of shape (..., ...).

Corrections to the printed thesis (sources.html#pose-rate, #track-width): eq. 4.6 rotates
[v, omega] as if it were a planar velocity, and eqs. 4.7/4.13/4.15 use the
symbol b both as the full and the half track width.  Here ``track_width`` is
always the full distance between the track centre lines (0.3 m, Table 8.1).

    >>> float(body_velocity_from_track_rates([3.0, 3.0], 0.06, 0.3)[0])   # both tracks at 3 rad/s: v = r u
    0.18
    >>> track_rates_from_body_velocity([0.0, 1.0], 0.06, 0.3)         # turning in place at 1 rad/s
    array([ 2.5, -2.5])
"""
from __future__ import annotations

import math

import numpy as np

from ._arrays import as_float_array, check_positive, stack_last


def pose_rate(pose, body_velocity):
    """Pose rate of the base, eq. 4.6 corrected (sources.html#pose-rate).

    ``xdot = v cos(theta)``, ``ydot = v sin(theta)``, ``thetadot = omega``,
    i.e. ``qdot = S(q) nu``.

    pose: (..., 3) [m, m, rad]; body_velocity: (..., 2) [m/s, rad/s].
    Returns (..., 3) [m/s, m/s, rad/s].
    """
    return pose_rate_unchecked(as_float_array(pose, "pose", (3,)),
                               as_float_array(body_velocity, "body_velocity", (2,)))


def pose_rate_unchecked(pose, body_velocity):
    """:func:`pose_rate` without argument checks, for simulation inner loops (float arrays only)."""
    theta = pose[..., 2]
    v = body_velocity[..., 0]
    return stack_last(v * np.cos(theta), v * np.sin(theta), body_velocity[..., 1])


def track_rate_matrix(wheel_radius, track_width):
    """The 2x2 map from track rates to body velocity, eq. 4.8 corrected.

    ``[v, omega] = [[r/2, r/2], [r/W, -r/W]] @ [rate_right, rate_left]``
    with r the wheel radius (m) and W the full track width (m); a faster right
    track turns the base counter-clockwise (omega > 0).
    """
    r = check_positive(wheel_radius, "wheel_radius")
    w = check_positive(track_width, "track_width")
    return np.array([[r / 2.0, r / 2.0], [r / w, -r / w]])


def body_velocity_from_track_rates(track_rates, wheel_radius, track_width):
    """Body velocity [v, omega] from track rates [right, left], eqs. 4.5 and 4.8.

    track_rates: (..., 2) [rad/s].  Returns (..., 2) [m/s, rad/s].
    ``v = r (rate_right + rate_left) / 2``, ``omega = r (rate_right - rate_left) / W``.
    """
    track_rates = as_float_array(track_rates, "track_rates", (2,))
    return track_rates @ track_rate_matrix(wheel_radius, track_width).T


def track_rates_from_body_velocity(body_velocity, wheel_radius, track_width):
    """Track rates [right, left] for a body velocity [v, omega], eq. 4.15 corrected.

    ``rate_right = (v + (W/2) omega) / r``, ``rate_left = (v - (W/2) omega) / r``,
    W the full track width.  body_velocity: (..., 2) [m/s, rad/s]; returns
    (..., 2) [rad/s].  This is the exact inverse of
    :func:`body_velocity_from_track_rates`.
    """
    body_velocity = as_float_array(body_velocity, "body_velocity", (2,))
    r = check_positive(wheel_radius, "wheel_radius")
    w = check_positive(track_width, "track_width")
    v = body_velocity[..., 0]
    omega = body_velocity[..., 1]
    return stack_last((v + 0.5 * w * omega) / r, (v - 0.5 * w * omega) / r)


def turning_radius(rate_right, rate_left, track_width):
    """The signed radius [m] of the circle the axle midpoint drives at constant sprocket rates [rad/s].

    ``R = v / omega = (W/2) (rate_right + rate_left) / (rate_right - rate_left)``, from
    :func:`body_velocity_from_track_rates` (the wheel radius cancels).  The circle's centre lies on
    the axle's line, R to the left of the axle midpoint (to the right for R < 0).  Equal rates drive
    a straight line: ``inf`` (with the sign of the rates' sum; ``nan`` when both are 0, the base at
    rest).  Opposite rates spin the base in place: 0.

        >>> turning_radius(6.0, 4.0, 0.3)      # (0.15 m) (10 / 2): 0.75 m to the left
        0.75
        >>> turning_radius(4.0, 6.0, 0.3), turning_radius(5.0, -5.0, 0.3), turning_radius(5.0, 5.0, 0.3)
        (-0.75, 0.0, inf)
    """
    right, left = float(rate_right), float(rate_left)
    w = check_positive(track_width, "track_width")
    total, difference = right + left, right - left
    if difference == 0.0:
        return math.copysign(math.inf, total) if total != 0.0 else math.nan
    return 0.5 * w * total / difference


def base_constraint_matrix(pose):
    """The nonholonomic (no lateral slip) constraint A(q), eq. 4.12.

    ``A(q) qdot = -sin(theta) xdot + cos(theta) ydot = 0``: the axle midpoint
    never moves sideways.  The thesis prints the same row with the opposite
    overall sign (``xdot sin - ydot cos = 0``); the constraint is identical.
    pose: (..., 3).  Returns (..., 1, 3).  The whole robot's A(q), 1x6, is
    :func:`mmlab.model.dynamics.constraint_matrix`.
    """
    pose = as_float_array(pose, "pose", (3,))
    theta = pose[..., 2]
    zero = np.zeros_like(theta)
    return np.stack((-np.sin(theta), np.cos(theta), zero), axis=-1)[..., np.newaxis, :]


def base_nullspace(pose):
    """A basis S(q) of the null space of A(q), so that ``qdot = S(q) nu``.

    ``S(q) = [[cos(theta), 0], [sin(theta), 0], [0, 1]]`` with nu = [v, omega]
    (the axle midpoint as the reference point); ``A S = 0``.  The whole robot's S(q), 6x5, is
    :func:`mmlab.model.dynamics.nullspace`.
    pose: (..., 3).  Returns (..., 3, 2).
    """
    pose = as_float_array(pose, "pose", (3,))
    theta = pose[..., 2]
    zero = np.zeros_like(theta)
    one = np.ones_like(theta)
    rows = (
        np.stack((np.cos(theta), zero), axis=-1),
        np.stack((np.sin(theta), zero), axis=-1),
        np.stack((zero, one), axis=-1),
    )
    return np.stack(rows, axis=-2)


def compose_pose(pose, offset):
    """The pose reached by moving ``offset`` = [along, lateral, heading] in the frame of ``pose``.

    ``along`` (m) is forward along the heading, ``lateral`` (m) to the left,
    ``heading`` (rad) is added to theta.  Used to place a start pose relative
    to a reference pose.  pose, offset: (..., 3).  Returns (..., 3).
    """
    pose = as_float_array(pose, "pose", (3,))
    offset = as_float_array(offset, "offset", (3,))
    theta = pose[..., 2]
    c, s = np.cos(theta), np.sin(theta)
    x = pose[..., 0] + c * offset[..., 0] - s * offset[..., 1]
    y = pose[..., 1] + s * offset[..., 0] + c * offset[..., 1]
    return stack_last(x, y, theta + offset[..., 2])


def arc_step(pose, v, omega, dt):
    """The pose after ``dt`` [s] at a held body velocity (v [m/s], omega [rad/s]): the exact solution of
    ``qdot = S(q) nu`` (an arc of radius v / omega, or a straight segment when omega is 0).

    ``x += (v/omega) (sin(theta + omega dt) - sin theta)``, ``y -= (v/omega) (cos(theta + omega dt) - cos theta)``,
    ``theta += omega dt``.  One pose as a list [m, m, rad]; for checks and sampled-control loops, where the
    command is held between samples (zero-order hold).
    """
    x, y, theta = float(pose[0]), float(pose[1]), float(pose[2])
    if abs(omega) > 1e-9:
        x += v / omega * (math.sin(theta + omega * dt) - math.sin(theta))
        y -= v / omega * (math.cos(theta + omega * dt) - math.cos(theta))
    else:  # the arc's limit, to second order in omega dt
        x += v * dt * math.cos(theta + 0.5 * omega * dt)
        y += v * dt * math.sin(theta + 0.5 * omega * dt)
    return [x, y, theta + omega * dt]
