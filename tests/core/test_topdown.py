"""The top-down view spec (mmlab.viz.topdown) and the two-robot 3D scene (mmlab.viz.scene.planar_pair_scene),
checked on a real run of the lab engine (two robots holding the beam, a small torque schedule over 1 s); and the team
wing's keys (lab issue 13): six robots' colours (told apart with any colour vision, checked by an independent
CIEDE2000 and dichromacy simulation), the communication graph, split and grouped arrows."""
import doctest
import json
import math
import pathlib
import re

import numpy as np
import pytest

from mmlab.model import planar_manipulator as planar
from mmlab.params import planar_preset
from mmlab.sim import pair_lab_engine
from mmlab.viz import scene as scene_module
from mmlab.viz.meshcat import scene_to_meshcat
from mmlab.viz.scene import frame_indices, planar_pair_scene
from mmlab.viz import topdown as topdown_module
from mmlab.viz.topdown import ARROW_LENGTH, FOLLOWER_COLOR, LEADER_COLOR, robot_color, topdown_view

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


# --- The team wing's keys (lab issue 13): colours for six robots, the communication graph, split arrows -------------

ROOT = pathlib.Path(__file__).resolve().parents[2]


def _css_colour(path, pattern):
    """A #rrggbb colour the page really uses, read from its source (so the check follows a change there)."""
    found = re.search(pattern, (ROOT / path).read_text())
    assert found, "{} not found in {}".format(pattern, path)
    return found.group(1)


def _linear_rgb(hex_colour):
    channels = np.array([int(hex_colour[i:i + 2], 16) for i in (1, 3, 5)]) / 255.0
    return np.where(channels <= 0.04045, channels / 12.92, ((channels + 0.055) / 1.055) ** 2.4)


def _contrast(a, b):
    """WCAG 2.1's contrast ratio of two sRGB colours (relative luminance, (L1 + 0.05) / (L2 + 0.05))."""
    la, lb = (float(np.dot([0.2126, 0.7152, 0.0722], _linear_rgb(c))) for c in (a, b))
    return (max(la, lb) + 0.05) / (min(la, lb) + 0.05)


def _lab(linear):
    """CIELAB (D65) of a linear-RGB colour (clipped to the gamut)."""
    xyz = np.array([[0.4124564, 0.3575761, 0.1804375], [0.2126729, 0.7151522, 0.0721750],
                    [0.0193339, 0.1191920, 0.9503041]]) @ np.clip(linear, 0.0, 1.0)
    f = xyz / np.array([0.95047, 1.0, 1.08883])
    f = np.where(f > (6 / 29) ** 3, np.cbrt(f), f / (3 * (6 / 29) ** 2) + 4 / 29)
    return np.array([116 * f[1] - 16, 500 * (f[0] - f[1]), 200 * (f[1] - f[2])])


