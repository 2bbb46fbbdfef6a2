"""A backend-neutral 3D scene: primitives, and per-frame poses of moving nodes.

A scene is a plain dict, so it can be serialised as it is::

    {"objects": [{"path": "base/body", "shape": "box", "size": [lx, ly, lz],
                  "origin": [x, y, z], "color": 0xRRGGBB, "opacity": 1.0}, ...,
                 {"path": "reference/path", "shape": "line", "points": [[x, y, z], ...], "color": ...}],
     "frames": {"t": [...], "poses": {"base": [[x, y, z, qw, qx, qy, qz], ...], ...}},
     "camera": {"target": [x, y, z], "position": [x, y, z]}}

World frame: z up, metres.  An object's ``origin`` places it in its parent
node (the path up to the last slash); frames move nodes.  Exporters turn this
into meshcat commands (:mod:`mmlab.viz.meshcat`) or other viewers' calls.
"""
from __future__ import annotations

import math

import numpy as np

MAX_FRAMES = 900  # enough for smooth playback, small enough for a page

BODY_COLOR = 0x4f6d7a
TRACK_COLOR = 0x2b2b2b
NOSE_COLOR = 0xe8a33d
REFERENCE_COLOR = 0xd1495b
PATH_COLOR = 0x00798c


def yaw_quaternion(theta):
    """Quaternions [w, x, y, z] of rotations by ``theta`` (rad) about z; theta (...,) -> (..., 4)."""
    theta = np.asarray(theta, dtype=float)
    zero = np.zeros_like(theta)
    return np.stack((np.cos(0.5 * theta), zero, zero, np.sin(0.5 * theta)), axis=-1)


def planar_frames(pose, height=0.0):
    """Node poses [x, y, z, qw, qx, qy, qz] for planar poses [x, y, theta]: (N, 3) -> (N, 7)."""
    pose = np.asarray(pose, dtype=float)
    z = np.full(pose.shape[:-1] + (1,), float(height))
    return np.concatenate((pose[..., :2], z, yaw_quaternion(pose[..., 2])), axis=-1)


def frame_indices(count, max_frames=MAX_FRAMES):
    """Indices of at most ``max_frames`` evenly strided samples out of ``count``, always keeping the last."""
    if count <= 0:
        return np.zeros(0, dtype=int)
    stride = max(1, int(math.ceil(count / float(max_frames))))
    indices = np.arange(0, count, stride)
    if indices[-1] != count - 1:
        indices = np.append(indices, count - 1)
    return indices


def tracked_base_objects(robot, node="base"):
    """Body, two tracks and a heading marker of the tracked base, in the base node's frame.

    The node frame is the axle midpoint on the ground, x forward, y left.
    Tracks: length ``appearance.track_length``, height 2 x wheel_radius, centred
    at y = +-track_width/2.  Body: between the tracks, raised by wheel_radius/2.
    """
    look = robot["appearance"]
    r = robot["wheel_radius"]
    w = robot["track_width"]
    belt = look["track_belt_width"]
    body_width = max(w - belt, 0.2 * w)
    body_bottom = 0.5 * r
    body_top = body_bottom + look["body_height"]
    nose = 0.06 * look["body_length"]
    return [
        {"path": node + "/body", "shape": "box",
         "size": [look["body_length"], body_width, look["body_height"]],
         "origin": [0.0, 0.0, body_bottom + 0.5 * look["body_height"]], "color": BODY_COLOR, "opacity": 1.0},
        {"path": node + "/track_left", "shape": "box", "size": [look["track_length"], belt, 2.0 * r],
         "origin": [0.0, 0.5 * w, r], "color": TRACK_COLOR, "opacity": 1.0},
        {"path": node + "/track_right", "shape": "box", "size": [look["track_length"], belt, 2.0 * r],
         "origin": [0.0, -0.5 * w, r], "color": TRACK_COLOR, "opacity": 1.0},
        {"path": node + "/nose", "shape": "box", "size": [nose, 0.5 * body_width, 0.01],
         "origin": [0.5 * look["body_length"] - 0.5 * nose, 0.0, body_top + 0.005],
         "color": NOSE_COLOR, "opacity": 1.0},
    ]


def reference_marker_objects(robot, node="reference_robot"):
    """A translucent outline of the base at the reference pose (the 'virtual robot' being tracked)."""
    look = robot["appearance"]
    return [{"path": node + "/ghost", "shape": "box",
             "size": [look["body_length"], robot["track_width"] + look["track_belt_width"], 0.02],
             "origin": [0.0, 0.0, 0.01], "color": REFERENCE_COLOR, "opacity": 0.35}]


def path_line(path, points, color, height=0.003):
    """A polyline through planar points (N, 2), drawn just above the ground."""
    points = np.asarray(points, dtype=float)
    z = np.full((len(points), 1), float(height))
    return {"path": path, "shape": "line", "points": np.round(np.hstack((points, z)), 5).tolist(),
            "color": color, "opacity": 1.0}


def base_tracking_scene(robot, trace, max_frames=MAX_FRAMES):
    """The scene of a base tracking run: the base, its reference 'ghost', both paths, and a camera."""
    series = trace.series
    pose = np.asarray(series["pose"])
    ref = np.asarray(series["reference_pose"])
    indices = frame_indices(len(series["t"]), max_frames)
    objects = tracked_base_objects(robot) + reference_marker_objects(robot) + [
        path_line("reference/path", ref[:, :2], REFERENCE_COLOR),
        path_line("robot_path", pose[:, :2], PATH_COLOR, height=0.005),
    ]
    frames = {
        "t": np.round(np.asarray(series["t"])[indices], 6).tolist(),
        "poses": {
            "base": np.round(planar_frames(pose[indices]), 6).tolist(),
            "reference_robot": np.round(planar_frames(ref[indices]), 6).tolist(),
        },
    }
    everything = np.vstack((pose[:, :2], ref[:, :2])) if len(pose) else np.zeros((1, 2))
    low, high = everything.min(axis=0), everything.max(axis=0)
    centre = 0.5 * (low + high)
    span = max(float(np.max(high - low)), 1.0)
    camera = {"target": [float(centre[0]), float(centre[1]), 0.0],
              "position": [float(centre[0]) - 0.45 * span, float(centre[1]) - 0.75 * span, 0.75 * span]}
    return {"objects": objects, "frames": frames, "camera": camera}
