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
    """Indices of at most ``max_frames`` evenly strided samples out of ``count``, always keeping the last.

    The stride ceil((count - 1) / (max_frames - 1)) leaves room for the last sample (a stride of
    ceil(count / max_frames) could give max_frames strided samples and then append the last one).
    """
    if count <= 0:
        return np.zeros(0, dtype=int)
    if max_frames < 2:
        return np.array([count - 1])
    stride = max(1, int(math.ceil((count - 1) / float(max_frames - 1))))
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


# --- Two planar mobile manipulators holding one beam (lab issue 12) ---------------------------------------------
#
# The planar robot's arm turns about vertical axes, so its links lie in one horizontal plane.  The 3D view draws
# that plane at PLANAR_ARM_HEIGHT above the ground: a drawing choice (the planar model has no heights), high
# enough to clear the base's body, and the beam, held by the end effectors, at the same height.

# robots 0 to 5: leader blue, follower orange, then four more for a team; the top-down view's too, which says why
# these (mmlab.viz.topdown.ROBOT_COLORS)
PAIR_ROBOT_COLORS = (0x1f6fb4, 0xc8641a, 0x009e73, 0xca77a5, 0xaa1100, 0x882255)
PAIR_BEAM_COLOR = 0x7a6a55
PLANAR_ARM_HEIGHT = 0.25  # m, drawing only (see above)
PLANAR_LINK_WIDTH = 0.03  # m, drawing only: the links' square cross-section
BEAM_THICKNESS = 0.03  # m, drawing only: the beam's height (its length and width are the run's)


def _darker(color, factor=0.7):
    return sum(int(((color >> shift) & 0xff) * factor) << shift for shift in (16, 8, 0))


def planar_robot_objects(params, node, color, look=None):
    """One planar mobile manipulator's base (body, two tracks, heading marker), pedestal and two links.

    Nodes: ``node + "_base"`` (axle midpoint on the ground, x the heading), ``node + "_link_a"`` (at joint 1,
    x along link a) and ``node + "_link_b"`` (at joint 2, x along link b), both at PLANAR_ARM_HEIGHT.
    """
    look = dict(DEFAULT_APPEARANCE, **(look or {}))
    robot = {"wheel_radius": params.wheel_radius, "track_width": params.track_width, "appearance": look}
    base = node + "_base"
    objects = tracked_base_objects(robot, node=base)
    objects[0] = dict(objects[0], color=color)  # the body: the robot's colour
    body_top = 0.5 * params.wheel_radius + look["body_height"]
    pedestal = max(PLANAR_ARM_HEIGHT - body_top, 0.01)
    link_color = _darker(color)
    objects += [
        {"path": base + "/pedestal", "shape": "box", "size": [look["pedestal_width"], look["pedestal_width"], pedestal],
         "origin": [params.arm_offset, 0.0, body_top + 0.5 * pedestal], "color": PEDESTAL_COLOR, "opacity": 1.0},
        {"path": node + "_link_a/body", "shape": "box", "size": [params.l_a, PLANAR_LINK_WIDTH, PLANAR_LINK_WIDTH],
         "origin": [0.5 * params.l_a, 0.0, 0.0], "color": link_color, "opacity": 1.0},
        {"path": node + "_link_a/joint", "shape": "sphere", "radius": 0.8 * PLANAR_LINK_WIDTH,
         "origin": [0.0, 0.0, 0.0], "color": JOINT_COLOR, "opacity": 1.0},
        {"path": node + "_link_b/body", "shape": "box", "size": [params.l_b, PLANAR_LINK_WIDTH, PLANAR_LINK_WIDTH],
         "origin": [0.5 * params.l_b, 0.0, 0.0], "color": link_color, "opacity": 1.0},
        {"path": node + "_link_b/joint", "shape": "sphere", "radius": 0.8 * PLANAR_LINK_WIDTH,
         "origin": [0.0, 0.0, 0.0], "color": JOINT_COLOR, "opacity": 1.0},
        {"path": node + "_link_b/gripper", "shape": "sphere", "radius": 0.6 * PLANAR_LINK_WIDTH,
         "origin": [params.l_b, 0.0, 0.0], "color": color, "opacity": 1.0},
    ]
    return objects


