"""The master arm view spec: the operator's 2-link arm seen side-on, drawn by ``lab/views/master_view.js``.

Lab issue 14 (the teleoperation wing).  The master is a fixed-base 2-link planar arm moving in a vertical plane
(x to the right, y up, gravity along -y; sources.html#teleoperation).  This module formats a finished run; it holds
no physics: the joints' positions come from the model's two-link formula
(:func:`mmlab.model.planar_manipulator.planar_arm_position`, the same x_m as the master's own model), the tracking
error is the hand's position minus the target's, everything else is copied from the arrays it is given, sampled and
rounded.  The page draws what the spec says and nothing more.

The spec (plain lists, JSON-ready; ``type`` = "master_arm")::

    {"type": "master_arm", "title", "caption",
     "t": [...],                                       frame times [s], at most max_frames of them
     "lengths": [L1, L2],                              the links [m]
     "workspace_radius": r,                            the reachable workspace's radius [m] (drawn as a circle)
     "q": [[q1, q2], ...],                             joint angles [rad] (q1 from the x axis, q2 from link 1)
     "points": [[[0, 0], [x1, y1], [x2, y2]], ...],    the base, the elbow and the hand x_m [m]
     "target": [[x, y], ...],                          the target x_md [m]
     "error": [|e_m|, ...],                            |x_m - x_md| [m] (6 significant digits)
     "human_force": [[fx, fy], ...],                   the operator's force F_h at the hand [N]
     "feedback_force": [[fx, fy], ...],                the force the operator feels, k_f F_fb [N]
     "force_scale": s,                                 both forces' drawing scale [m per N]
     "trail": T}                                       the hand's trail shows its last T seconds [s]

Every per-frame list holds one row per frame, the same frames for all, and the same frames as a top-down view of
the same run (:func:`mmlab.viz.scene.frame_indices`).  Rounding: positions 1e-5 m (the arm is 0.2 m long), angles
1e-5 rad, forces 1e-4 N, times 1e-6 s.

    >>> import math
    >>> spec = master_arm_view("Master", "", [0.0, 1.0], [[0.0, 0.0], [0.0, math.pi / 2]], (0.1, 0.1),
    ...                        [[0.2, 0.0], [0.1, 0.1]], [[0.0, 1.0], [0.5, 0.0]], [[0.0, -0.1], [0.0, 0.0]])
    >>> spec["points"][1]                     # link 1 along x, link 2 straight up: the hand at (0.1, 0.1)
    [[0.0, 0.0], [0.1, 0.0], [0.1, 0.1]]
    >>> spec["workspace_radius"], spec["force_scale"]        # the reach; the largest force (1 N) drawn 0.08 m
    (0.2, 0.08)
"""
from __future__ import annotations

import numpy as np

from ..model.planar_manipulator import planar_arm_position
from .scene import frame_indices
from .topdown import MAX_FRAMES, TIME_DECIMALS, _array, _positive, _round

LENGTH_DECIMALS, ANGLE_DECIMALS, FORCE_DECIMALS = 5, 5, 4
FORCE_SHARE = 0.4  # with force_scale None, the largest force of the run is drawn 0.4 times the reach (a drawing choice)
TRAIL_SECONDS = 1.0  # s: how much of the hand's path the view draws behind it (a drawing choice)


def _times(t):
    times = np.asarray(t, dtype=float)
    if times.ndim != 1 or len(times) == 0:
        raise ValueError("t: a non-empty 1-D array of times is needed, got shape {}".format(times.shape))
    if not np.all(np.isfinite(times)):
        raise ValueError("t: a value is not finite")
    if len(times) > 1 and np.any(np.diff(times) <= 0):
        raise ValueError("t: times must increase")
    return times


def _lengths(lengths):
    if isinstance(lengths, (str, dict)) or not hasattr(lengths, "__len__") or len(lengths) != 2:
        raise ValueError("lengths: {!r} is not the two link lengths (L1, L2) [m]".format(lengths))
    return [_positive(value, "lengths[{}]".format(j)) for j, value in enumerate(lengths)]


def master_arm_view(title, caption, t, q_m, lengths, target, human_force, feedback_force, workspace_radius=None,
                    force_scale=None, trail=TRAIL_SECONDS, max_frames=MAX_FRAMES):
    """The master arm view spec of a run (module docstring), sampled to at most ``max_frames`` frames.

    ``t`` (N,) [s], increasing.  ``q_m`` (N, 2) the master's joint angles [rad].  ``lengths`` (L1, L2) [m], > 0.
    ``target`` (N, 2) the target x_md [m] in the master's base frame.  ``human_force`` (N, 2) the operator's force
    F_h [N]; ``feedback_force`` (N, 2) the force the operator feels, k_f F_fb [N] (both at the hand).
    ``workspace_radius`` [m] > 0 (None: L1 + L2, the reach).  ``force_scale`` [m per N] > 0, shared by both forces
    so that they compare (None: the largest of either over the whole run drawn FORCE_SHARE times the workspace
    radius long).  ``trail`` [s] > 0: the length in time of the hand's trail.
    ValueError naming the argument on mismatched lengths, non-finite values, non-positive sizes.
    """
    times = _times(t)
    if int(max_frames) != max_frames or max_frames < 2:
        raise ValueError("max_frames: {!r} must be a whole number >= 2".format(max_frames))
    count = len(times)
    pick = frame_indices(count, int(max_frames))
    link_1, link_2 = _lengths(lengths)
    q = _array(q_m, "q_m", (2,), count)
    goal = _array(target, "target", (2,), count)
    human = _array(human_force, "human_force", (2,), count)
    felt = _array(feedback_force, "feedback_force", (2,), count)
    radius = link_1 + link_2 if workspace_radius is None else _positive(workspace_radius, "workspace_radius")
    if force_scale is None:
        largest = max(float(np.max(np.hypot(human[:, 0], human[:, 1]))), float(np.max(np.hypot(felt[:, 0], felt[:, 1]))))
        force_scale = FORCE_SHARE * radius / largest if largest > 0.0 else FORCE_SHARE * radius
    else:
        force_scale = _positive(force_scale, "force_scale")
    trail = _positive(trail, "trail")

    q = q[pick]
    elbow = planar_arm_position(q, link_1, 0.0)  # a two-link arm whose second link is 0 long ends at the elbow
    hand = planar_arm_position(q, link_1, link_2)
    points = np.stack((np.zeros_like(hand), elbow, hand), axis=1)
    error = hand - goal[pick]
    return {"type": "master_arm", "title": str(title), "caption": str(caption),
            "t": _round(times[pick], TIME_DECIMALS), "lengths": [link_1, link_2],
            "workspace_radius": float("{:.6g}".format(radius)),
            "q": _round(q, ANGLE_DECIMALS), "points": _round(points, LENGTH_DECIMALS),
            "target": _round(goal[pick], LENGTH_DECIMALS),
            "error": [float("{:.6g}".format(v)) for v in np.hypot(error[:, 0], error[:, 1])],
            "human_force": _round(human[pick], FORCE_DECIMALS), "feedback_force": _round(felt[pick], FORCE_DECIMALS),
            "force_scale": float("{:.6g}".format(force_scale)), "trail": float(trail)}