def _ciede2000(lab1, lab2):
    """The CIEDE2000 colour difference (Sharma, Wu and Dalal 2005, eqs. 1-22)."""
    (l1, a1, b1), (l2, a2, b2) = lab1, lab2
    c_mean = 0.5 * (math.hypot(a1, b1) + math.hypot(a2, b2))
    g = 0.5 * (1 - math.sqrt(c_mean ** 7 / (c_mean ** 7 + 25.0 ** 7)))
    a1p, a2p = (1 + g) * a1, (1 + g) * a2
    c1p, c2p = math.hypot(a1p, b1), math.hypot(a2p, b2)
    h1p = math.degrees(math.atan2(b1, a1p)) % 360 if c1p else 0.0
    h2p = math.degrees(math.atan2(b2, a2p)) % 360 if c2p else 0.0
    dh = 0.0 if c1p * c2p == 0 else (h2p - h1p + 180) % 360 - 180
    d_l, d_c = l2 - l1, c2p - c1p
    d_h = 2 * math.sqrt(c1p * c2p) * math.sin(math.radians(dh / 2))
    l_mean, cp_mean = 0.5 * (l1 + l2), 0.5 * (c1p + c2p)
    if c1p * c2p == 0:
        h_mean = h1p + h2p
    elif abs(h1p - h2p) <= 180:
        h_mean = 0.5 * (h1p + h2p)
    else:
        h_mean = 0.5 * (h1p + h2p + (360 if h1p + h2p < 360 else -360))
    t = (1 - 0.17 * math.cos(math.radians(h_mean - 30)) + 0.24 * math.cos(math.radians(2 * h_mean))
         + 0.32 * math.cos(math.radians(3 * h_mean + 6)) - 0.20 * math.cos(math.radians(4 * h_mean - 63)))
    rotation = 30 * math.exp(-((h_mean - 275) / 25) ** 2)
    r_c = 2 * math.sqrt(cp_mean ** 7 / (cp_mean ** 7 + 25.0 ** 7))
    s_l = 1 + 0.015 * (l_mean - 50) ** 2 / math.sqrt(20 + (l_mean - 50) ** 2)
    s_c, s_h = 1 + 0.045 * cp_mean, 1 + 0.015 * cp_mean * t
    r_t = -math.sin(math.radians(2 * rotation)) * r_c
    return math.sqrt((d_l / s_l) ** 2 + (d_c / s_c) ** 2 + (d_h / s_h) ** 2 + r_t * (d_c / s_c) * (d_h / s_h))


# Machado, Oliveira and Fernandes 2009, "A physiologically-based model for simulation of color vision deficiency"
# (IEEE TVCG 15(6)), severity 1.0: dichromacy, applied to linear RGB.
DICHROMACY = {
    "protanopia": [[0.152286, 1.052583, -0.204868], [0.114503, 0.786281, 0.099216], [-0.003882, -0.048116, 1.051998]],
    "deuteranopia": [[0.367322, 0.860646, -0.227968], [0.280085, 0.672501, 0.047413],
                     [-0.011820, 0.042940, 0.968881]],
    "tritanopia": [[1.255528, -0.076749, -0.178779], [-0.078411, 0.930809, 0.147602], [0.004733, 0.691367, 0.303900]],
}
# Two colours side by side are told apart at a glance well above 10 CIEDE2000 units (about 1 is the smallest
# difference seen at all).  Measured, the closest pair of the six robot colours (indices as in robot_color): 11.9
# under tritanopia (1's orange, 3's purple), 12.7 under protanopia (0's blue, 3's purple), 15.6 under deuteranopia
# (2's green, 3's purple), 20.4 with normal vision (1's orange, 4's red).  Okabe-Ito's vermillion (#d55e00) as
# robot 5 would be 0.6 from the orange under protanopia and fails.
MIN_COLOUR_DIFFERENCE = 10.0


def test_the_colour_difference_is_sharmas():
    """The CIEDE2000 used below gives Sharma, Wu and Dalal's own test pairs (their Table 1: pairs 1, 7, 17)."""
    assert _ciede2000((50.0, 2.6772, -79.7751), (50.0, 0.0, -82.7485)) == pytest.approx(2.0425, abs=1e-4)
    assert _ciede2000((50.0, 0.0, 0.0), (50.0, -1.0, 2.0)) == pytest.approx(2.3669, abs=1e-4)
    assert _ciede2000((50.0, 2.5, 0.0), (73.0, 25.0, -18.0)) == pytest.approx(27.1492, abs=1e-4)


