"""The widget payload shared by the build and the in-page worker."""
import json

import yaml

from mmlab.worker import handle_request

from conftest import SCENARIOS

CONTROLS = ["controller.gains.K1", "reference.radius"]


def request(overrides=None):
    with open(SCENARIOS / "base_circle.yaml") as handle:
        scenario = yaml.safe_load(handle)
    return json.dumps({"scenario": scenario, "overrides": overrides or {}, "controls": CONTROLS})


def test_payload_has_what_the_page_draws():
    response = json.loads(handle_request(request()))
    assert response["ok"]
    payload = response["payload"]
    assert [c["path"] for c in payload["controls"]] == CONTROLS
    k1 = payload["controls"][0]
    assert (k1["unit"], k1["minimum"], k1["maximum"], k1["value"]) == ("1/s", 0.0, 20.0, 2.0)
    assert k1["provenance"]["source"] == "assumed" and k1["provenance"]["why"]
    n = len(payload["series"]["t"])
    assert all(len(payload["series"][key]) == n for key in ("e1", "e2", "e3", "x", "y", "x_r", "y_r"))
    frames = payload["meshcat"]["frames"]
    assert len(frames["t"]) <= 901 and frames["t"][-1] == payload["series"]["t"][-1]
    assert all(len(rows) == len(frames["t"]) and len(rows[0]) == 7 for rows in frames["paths"].values())
    paths = {c["path"] for c in payload["meshcat"]["setup"]}
    assert {"/meshcat/base/body", "/meshcat/base/track_left", "/meshcat/base/track_right"} <= paths


def test_track_boxes_are_sized_from_table_8_1():
    payload = json.loads(handle_request(request()))["payload"]
    tracks = [c for c in payload["meshcat"]["setup"] if c["path"].startswith("/meshcat/base/track_")]
    for command in tracks:
        geometry = command["object"]["geometries"][0]
        assert abs(geometry["depth"] - 2 * 0.06) < 1e-12  # track height = wheel diameter
        offset_y = command["object"]["object"]["matrix"][13]
        assert abs(abs(offset_y) - 0.15) < 1e-12  # centre lines 0.3 m apart


def test_override_changes_the_result():
    base = json.loads(handle_request(request()))["payload"]["metrics"]
    other = json.loads(handle_request(request({"controller.gains.K1": 0.5})))["payload"]["metrics"]
    assert other["tracking_error_rms"] != base["tracking_error_rms"]


def test_refused_values_come_back_as_data():
    response = json.loads(handle_request(request({"controller.gains.K1": 99.0})))
    assert not response["ok"] and response["error"]["kind"] == "invalid"
    assert response["error"]["problems"][0]["path"] == "controller.gains.K1"
    assert "<= 20" in response["error"]["problems"][0]["message"]
    broken = json.loads(handle_request("{not json"))
    assert not broken["ok"] and broken["error"]["kind"] == "exception"
