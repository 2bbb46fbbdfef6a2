"""The open-loop drive of chapter 1 (scenarios/base_drive.yaml, controller.type: track_rates): the run against
the closed form, the scenario's checks between fields, and what the page's widget receives.

The run integrates qdot = S(q) nu with RK4 at constant sprocket rates; the closed form is the circle of radius
R = (W/2)(rate_right + rate_left)/(rate_right - rate_left) centred on the axle's line, R to the left of the
start (mmlab.model.base.turning_radius).  Measured over the rate pairs of RATE_PAIRS (and 48 more pairs between
-20 and 25 rad/s) at dt = 0.01 s, the fitted radius and centre differ from the closed form by at most 5.0e-10
times max(1 m, |R|): RK4's error per step grows as (omega dt)^5, so the tolerance is 1e-9 of that scale.
"""
import copy
import json
import math

import pytest
import yaml

from mmlab.model.base import arc_step, body_velocity_from_track_rates, turning_radius
from mmlab.scenarios import ScenarioError, from_dict, load_file
from mmlab.sim import preflight, run
from mmlab.worker import handle_request, widget_payload

from conftest import SCENARIOS

DRIVE = SCENARIOS / "base_drive.yaml"
CONTROLS = ["controller.rate_right", "controller.rate_left", "simulation.duration"]
TOLERANCE = 1e-9  # relative to max(1 m, |R|); measured worst case 5.0e-10 at dt = 0.01 s (module docstring)
RATE_PAIRS = [(6.0, 4.0), (4.0, 6.0), (10.0, 5.0), (-3.0, 8.0), (25.0, -6.0), (-7.5, -20.0), (0.5, 9.0)]


def raw(name="base_drive.yaml"):
    with open(SCENARIOS / name) as handle:
        return yaml.safe_load(handle)


def drive(right, left, **more):
    overrides = {"controller.rate_right": right, "controller.rate_left": left}
    overrides.update(more)
    return run(load_file(DRIVE, overrides))


def problems_of(data, source="drive.yaml"):
    with pytest.raises(ScenarioError) as info:
        from_dict(data, source)
    return info.value


@pytest.mark.parametrize("right,left", RATE_PAIRS)
def test_the_path_is_the_predicted_circle(right, left):
    trace = drive(right, left)
    m = trace.metrics
    width = load_file(DRIVE).get("robot.track_width")
    radius = turning_radius(right, left, width)
    scale = max(1.0, abs(radius))
    assert m["path_shape"] == "circle"
    assert m["turning_radius_predicted"] == radius
    assert abs(m["turning_radius_measured"] - radius) <= TOLERANCE * scale
    # the centre lies on the start's axle line (x = 0), R to the left (+y)
    assert abs(m["centre_x_measured"] - 0.0) <= TOLERANCE * scale
    assert abs(m["centre_y_measured"] - radius) <= TOLERANCE * scale
    assert m["path_fit_residual"] <= TOLERANCE * scale
    # every sample is R from the centre, and the heading turns at omega
    v, omega = body_velocity_from_track_rates([right, left], 0.06, width)
    pose = trace.series["pose"]
    distances = [math.hypot(x, y - radius) for x, y, _ in pose]
    assert max(abs(d - abs(radius)) for d in distances) <= TOLERANCE * scale
    assert abs(m["heading_final"] - omega * trace.series["t"][-1]) <= 1e-12 * max(1.0, abs(omega) * 12.0)


def test_the_run_agrees_with_the_exact_arc():
    """RK4 at constant rates against mmlab.model.base.arc_step, the exact solution, at the end of the run."""
    trace = drive(6.0, 4.0)
    exact = arc_step([0.0, 0.0, 0.0], 0.3, 0.4, trace.series["t"][-1])
    assert max(abs(a - b) for a, b in zip(trace.series["pose"][-1], exact)) <= 1e-10


