"""Scenario validation: every problem named by file, field path, value and what is allowed."""
import copy
import json
import subprocess
import sys

import jsonschema
import pytest
import yaml

from mmlab.scenarios import ScenarioError, from_dict, load_file
from mmlab.scenarios.load import read_yaml
from mmlab.scenarios.registry import SCHEMAS, export_json_schema
from mmlab.sim import preflight

from conftest import ROOT, SCENARIOS

SCENARIO_FILES = sorted(SCENARIOS.glob("*.yaml"))


def raw(name="base_circle.yaml"):
    with open(SCENARIOS / name) as handle:
        return yaml.safe_load(handle)


def problems_of(data, overrides=None):
    with pytest.raises(ScenarioError) as info:
        from_dict(data, "test.yaml", overrides)
    return {p.path: p for p in info.value.problems}


@pytest.mark.parametrize("path", SCENARIO_FILES, ids=lambda p: p.name)
def test_shipped_scenarios_are_valid(path):
    scenario = load_file(path)
    assert scenario.kind in SCHEMAS
    # every number carries provenance, and assumed ones say why
    for where, tag in scenario.provenance.items():
        assert tag["source"] in ("thesis", "paper", "assumed"), where
        assert tag.get("why" if tag["source"] == "assumed" else "ref"), where


def test_table_8_1_values_are_tagged_thesis(default_scenario):
    assert default_scenario.get("robot.wheel_radius") == 0.06
    assert default_scenario.get("robot.track_width") == 0.3
    for path in ("robot.wheel_radius", "robot.track_width"):
        assert default_scenario.provenance[path]["source"] == "thesis"
        assert "Table 8.1" in default_scenario.provenance[path]["ref"]


def test_out_of_range_gain():
    data = raw()
    data["controller"]["gains"]["K2"]["value"] = -1.0
    problem = problems_of(data)["controller.gains.K2"]
    assert problem.value == -1.0
    assert "> 0" in problem.message and "1/m^2" in problem.message
    line = problem.format("test.yaml")
    assert line.startswith("test.yaml: controller.gains.K2: -1.0: must be")


def test_typo_is_an_error_not_ignored():
    data = raw()
    data["controller"]["gains"]["K4"] = data["controller"]["gains"].pop("K3")
    data["contoller"] = data.pop("controller")
    found = problems_of(data)
    assert "unknown field" in found["contoller"].message
    assert found["controller"].missing


def test_bare_number_needs_provenance():
    data = raw()
    data["robot"]["wheel_radius"] = 0.06
    assert "provenance" in problems_of(data)["robot.wheel_radius"].message


def test_assumed_needs_why_and_thesis_needs_ref():
    data = raw()
    del data["controller"]["gains"]["K1"]["why"]
    del data["robot"]["wheel_radius"]["ref"]
    data["reference"]["radius"]["source"] = "guess"
    found = problems_of(data)
    assert "why" in found["controller.gains.K1.why"].message
    assert "ref" in found["robot.wheel_radius.ref"].message
    assert "thesis, paper, assumed" in found["reference.radius.source"].message


def test_every_problem_is_reported_at_once():
    data = raw()
    data["controller"]["gains"]["K1"]["value"] = 0.0
    data["simulation"]["dt"]["value"] = "fast"
    data["reference"]["type"] = "square"
    assert {"controller.gains.K1", "simulation.dt", "reference.type"} <= set(problems_of(data))


def test_too_many_steps_is_refused():
    found = problems_of(raw(), {"simulation.dt": 0.0001, "simulation.duration": 600.0})
    assert "steps" in found["simulation.dt"].message


def test_overrides_apply_and_are_recorded():
    scenario = from_dict(raw(), "x.yaml", {"controller.gains.K1": 3.5})
    assert scenario.get("controller.gains.K1") == 3.5
    assert scenario.overrides == {"controller.gains.K1": 3.5}
    assert "controller.gains.K9" in problems_of(raw(), {"controller.gains.K9": 1.0})


def test_speed_beyond_the_thesis_assumption_warns():
    scenario = from_dict(raw(), "x.yaml", {"reference.radius": 4.0, "reference.angular_rate": 0.5})
    assert [w.path for w in preflight(scenario)] == ["reference.radius"]
    assert "5 km/h" in preflight(scenario)[0].message


