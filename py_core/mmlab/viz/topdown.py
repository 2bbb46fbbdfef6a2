"""The 2D top-down view spec: two-robot transport runs seen from above, drawn by ``lab/views/topdown_view.js``.

Lab issue 12 ("The 2D top-down view").  This module formats a finished run; it holds no physics: the arm
points come from :func:`mmlab.model.planar_manipulator.arm_points`, everything else is copied from the
arrays it is given, sampled and rounded.  The page draws what the spec says and nothing more.

The spec (plain lists, JSON-ready; the contract of lab issue 12, ``type`` = "topdown")::

    {"type": "topdown", "title", "caption",
     "t": [...],                                    frame times [s], at most max_frames of them
     "beam": {"color", "length", "width", "pose": [[x, y, phi], ...]},
     "robots": [{"name", "color", "track_width", "wheel_radius", "arm_offset", "base_length", "base_width",
                 "track_belt_width", "pose": [[x, y, theta], ...],
                 "arm": [[[x0, y0], [x1, y1], [x2, y2]], ...]}, ...],   arm base, joint 2, end effector
     "arrows": [{"name", "color", "unit", "scale", "at": [[x, y], ...], "vector": [[fx, fy], ...],
                 "moment": [mz, ...] or None, "moment_unit"}, ...],
     "trails": [{"name", "color", "dash", "points": [[x, y], ...]}, ...],
     "ghosts": [{"name", "color", "pose": [[x, y, phi], ...]}, ...],
     "snapshots": [t, ...]}

Every per-frame list holds one row per frame, the same frames for all (:func:`mmlab.viz.scene.frame_indices`:
evenly strided samples, the last always kept).  Rounding: positions 1e-4 m, angles 1e-4 rad, forces 1e-3 N,
moments 1e-3 N m; times 1e-6 s.  ``track_belt_width`` (the drawn width of each track strip, a drawing size like
``base_length``), the beam's ``color`` and an arrow's ``moment_unit`` are keys beside the contract's.
"""
from __future__ import annotations

import math

import numpy as np

from ..model.planar_manipulator import arm_points
from .scene import DEFAULT_APPEARANCE, PAIR_BEAM_COLOR, PAIR_ROBOT_COLORS, frame_indices

MAX_FRAMES = 3001  # 60 frames per second over a 50 s run
ARROW_LENGTH = 0.3  # m: with scale None, the largest force of the run is drawn this long (a drawing choice)
LENGTH_DECIMALS, ANGLE_DECIMALS, FORCE_DECIMALS, TIME_DECIMALS = 4, 4, 3, 6

# Colours of the two-robot views, the 3D scene's (mmlab.viz.scene.PAIR_ROBOT_COLORS): the leader blue, the
# follower orange (a pair told apart with any colour vision), the beam a neutral brown.
ROBOT_COLORS = tuple("#{:06x}".format(c) for c in PAIR_ROBOT_COLORS)
LEADER_COLOR, FOLLOWER_COLOR = ROBOT_COLORS
BEAM_COLOR = "#{:06x}".format(PAIR_BEAM_COLOR)


def robot_color(index):
    """The colour of robot ``index`` (0 the leader, 1 the follower, then the same two again)."""
    return ROBOT_COLORS[index % len(ROBOT_COLORS)]


def _array(value, name, shape_tail, count):
    """``value`` as a finite float array of shape (count,) + shape_tail; ValueError naming ``name``."""
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError("{}: not an array of numbers".format(name))
    expected = (count,) + tuple(shape_tail)
    if array.shape != expected:
        raise ValueError("{}: shape {} does not match the {} samples of t (expected {})".format(
            name, array.shape, count, expected))
    if not np.all(np.isfinite(array)):
        bad = int(np.argwhere(~np.isfinite(array.reshape(count, -1)))[0][0])
        raise ValueError("{}: a value is not finite (sample {})".format(name, bad))
    return array


def _positive(value, name):
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ValueError("{}: {!r} is not a number".format(name, value))
    if not (math.isfinite(number) and number > 0.0):
        raise ValueError("{}: {!r} must be a positive number".format(name, value))
    return number


def _round(array, decimals):
    return np.round(np.asarray(array, dtype=float), decimals).tolist()


def _poses(pose):
    """(n, 3) planar poses rounded: metres to 1e-4 m, the angle to 1e-4 rad."""
    out = np.round(np.asarray(pose, dtype=float), LENGTH_DECIMALS)
    return out.tolist()


