"""The page's engine rule (mmlab.worker): a scenario that asks for pymunk where pymunk cannot be
imported (the bundled runtime; the cdn runtime when its load failed) runs with the lab engine and says
so in its notes, never silently; and the pymunk pins of setup, py_core and the engine agree with the
cdn runtime's Pyodide.
"""
import json
import os
import re
import sys

import pytest

from conftest import ROOT

from mmlab import worker
from mmlab.scenarios.load import from_dict, read_yaml
from mmlab.sim import pymunk_world

SCENARIO = "pair_transport.yaml"
SHORT = {"simulation.duration": 0.25}  # a few steps: the rule, not the run, is under test


def request(overrides=None):
    raw = read_yaml(os.path.join(ROOT, "scenarios", SCENARIO))
    return json.dumps({"scenario": raw, "source": SCENARIO, "overrides": dict(SHORT, **(overrides or {}))})


@pytest.fixture
def no_pymunk(monkeypatch):
    """This interpreter as the bundled runtime sees it: `import pymunk` fails."""
    monkeypatch.setitem(sys.modules, "pymunk", None)
    monkeypatch.setattr(worker, "_UNAVAILABLE", {})
    assert not worker.importable("pymunk")


def response(text):
    reply = json.loads(text)
    assert reply["ok"], reply.get("error")
    return reply["payload"]


def test_without_pymunk_a_pymunk_scenario_runs_with_the_lab_engine_and_says_so(no_pymunk):
    payload = response(worker.handle_request(request()))
    engine = payload["engine"]
    assert engine["requested"]["simulation.engine"] == "pymunk"
    assert engine["used"] == {"simulation.engine": "lab", "simulation.compare_engine": "none"}
    assert engine["packages"] == []
    assert payload["scenario"]["overrides"]["simulation.engine"] == "lab"
    assert payload["metrics"]["engine"] == "lab"  # the run itself says which engine drew it
    note = [n for n in payload["notes"] if "pymunk" in n]
    assert note == ["pymunk needs the online runtime (this Python has no pymunk), so this re-run used the lab "
                    "engine (the lab's own planar model) instead of pymunk; the baked result, computed when the "
                    "site was built, was drawn by pymunk"]


def test_a_failed_load_is_named_in_the_note(no_pymunk):
    worker.package_unavailable("pymunk", "cffi did not load from the Pyodide CDN (404)")
    payload = response(worker.handle_request(request()))
    assert any(n.startswith("pymunk could not be loaded in this page (cffi did not load from the Pyodide CDN (404)), "
                            "so this re-run used the lab engine") for n in payload["notes"]), payload["notes"]
    assert payload["engine"]["reason"].startswith("pymunk could not be loaded")


def test_a_lab_run_asking_for_a_pymunk_comparison_drops_it_and_says_so(no_pymunk):
    payload = response(worker.handle_request(request({"simulation.engine": "lab", "simulation.compare_engine": "pymunk"})))
    assert payload["engine"]["used"] == {"simulation.engine": "lab", "simulation.compare_engine": "none"}
    note = [n for n in payload["notes"] if "pymunk" in n]
    # the baked run was pymunk's, but this re-run's own engine was not swapped: only the comparison went
    assert note == ["pymunk needs the online runtime (this Python has no pymunk), so this re-run leaves out the "
                    "comparison with pymunk"]


def test_the_worker_asks_for_pymunk_only_where_it_is_missing_and_wanted(no_pymunk):
    assert json.loads(worker.missing_packages(request())) == ["pymunk"]
    assert json.loads(worker.missing_packages(request({"simulation.compare_engine": "none",
                                                       "simulation.engine": "lab"}))) == []
    circle = json.dumps({"scenario": read_yaml(os.path.join(ROOT, "scenarios", "base_circle.yaml"))})
    assert json.loads(worker.missing_packages(circle)) == []
    assert json.loads(worker.missing_packages("not json")) == []


