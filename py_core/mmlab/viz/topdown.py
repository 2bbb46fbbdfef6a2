"""The 2D top-down view spec: transport runs seen from above (two robots and a beam, or a team of N robots and one
plate), drawn by ``lab/views/topdown_view.js``.

Lab issues 12 ("The 2D top-down view") and 13 (the team wing).  This module formats a finished run; it holds no
physics: the arm points come from :func:`mmlab.model.planar_manipulator.arm_points`, everything else is copied from
the arrays it is given, sampled and rounded.  The page draws what the spec says and nothing more.

The spec (plain lists, JSON-ready; the contract of lab issue 12, ``type`` = "topdown", with issue 13's keys)::

    {"type": "topdown", "title", "caption",
     "t": [...],                                    frame times [s], at most max_frames of them
     "beam": {"name", "color", "length", "width", "pose": [[x, y, phi], ...]},    the payload (a beam or a plate)
     "robots": [{"name", "color", "track_width", "wheel_radius", "arm_offset", "base_length", "base_width",
                 "track_belt_width", "pose": [[x, y, theta], ...],
                 "arm": [[[x0, y0], [x1, y1], [x2, y2]], ...]}, ...],   arm base, joint 2, end effector
     "arrows": [{"name", "color", "unit", "scale", "at": [[x, y], ...], "vector": [[fx, fy], ...],
                 "moment": [mz, ...] or None, "moment_unit", "dash": [px, ...] or None, "group": str or None}, ...],
     "trails": [{"name", "color", "dash", "points": [[x, y], ...]}, ...],
     "ghosts": [{"name", "color", "pose": [[x, y, phi], ...]}, ...],
     "snapshots": [t, ...],
     "graph": None or {"edges": [{"from": j, "to": i, "weight": w, "delay": T_d}, ...], "anchor": str or None,
                       "points": [[[x, y] per robot] per frame]},
     "environment": None or {"origin": [x0, y0], "stiffness": [K1, K2], "damping": [B1, B2], "offset": [C1, C2],
                             "force": [[F1, F2], ...], "label": str, "scale": m per N}}

Every per-frame list holds one row per frame, the same frames for all (:func:`mmlab.viz.scene.frame_indices`:
evenly strided samples, the last always kept).  Rounding: positions 1e-4 m, angles 1e-4 rad, forces 1e-3 N,
moments 1e-3 N m; times and delays 1e-6 s.  ``track_belt_width`` (the drawn width of each track strip, a drawing
size like ``base_length``), the beam's ``color`` and ``name`` and an arrow's ``moment_unit`` are keys beside the
contract's.

The team wing's keys (lab issue 13):

- an arrow's ``dash`` (its shaft's dash pattern in screen px, None for a solid arrow; given as ``"style": "solid"``
  or ``"dashed"``, or as ``"dash"``) and ``group``: the arrows of one group share one legend line and one sentence
  of the readout, each named there by its own ``name`` (so, in a group, the name is the arrow's label inside it,
  say the robot's name: group "internal part", name "robot 2").  The arrows of a group share one style.
- ``graph``: the communication graph.  Edge ``from`` sends to ``to`` (robot indices) with ``delay`` [s] and
  consensus ``weight`` (> 0, no unit); ``points`` is where each robot's node is drawn in each frame [m] (the team
  pages pass the bases' look-ahead points, ``anchor`` "look_ahead").  The view draws each edge as a curved arrow
  from the sender to the receiver, labelled with its delay.

The teleoperation wing's key (lab issue 14):

- ``environment``: the environment the payload presses on, per world axis j a spring K_j [N/m] and a damper B_j
  [N s/m] in parallel with an offset C_j [N], at rest with the payload centre at ``origin`` [m].  ``force`` is the
  payload's force on the environment F_e [N] in each frame (as the run recorded it, F_e = B o x' + K o (p - p_0) + C,
  sources.html#teleoperation); the view draws the environment's force on the payload, -F_e, at the payload's
  centre, to the scale ``scale`` [m per N] it shares with the arrows of unit "N" without a scale of their own (the
  largest force of all of them over the run drawn ARROW_LENGTH long).  Per axis the view draws a spring and a
  damper from a wall fixed beside the rest point to the payload centre's position along that axis, with K and B
  written beside them; a negative B (an active environment, which feeds energy in) is drawn in the warning colour,
  its label saying so.
"""
from __future__ import annotations

import math

import numpy as np

from ..model.planar_manipulator import arm_points
from .scene import DEFAULT_APPEARANCE, PAIR_BEAM_COLOR, PAIR_ROBOT_COLORS, frame_indices

MAX_FRAMES = 3001  # 60 frames per second over a 50 s run
ARROW_LENGTH = 0.3  # m: with scale None, the largest force of the run is drawn this long (a drawing choice)
LENGTH_DECIMALS, ANGLE_DECIMALS, FORCE_DECIMALS, TIME_DECIMALS = 4, 4, 3, 6

