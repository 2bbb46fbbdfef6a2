"""Kinematics of paper 1's wheeled mobile manipulator (parameters: :func:`mmlab.params.wheeled_preset`).

A differential-drive base with two driven wheels carries a 2-DOF arm: joint 1 turns about a vertical axis at the
coupling point O_c, ``arm_offset`` (l_c) ahead of the axle midpoint; joint 2 turns about a horizontal axis at the
top of link 1, ``l1`` above O_c; link 2 (``l2``) ends at the end effector.  The lab's coordinates are
``q = [x, y, theta, q1, q2]`` ((x, y) the axle midpoint, theta the heading) and the reduced velocity
``nu = [v, omega, dq1, dq2]``; the wheels' rates follow from (v, omega) (:func:`wheel_rates`).

Paper 1's own equations are garbled in several places; these are the reconstructions the lab's sources chapter
gives, each checked here against an independent computation (tests/core/test_wheeled_arm.py):

- the arm's modified Denavit-Hartenberg table: row 1 ``alpha = 0, a = 0, d = l1, theta = q1``, row 2
  ``alpha = pi/2, a = 0, d = 0, theta = q2 + pi/2``, the end effector at ``[l2, 0, 0]`` in frame 2 (the printed
  table swaps the a and alpha columns and places l1 where no row can hold it);
- the end effector, with z measured from the coupling point's plane (the printed z, ``l1 + c1 s2 l2``, is not the
  table's; eq. 9 confirms ``l1 + c2 l2``)::

      p_x = x + l_c cos(theta) - l2 sin(q2) cos(theta + q1)
      p_y = y + l_c sin(theta) - l2 sin(q2) sin(theta + q1)
      p_z = l1 + l2 cos(q2)

  so q2 = 0 points link 2 straight up, and q1 = 0, q2 = pi/2 points it backwards, along -heading;
- the inverse of joint 1 with the standard atan2(y, x) (the printed form holds only with the arguments swapped, as
  some spreadsheets order them).

>>> from mmlab.params import wheeled_preset
>>> p = wheeled_preset("wheeled-paper1-printed")
>>> [round(float(v), 6) for v in ee_position([0.0, 0.0, 0.0, 0.0, 0.0], p)]
[0.01094, 0.0, 0.351]
>>> [round(float(v), 6) for v in ee_position([0.0, 0.0, 0.0, 0.0, 1.5707963267948966], p)]
[-0.19506, 0.0, 0.145]
>>> [round(float(v), 6) for v in wheel_rates(0.061, 0.0, p)]
[1.0, 1.0]
"""
from __future__ import annotations

import math

import numpy as np


def coupling_point(q, params):
    """O_c's horizontal position [m]: the axle midpoint plus ``arm_offset`` along the heading; q (..., 5) -> (..., 2)."""
    q = np.asarray(q, dtype=float)
    theta = q[..., 2]
    return np.stack((q[..., 0] + params.arm_offset * np.cos(theta), q[..., 1] + params.arm_offset * np.sin(theta)),
                    axis=-1)


def ee_position(q, params):
    """The end effector [m] (z from the coupling point's plane); q (..., 5) -> (..., 3)."""
    q = np.asarray(q, dtype=float)
    heading = q[..., 2] + q[..., 3]
    reach = params.l2 * np.sin(q[..., 4])
    centre = coupling_point(q, params)
    return np.stack((centre[..., 0] - reach * np.cos(heading), centre[..., 1] - reach * np.sin(heading),
                     params.l1 + params.l2 * np.cos(q[..., 4])), axis=-1)


def ee_jacobian(q, params):
    """d p_e / d nu at q, nu = [v, omega, dq1, dq2]: (..., 5) -> (..., 3, 4) [m per unit of nu].

    Columns: v moves O_c along the heading; omega turns O_c about the axle midpoint and swings the arm with the base;
    dq1 swings the arm alone; dq2 tilts link 2.
    """
    q = np.asarray(q, dtype=float)
    theta, heading, tilt = q[..., 2], q[..., 2] + q[..., 3], q[..., 4]
    c, s = np.cos(theta), np.sin(theta)
    ch, sh = np.cos(heading), np.sin(heading)
    reach, rise = params.l2 * np.sin(tilt), params.l2 * np.cos(tilt)
    zero = np.zeros_like(theta)
    swing_x, swing_y = reach * sh, -reach * ch
    rows = (
        (c, -params.arm_offset * s + swing_x, swing_x, -rise * ch),
        (s, params.arm_offset * c + swing_y, swing_y, -rise * sh),
        (zero, zero, zero, -reach),
    )
    return np.stack([np.stack(row, axis=-1) for row in rows], axis=-2)


