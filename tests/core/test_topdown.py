"""The top-down view spec (mmlab.viz.topdown) and the two-robot 3D scene (mmlab.viz.scene.planar_pair_scene),
checked on a real run of the lab engine (two robots holding the beam, a small torque schedule over 1 s)."""
import json
import math

import numpy as np
import pytest

from mmlab.model import planar_manipulator as planar
from mmlab.params import planar_preset
from mmlab.sim import pair_lab_engine
from mmlab.viz import scene as scene_module
from mmlab.viz.meshcat import scene_to_meshcat
from mmlab.viz.scene import frame_indices, planar_pair_scene
from mmlab.viz.topdown import ARROW_LENGTH, FOLLOWER_COLOR, LEADER_COLOR, topdown_view

PARAMS = planar_preset()
# a small torque schedule (N m): both bases pushed forward, the arms' joints nudged, held over the run
TORQUES = np.array([[0.5, 0.5, 0.2, -0.1], [0.5, 0.5, -0.1, 0.05]])
DURATION = 1.0


@pytest.fixture(scope="module")
def run():
    out = pair_lab_engine.run(TORQUES, DURATION)
    out["wrench_world"][0] = 0.0  # the reading before any step (NaN from the engine): 0 at rest, as in a Trace
    return out


def inputs(run, **changes):
    """The arguments of topdown_view for ``run``; ``changes`` replace some."""
    robots = [{"name": who, "color": color, "q": run["q"][:, k], "params": PARAMS}
              for k, (who, color) in enumerate((("leader", LEADER_COLOR), ("follower", FOLLOWER_COLOR)))]
    ee = [planar.ee_pose(run["q"][:, k], PARAMS) for k in range(2)]
    args = {
        "title": "Seen from above", "caption": "Two robots and a beam", "t": run["t"], "robots": robots,
        "beam": {"pose": run["beam"], "length": 1.0, "width": 0.05},
        "arrows": [{"name": "beam on the {}'s wrist".format(who), "color": "#000000", "unit": "N", "at": ee[k][:, :2],
                    "vector": run["wrench_world"][:, k, :2], "moment": run["wrench_world"][:, k, 2], "scale": None}
                   for k, who in enumerate(("leader", "follower"))],
        "trails": [{"name": "beam centre", "color": "#7a6a55", "dash": [2, 3], "points": run["beam"][:, :2]}],
        "ghosts": [{"name": "a second beam", "color": "#555555", "pose": run["beam"] + [0.01, 0.0, 0.0]}],
        "snapshots": [0.0, 0.5, 1.0],
    }
    args.update(changes)
    return args


def plain(value):
    """Whether ``value`` holds only JSON's own types (dict, list, str, float, int, bool, None)."""
    if isinstance(value, dict):
        return all(isinstance(k, str) and plain(v) for k, v in value.items())
    if isinstance(value, list):
        return all(plain(v) for v in value)
    return value is None or type(value) in (str, float, int, bool)


def test_the_run_moves(run):
    """The run the tests draw is a real one: the beam travels, the arms turn, the grasps carry force."""
    assert len(run["t"]) == 201
    assert np.hypot(*(run["beam"][-1, :2] - run["beam"][0, :2])) > 0.05
    assert np.abs(run["q"][-1, :, 3:] - run["q"][0, :, 3:]).max() > 0.05
    assert np.abs(run["wrench_world"][1:, :, :2]).max() > 0.1


def test_spec_is_json_ready_and_sampled(run):
    spec = topdown_view(**inputs(run), max_frames=50)
    assert plain(spec), "the spec holds only plain JSON types"
    json.dumps(spec)
    pick = frame_indices(len(run["t"]), 50)
    assert len(spec["t"]) == len(pick) <= 50
    assert spec["t"][-1] == pytest.approx(run["t"][-1]), "the last sample is always a frame"
    for key in ("pose", "arm"):
        assert all(len(r[key]) == len(pick) for r in spec["robots"])
    assert len(spec["beam"]["pose"]) == len(spec["arrows"][0]["at"]) == len(spec["trails"][0]["points"]) == len(pick)
    assert spec["type"] == "topdown" and spec["snapshots"] == [0.0, 0.5, 1.0]
    assert spec["robots"][0]["track_width"] == PARAMS.track_width and spec["robots"][0]["arm_offset"] == PARAMS.arm_offset