def test_six_robots_get_six_colours_told_apart_with_any_colour_vision_and_on_the_page():
    colours = [robot_color(k) for k in range(6)]
    assert len(set(colours)) == 6
    assert colours[:2] == [LEADER_COLOR, FOLLOWER_COLOR], "robots 0 and 1 keep the pair's colours"
    assert colours == ["#{:06x}".format(c) for c in scene_module.PAIR_ROBOT_COLORS], "the 3D scene colours alike"
    assert robot_color(6) == colours[0]
    views = {"normal": np.eye(3)}
    views.update({name: np.array(m) for name, m in DICHROMACY.items()})
    closest = min((_ciede2000(_lab(m @ _linear_rgb(a)), _lab(m @ _linear_rgb(b))), name, a, b)
                  for name, m in views.items() for i, a in enumerate(colours) for b in colours[i + 1:])
    assert closest[0] >= MIN_COLOUR_DIFFERENCE, "too close: {}".format(closest)
    # graphics against what they are drawn on: the canvas, and the page's paper around the legend (3:1, WCAG 2.1 1.4.11)
    backgrounds = [_css_colour("lab/views/topdown_view.js", r'const BACKGROUND = "(#[0-9a-f]{6})"'),
                   _css_colour("static/lab.css", r"--paper:\s*(#[0-9a-f]{6})")]
    low = min((_contrast(c, bg), c, bg) for c in colours for bg in backgrounds)
    assert low[0] >= 3.0, "too faint: {}".format(low)