# Robot colours, for N = 2 to 6 robots (lab issue 13).  Robots 0 and 1 keep the two-robot views' colours, the 3D
# scene's (mmlab.viz.scene.PAIR_ROBOT_COLORS): the leader blue, the follower orange.  Robots 2 and 3 take the
# Okabe-Ito palette's bluish green and reddish purple (the latter 1 % darker: #cc79a7 has 2.95:1 against the page's
# paper); Okabe-Ito's sky blue and yellow are too light on white (2.3:1, 1.2:1), so robots 4 and 5 take a dark red
# and Paul Tol's "wine".  source: assumed (a drawing choice), checked by tests/core/test_topdown.py: every colour
# has at least 3:1 against the view's white and the page's paper (WCAG 2.1's contrast for graphics, 1.4.11; the
# lowest, 3.0:1, is the purple on the paper), and any two stay at least 10 CIEDE2000 units apart with normal colour
# vision and under simulated protanopia, deuteranopia and tritanopia (measured: 11.9 at the closest, the orange and
# the purple under tritanopia).  Small text needs 4.5:1, which only robots 0, 4 and 5 reach: the view writes its
# text in the page's ink, never in these colours.  The beam's colour is a neutral brown.
ROBOT_COLORS = tuple("#{:06x}".format(c) for c in PAIR_ROBOT_COLORS)
LEADER_COLOR, FOLLOWER_COLOR = ROBOT_COLORS[:2]
BEAM_COLOR = "#{:06x}".format(PAIR_BEAM_COLOR)
ARROW_STYLES = ("solid", "dashed")
DASHED_ARROW = (6.0, 4.0)  # px: the dash pattern of an arrow of style "dashed" (a drawing choice)
GRAPH_KEYS, EDGE_KEYS = ("edges", "points", "anchor"), ("from", "to", "weight", "delay")
ENVIRONMENT_KEYS = ("origin", "stiffness", "damping", "offset", "force", "label")


def robot_color(index):
    """The colour of robot ``index`` (0 the leader, 1 the follower, up to 5; then the six again).

    >>> robot_color(0), robot_color(1), robot_color(5), robot_color(6)
    ('#1f6fb4', '#c8641a', '#882255', '#1f6fb4')
    """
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


