"""The local viewer's scene and its re-runs (mmlab.viz.viser_scene, mmlab.viewer).

The viser calls are held against the meshcat export of the same backend-neutral scene (the pages' 3D view, an
exporter written separately): one drawn object per scene object, the same sizes, colours and places.  The viewer
itself runs on a free port without a browser: a refused value keeps the last good run and says which field; a good
one re-runs.  tests/e2e/viewer.test.mjs opens it in Chromium.
"""
import math

import numpy as np
import pytest

from mmlab.scenarios.fields import Matrix, Quantity, Vector
from mmlab.scenarios.load import load_file
from mmlab.viewer import Viewer, default_controls, free_port, scenario_scene
from mmlab.viz import viser_scene
from mmlab.viz.meshcat import scene_to_meshcat

SCENARIOS = ["scenarios/base_circle.yaml", "scenarios/mm_case1_smooth.yaml", "scenarios/pair_transport.yaml"]


@pytest.fixture(scope="module", params=SCENARIOS)
def scene(request):
    return scenario_scene(load_file(request.param))[0]


def test_every_scene_object_is_drawn_once_as_the_page_draws_it(scene):
    calls = viser_scene.viser_calls(scene)
    drawn = {kwargs["name"]: (method, kwargs) for method, kwargs in calls if method != "add_frame"}
    meshcat = {c["path"].replace("/meshcat/", "/mmlab/", 1): c["object"] for c in scene_to_meshcat(scene)["setup"]}
    lines = [o for o in scene["objects"] if o["shape"] == "line" and len(o["points"]) < 2]
    assert set(drawn) == set(meshcat) - {"/mmlab/" + o["path"] for o in lines}
    for name, (method, kwargs) in drawn.items():
        obj = meshcat[name]
        geometry, material = obj["geometries"][0], obj["materials"][0]
        assert kwargs.get("color", kwargs.get("colors")) == viser_scene.rgb(material["color"])
        if method == "add_box":
            assert kwargs["dimensions"] == (geometry["width"], geometry["height"], geometry["depth"])
        elif method == "add_icosphere":
            assert kwargs["radius"] == geometry["radius"]
        else:
            assert method == "add_line_segments"
            points = np.asarray(geometry["data"]["attributes"]["position"]["array"]).reshape(-1, 3)
            segments = np.asarray(kwargs["points"])
            assert segments.shape == (len(points) - 1, 2, 3)
            assert np.array_equal(segments[:, 0], points[:-1]) and np.array_equal(segments[:, 1], points[1:])
        if method != "add_line_segments":  # placed where meshcat's matrix puts it in its node
            matrix = np.asarray(obj["object"]["matrix"]).reshape(4, 4).T
            assert np.allclose(kwargs["position"], matrix[:3, 3], atol=1e-12)
            assert np.allclose(_rotation(kwargs["wxyz"]), matrix[:3, :3], atol=1e-9)
        assert "opacity" not in kwargs or kwargs["opacity"] == material["opacity"]