@pytest.mark.parametrize("max_frames", [2, 7, 50, 200, 201, 3001])
def test_frame_sampling_keeps_the_last_sample_and_at_most_max_frames(run, max_frames):
    spec = topdown_view(**inputs(run), max_frames=max_frames)
    count = len(run["t"])
    assert 2 <= len(spec["t"]) <= min(max_frames, count)
    assert spec["t"][0] == 0.0 and spec["t"][-1] == pytest.approx(DURATION)
    strides = np.diff(spec["t"][:-1])
    assert strides.size == 0 or np.ptp(strides) < 1e-9, "evenly sampled (but for the last frame)"


def test_arm_points_are_the_models_at_the_sampled_frames(run):
    spec = topdown_view(**inputs(run), max_frames=40)
    pick = frame_indices(len(run["t"]), 40)
    for k, robot in enumerate(spec["robots"]):
        expected = planar.arm_points(run["q"][pick, k], PARAMS)
        assert np.abs(np.array(robot["arm"]) - expected).max() <= 0.5e-4 + 1e-12
        assert np.abs(np.array(robot["pose"]) - run["q"][pick, k, :3]).max() <= 0.5e-4 + 1e-12
        # and the end effector is the model's, where the beam is held
        tip = np.array(robot["arm"])[:, 2]
        assert np.abs(tip - planar.ee_pose(run["q"][pick, k], PARAMS)[:, :2]).max() <= 0.5e-4 + 1e-12


def test_beam_pose_at_a_frame_is_the_inputs(run):
    spec = topdown_view(**inputs(run), max_frames=40)
    pick = frame_indices(len(run["t"]), 40)
    for frame in (0, 17, len(pick) - 1):
        assert spec["t"][frame] == pytest.approx(run["t"][pick[frame]])
        assert np.abs(np.array(spec["beam"]["pose"][frame]) - run["beam"][pick[frame]]).max() <= 0.5e-4 + 1e-12
    assert spec["beam"]["length"] == 1.0 and spec["beam"]["width"] == 0.05


def test_arrows_share_a_scale_that_draws_the_largest_force_of_the_run_arrow_length_long(run):
    spec = topdown_view(**inputs(run), max_frames=20)
    forces = np.hypot(run["wrench_world"][:, :, 0], run["wrench_world"][:, :, 1])
    scales = {a["scale"] for a in spec["arrows"]}
    assert len(scales) == 1, "arrows of one unit without a given scale share one scale"
    assert scales.pop() * forces.max() == pytest.approx(ARROW_LENGTH, rel=1e-5)
    pick = frame_indices(len(run["t"]), 20)
    arrow = spec["arrows"][1]
    assert np.abs(np.array(arrow["vector"]) - run["wrench_world"][pick, 1, :2]).max() <= 0.5e-3 + 1e-12
    assert np.abs(np.array(arrow["moment"]) - run["wrench_world"][pick, 1, 2]).max() <= 0.5e-3 + 1e-12
    given = inputs(run)
    given["arrows"][0]["scale"] = 0.05
    spec = topdown_view(**given)
    assert spec["arrows"][0]["scale"] == 0.05
    assert spec["arrows"][1]["scale"] * forces[:, 1].max() == pytest.approx(ARROW_LENGTH, rel=1e-5)


def _replaced(run, path, value):
    args = inputs(run)
    target = args
    for key in path[:-1]:
        target = target[key]
    target[path[-1]] = value
    return args


@pytest.mark.parametrize("path, bad, named", [
    (("robots", 1, "q"), lambda r: r["q"][:-1, 1], "robots[1].q"),
    (("robots", 0, "q"), lambda r: r["q"][:, 0, :3], "robots[0].q"),
    (("beam", "pose"), lambda r: r["beam"][:, :2], "beam.pose"),
    (("beam", "length"), lambda r: 0.0, "beam.length"),
    (("arrows", 0, "vector"), lambda r: np.where(np.arange(201)[:, None] == 7, np.nan, r["wrench_world"][:, 0, :2]),
     "arrows[0].vector"),
    (("arrows", 1, "moment"), lambda r: r["wrench_world"][:-3, 1, 2], "arrows[1].moment"),
    (("arrows", 1, "at"), lambda r: np.full((201, 2), np.inf), "arrows[1].at"),
    (("arrows", 0, "scale"), lambda r: -1.0, "arrows[0].scale"),
    (("trails", 0, "points"), lambda r: r["beam"][::2, :2], "trails[0].points"),
    (("ghosts", 0, "pose"), lambda r: r["beam"][:10], "ghosts[0].pose"),
    (("t",), lambda r: r["t"][::-1], "t"),
    (("snapshots",), lambda r: [0.0, float("nan")], "snapshots"),
])
def test_bad_inputs_raise_naming_the_argument(run, path, bad, named):
    with pytest.raises(ValueError) as error:
        topdown_view(**_replaced(run, path, bad(run)))
    assert str(error.value).startswith(named + ":"), str(error.value)