def topdown_view(title, caption, t, robots, beam, arrows=(), trails=(), ghosts=(), snapshots=(), graph=None,
                 environment=None, max_frames=MAX_FRAMES):
    """The top-down view spec of a run (module docstring), sampled to at most ``max_frames`` frames.

    ``t`` (N,) [s].  ``robots``: dicts {"name", "color", "q": (N, 5) planar q = [x, y, theta, q1, q2],
    "params": a :class:`mmlab.params.PlanarParams`} (optional "base_length", "track_belt_width" [m], drawing
    sizes; default the 3D scene's; "color" defaults to :func:`robot_color`).  ``beam``: the payload, {"pose": (N, 3)
    [x_o, y_o, phi_o], "length", "width"} [m], optional "name" (default "beam"; a team's square plate: "plate",
    length = width = its side).
    ``arrows``: {"name", "color", "unit", "at": (N, 2) [m], "vector": (N, 2) [unit], "moment": (N,) [N m] or
    None, "scale": m per unit or None (None: the arrows without a scale share one per unit, the largest vector of
    any of them over the run drawn ARROW_LENGTH long)}, optional "style" ("solid", the default, or "dashed") or
    "dash" (px, for a dashed shaft), optional "group" (a legend line and a readout sentence shared with the
    group's other arrows, which must have the same style).
    ``trails``: {"name", "color", "dash" (list of px or None), "points": (N, 2) [m]}.  ``ghosts``: {"name",
    "color", "pose": (N, 3)}.  ``snapshots``: times [s] the view marks.
    ``graph``: None or {"edges": [{"from", "to", "weight", "delay"}, ...], "points": (N, len(robots), 2) [m],
    "anchor": what the points are, e.g. "look_ahead" (optional)}: robot indices from the sender to the receiver,
    distinct and in range, no edge twice; weight finite and > 0; delay [s] finite and >= 0.
    ``environment``: None or {"origin": (2,) [m], "stiffness": (2,) [N/m] finite and >= 0, "damping": (2,)
    [N s/m] finite (negative: an active environment), "offset": (2,) [N] (optional, default 0), "force": (N, 2)
    [N] the payload's force on the environment, "label": a name (optional, default "environment")}.
    ValueError naming the argument on mismatched lengths, non-finite values, missing or unknown keys.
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
    out_beam = {"name": str(beam.get("name") or "beam"), "color": BEAM_COLOR,
                "length": _positive(need(beam, "length", "beam"), "beam.length"),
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
    styles = _arrow_styles(arrows)
    env = None if environment is None else _environment(environment, count)
    # arrows without a scale share one per unit, so that equal forces are drawn equally long: the largest of them
    # over the whole run (not only the sampled frames: the scale must not depend on the sampling) ARROW_LENGTH long;
    # the environment's force is one of them (unit N)
    largest = {} if env is None else {"N": float(np.max(np.hypot(env["force"][:, 0], env["force"][:, 1])))}
    for name, arrow, at, vector, moment, scale, unit in checked:
        if scale is None:
            largest[unit] = max(largest.get(unit, 0.0), float(np.max(np.hypot(vector[:, 0], vector[:, 1]))))
    def shared_scale(unit):
        return ARROW_LENGTH / largest[unit] if largest[unit] > 0.0 else ARROW_LENGTH

    out_arrows = []
    for (name, arrow, at, vector, moment, scale, unit), (dash, group) in zip(checked, styles):
        if scale is None:
            scale = shared_scale(unit)
        out_arrows.append({
            "name": str(need(arrow, "name", name)), "color": str(need(arrow, "color", name)),
            "unit": unit, "scale": float("{:.6g}".format(scale)),
            "at": _round(at[pick], LENGTH_DECIMALS), "vector": _round(vector[pick], FORCE_DECIMALS),
            "moment": None if moment is None else _round(moment[pick], FORCE_DECIMALS),
            "moment_unit": str(arrow.get("moment_unit", "N m")), "dash": dash, "group": group,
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
    if env is not None:
        env = dict(env, force=_round(env["force"][pick], FORCE_DECIMALS),
                   scale=float("{:.6g}".format(shared_scale("N"))))
    return {"type": "topdown", "title": str(title), "caption": str(caption),
            "t": _round(times[pick], TIME_DECIMALS), "beam": out_beam, "robots": out_robots,
            "arrows": out_arrows, "trails": out_trails, "ghosts": out_ghosts,
            "snapshots": _round(marks, TIME_DECIMALS),
            "graph": None if graph is None else _graph(graph, len(out_robots), count, pick),
            "environment": env}


def _arrow_styles(arrows):
    """Each arrow's (dash, group): dash a list of px or None (solid), group a name or None; ValueError naming the
    arrow when its style is unknown, given twice, or differs from its group's."""
    out, first = [], {}
    for k, arrow in enumerate(arrows):
        name = "arrows[{}]".format(k)
        style, dash = arrow.get("style"), arrow.get("dash")
        if style is not None and style not in ARROW_STYLES:
            raise ValueError("{}.style: {!r} is not one of {}".format(name, style, ", ".join(map(repr, ARROW_STYLES))))
        if dash is not None:
            if style == "solid":
                raise ValueError("{}.dash: a dash pattern for an arrow of style 'solid' (give one or the other)".format(
                    name))
            if isinstance(dash, str) or not hasattr(dash, "__len__") or len(dash) == 0:
                raise ValueError("{}.dash: {!r} is not a list of dash lengths [px]".format(name, dash))
            dash = [_positive(v, name + ".dash") for v in dash]
        elif style == "dashed":
            dash = list(DASHED_ARROW)
        group = arrow.get("group")
        if group is not None:
            group = str(group)
            if not group:
                raise ValueError("{}.group: an empty name (leave the key out for an arrow of its own)".format(name))
            if group in first and out[first[group]][0] != dash:
                raise ValueError("{}.dash: {} differs from that of arrows[{}] in group {!r} (a group shares one "
                                 "style)".format(name, dash, first[group], group))
            first.setdefault(group, k)
        out.append((dash, group))
    return out


