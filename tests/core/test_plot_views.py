"""The plots' view specs (mmlab.viz): a diverged run's payload carries its series up to where it diverged, every
value finite (the page draws it up to there, lab/views/plots.js), and each plot has a short title, a caption and
references that name their signals.

Measured (``mmlab.worker.handle_request``): the kinematic circle with K1 = 15 1/s at dt = 0.2 s diverges at
t = 1.60 s (its last sample 1.40 s); the team's naive split becomes non-finite at t = 0.28 s (last sample 0.27 s).
"""
from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from mmlab.scenarios.load import read_yaml
from mmlab.worker import handle_request

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"
MAX_TITLE = 36  # characters: "a few words" (the longest title, "Configuration along the null motion", has 35)
ROLES = {"reference", "robot", "end_effector"}


def _refuse_constant(name):
    raise AssertionError("the payload's JSON holds {}".format(name))


def respond(file, overrides=None, views=None):
    request = {"scenario": read_yaml(str(SCENARIOS / file)), "source": file, "overrides": overrides or {}}
    if views:
        request["views"] = views
    text = handle_request(json.dumps(request))
    response = json.loads(text, parse_constant=_refuse_constant)  # NaN / Infinity never reach the page
    assert response["ok"], response
    return response["payload"]


def plotted_keys(view):
    """The series keys a line or path view draws (its x first for a line view)."""
    if view["type"] == "line":
        return [view["x"]] + [s["key"] for s in view["series"]]
    return [k for p in view["paths"] for k in (p["x"], p["y"])]


def plots(payload):
    return {name: v for name, v in payload["views"].items() if v["type"] in ("line", "path")}


DIVERGING = [
    # (scenario, overrides, views)
    ("base_circle.yaml", {"controller.gains.K1": 15, "simulation.dt": 0.2}, ["3d", "metrics", "errors", "path"]),
    ("team_transport_naive.yaml", {}, None),
]


@pytest.mark.parametrize("file, overrides, views", DIVERGING, ids=[d[0] for d in DIVERGING])
def test_a_diverged_payload_ends_at_the_divergence_with_finite_series(file, overrides, views):
    payload = respond(file, overrides, views)
    status = payload["status"]
    assert status["diverged"] and isinstance(status["diverged_at"], float), status
    t = payload["series"]["t"]
    step = t[-1] - t[-2]  # the run's sample step (0.2 s; the team's 10 ms)
    # the last sample is the last good step, one sample before the divergence
    assert status["diverged_at"] - step - 1e-9 <= t[-1] < status["diverged_at"] + 1e-9, (t[-1], status)
    drawn = plots(payload)
    assert drawn, "the diverged run has plots to draw"
    for name, view in drawn.items():
        keys = plotted_keys(view)
        x_len = len(payload["series"][keys[0]])
        for key in keys:
            values = payload["series"][key]
            assert len(values) == x_len, (name, key)
            assert all(isinstance(v, (int, float)) and math.isfinite(v) for v in values), (name, key)
        if view["type"] == "line" and view["x"] == "t":
            assert x_len == len(t)


def test_each_plot_has_a_short_title_a_caption_and_references_that_name_their_signals():
    payloads = [respond("base_circle.yaml"), respond("mm_redundancy.yaml"), respond("arm_explorer.yaml"),
                respond("team_transport_naive.yaml")]
    seen = 0
    for payload in payloads:
        for name, view in plots(payload).items():
            seen += 1
            assert 0 < len(view["title"]) <= MAX_TITLE, (name, view["title"])
            assert len(view.get("caption", "")) > len(view["title"]), (name, "a caption says what the plot shows")
            if view["type"] == "line":
                keys = [s["key"] for s in view["series"]]
                for s in view["series"]:
                    if "reference_for" in s:
                        assert s["reference_for"] in keys and s["reference_for"] != s["key"], (name, s)
            else:
                for p in view["paths"]:
                    assert p.get("role") in ROLES | {None}, (name, p)
    assert seen >= 8