def test_equal_rates_drive_a_straight_line():
    trace = drive(5.0, 5.0)
    m = trace.metrics
    pose = trace.series["pose"]
    assert m["path_shape"] == "straight"
    assert m["turning_radius_predicted"] is None and m["turning_radius_measured"] is None
    assert m["centre_x_measured"] is None
    # no sideways motion, no turn (to rounding: the rates' difference times r/W is 0 to about 1e-16 rad/s)
    assert abs(pose[:, 1]).max() <= 1e-12 and abs(pose[:, 2]).max() <= 1e-12
    assert abs(pose[-1, 0] - 0.06 * 5.0 * 12.0) <= 1e-12  # x = v T = r rate T
    assert math.isinf(turning_radius(5.0, 5.0, 0.3))


def test_opposite_rates_spin_in_place():
    trace = drive(5.0, -5.0)
    m = trace.metrics
    pose = trace.series["pose"]
    assert m["path_shape"] == "still"
    assert m["turning_radius_predicted"] == 0.0 and m["turning_radius_measured"] == 0.0
    assert abs(pose[:, :2]).max() == 0.0  # the axle midpoint never moves
    omega = 0.06 * 10.0 / 0.3
    assert abs(m["heading_final"] - omega * 12.0) <= 1e-12 * omega * 12.0


def test_swapping_the_rates_mirrors_the_circle():
    left_turn, right_turn = drive(6.0, 4.0).metrics, drive(4.0, 6.0).metrics
    assert left_turn["turning_radius_measured"] > 0 > right_turn["turning_radius_measured"]
    assert abs(left_turn["turning_radius_measured"] + right_turn["turning_radius_measured"]) <= 1e-9
    assert abs(left_turn["heading_final"] + right_turn["heading_final"]) <= 1e-12


def test_scaling_both_rates_keeps_the_radius():
    slow, fast = drive(6.0, 4.0).metrics, drive(12.0, 8.0).metrics
    assert abs(slow["turning_radius_measured"] - fast["turning_radius_measured"]) <= 1e-9
    assert abs(fast["heading_final"] - 2.0 * slow["heading_final"]) <= 1e-12


def test_a_fast_track_is_warned_about():
    assert not preflight(load_file(DRIVE))
    warnings = preflight(load_file(DRIVE, {"controller.rate_left": -30.0}))
    assert [w.path for w in warnings] == ["controller.rate_left"] and "5 km/h" in warnings[0].message


# --- the file format: each controller takes its own fields, and says so --------------------------------

def test_the_shipped_drive_is_valid_and_tagged():
    scenario = load_file(DRIVE)
    assert scenario.get("controller.type") == "track_rates"
    for path in ("controller.rate_right", "controller.rate_left", "simulation.duration", "simulation.dt"):
        tag = scenario.provenance[path]
        assert tag["source"] == "assumed" and tag["why"], path
    for path in ("robot.wheel_radius", "robot.track_width"):
        assert scenario.provenance[path]["source"] == "thesis" and "Table 8.1" in scenario.provenance[path]["ref"]


def test_track_rates_refuses_a_reference_and_the_tracking_fields():
    data = raw()
    circle = raw("base_circle.yaml")
    for name in ("reference", "initial_offset"):
        data[name] = copy.deepcopy(circle[name])
    data["controller"]["gains"] = copy.deepcopy(circle["controller"]["gains"])
    data["simulation"]["error_bound"] = copy.deepcopy(circle["simulation"]["error_bound"])
    error = problems_of(data)
    found = {p.path: p for p in error.problems}
    assert sorted(found) == ["controller.gains", "initial_offset", "reference", "simulation.error_bound"]
    line = found["reference"].format("drive.yaml")
    assert line.startswith("drive.yaml: reference: ")
    assert "not used by a track_rates controller" in line and "remove it" in line
    assert "takes: controller.rate_left, controller.rate_right" in line  # what is allowed


def test_kanayama_without_a_reference_is_refused_with_what_it_needs():
    data = raw("base_circle.yaml")
    del data["reference"]
    del data["initial_offset"]
    found = {p.path: p for p in problems_of(data, "circle.yaml").problems}
    assert sorted(found) == ["initial_offset", "reference"]
    assert found["reference"].missing
    line = found["reference"].format("circle.yaml")
    assert line == "circle.yaml: reference: (missing): needed by a kanayama controller: the path the backstepping " \
                   "law tracks"