def _index(value, name, robots):
    """``value`` as a robot index in range(robots); ValueError naming ``name``."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise ValueError("{}: {!r} is not a robot index (a whole number from 0 to {})".format(name, value, robots - 1))
    if not 0 <= int(value) < robots:
        raise ValueError("{}: {} is not a robot index (0 to {})".format(name, value, robots - 1))
    return int(value)


def _graph(graph, robots, count, pick):
    """The ``graph`` key of the spec: edges checked (module docstring), the node points sampled and rounded."""
    if not isinstance(graph, dict):
        raise ValueError("graph: {!r} is not a dict with 'edges' and 'points'".format(type(graph).__name__))
    unknown = sorted(set(graph) - set(GRAPH_KEYS))
    if unknown:
        raise ValueError("graph.{}: unknown key (allowed: {})".format(unknown[0], ", ".join(GRAPH_KEYS)))
    for key in ("edges", "points"):
        if key not in graph:
            raise ValueError("graph: missing {!r}".format(key))
    points = _array(graph["points"], "graph.points", (robots, 2), count)[pick]
    anchor = graph.get("anchor")
    if anchor is not None and (not isinstance(anchor, str) or not anchor):
        raise ValueError("graph.anchor: {!r} is not a name of what the points are (e.g. 'look_ahead')".format(anchor))
    if isinstance(graph["edges"], (str, dict)) or not hasattr(graph["edges"], "__iter__"):
        raise ValueError("graph.edges: {!r} is not a list of edges".format(graph["edges"]))
    edges, seen = [], {}
    for k, edge in enumerate(graph["edges"]):
        name = "graph.edges[{}]".format(k)
        if not isinstance(edge, dict):
            raise ValueError("{}: {!r} is not a dict with {}".format(name, edge, ", ".join(EDGE_KEYS)))
        unknown = sorted(set(edge) - set(EDGE_KEYS))
        if unknown:
            raise ValueError("{}.{}: unknown key (allowed: {})".format(name, unknown[0], ", ".join(EDGE_KEYS)))
        missing = [key for key in EDGE_KEYS if key not in edge]
        if missing:
            raise ValueError("{}: missing {!r}".format(name, missing[0]))
        sender, receiver = _index(edge["from"], name + ".from", robots), _index(edge["to"], name + ".to", robots)
        if sender == receiver:
            raise ValueError("{}.to: {} is the sender too (no edge from a robot to itself)".format(name, receiver))
        if (sender, receiver) in seen:
            raise ValueError("{}: the edge {} -> {} is graph.edges[{}] already".format(
                name, sender, receiver, seen[(sender, receiver)]))
        seen[(sender, receiver)] = k
        weight = _positive(edge["weight"], name + ".weight")
        try:
            delay = float(edge["delay"])
        except (TypeError, ValueError):
            raise ValueError("{}.delay: {!r} is not a number [s]".format(name, edge["delay"]))
        if not (math.isfinite(delay) and delay >= 0.0):
            raise ValueError("{}.delay: {!r} must be a finite time >= 0 [s]".format(name, edge["delay"]))
        edges.append({"from": sender, "to": receiver, "weight": float("{:.6g}".format(weight)),
                      "delay": round(delay, TIME_DECIMALS)})
    return {"edges": edges, "anchor": anchor, "points": _round(points, LENGTH_DECIMALS)}


def _pair(value, name, unit, minimum=None):
    """``value`` as two finite floats (one per world axis); ValueError naming ``name`` (and the axis)."""
    if isinstance(value, (str, dict)) or not hasattr(value, "__len__"):
        raise ValueError("{}: {!r} is not two numbers [{}] (one per axis)".format(name, value, unit))
    if np.ndim(value) != 1 or len(value) != 2:
        raise ValueError("{}: shape {} is not two numbers [{}] (one per axis)".format(name, np.shape(value), unit))
    out = []
    for j, item in enumerate(value):
        try:
            number = float(item)
        except (TypeError, ValueError):
            raise ValueError("{}[{}]: {!r} is not a number [{}]".format(name, j, item, unit))
        if not math.isfinite(number):
            raise ValueError("{}[{}]: {!r} is not finite".format(name, j, number))
        if minimum is not None and number < minimum:
            raise ValueError("{}[{}]: {!r} must be >= {:g} [{}]".format(name, j, number, minimum, unit))
        out.append(number)
    return out


def _significant(values):
    return [float("{:.6g}".format(v)) for v in values]


def _environment(environment, count):
    """The ``environment`` key checked (module docstring); its force still whole, (count, 2), for the scale."""
    if not isinstance(environment, dict):
        raise ValueError("environment: {!r} is not a dict with {}".format(
            type(environment).__name__, ", ".join(ENVIRONMENT_KEYS)))
    unknown = sorted(set(environment) - set(ENVIRONMENT_KEYS))
    if unknown:
        raise ValueError("environment.{}: unknown key (allowed: {})".format(unknown[0], ", ".join(ENVIRONMENT_KEYS)))
    for key in ("origin", "stiffness", "damping", "force"):
        if key not in environment:
            raise ValueError("environment: missing {!r}".format(key))
    label = environment.get("label", "environment")
    if not isinstance(label, str) or not label.strip():
        raise ValueError("environment.label: {!r} is not a name (a non-empty string)".format(label))
    return {
        "origin": [round(v, LENGTH_DECIMALS) for v in _pair(environment["origin"], "environment.origin", "m")],
        "stiffness": _significant(_pair(environment["stiffness"], "environment.stiffness", "N/m", minimum=0.0)),
        "damping": _significant(_pair(environment["damping"], "environment.damping", "N s/m")),
        "offset": _significant(_pair(environment.get("offset", (0.0, 0.0)), "environment.offset", "N")),
        "force": _array(environment["force"], "environment.force", (2,), count),
        "label": label,
    }