def topdown_view(title, caption, t, robots, beam, arrows=(), trails=(), ghosts=(), snapshots=(),
                 max_frames=MAX_FRAMES):
    """The top-down view spec of a run (module docstring), sampled to at most ``max_frames`` frames.

    ``t`` (N,) [s].  ``robots``: dicts {"name", "color", "q": (N, 5) planar q = [x, y, theta, q1, q2],
    "params": a :class:`mmlab.params.PlanarParams`} (optional "base_length", "track_belt_width" [m], drawing
    sizes; default the 3D scene's).  ``beam``: {"pose": (N, 3) [x_o, y_o, phi_o], "length", "width"} [m].
    ``arrows``: {"name", "color", "unit", "at": (N, 2) [m], "vector": (N, 2) [unit], "moment": (N,) [N m] or
    None, "scale": m per unit or None (None: the arrows without a scale share one per unit, the largest vector of
    any of them over the run drawn ARROW_LENGTH long)}.
    ``trails``: {"name", "color", "dash" (list of px or None), "points": (N, 2) [m]}.  ``ghosts``: {"name",
    "color", "pose": (N, 3)}.  ``snapshots``: times [s] the view marks.  ValueError naming the argument on
    mismatched lengths, non-finite values or missing keys.
    """
    times = np.asarray(t, dtype=float)
    if times.ndim != 1 or len(times) == 0:
        raise ValueError("t: a non-empty 1-D array of times is needed, got shape {}".format(times.shape))
    if not np.all(np.isfinite(times)):
        raise ValueError("t: a value is not finite")
    if len(times) > 1 and np.any(np.diff(times) <= 0):
        raise ValueError("t: times must increase")
    if int(max_frames) != max_frames or max_frames < 2:
        raise ValueError("max_frames: {!r} must be a whole number >= 2".format(max_frames))
    count = len(times)
    pick = frame_indices(count, int(max_frames))
    if not robots:
        raise ValueError("robots: at least one robot is needed")

    def need(spec, key, name):
        try:
            return spec[key]
        except (KeyError, TypeError):
            raise ValueError("{}: missing {!r}".format(name, key))

    out_robots = []
    for k, robot in enumerate(robots):
        name = "robots[{}]".format(k)
        q = _array(need(robot, "q", name), name + ".q", (5,), count)[pick]
        params = need(robot, "params", name)
        look = DEFAULT_APPEARANCE
        belt = _positive(robot.get("track_belt_width", look["track_belt_width"]), name + ".track_belt_width")
        out_robots.append({
            "name": str(need(robot, "name", name)), "color": str(robot.get("color") or robot_color(k)),
            "track_width": float(params.track_width), "wheel_radius": float(params.wheel_radius),
            "arm_offset": float(params.arm_offset),
            "base_length": _positive(robot.get("base_length", look["body_length"]), name + ".base_length"),
            # the body between the tracks' inner edges, as the 3D scene draws it (mmlab.viz.scene.tracked_base_objects)
            "base_width": max(float(params.track_width) - belt, 0.2 * float(params.track_width)),
            "track_belt_width": belt,
            "pose": _poses(q[:, :3]),
            "arm": _round(arm_points(q, params), LENGTH_DECIMALS),
        })

    beam_pose = _array(need(beam, "pose", "beam"), "beam.pose", (3,), count)[pick]
    out_beam = {"color": BEAM_COLOR, "length": _positive(need(beam, "length", "beam"), "beam.length"),
                "width": _positive(need(beam, "width", "beam"), "beam.width"), "pose": _poses(beam_pose)}

    checked = []
    for k, arrow in enumerate(arrows):
        name = "arrows[{}]".format(k)
        at = _array(need(arrow, "at", name), name + ".at", (2,), count)
        vector = _array(need(arrow, "vector", name), name + ".vector", (2,), count)
        moment = arrow.get("moment")
        moment = None if moment is None else _array(moment, name + ".moment", (), count)
        scale = arrow.get("scale")
        if scale is not None:
            scale = _positive(scale, name + ".scale")
        checked.append((name, arrow, at, vector, moment, scale, str(arrow.get("unit", "N"))))
    # arrows without a scale share one per unit, so that equal forces are drawn equally long: the largest of them
    # over the whole run (not only the sampled frames: the scale must not depend on the sampling) ARROW_LENGTH long
    largest = {}
    for name, arrow, at, vector, moment, scale, unit in checked:
        if scale is None:
            largest[unit] = max(largest.get(unit, 0.0), float(np.max(np.hypot(vector[:, 0], vector[:, 1]))))
    out_arrows = []
    for name, arrow, at, vector, moment, scale, unit in checked:
        if scale is None:
            scale = ARROW_LENGTH / largest[unit] if largest[unit] > 0.0 else ARROW_LENGTH
        out_arrows.append({
            "name": str(need(arrow, "name", name)), "color": str(need(arrow, "color", name)),
            "unit": unit, "scale": float("{:.6g}".format(scale)),
            "at": _round(at[pick], LENGTH_DECIMALS), "vector": _round(vector[pick], FORCE_DECIMALS),
            "moment": None if moment is None else _round(moment[pick], FORCE_DECIMALS),
            "moment_unit": str(arrow.get("moment_unit", "N m")),
        })

    out_trails = []
    for k, trail in enumerate(trails):
        name = "trails[{}]".format(k)
        points = _array(need(trail, "points", name), name + ".points", (2,), count)[pick]
        dash = trail.get("dash")
        if dash is not None:
            dash = [_positive(v, name + ".dash") for v in dash]
        out_trails.append({"name": str(need(trail, "name", name)), "color": str(need(trail, "color", name)),
                           "dash": dash, "points": _round(points, LENGTH_DECIMALS)})

    out_ghosts = []
    for k, ghost in enumerate(ghosts):
        name = "ghosts[{}]".format(k)
        pose = _array(need(ghost, "pose", name), name + ".pose", (3,), count)[pick]
        out_ghosts.append({"name": str(need(ghost, "name", name)), "color": str(need(ghost, "color", name)),
                           "pose": _poses(pose)})

    marks = np.asarray(list(snapshots), dtype=float).reshape(-1)
    if not np.all(np.isfinite(marks)):
        raise ValueError("snapshots: a time is not finite")
    return {"type": "topdown", "title": str(title), "caption": str(caption),
            "t": _round(times[pick], TIME_DECIMALS), "beam": out_beam, "robots": out_robots,
            "arrows": out_arrows, "trails": out_trails, "ghosts": out_ghosts,
            "snapshots": _round(marks, TIME_DECIMALS)}
