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


# Drawing dimensions for robots whose scenario gives none (the mobile manipulator kinds).
# Drawing only: no physics depends on them.  source: assumed (the thesis gives no drawings' sizes).
DEFAULT_APPEARANCE = {"body_length": 0.5, "body_height": 0.12, "track_belt_width": 0.06, "track_length": 0.5,
                      "link_width": 0.035, "pedestal_width": 0.08}
ARM_COLOR = 0xc8553d
JOINT_COLOR = 0x2f2f2f
PEDESTAL_COLOR = 0x6b7f88
EE_PATH_COLOR = 0x8f2d56


def tracked_base_objects(robot, node="base"):
    """Body, two tracks and a heading marker of the tracked base, in the base node's frame.

    ``robot`` holds ``wheel_radius``, ``track_width`` and ``appearance`` (drawing sizes).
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


def base_drive_scene(robot, trace, max_frames=MAX_FRAMES):
    """The scene of an open-loop drive: the base and its path, no reference, and a camera on the path."""
    series = trace.series
    pose = np.asarray(series["pose"])
    indices = frame_indices(len(series["t"]), max_frames)
    objects = tracked_base_objects(robot) + [path_line("robot_path", pose[:, :2], PATH_COLOR, height=0.005)]
    frames = {"t": np.round(np.asarray(series["t"])[indices], 6).tolist(),
              "poses": {"base": np.round(planar_frames(pose[indices]), 6).tolist()}}
    low, high = pose[:, :2].min(axis=0), pose[:, :2].max(axis=0)
    centre = 0.5 * (low + high)
    span = max(float(np.max(high - low)), 1.0)
    camera = {"target": [float(centre[0]), float(centre[1]), 0.0],
              "position": [float(centre[0]) - 0.45 * span, float(centre[1]) - 0.75 * span, 0.75 * span]}
    return {"objects": objects, "frames": frames, "camera": camera}


def matrix_to_quaternion(rotation):
    """Unit quaternions [w, x, y, z] of rotation matrices (..., 3, 3) -> (..., 4) (Shepperd's method)."""
    r = np.asarray(rotation, dtype=float)
    trace = r[..., 0, 0] + r[..., 1, 1] + r[..., 2, 2]
    candidates = np.stack((trace, r[..., 0, 0], r[..., 1, 1], r[..., 2, 2]), axis=-1)
    pick = np.argmax(candidates, axis=-1)
    out = np.empty(r.shape[:-2] + (4,))
    w_big = np.sqrt(np.maximum(1.0 + trace, 0.0)) * 0.5
    x_big = np.sqrt(np.maximum(1.0 + r[..., 0, 0] - r[..., 1, 1] - r[..., 2, 2], 0.0)) * 0.5
    y_big = np.sqrt(np.maximum(1.0 - r[..., 0, 0] + r[..., 1, 1] - r[..., 2, 2], 0.0)) * 0.5
    z_big = np.sqrt(np.maximum(1.0 - r[..., 0, 0] - r[..., 1, 1] + r[..., 2, 2], 0.0)) * 0.5
    with np.errstate(divide="ignore", invalid="ignore"):
        options = (
            (w_big, (r[..., 2, 1] - r[..., 1, 2]) / (4 * w_big), (r[..., 0, 2] - r[..., 2, 0]) / (4 * w_big),
             (r[..., 1, 0] - r[..., 0, 1]) / (4 * w_big)),
            ((r[..., 2, 1] - r[..., 1, 2]) / (4 * x_big), x_big, (r[..., 0, 1] + r[..., 1, 0]) / (4 * x_big),
             (r[..., 0, 2] + r[..., 2, 0]) / (4 * x_big)),
            ((r[..., 0, 2] - r[..., 2, 0]) / (4 * y_big), (r[..., 0, 1] + r[..., 1, 0]) / (4 * y_big), y_big,
             (r[..., 1, 2] + r[..., 2, 1]) / (4 * y_big)),
            ((r[..., 1, 0] - r[..., 0, 1]) / (4 * z_big), (r[..., 0, 2] + r[..., 2, 0]) / (4 * z_big),
             (r[..., 1, 2] + r[..., 2, 1]) / (4 * z_big), z_big),
        )
    for k, option in enumerate(options):
        chosen = pick == k
        for j in range(4):
            out[..., j] = np.where(chosen, option[j], out[..., j]) if k else np.where(chosen, option[j], 0.0)
    return out


def frames_to_poses(frames):
    """Node poses [x, y, z, qw, qx, qy, qz] of homogeneous transforms (..., 4, 4) -> (..., 7)."""
    frames = np.asarray(frames, dtype=float)
    return np.concatenate((frames[..., :3, 3], matrix_to_quaternion(frames[..., :3, :3])), axis=-1)


def mobile_manipulator_objects(params, look=None):
    """The base, the pedestal to the arm base, three links, joints and an end-effector triad.

    Nodes: ``base`` (axle midpoint), ``link1`` .. ``link3`` (DH frames 1-3, whose
    origins are the links' far ends: the waist top, the elbow, the end effector).
    """
    look = dict(DEFAULT_APPEARANCE, **(look or {}))
    width = look["link_width"]
    d, h = params.arm_offset, params.platform_height
    robot = {"wheel_radius": params.wheel_radius, "track_width": params.track_width, "appearance": look}
    body_top = 0.5 * params.wheel_radius + look["body_height"]
    pedestal = max(h - body_top, 0.01)
    objects = tracked_base_objects(robot) + [
        {"path": "base/pedestal", "shape": "box", "size": [look["pedestal_width"], look["pedestal_width"], pedestal],
         "origin": [d, 0.0, body_top + 0.5 * pedestal], "color": PEDESTAL_COLOR, "opacity": 1.0},
        # link 1 runs down frame 1's -y axis (frame 1's y is the waist axis), link 2 and 3 along their -x
        {"path": "link1/body", "shape": "box", "size": [width, max(params.l1, 0.005), width],
         "origin": [0.0, -0.5 * params.l1, 0.0], "color": ARM_COLOR, "opacity": 1.0},
        {"path": "link2/body", "shape": "box", "size": [params.l2, width, width],
         "origin": [-0.5 * params.l2, 0.0, 0.0], "color": ARM_COLOR, "opacity": 1.0},
        {"path": "link3/body", "shape": "box", "size": [params.l3, 0.8 * width, 0.8 * width],
         "origin": [-0.5 * params.l3, 0.0, 0.0], "color": ARM_COLOR, "opacity": 1.0},
    ]
    for node in ("link1", "link2"):
        objects.append({"path": node + "/joint", "shape": "sphere", "radius": 0.75 * width, "origin": [0.0, 0.0, 0.0],
                        "color": JOINT_COLOR, "opacity": 1.0})
    triad = 0.06
    for axis, color in ((0, 0xd62728), (1, 0x2ca02c), (2, 0x1f77b4)):
        size = [0.006, 0.006, 0.006]
        size[axis] = triad
        origin = [0.0, 0.0, 0.0]
        origin[axis] = 0.5 * triad
        objects.append({"path": "link3/axis{}".format("xyz"[axis]), "shape": "box", "size": size, "origin": origin,
                        "color": color, "opacity": 1.0})
    return objects


def mobile_manipulator_poses(frames):
    """Per-node poses from world_frames (..., 5, 4, 4): base, link1, link2, link3."""
    return {"base": frames_to_poses(frames[..., 0, :, :]), "link1": frames_to_poses(frames[..., 2, :, :]),
            "link2": frames_to_poses(frames[..., 3, :, :]), "link3": frames_to_poses(frames[..., 4, :, :])}


def ellipsoid_object(path, centre, axes, color=0x30638e, opacity=0.3):
    """An ellipsoid with semi-axes given as the columns of ``axes`` (3x3: directions times lengths) at ``centre``."""
    matrix = np.eye(4)
    matrix[:3, :3] = np.asarray(axes, dtype=float)
    matrix[:3, 3] = centre
    return {"path": path, "shape": "sphere", "radius": 1.0, "matrix": matrix.T.reshape(-1).tolist(),
            "color": color, "opacity": opacity}


def camera_around(points, distance=1.0):
    """A camera looking at the middle of ``points`` (N, 3) from the front left, far enough to see them all."""
    points = np.asarray(points, dtype=float).reshape(-1, 3)
    low, high = points.min(axis=0), points.max(axis=0)
    centre = 0.5 * (low + high)
    span = max(float(np.max(high - low)), 0.5) * distance
    return {"target": [float(v) for v in centre],
            "position": [float(centre[0]) + 0.7 * span, float(centre[1]) - 1.0 * span, float(centre[2]) + 0.55 * span]}


def mobile_manipulator_scene(params, times, q, extra_objects=(), max_frames=MAX_FRAMES):
    """The robot animated through configurations q (N, 6) at ``times`` (N,), with extra static objects."""
    from ..model.kinematics import world_frames

    q = np.asarray(q, dtype=float)
    indices = frame_indices(len(q), max_frames)
    frames = world_frames(q[indices], params)
    poses = mobile_manipulator_poses(frames)
    visible = np.concatenate((frames[:, 0, :3, 3], frames[:, 4, :3, 3], frames[:, 0, :3, 3] * [1, 1, 0]))
    return {
        "objects": mobile_manipulator_objects(params) + list(extra_objects),
        "frames": {"t": np.round(np.asarray(times, dtype=float)[indices], 6).tolist(),
                   "poses": {node: np.round(rows, 6).tolist() for node, rows in poses.items()}},
        "camera": camera_around(visible, 1.7),
    }