def test_a_scenario_without_engine_fields_is_left_alone(no_pymunk):
    scenario = from_dict(read_yaml(os.path.join(ROOT, "scenarios", "base_circle.yaml")), "base_circle.yaml")
    assert worker.choose_engine(scenario) == (scenario, None, None)


def test_the_bake_never_swaps_the_engine(no_pymunk):
    """The build's baked run is pymunk's or the bake fails: the rule is the page's, not the build's."""
    scenario = from_dict(read_yaml(os.path.join(ROOT, "scenarios", SCENARIO)), SCENARIO, SHORT)
    with pytest.raises(pymunk_world.PymunkMissing):
        worker.widget_payload(scenario)


def test_with_pymunk_the_scenario_runs_as_asked():
    if os.environ.get("CI"):  # CI installs the test extra: a missing pymunk there is a broken setup, not a skip
        import pymunk  # noqa: F401
    else:
        pytest.importorskip("pymunk", reason="pymunk==7.4.0 is in py_core's test extra")
    payload = response(worker.handle_request(request()))
    assert payload["engine"]["used"]["simulation.engine"] == "pymunk"
    assert payload["engine"]["packages"] == ["pymunk"]
    assert payload["engine"]["reason"] is None
    assert payload["metrics"]["engine"] == "pymunk"
    assert not [n for n in payload.get("notes", []) if "online runtime" in n or "could not be loaded" in n]


def _setup_pymunk():
    text = open(os.path.join(ROOT, "scripts", "setup.mjs")).read()
    block = re.search(r"export const PYMUNK = \{(.*?)\};", text, re.S).group(1)
    return dict(re.findall(r'(\w+): "([^"]*)"', block))


def test_one_pymunk_version_everywhere_and_a_wheel_for_the_cdn_pyodide():
    pinned = _setup_pymunk()
    pyproject = open(os.path.join(ROOT, "py_core", "pyproject.toml")).read()
    assert re.findall(r'"pymunk==([^"]+)"', pyproject) == [pinned["version"]]
    assert pymunk_world.PYMUNK_VERSION == pinned["version"]
    # the wheel's tags are the cdn Pyodide's: its Python and its ABI (node_modules/pyodide, the pinned version)
    lock = json.load(open(os.path.join(ROOT, "node_modules", "pyodide", "pyodide-lock.json")))["info"]
    python = "cp" + "".join(lock["python"].split(".")[:2])
    platform = "pyemscripten_{}_{}".format(lock["abi_version"], lock["arch"])
    assert pinned["wheel"] == "pymunk-{0}-{1}-{1}-{2}.whl".format(pinned["version"], python, platform)
    assert pinned["platform"] == platform and pinned["python"] == lock["python"].rsplit(".", 1)[0]
    assert re.fullmatch(r"[0-9a-f]{64}", pinned["sha256"])
    build = open(os.path.join(ROOT, "lab", "build", "build.mjs")).read()
    cdn = json.load(open(os.path.join(ROOT, "node_modules", "pyodide", "package.json")))["version"]
    assert 'PYODIDE_CDN = "{}"'.format(cdn) in build


# --- the live rule (simulation.live): the page's re-run takes the scenario's live step and horizon ----------------

def _live():
    return from_dict(read_yaml(os.path.join(ROOT, "scenarios", SCENARIO)), SCENARIO).get("simulation.live")


def test_the_page_re_runs_at_the_live_settings_and_says_what_they_cost(no_pymunk):
    live = _live()
    raw = read_yaml(os.path.join(ROOT, "scenarios", SCENARIO))
    payload = response(worker.handle_request(json.dumps({"scenario": raw, "source": SCENARIO})))
    overrides = payload["scenario"]["overrides"]
    assert (overrides["simulation.dt"], overrides["simulation.duration"]) == (live["dt"], live["duration"]) == (0.01, 20.0)
    t = payload["series"]["t"]
    assert t[-1] == live["duration"] and t[1] - t[0] == pytest.approx(live["dt"])
    note = [n for n in payload["notes"] if "live re-run" in n]
    assert note == ["this live re-run used the control period dt = 10 ms over 20 s (the baked run: dt = 5 ms over "
                    "50 s), to keep it short in this browser's Python; its plots and metrics cover those 20 s; "
                    + live["note"]]
    assert payload["views"]["topdown"]["snapshots"] == [0.0, 13.0]  # 50 s lies past the live horizon