def base_rates(q, nu):
    """qdot = S(q) nu for the base's pose and the joints: [x', y', theta', q1', q2'] (..., 5)."""
    q, nu = np.asarray(q, dtype=float), np.asarray(nu, dtype=float)
    theta = q[..., 2]
    return np.stack((nu[..., 0] * np.cos(theta), nu[..., 0] * np.sin(theta), nu[..., 1], nu[..., 2], nu[..., 3]),
                    axis=-1)


def wheel_rates(v, omega, params):
    """The right and left wheels' rates [rad/s] for a forward speed ``v`` [m/s] and a yaw rate ``omega`` [rad/s]:
    v = r (w_R + w_L) / 2 and omega = r (w_R - w_L) / W (W the track width)."""
    v, omega = np.asarray(v, dtype=float), np.asarray(omega, dtype=float)
    half = 0.5 * params.track_width
    return np.stack(((v + half * omega) / params.wheel_radius, (v - half * omega) / params.wheel_radius), axis=-1)


def body_velocity(rate_right, rate_left, params):
    """(v [m/s], omega [rad/s]) of the wheels' rates [rad/s]: the inverse of :func:`wheel_rates`."""
    r = params.wheel_radius
    return 0.5 * r * (rate_right + rate_left), r * (rate_right - rate_left) / params.track_width


def wrap_angle(angle):
    """An angle [rad] in (-pi, pi] (paper 1's Algorithm 1, with both of its branches live)."""
    wrapped = math.fmod(float(angle) + math.pi, 2.0 * math.pi)
    if wrapped <= 0.0:
        wrapped += 2.0 * math.pi
    return wrapped - math.pi


def arm_inverse(target, pose, params, elbow=1.0, tolerance=1e-9):
    """Joint angles (q1, q2) [rad] that point the arm at ``target`` [m] from the base pose (x, y, theta).

    q2 = elbow * acos((p_z - l1) / l2) (eq. 9; ``elbow`` +1 or -1 picks the branch) and q1 from the target's direction
    seen from the coupling point (eq. 10 with the standard atan2).  Returns (q1, q2, horizontal_miss): a 2-DOF arm
    reaches a 3-D point only when the base stands where the point is l2 |sin q2| from O_c; ``horizontal_miss`` [m] is
    by how much it is not (0 for a reachable target).  ValueError when the height is out of reach
    (|p_z - l1| > l2) or link 2 would be vertical (sin q2 = 0, where q1 is undefined).
    """
    px, py, pz = (float(v) for v in target)
    x, y, theta = (float(v) for v in pose)
    height = (pz - params.l1) / params.l2
    if abs(height) > 1.0 + tolerance:
        raise ValueError("the target's height {:.6g} m is out of the arm's reach: |p_z - l1| = {:.6g} m > l2 = {:g} m"
                         .format(pz, abs(pz - params.l1), params.l2))
    tilt = float(np.sign(elbow) or 1.0) * math.acos(max(-1.0, min(1.0, height)))
    reach = params.l2 * math.sin(tilt)
    if abs(reach) < tolerance:
        raise ValueError("link 2 points straight {} to reach the target (sin q2 = 0): q1 is undefined there".format(
            "up" if height > 0 else "down"))
    across_x = px - x - params.arm_offset * math.cos(theta)  # G2 of eq. 10
    across_y = py - y - params.arm_offset * math.sin(theta)  # G1 of eq. 10
    side = 1.0 if reach > 0 else -1.0
    turn = wrap_angle(math.atan2(-across_y * side, -across_x * side) - theta)
    miss = abs(math.hypot(across_x, across_y) - abs(reach))
    return turn, tilt, miss