def test_every_moving_node_is_a_frame_before_its_objects_and_follows_the_run(scene):
    calls = viser_scene.viser_calls(scene)
    names = [kwargs["name"] for _, kwargs in calls]
    frames = [kwargs["name"] for method, kwargs in calls if method == "add_frame"]
    for node, rows in scene["frames"]["poses"].items():
        assert "/mmlab/" + node in frames
        for index in (0, len(rows) // 2, len(rows) - 1):
            position, wxyz = viser_scene.node_pose(scene, node, index)
            assert position == tuple(rows[index][:3]) and wxyz == tuple(rows[index][3:7])
    for name in names:  # every parent comes first
        parent = name.rsplit("/", 1)[0]
        if parent != "/mmlab":
            assert names.index(parent) < names.index(name), name


def _rotation(wxyz):
    w, x, y, z = wxyz
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def test_a_rotated_object_keeps_its_rotation():
    turn = 0.3
    matrix = np.eye(4)
    matrix[:3, :3] = [[math.cos(turn), -math.sin(turn), 0.0], [math.sin(turn), math.cos(turn), 0.0], [0.0, 0.0, 1.0]]
    matrix[:3, 3] = [0.1, -0.2, 0.3]
    scene = {"objects": [{"path": "a/box", "shape": "box", "size": [1, 2, 3], "color": 0x102030,
                          "matrix": matrix.T.reshape(-1).tolist()}],
             "frames": {"t": [0.0], "poses": {}}, "camera": {"target": [0, 0, 0], "position": [1, 1, 1]}}
    (frame, box) = viser_scene.viser_calls(scene)
    assert frame == ("add_frame", {"name": "/mmlab/a", "show_axes": False, "position": (0.0, 0.0, 0.0),
                                   "wxyz": (1.0, 0.0, 0.0, 0.0)})
    assert box[1]["position"] == (0.1, -0.2, 0.3)
    assert np.allclose(_rotation(box[1]["wxyz"]), matrix[:3, :3], atol=1e-12)
    assert box[1]["color"] == (0x10, 0x20, 0x30)
    with pytest.raises(ValueError, match="a/cone: unknown shape 'cone'"):
        viser_scene.viser_calls(dict(scene, objects=[{"path": "a/cone", "shape": "cone", "color": 0}]))


def test_the_default_controls_are_the_files_scalar_numbers():
    scenario = load_file("scenarios/base_circle.yaml")
    paths = default_controls(scenario)
    assert "reference.radius" in paths and "controller.gains.K1" in paths
    for path in paths:
        field = scenario.schema_field(path)
        assert isinstance(field, Quantity) and not isinstance(field, (Vector, Matrix))


def test_a_kind_without_a_3d_scene_is_refused_by_name():
    with pytest.raises(ValueError, match="a contact_estimation scenario has no 3D scene"):
        scenario_scene(load_file("scenarios/contact_estimation.yaml"))


def test_a_refused_value_keeps_the_last_good_run_and_names_the_field():
    said = []
    viewer = Viewer("scenarios/base_circle.yaml", port=free_port(), controls=["reference.radius"], say=said.append)
    try:
        assert viewer.runs == 1 and viewer.scene is not None
        good = viewer.scene
        viewer.overrides["reference.radius"] = -1.0
        assert viewer.rerun() is False
        assert viewer.scene is good and viewer.runs == 1
        assert "Refused" in viewer.status.content and "reference.radius" in viewer.status.content
        assert any(line.startswith("refused: ") and "reference.radius" in line for line in said)
        viewer.overrides["reference.radius"] = 2.0
        assert viewer.rerun() is True and viewer.runs == 2 and viewer.scene is not good
        xs = [row[0] for row in viewer.scene["frames"]["poses"]["base"]]
        assert 3.8 < max(xs) - min(xs) < 4.2, (min(xs), max(xs))  # the base now drives the 2 m circle
        viewer.show_frame(10 ** 6)  # past the end: the last frame
        assert viewer.frame == len(viewer.scene["frames"]["t"]) - 1
    finally:
        viewer.stop()


def test_a_bug_in_a_run_is_reported_and_the_next_change_runs_again(monkeypatch):
    """The runner thread outlives a run that raises: the status says what went wrong, the next change re-runs."""
    import time

    import mmlab.viewer as viewer_module

    said = []
    viewer = Viewer("scenarios/base_circle.yaml", port=free_port(), controls=["reference.radius"], say=said.append)
    real = viewer_module.scenario_scene
    try:
        monkeypatch.setattr(viewer_module, "scenario_scene", lambda scenario: (_ for _ in ()).throw(KeyError("boom")))
        viewer.wanted.set()
        deadline = time.monotonic() + 30
        while not any("internal error: KeyError" in line for line in said) and time.monotonic() < deadline:
            time.sleep(0.02)
        assert "internal error: KeyError: 'boom'" in viewer.status.content
        assert viewer.runner.is_alive() and viewer.runs == 1
        monkeypatch.setattr(viewer_module, "scenario_scene", real)
        viewer.wanted.set()
        while viewer.runs == 1 and time.monotonic() < deadline:
            time.sleep(0.02)
        assert viewer.runs == 2
    finally:
        viewer.stop()


def test_play_advances_the_timeline_by_the_runs_time_and_stops_at_the_end():
    import time

    viewer = Viewer("scenarios/base_circle.yaml", port=free_port(), controls=["reference.radius"], say=lambda _: None)
    times = viewer.scene["frames"]["t"]

    def frame_after(step):
        before = viewer.frame
        viewer.play_step(step)
        deadline = time.monotonic() + 10
        while viewer.frame == before and time.monotonic() < deadline:
            time.sleep(0.01)  # the timeline's callback moves the robot
        return viewer.frame

    try:
        viewer.play_step(2.0)
        assert viewer.frame == 0, "Play is off: nothing moves"
        viewer.playing.value = True
        index = frame_after(2.0)
        assert times[index] >= 2.0 > times[index - 1]
        assert viewer.time_label.content == "t = {:.2f} s".format(times[index])
        assert frame_after(10 ** 6) == len(times) - 1
        assert viewer.playing.value is False  # at the end Play turns itself off
    finally:
        viewer.stop()