def test_bad_max_frames_and_missing_keys(run):
    with pytest.raises(ValueError, match="^max_frames:"):
        topdown_view(**inputs(run), max_frames=1)
    args = inputs(run)
    del args["robots"][0]["params"]
    with pytest.raises(ValueError, match=r"^robots\[0\]: missing 'params'"):
        topdown_view(**args)
    with pytest.raises(ValueError, match="^robots:"):
        topdown_view(**inputs(run, robots=[]))


def test_pair_scene_has_every_body_and_animates(run):
    scene = planar_pair_scene(PARAMS, run["t"], [run["q"][:, 0], run["q"][:, 1]], run["beam"], 1.0, 0.05,
                              max_frames=60)
    paths = {obj["path"] for obj in scene["objects"]}
    for who in ("leader", "follower"):
        for part in ("_base/body", "_base/track_left", "_base/track_right", "_base/nose", "_base/pedestal",
                     "_link_a/body", "_link_b/body", "_link_b/gripper"):
            assert who + part in paths
    assert "beam/body" in paths
    poses = scene["frames"]["poses"]
    assert set(poses) == {"leader_base", "leader_link_a", "leader_link_b", "follower_base", "follower_link_a",
                          "follower_link_b", "beam"}
    pick = frame_indices(len(run["t"]), 60)
    assert len(scene["frames"]["t"]) == len(pick) and scene["frames"]["t"][-1] == pytest.approx(DURATION)
    for node, rows in poses.items():
        rows = np.array(rows)
        assert rows.shape == (len(pick), 7)
        assert np.abs(rows[-1] - rows[0]).max() > 1e-3, "{} moves".format(node)
    # the nodes sit where the model puts them: the bases at the axle midpoints, link b's far end at the end
    # effector, the beam at the grasp height on its pose
    for k, who in enumerate(("leader", "follower")):
        base = np.array(poses[who + "_base"])
        assert np.abs(base[:, :2] - run["q"][pick, k, :2]).max() < 1e-5
        link_b = np.array(poses[who + "_link_b"])
        yaw = 2.0 * np.arctan2(link_b[:, 6], link_b[:, 3])
        tip = link_b[:, :2] + PARAMS.l_b * np.column_stack((np.cos(yaw), np.sin(yaw)))
        assert np.abs(tip - planar.arm_points(run["q"][pick, k], PARAMS)[:, 2]).max() < 1e-5
        assert np.allclose(link_b[:, 2], scene_module.PLANAR_ARM_HEIGHT)
    beam = np.array(poses["beam"])
    assert np.abs(beam[:, :2] - run["beam"][pick, :2]).max() < 1e-5
    assert np.allclose(beam[:, 2], scene_module.PLANAR_ARM_HEIGHT)
    beam_yaw = 2.0 * np.arctan2(beam[:, 6], beam[:, 3])
    assert np.abs(planar.wrap_angle(beam_yaw - run["beam"][pick, 2])).max() < 1e-5
    exported = scene_to_meshcat(scene)
    assert len(exported["setup"]) == len(scene["objects"]) and len(exported["frames"]["paths"]) == 7
    json.dumps(exported)


def test_pair_scene_colours_match_the_top_down_views(run):
    scene = planar_pair_scene(PARAMS, run["t"], [run["q"][:, 0], run["q"][:, 1]], run["beam"], 1.0, 0.05)
    bodies = {obj["path"]: obj["color"] for obj in scene["objects"]}
    leader, follower = bodies["leader_base/body"], bodies["follower_base/body"]
    assert leader != follower
    assert ("#{:06x}".format(leader), "#{:06x}".format(follower)) == (LEADER_COLOR, FOLLOWER_COLOR)
    spec = topdown_view(**inputs(run, robots=[{"name": "leader", "q": run["q"][:, 0], "params": PARAMS},
                                              {"name": "follower", "q": run["q"][:, 1], "params": PARAMS}]))
    assert [r["color"] for r in spec["robots"]] == [LEADER_COLOR, FOLLOWER_COLOR], "the default colours are the scene's"


def test_pair_scene_refuses_mismatched_arrays(run):
    with pytest.raises(ValueError, match=r"^robots_q\[1\]:"):
        planar_pair_scene(PARAMS, run["t"], [run["q"][:, 0], run["q"][:-1, 1]], run["beam"], 1.0, 0.05)
    with pytest.raises(ValueError, match="^beam_pose:"):
        planar_pair_scene(PARAMS, run["t"], [run["q"][:, 0], run["q"][:, 1]], run["beam"][:5], 1.0, 0.05)
    assert math.isfinite(scene_module.PLANAR_ARM_HEIGHT)
