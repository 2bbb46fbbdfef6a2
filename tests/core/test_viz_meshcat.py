"""The meshcat export's entries for the page's 3D view (issue 15): ``describe`` names the nodes the view's text
alternative reads out, and the hand it names is the model's end effector; ``view`` is the scene's own camera.

The hand is checked against the model's forward kinematics (eq. 4.26 for the mobile manipulator, the planar
robot's end-effector pose), through a quaternion rotation written here, not the scene's code.
"""
from __future__ import annotations

import doctest

import numpy as np

from mmlab.model import kinematics, planar_manipulator as planar
from mmlab.params import planar_preset, preset
from mmlab.viz import meshcat as meshcat_export
from mmlab.viz.meshcat import scene_to_meshcat
from mmlab.viz.scene import base_drive_scene, mobile_manipulator_scene, planar_pair_scene


def _apply(row, offset):
    """A node pose row [x, y, z, qw, qx, qy, qz] applied to a point of the node's frame (rotation matrix form)."""
    x, y, z, w, a, b, c = row
    rotation = np.array([
        [1 - 2 * (b * b + c * c), 2 * (a * b - w * c), 2 * (a * c + w * b)],
        [2 * (a * b + w * c), 1 - 2 * (a * a + c * c), 2 * (b * c - w * a)],
        [2 * (a * c - w * b), 2 * (b * c + w * a), 1 - 2 * (a * a + b * b)]])
    return np.array([x, y, z]) + rotation.dot(offset)


def test_doctests():
    assert doctest.testmod(meshcat_export).failed == 0


def test_mobile_manipulator_hand_is_the_end_effector():
    params = preset("thesis")
    times = np.linspace(0.0, 2.0, 41)
    q = np.column_stack((0.5 * times, 0.2 * np.sin(times), 0.3 * times, 0.4 * np.cos(times), 0.3 + 0.1 * times,
                         -0.5 + 0.2 * np.sin(2 * times)))
    out = scene_to_meshcat(mobile_manipulator_scene(params, times, q))
    describe = out["describe"]
    assert describe["follow"] == "/meshcat/base" and describe["payload"] is None and describe["reference"] is None
    [robot] = describe["robots"]
    assert robot["name"] == "" and robot["base"] == "/meshcat/base"
    rows = out["frames"]["paths"][robot["hand"]["node"]]
    hands = np.array([_apply(row, robot["hand"]["offset"]) for row in rows])
    # the frames are rounded to 1e-6 m (mmlab.viz.scene); the hand agrees with eq. 4.26 to that
    assert np.max(np.abs(hands - kinematics.ee_position(q, params))) < 1e-5
    base = np.array(out["frames"]["paths"][robot["base"]])
    assert np.max(np.abs(base[:, :2] - q[:, :2])) < 1e-5
    assert "camera" not in out, "the page aims the camera itself (the commands left the orbit target at the origin)"
    assert out["view"] == {"target": [float(v) for v in out["view"]["target"]],
                           "position": [float(v) for v in out["view"]["position"]]}


def test_planar_pair_hands_are_the_grippers_and_follow_is_the_beam():
    params = planar_preset()
    times = np.linspace(0.0, 1.0, 11)
    q0 = np.column_stack((times, 0.1 * times, 0.2 * times, 0.5 + 0.0 * times, -0.3 + 0.1 * times))
    q1 = q0 + np.array([1.5, 0.0, np.pi, 0.0, 0.0])
    beam = np.column_stack((times + 0.75, 0.05 * times, 0.1 * times))
    out = scene_to_meshcat(planar_pair_scene(params, times, [q0, q1], beam, 1.0, 0.05))
    describe = out["describe"]
    assert [r["name"] for r in describe["robots"]] == ["leader", "follower"]
    assert describe["follow"] == describe["payload"] == "/meshcat/beam"
    for robot, q in zip(describe["robots"], (q0, q1)):
        rows = out["frames"]["paths"][robot["hand"]["node"]]
        hands = np.array([_apply(row, robot["hand"]["offset"]) for row in rows])
        assert np.max(np.abs(hands[:, :2] - planar.ee_pose(q, params)[:, :2])) < 1e-5


def test_team_names_match_the_top_down_view_and_a_base_alone_has_no_hand():
    params = planar_preset()
    times = np.linspace(0.0, 1.0, 5)
    qs = [np.column_stack((times + k, 0.0 * times, 0.0 * times, 0.0 * times, 0.0 * times)) for k in range(3)]
    beam = np.column_stack((times, 0.0 * times, 0.0 * times))
    scene = planar_pair_scene(params, times, qs, beam, 1.0, 1.0, names=["robot{}".format(k) for k in range(3)])
    assert [r["name"] for r in scene_to_meshcat(scene)["describe"]["robots"]] == ["robot 0", "robot 1", "robot 2"]

    class Trace:
        series = {"t": list(times), "pose": np.column_stack((times, times, 0.0 * times)).tolist()}

    robot = {"wheel_radius": 0.1, "track_width": 0.4,
             "appearance": {"body_length": 0.5, "body_height": 0.12, "track_belt_width": 0.06, "track_length": 0.5}}
    describe = scene_to_meshcat(base_drive_scene(robot, Trace()))["describe"]
    assert describe["robots"] == [{"name": "", "base": "/meshcat/base", "hand": None}]
    assert describe["follow"] == "/meshcat/base"