def planar_pair_scene(params, t, robots_q, beam_pose, beam_length, beam_width, extras=(), max_frames=MAX_FRAMES,
                      names=None):
    """The 3D scene of planar mobile manipulators holding one beam, animated over ``t`` (N,) [s].

    ``params`` a :class:`mmlab.params.PlanarParams` (one for all, or a list, one per robot); ``robots_q`` a list
    of (N, 5) planar q = [x, y, theta, q1, q2]; ``beam_pose`` (N, 3) [x_o, y_o, phi_o]; ``beam_length``,
    ``beam_width`` [m]; ``extras`` further static objects (paths, markers).  Nodes ``<name>_base``,
    ``<name>_link_a``, ``<name>_link_b`` per robot (``names`` default "leader", "follower", then "robot2", ...)
    and ``beam``.  The arm points come from :func:`mmlab.model.planar_manipulator.arm_points`.
    """
    from ..model.planar_manipulator import arm_points

    times = np.asarray(t, dtype=float)
    count = len(times)
    robots_q = [np.asarray(q, dtype=float) for q in robots_q]
    if not robots_q:
        raise ValueError("robots_q: at least one robot is needed")
    per_robot = list(params) if isinstance(params, (list, tuple)) and not hasattr(params, "l_a") else \
        [params] * len(robots_q)
    if len(per_robot) != len(robots_q):
        raise ValueError("params: {} parameter sets for {} robots".format(len(per_robot), len(robots_q)))
    if names is None:
        names = ["leader", "follower"] + ["robot{}".format(k) for k in range(2, len(robots_q))]
    for k, q in enumerate(robots_q):
        if q.shape != (count, 5):
            raise ValueError("robots_q[{}]: shape {} does not match the {} samples of t (expected ({}, 5))".format(
                k, q.shape, count, count))
    beam_pose = np.asarray(beam_pose, dtype=float)
    if beam_pose.shape != (count, 3):
        raise ValueError("beam_pose: shape {} does not match the {} samples of t".format(beam_pose.shape, count))
    indices = frame_indices(count, max_frames)
    objects, poses, visible = [], {}, [beam_pose[:, :2]]
    for k, (q, p) in enumerate(zip(robots_q, per_robot)):
        node = names[k]
        objects += planar_robot_objects(p, node, PAIR_ROBOT_COLORS[k % len(PAIR_ROBOT_COLORS)])
        qs = q[indices]
        points = arm_points(qs, p)
        poses[node + "_base"] = planar_frames(qs[:, :3])
        poses[node + "_link_a"] = planar_frames(np.column_stack((points[:, 0], qs[:, 2] + qs[:, 3])),
                                                PLANAR_ARM_HEIGHT)
        poses[node + "_link_b"] = planar_frames(np.column_stack((points[:, 1], qs[:, 2] + qs[:, 3] + qs[:, 4])),
                                                PLANAR_ARM_HEIGHT)
        visible.append(q[:, :2])
    objects.append({"path": "beam/body", "shape": "box", "size": [float(beam_length), float(beam_width), BEAM_THICKNESS],
                    "origin": [0.0, 0.0, 0.0], "color": PAIR_BEAM_COLOR, "opacity": 1.0})
    poses["beam"] = planar_frames(beam_pose[indices], PLANAR_ARM_HEIGHT)
    flat = np.vstack(visible)
    points3 = np.column_stack((flat, np.zeros(len(flat))))
    points3 = np.vstack((points3, [[float(flat[:, 0].mean()), float(flat[:, 1].mean()), PLANAR_ARM_HEIGHT]]))
    return {
        "objects": objects + list(extras),
        "frames": {"t": np.round(times[indices], 6).tolist(),
                   "poses": {node: np.round(rows, 6).tolist() for node, rows in poses.items()}},
        "camera": camera_around(points3, 0.75),
    }