def test_json_schema_agrees_with_the_validator():
    schema = export_json_schema()
    jsonschema.Draft202012Validator.check_schema(schema)
    validator = jsonschema.Draft202012Validator(schema)
    for path in SCENARIO_FILES:  # a variant (extends: ...) is checked as it resolves
        assert not list(validator.iter_errors(read_yaml(path))), path.name
    for mutate in (
        lambda d: d["controller"]["gains"].update(K4=copy.deepcopy(d["controller"]["gains"]["K1"])),
        lambda d: d["controller"]["gains"]["K1"].pop("why"),
        lambda d: d["controller"]["gains"]["K2"].update(value=-1.0),
        lambda d: d["robot"]["wheel_radius"].pop("ref"),
    ):
        data = raw()
        mutate(data)
        assert list(validator.iter_errors(data))
        with pytest.raises(ScenarioError):
            from_dict(data)


def run_cli(*args):
    return subprocess.run([sys.executable, "-m", "mmlab"] + list(args), capture_output=True, text=True,
                          cwd=str(ROOT))


def test_cli_validate_bad_file_exits_2_one_line_per_problem(tmp_path):
    data = raw()
    data["controller"]["gains"]["K2"]["value"] = -1.0
    data["robot"]["apearance"] = data["robot"].pop("appearance")
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(data))
    result = run_cli("validate", str(SCENARIOS / "base_circle.yaml"), str(bad))
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 3  # K2, the unknown 'apearance', the missing 'appearance'
    assert all(line.startswith(str(bad) + ": ") for line in lines)
    assert any("controller.gains.K2: -1.0: must be > 0" in line for line in lines)
    assert "Traceback" not in result.stderr
    assert "valid base_kinematic scenario" in result.stdout  # the good file is still reported


def test_cli_run_writes_trace_and_applies_set(tmp_path):
    out = tmp_path / "trace.json"
    base = run_cli("run", "scenarios/base_circle.yaml", "--out", str(out))
    assert base.returncode == 0, base.stderr
    trace = json.loads(out.read_text())
    assert {"tracking_error_rms", "tracking_error_final", "heading_error_final", "diverged"} <= set(trace["metrics"])
    assert len(trace["series"]["t"]) == 2601 and trace["units"]["e1"] == "m"
    changed = run_cli("run", "scenarios/base_circle.yaml", "--set", "controller.gains.K1=0.5",
                      "--out", str(out))
    assert changed.returncode == 0
    assert json.loads(out.read_text())["metrics"]["tracking_error_rms"] != trace["metrics"]["tracking_error_rms"]


@pytest.mark.parametrize("args, needle", [
    (("run", "scenarios/base_circle.yaml", "--set", "controller.gains.K9=1"), "controller.gains.K9"),
    (("run", "scenarios/base_circle.yaml", "--set", "K1"), "path=value"),
    (("run", "no_such_file.yaml"), "cannot read the file"),
    (("validate", "README.md"), "README.md"),
])
def test_cli_bad_input_exits_2_without_traceback(args, needle):
    result = run_cli(*args)
    assert result.returncode == 2
    assert needle in result.stderr and "Traceback" not in result.stderr


def test_committed_json_schema_is_current():
    # editors validate scenario files against scenarios/scenario.schema.json (see the file's first line)
    with open(SCENARIOS / "scenario.schema.json") as handle:
        committed = json.load(handle)
    assert committed == export_json_schema(), (
        "scenarios/scenario.schema.json is stale: run .venv/bin/python -m mmlab schema --out scenarios/scenario.schema.json")


def test_a_variant_file_extends_its_parent_with_named_changes(tmp_path):
    parent = load_file(SCENARIOS / "base_smc_cmac_circle.yaml")
    variant = load_file(SCENARIOS / "base_smc_cmac_circle_offset.yaml")
    assert variant.get("initial_offset.along") == -0.2 and parent.get("initial_offset.along") == 0.0
    assert variant.get("controller.feedback_gain.v") == parent.get("controller.feedback_gain.v")
    assert variant.values["title"] != parent.values["title"]
    assert variant.provenance["initial_offset.along"]["source"] == "assumed"
    assert "extends" not in variant.raw  # the page gets the resolved scenario
    # extends names a file in the variant's folder (or below it), never an absolute path
    (tmp_path / "base_smc_cmac_circle.yaml").write_bytes((SCENARIOS / "base_smc_cmac_circle.yaml").read_bytes())
    bad = tmp_path / "bad.yaml"
    bad.write_text("extends: base_smc_cmac_circle.yaml\ntitle: x\nchanges:\n"
                   "  controller.gains.K9: {value: 1.0, source: assumed, why: x}\n")
    with pytest.raises(ScenarioError) as caught:
        load_file(bad)
    assert caught.value.problems[0].path == "changes.controller.gains.K9"
    assert "no such field in a base_dynamic scenario" in caught.value.problems[0].message
    loop = tmp_path / "loop.yaml"
    loop.write_text("extends: loop.yaml\n")
    with pytest.raises(ScenarioError, match="extends itself"):
        load_file(loop)