def _robots(run, count):
    """``count`` robots without colours: the run's two, then copies moved 2 m along y at a time."""
    robots = []
    for k in range(count):
        q = run["q"][:, k % 2].copy()
        q[:, 1] += 2.0 * (k // 2)
        robots.append({"name": "robot {}".format(k + 1), "q": q, "params": PARAMS})
    return robots


def test_a_six_robot_spec_colours_each_robot_its_own_way(run):
    spec = topdown_view(**inputs(run, robots=_robots(run, 6)), max_frames=20)
    assert [r["color"] for r in spec["robots"]] == [robot_color(k) for k in range(6)]
    assert len({r["color"] for r in spec["robots"]}) == 6


def _graph(run, robots=2, **changes):
    """A graph over ``robots`` robots: each sends to the next and back (0.2 s), its nodes 0.3 m ahead of the axles."""
    q = np.stack([run["q"][:, k % 2] for k in range(robots)], axis=1)
    points = q[:, :, :2] + 0.3 * np.stack((np.cos(q[:, :, 2]), np.sin(q[:, :, 2])), axis=-1)
    edges = [{"from": j, "to": (j + 1) % robots, "weight": 1.0, "delay": 0.2} for j in range(robots)]
    if robots > 2:
        edges += [{"from": (j + 1) % robots, "to": j, "weight": 0.5, "delay": 0.25} for j in range(robots)]
    else:
        edges = edges[:2]
    graph = {"edges": edges, "anchor": "look_ahead", "points": points}
    graph.update(changes)
    return graph


def test_the_graph_round_trips_sampled_like_the_rest(run):
    graph = _graph(run, robots=3)
    spec = topdown_view(**inputs(run, robots=_robots(run, 3), graph=graph), max_frames=40)
    assert plain(spec)
    json.dumps(spec)
    out = spec["graph"]
    assert out["edges"] == [{"from": e["from"], "to": e["to"], "weight": e["weight"], "delay": e["delay"]}
                            for e in graph["edges"]]
    assert all(type(e["from"]) is int and type(e["to"]) is int for e in out["edges"])
    assert out["anchor"] == "look_ahead"
    pick = frame_indices(len(run["t"]), 40)
    points = np.array(out["points"])
    assert points.shape == (len(spec["t"]), 3, 2)
    assert np.abs(points - graph["points"][pick]).max() <= 0.5e-4 + 1e-12
    # no graph: the key says so
    assert topdown_view(**inputs(run))["graph"] is None
    # numpy integers are robot indices too (a graph built with numpy)
    graph = _graph(run)
    graph["edges"][0]["from"], graph["edges"][0]["to"] = np.int64(0), np.int64(1)
    assert topdown_view(**inputs(run, graph=graph))["graph"]["edges"][0] == {"from": 0, "to": 1, "weight": 1.0,
                                                                             "delay": 0.2}


def _edge(run, k, key, value):
    graph = _graph(run)
    if value is KeyError:
        del graph["edges"][k][key]
    else:
        graph["edges"][k][key] = value
    return graph


@pytest.mark.parametrize("make, named", [
    (lambda r: _edge(r, 1, "to", 2), r"graph\.edges\[1\]\.to: 2 is not a robot index \(0 to 1\)"),
    (lambda r: _edge(r, 0, "from", -1), r"graph\.edges\[0\]\.from: -1 is not a robot index"),
    (lambda r: _edge(r, 0, "from", True), r"graph\.edges\[0\]\.from: True is not a robot index"),
    (lambda r: _edge(r, 0, "from", 0.0), r"graph\.edges\[0\]\.from: 0\.0 is not a robot index"),
    (lambda r: _edge(r, 0, "to", 0), r"graph\.edges\[0\]\.to: 0 is the sender too"),
    (lambda r: _edge(r, 0, "delay", -0.1), r"graph\.edges\[0\]\.delay: -0\.1 must be a finite time >= 0"),
    (lambda r: _edge(r, 1, "delay", float("nan")), r"graph\.edges\[1\]\.delay: nan must be a finite time"),
    (lambda r: _edge(r, 1, "delay", float("inf")), r"graph\.edges\[1\]\.delay: inf must be a finite time"),
    (lambda r: _edge(r, 1, "delay", "soon"), r"graph\.edges\[1\]\.delay: 'soon' is not a number"),
    (lambda r: _edge(r, 0, "weight", 0.0), r"graph\.edges\[0\]\.weight: 0\.0 must be a positive number"),
    (lambda r: _edge(r, 0, "weight", KeyError), r"graph\.edges\[0\]: missing 'weight'"),
    (lambda r: _edge(r, 0, "delays", 0.2), r"graph\.edges\[0\]\.delays: unknown key"),
    (lambda r: _graph(r, edges=_graph(r)["edges"] + [{"from": 0, "to": 1, "weight": 1.0, "delay": 0.1}]),
     r"graph\.edges\[2\]: the edge 0 -> 1 is graph\.edges\[0\] already"),
    (lambda r: _graph(r, edges=None), r"graph\.edges: None is not a list"),
    (lambda r: _graph(r, points=_graph(r, robots=3)["points"]), r"graph\.points: shape \(201, 3, 2\) .*\(201, 2, 2\)"),
    (lambda r: _graph(r, points=_graph(r)["points"][:-1]), r"graph\.points: shape \(200, 2, 2\)"),
    (lambda r: _graph(r, points=np.where(np.arange(201)[:, None, None] == 9, np.nan, _graph(r)["points"])),
     r"graph\.points: a value is not finite \(sample 9\)"),
    (lambda r: {k: v for k, v in _graph(r).items() if k != "points"}, r"graph: missing 'points'"),
    (lambda r: _graph(r, anchor=""), r"graph\.anchor: ''"),
    (lambda r: dict(_graph(r), nodes=[]), r"graph\.nodes: unknown key"),
    (lambda r: [_graph(r)], r"graph: 'list' is not a dict"),
])
def test_bad_graphs_raise_naming_the_field(run, make, named):
    with pytest.raises(ValueError, match="^" + named):
        topdown_view(**inputs(run, graph=make(run)))


def _split_arrows(run):
    """Each robot's force split in two: a moving part (solid) and an internal part (dashed), grouped."""
    ee = [planar.ee_pose(run["q"][:, k], PARAMS) for k in range(2)]
    force = run["wrench_world"][:, :, :2]
    arrows = []
    for k, who in enumerate(("leader", "follower")):
        arrows.append({"name": who, "group": "moving part", "style": "solid", "color": robot_color(k), "unit": "N",
                       "at": ee[k][:, :2], "vector": 0.5 * force[:, k]})
        arrows.append({"name": who, "group": "internal part", "style": "dashed", "color": robot_color(k),
                       "unit": "N", "at": ee[k][:, :2], "vector": 0.5 * force[:, k]})
    return arrows


def test_split_arrows_carry_their_style_and_group_and_share_one_scale(run):
    arrows = _split_arrows(run)
    arrows.append(dict(arrows[0], name="a dotted one", group=None, style=None, dash=[1, 3]))
    arrows.append(dict(arrows[0], name="a plain one", group=None, style=None))
    spec = topdown_view(**inputs(run, arrows=arrows), max_frames=20)
    got = [(a["name"], a["group"], a["dash"]) for a in spec["arrows"]]
    assert got == [("leader", "moving part", None), ("leader", "internal part", [6.0, 4.0]),
                   ("follower", "moving part", None), ("follower", "internal part", [6.0, 4.0]),
                   ("a dotted one", None, [1.0, 3.0]), ("a plain one", None, None)]
    assert len({a["scale"] for a in spec["arrows"]}) == 1, "arrows of one unit share one scale, split or not"
    # the pair's arrows (no style, no group) are solid arrows of their own
    assert all(a["dash"] is None and a["group"] is None for a in topdown_view(**inputs(run))["arrows"])
    assert topdown_view(**inputs(run))["beam"]["name"] == "beam"
    plate = dict(inputs(run)["beam"], name="plate")
    assert topdown_view(**inputs(run, beam=plate))["beam"]["name"] == "plate"


@pytest.mark.parametrize("change, named", [
    (lambda a: a[0].update(style="dotted"), r"arrows\[0\]\.style: 'dotted' is not one of 'solid', 'dashed'"),
    (lambda a: a[0].update(dash=[4, 2]), r"arrows\[0\]\.dash: a dash pattern for an arrow of style 'solid'"),
    (lambda a: a[1].update(style=None, dash=[4, 0]), r"arrows\[1\]\.dash: 0 must be a positive number"),
    (lambda a: a[1].update(style=None, dash=[]), r"arrows\[1\]\.dash: \[\] is not a list of dash lengths"),
    (lambda a: a[1].update(style=None, dash="4 2"), r"arrows\[1\]\.dash: '4 2' is not a list"),
    (lambda a: a[3].update(style="solid"), r"arrows\[3\]\.dash: None differs from that of arrows\[1\] in group "
                                           r"'internal part'"),
    (lambda a: a[2].update(group=""), r"arrows\[2\]\.group: an empty name"),
])
def test_bad_arrow_styles_raise_naming_the_arrow(run, change, named):
    arrows = _split_arrows(run)
    change(arrows)
    with pytest.raises(ValueError, match="^" + named):
        topdown_view(**inputs(run, arrows=arrows))


def test_the_modules_examples_run():
    """viz.topdown's docstring examples (robot_color) print what they say."""
    result = doctest.testmod(topdown_module, optionflags=doctest.NORMALIZE_WHITESPACE, verbose=False)
    assert result.attempted >= 1 and result.failed == 0, result


# --- the environment (lab issue 14) -------------------------------------------------------------------------------

def _environment(run, **changes):
    """An environment at rest where the beam starts: paper 2's values (B_2 < 0), its force from the beam's motion."""
    centre = run["beam"][:, :2]
    velocity = np.gradient(centre, run["t"], axis=0)
    stiffness, damping, offset = (50.0, 10.0), (50.0, -30.0), (0.5, 0.0)
    force = np.asarray(damping) * velocity + np.asarray(stiffness) * (centre - centre[0]) + np.asarray(offset)
    environment = {"origin": centre[0], "stiffness": stiffness, "damping": damping, "offset": offset,
                   "force": force, "label": "the wall"}
    environment.update(changes)
    return environment


def test_the_environment_round_trips_sampled_like_the_rest_and_shares_the_arrows_scale(run):
    environment = _environment(run)
    spec = topdown_view(**inputs(run, environment=environment), max_frames=40)
    assert plain(spec)
    json.dumps(spec)
    out = spec["environment"]
    assert sorted(out) == ["damping", "force", "label", "offset", "origin", "scale", "stiffness"]
    assert out["stiffness"] == [50.0, 10.0] and out["damping"] == [50.0, -30.0] and out["offset"] == [0.5, 0.0]
    assert out["label"] == "the wall"
    assert np.abs(np.array(out["origin"]) - run["beam"][0, :2]).max() <= 0.5e-4 + 1e-12
    pick = frame_indices(len(run["t"]), 40)
    force = np.array(out["force"])
    assert force.shape == (len(spec["t"]), 2)
    assert np.abs(force - environment["force"][pick]).max() <= 0.5e-3 + 1e-12
    # one scale for the environment's force and the grasp forces (all in N, none with a scale of its own): the
    # largest of all of them over the whole run drawn ARROW_LENGTH long
    grasp = np.hypot(run["wrench_world"][:, :, 0], run["wrench_world"][:, :, 1]).max()
    pushed = np.hypot(environment["force"][:, 0], environment["force"][:, 1]).max()
    assert {a["scale"] for a in spec["arrows"]} == {out["scale"]}
    assert out["scale"] * max(grasp, pushed) == pytest.approx(ARROW_LENGTH, rel=1e-5)
    # an environment pushing harder than the grasps sets the scale for both
    strong = _environment(run, force=environment["force"] + [3.0 * grasp, 0.0])
    spec = topdown_view(**inputs(run, environment=strong), max_frames=40)
    largest = np.hypot(strong["force"][:, 0], strong["force"][:, 1]).max()
    assert largest > grasp
    assert spec["environment"]["scale"] * largest == pytest.approx(ARROW_LENGTH, rel=1e-5)
    assert spec["arrows"][0]["scale"] == spec["environment"]["scale"]
    # the label and the offset may be left out; no environment: the key says so
    bare = {key: value for key, value in environment.items() if key not in ("label", "offset")}
    out = topdown_view(**inputs(run, environment=bare))["environment"]
    assert out["label"] == "environment" and out["offset"] == [0.0, 0.0]
    assert topdown_view(**inputs(run))["environment"] is None
    # without any arrow of its own unit the environment's force still gets its scale
    alone = topdown_view(**inputs(run, arrows=[], environment=environment))["environment"]
    assert alone["scale"] * pushed == pytest.approx(ARROW_LENGTH, rel=1e-5)


@pytest.mark.parametrize("make, named", [
    (lambda r: [_environment(r)], r"environment: 'list' is not a dict"),
    (lambda r: _environment(r, rest=[0.0, 0.0]), r"environment\.rest: unknown key \(allowed: origin, stiffness,"),
    (lambda r: {k: v for k, v in _environment(r).items() if k != "force"}, r"environment: missing 'force'"),
    (lambda r: {k: v for k, v in _environment(r).items() if k != "damping"}, r"environment: missing 'damping'"),
    (lambda r: _environment(r, origin=[0.0, 0.0, 0.0]), r"environment\.origin: shape \(3,\) is not two numbers \[m\]"),
    (lambda r: _environment(r, origin="here"), r"environment\.origin: 'here' is not two numbers \[m\]"),
    (lambda r: _environment(r, stiffness=(50.0, -10.0)), r"environment\.stiffness\[1\]: -10\.0 must be >= 0 \[N/m\]"),
    (lambda r: _environment(r, damping=(float("nan"), -30.0)), r"environment\.damping\[0\]: nan is not finite"),
    (lambda r: _environment(r, damping=(50.0, None)), r"environment\.damping\[1\]: None is not a number \[N s/m\]"),
    (lambda r: _environment(r, offset=(0.0, float("inf"))), r"environment\.offset\[1\]: inf is not finite"),
    (lambda r: _environment(r, force=_environment(r)["force"][:-1]), r"environment\.force: shape \(200, 2\)"),
    (lambda r: _environment(r, force=np.where(np.arange(201)[:, None] == 9, np.nan, _environment(r)["force"])),
     r"environment\.force: a value is not finite \(sample 9\)"),
    (lambda r: _environment(r, label=""), r"environment\.label: '' is not a name"),
    (lambda r: _environment(r, label=3), r"environment\.label: 3 is not a name"),
])
def test_bad_environments_raise_naming_the_field(run, make, named):
    with pytest.raises(ValueError, match="^" + named):
        topdown_view(**inputs(run, environment=make(run)))
