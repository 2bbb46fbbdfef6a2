"""A :mod:`mmlab.viz.scene` scene as calls of viser's scene API, for the local viewer (:mod:`mmlab.viewer`).

The same backend-neutral scene the pages draw with meshcat (:mod:`mmlab.viz.meshcat`) becomes a list of
``(method, keyword arguments)`` pairs of viser's ``server.scene`` (``add_frame``, ``add_box``,
``add_icosphere``, ``add_line_segments``), with plain numbers only, so that this module needs no viser
and a test can read what the viewer will draw.  Every node lives under ``root``: a scene object's parent
(the path up to its last slash) becomes an invisible frame, and the nodes the scene's frames move are
among them; :func:`node_pose` gives a moving node's pose at one frame of the run.

>>> scene = {"objects": [{"path": "base/body", "shape": "box", "size": [0.5, 0.4, 0.1],
...                       "origin": [0.0, 0.0, 0.05], "color": 0x4f6d7a}],
...          "frames": {"t": [0.0, 1.0], "poses": {"base": [[0, 0, 0, 1, 0, 0, 0], [1, 0, 0, 1, 0, 0, 0]]}},
...          "camera": {"target": [0, 0, 0], "position": [2, -2, 1.5]}}
>>> [(method, kwargs["name"]) for method, kwargs in viser_calls(scene)]
[('add_frame', '/mmlab/base'), ('add_box', '/mmlab/base/body')]
>>> viser_calls(scene)[1][1]["color"], viser_calls(scene)[1][1]["dimensions"]
((79, 109, 122), (0.5, 0.4, 0.1))
>>> node_pose(scene, "base", 1)
((1.0, 0.0, 0.0), (1.0, 0.0, 0.0, 0.0))
"""
from __future__ import annotations

import numpy as np

from .scene import matrix_to_quaternion

ROOT = "/mmlab"


def rgb(color):
    """An 0xRRGGBB integer as viser's (r, g, b) tuple of 0-255 integers."""
    color = int(color)
    return ((color >> 16) & 0xFF, (color >> 8) & 0xFF, color & 0xFF)


def _placement(obj):
    """(position, wxyz) of an object in its parent node: its column-major ``matrix``, or its ``origin``."""
    if "matrix" in obj:
        matrix = np.asarray([float(v) for v in obj["matrix"]]).reshape(4, 4).T  # column-major rows
        wxyz = matrix_to_quaternion(matrix[:3, :3])
        return tuple(float(v) for v in matrix[:3, 3]), tuple(float(v) for v in wxyz)
    origin = obj.get("origin", [0.0, 0.0, 0.0])
    return tuple(float(v) for v in origin), (1.0, 0.0, 0.0, 0.0)


def _parents(path):
    """Every ancestor node of a scene path, outermost first: "a/b/c" -> ["a", "a/b"]."""
    parts = path.split("/")[:-1]
    return ["/".join(parts[:k + 1]) for k in range(len(parts))]


def viser_calls(scene, root=ROOT):
    """The viser calls that draw ``scene``: [(method, kwargs)], frames (parents first) before the objects.

    A moving node starts at its first frame's pose; an object keeps its placement in its node.  Colours become
    (r, g, b); an opacity below 1 is passed on; a line of N points becomes N - 1 segments.  ValueError for a
    shape the scene format does not have.
    """
    poses = scene["frames"]["poses"]
    nodes = []
    for name in list(poses) + [p for obj in scene["objects"] for p in _parents(obj["path"])]:
        for node in _parents(name + "/x"):
            if node not in nodes:
                nodes.append(node)
    nodes.sort(key=lambda node: node.count("/"))
    calls = []
    for node in nodes:
        position, wxyz = node_pose(scene, node, 0) if node in poses and len(poses[node]) else (
            (0.0, 0.0, 0.0), (1.0, 0.0, 0.0, 0.0))
        calls.append(("add_frame", {"name": root + "/" + node, "show_axes": False, "position": position,
                                    "wxyz": wxyz}))
    for obj in scene["objects"]:
        name = root + "/" + obj["path"]
        common = {"name": name, "color": rgb(obj["color"])}
        opacity = float(obj.get("opacity", 1.0))
        if obj["shape"] in ("box", "sphere") and opacity < 1.0:
            common["opacity"] = opacity
        if obj["shape"] == "box":
            position, wxyz = _placement(obj)
            calls.append(("add_box", dict(common, dimensions=tuple(float(v) for v in obj["size"]),
                                          position=position, wxyz=wxyz)))
        elif obj["shape"] == "sphere":
            position, wxyz = _placement(obj)
            calls.append(("add_icosphere", dict(common, radius=float(obj["radius"]), position=position,
                                                wxyz=wxyz)))
        elif obj["shape"] == "line":
            points = np.asarray(obj["points"], dtype=float).reshape(-1, 3)
            if len(points) < 2:
                continue  # a line of one point draws nothing
            segments = np.stack((points[:-1], points[1:]), axis=1)
            calls.append(("add_line_segments", {"name": name, "points": segments.tolist(), "colors": common["color"],
                                                "thickness": 3.0, "thickness_units": "screen"}))
        else:
            raise ValueError("scene object {}: unknown shape {!r}".format(obj["path"], obj["shape"]))
    return calls


def node_pose(scene, node, index):
    """A moving node's (position, wxyz) at frame ``index`` of the run (rows are [x, y, z, qw, qx, qy, qz])."""
    row = scene["frames"]["poses"][node][index]
    return tuple(float(v) for v in row[:3]), tuple(float(v) for v in row[3:7])


def camera(scene):
    """The scene's camera as viser's (position, look_at) tuples, metres."""
    return (tuple(float(v) for v in scene["camera"]["position"]),
            tuple(float(v) for v in scene["camera"]["target"]))