def test_a_request_that_sets_the_step_or_the_horizon_keeps_its_own(no_pymunk):
    payload = response(worker.handle_request(request()))  # SHORT sets simulation.duration
    assert payload["scenario"]["overrides"]["simulation.duration"] == SHORT["simulation.duration"]
    assert payload["scenario"]["overrides"]["simulation.dt"] == _live()["dt"]
    note = [n for n in payload["notes"] if "live re-run" in n]
    assert len(note) == 1 and note[0].startswith("this live re-run used the control period dt = 10 ms over 0.25 s "
                                                 "(the baked run: dt = 5 ms), to keep it short")
    assert "cover those" not in note[0]
    payload = response(worker.handle_request(request({"simulation.dt": 0.005})))
    assert not [n for n in payload.get("notes", []) if "live re-run" in n]
    assert payload["series"]["t"][1] == pytest.approx(0.005)


def test_the_live_rule_leaves_a_scenario_without_live_settings_alone():
    circle = from_dict(read_yaml(os.path.join(ROOT, "scenarios", "base_circle.yaml")), "base_circle.yaml")
    assert worker.choose_live(circle) == (circle, None)
    raw = read_yaml(os.path.join(ROOT, "scenarios", SCENARIO))
    del raw["simulation"]["live"]
    bare = from_dict(raw, SCENARIO)
    assert worker.choose_live(bare) == (bare, None)


def test_the_bake_never_takes_the_live_settings():
    """widget_payload (the build's bake) runs the scenario's own step: the live rule is the page's."""
    scenario = from_dict(read_yaml(os.path.join(ROOT, "scenarios", SCENARIO)), SCENARIO,
                         dict(SHORT, **{"simulation.engine": "lab", "simulation.compare_engine": "none"}))
    payload = worker.widget_payload(scenario)
    assert payload["series"]["t"][1] == pytest.approx(0.005) and "simulation.dt" not in payload["scenario"]["overrides"]
    assert not [n for n in payload.get("notes", []) if "live re-run" in n]


def test_the_live_settings_are_the_lab_engines_only():
    """Measured for the lab engine (pymunk at 10 ms drops the beam): a re-run in pymunk, or compared with it, keeps
    the scenario's own step (the cdn runtime, where pymunk loads)."""
    raw = read_yaml(os.path.join(ROOT, "scenarios", SCENARIO))
    for overrides in ({}, {"simulation.engine": "lab", "simulation.compare_engine": "pymunk"},
                      {"simulation.compare_engine": "none"}):
        scenario = from_dict(raw, SCENARIO, overrides)
        assert worker.choose_live(scenario) == (scenario, None), overrides
    lab = from_dict(raw, SCENARIO, {"simulation.engine": "lab", "simulation.compare_engine": "none"})
    live, note = worker.choose_live(lab)
    assert live.get("simulation.dt") == 0.01 and note.startswith("this live re-run used")


def test_a_long_run_reports_its_progress_through_the_worker():
    """handle_request hands its progress callback to the run: the page's bar moves forward to the end."""
    scenario = read_yaml(os.path.join(ROOT, "scenarios", SCENARIO))
    seen = []
    response = json.loads(worker.handle_request(json.dumps({
        "scenario": scenario, "source": "pair_transport.yaml",
        "overrides": {"simulation.engine": "lab", "simulation.compare_engine": "none", "simulation.duration": 1.0}}),
        seen.append))
    assert response["ok"], response
    assert len(seen) >= 50 and seen == sorted(seen) and 0.0 <= seen[0] and 0.95 <= seen[-1] <= 1.0