def test_kanayama_refuses_the_sprocket_rates_and_track_rates_needs_them():
    data = raw("base_circle.yaml")
    data["controller"]["rate_right"] = copy.deepcopy(raw()["controller"]["rate_right"])
    found = {p.path: p for p in problems_of(data).problems}
    assert list(found) == ["controller.rate_right"]
    assert "not used by a kanayama controller" in found["controller.rate_right"].message
    data = raw()
    del data["controller"]["rate_left"]
    found = {p.path: p for p in problems_of(data).problems}
    assert list(found) == ["controller.rate_left"] and found["controller.rate_left"].missing
    assert "needed by a track_rates controller" in found["controller.rate_left"].message


def test_a_rate_out_of_range_names_the_range():
    data = raw()
    data["controller"]["rate_right"]["value"] = 80.0
    problem = {p.path: p for p in problems_of(data).problems}["controller.rate_right"]
    assert problem.format("drive.yaml") == "drive.yaml: controller.rate_right: 80.0: must be >= -50 and <= 50 rad/s"


# --- what the page's widget receives ----------------------------------------------------------------

def test_the_widget_payload_has_the_controls_views_and_metrics():
    payload = widget_payload(load_file(DRIVE), CONTROLS, ["3d", "path", "metrics"])
    labels = {c["path"]: (c["label"], c["unit"], c["value"]) for c in payload["controls"]}
    assert labels == {"controller.rate_right": ("right sprocket rate", "rad/s", 6.0),
                      "controller.rate_left": ("left sprocket rate", "rad/s", 4.0),
                      "simulation.duration": ("duration", "s", 12.0)}
    items = {item["key"]: item for item in payload["views"]["metrics"]["items"]}
    assert items["turning_radius_predicted"]["value"] == 0.75
    assert items["turning_radius_measured"]["value"] == 0.75  # shown to a nanometre
    assert items["path_shape"]["value"] == "a circle"
    assert {"/meshcat/base/body", "/meshcat/robot_path"} <= {c["path"] for c in payload["meshcat"]["setup"]}
    assert len(payload["series"]["x"]) == len(payload["series"]["t"]) == 1201


def test_the_worker_reruns_with_a_changed_rate():
    request = json.dumps({"scenario": raw(), "controls": CONTROLS, "views": ["3d", "path", "metrics"],
                          "overrides": {"controller.rate_left": 6.0}})
    response = json.loads(handle_request(request))
    assert response["ok"], response
    items = {item["key"]: item for item in response["payload"]["views"]["metrics"]["items"]}
    assert items["path_shape"]["value"] == "a straight line"
    assert items["turning_radius_measured"]["value"] == "none: a straight line"
    refused = json.loads(handle_request(json.dumps({"scenario": raw(), "overrides": {"controller.rate_left": 99}})))
    assert not refused["ok"] and refused["error"]["problems"][0]["path"] == "controller.rate_left"


def test_the_axle_never_slips_sideways_along_the_drive():
    """Chapter 1's claim about this widget's run: the sideways part of every step is zero (to rounding).

    As in test_backstepping: at a held (v, omega) each step is an arc whose chord points along the mean of the
    step's two headings, so -sin(theta_mid) dx + cos(theta_mid) dy vanishes when the axle never slips."""
    import numpy as np

    pose = run(load_file(DRIVE)).series["pose"]
    step = np.diff(pose, axis=0)
    theta_mid = pose[:-1, 2] + 0.5 * step[:, 2]
    sideways = -np.sin(theta_mid) * step[:, 0] + np.cos(theta_mid) * step[:, 1]
    assert np.max(np.hypot(step[:, 0], step[:, 1])) > 2e-3  # 3 mm steps: the check has something to see
    assert np.max(np.abs(sideways)) < 1e-12
