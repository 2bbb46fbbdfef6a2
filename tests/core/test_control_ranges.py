"""The page controls' teaching ranges (a widget block's ``ranges:``), their checks at build time, and the page's own
check of a typed value against Python's.

* Every number control of every chapter has a teaching range that Python accepts, with a slider fine enough to
  steer by.
* A bad range (outside the schema, reversed, without the scenario's value, off its step's grid) stops
  ``mmlab bake-batch`` before any bake, naming the page, the widget and the control, and what is allowed.
* The page's check of a typed value (lab/widgets/control_panel.js ``checkValue``, run under node) gives the same
  verdict as Python's ``Quantity.check_number`` at every edge of every page control's schema range.
"""
import json
import math
import re
import shutil
import subprocess
import sys

import pytest
import yaml

from conftest import ROOT, SCENARIOS

PAGES = sorted((ROOT / "pages").glob("*.md"))


def scenario_widgets():
    """(page name, line, widget block) of every scenario widget of every chapter."""
    found = []
    for page in PAGES:
        text = page.read_text(encoding="utf-8")
        for match in re.finditer(r"```widget\n(.*?)```", text, re.S):
            block = yaml.safe_load(match.group(1))
            if block.get("type") == "scenario":
                found.append((page.name, text[:match.start()].count("\n") + 1, block))
    return found


def widget_specs(block):
    from mmlab.scenarios.load import load_file
    from mmlab.worker import control_specs

    return control_specs(load_file(SCENARIOS / block["scenario"]), block.get("controls", []), block.get("ranges"))


WIDGETS = scenario_widgets()


def test_the_chapters_have_scenario_widgets_with_number_controls():
    numbers = [s for _, _, block in WIDGETS for s in widget_specs(block) if s["type"] == "number"]
    assert len(WIDGETS) >= 30 and len(numbers) >= 100, (len(WIDGETS), len(numbers))  # measured: 32 widgets, 116 number controls


@pytest.mark.parametrize("page, line, block", WIDGETS, ids=["{}:{}".format(p, b["id"]) for p, _, b in WIDGETS])
def test_every_number_control_has_a_teaching_range_python_accepts(page, line, block):
    """Each number control's slider spans a range chosen for the page, not the schema's validity range."""
    for spec in widget_specs(block):
        if spec["type"] != "number":
            assert spec["path"] not in (block.get("ranges") or {})
            continue
        where = "{}:{}: widget {}: control {}".format(page, line, block["id"], spec["path"])
        assert spec["range"] is not None, where + ": no teaching range (ranges: in the widget block)"
        low, high = spec["range"]
        assert low <= spec["value"] <= high, where
        positions = (high - low) / spec["step"]
        assert abs(positions - round(positions)) < 1e-6, where  # the top end is a slider position
        # a slider steers by at least 10 steps (a whole-number count: at least 2, three values), at most 10,000
        # (measured over the chapters: 2 for the pinned robot 0..2, 4 for the team size, up to 2000 for k_P v)
        assert (2 if spec["integer"] else 10) <= positions <= 10000, (where, positions)


BASE = {"scenario": "scenarios/base_circle.yaml", "controls": ["controller.gains.K1", "reference.radius"]}
LABEL = 'pages/05-base-control.md:178: widget "kinematic" from scenarios/base_circle.yaml'


@pytest.mark.parametrize("ranges, why", [
    ({"controller.gains.K1": [0, 10]}, r"its low end 0 is outside what the field accepts \(must be > 0 and <= 20 1/s\)"),
    ({"controller.gains.K1": [0.5, 25]}, r"its high end 25 is outside what the field accepts"),
    ({"controller.gains.K1": [10, 0.5]}, r"low 10 is not below high 0.5"),
    ({"controller.gains.K1": [3, 10]}, r"the scenario's value 2 is outside it"),
    ({"controller.gains.K1": [0.55, 10]}, r"its low end 0.55 is not a whole multiple of the step 0.1"),
    ({"controller.gains.K1": [0.5, 10, 0]}, r"step 0 must be > 0"),
    ({"controller.gains.K1": "0.5 to 10"}, r"not a list of two or three numbers"),
    ({"controller.gains.K9": [0.5, 10]}, r"ranges: controller.gains.K9: not one of the widget's controls"),
])
def test_a_bad_range_stops_the_bake_naming_page_widget_and_control(tmp_path, ranges, why):
    good = dict(BASE, label="pages/01.md:1: widget \"first\"", out=str(tmp_path / "first.json"))
    bad = dict(BASE, label=LABEL, out=str(tmp_path / "bad.json"), ranges=ranges)
    result = subprocess.run([sys.executable, "-m", "mmlab", "bake-batch", "-"], input=json.dumps([good, bad]),
                            capture_output=True, text=True, cwd=str(ROOT), timeout=120)
    assert result.returncode == 2, result.stderr
    message = result.stderr.strip().splitlines()[-1]
    assert message.startswith("mmlab bake-batch: " + LABEL + ": "), message   # the page, its line, the widget
    path = "controller.gains.K9" if "K9" in json.dumps(ranges) else "controller.gains.K1"
    assert path in message and re.search(why, message), message               # the control, and why
    if "K9" not in json.dumps(ranges):
        assert "allowed: " in message or "must be" in message, message          # what is allowed
    assert not (tmp_path / "first.json").exists()  # refused before any bake, even the good widget's


def test_a_good_range_and_a_typeset_label_reach_the_baked_controls(tmp_path):
    html = '<span class="katex">K<sub>1</sub></span>'  # the build's KaTeX of "$K_1$" (lab/build/build.mjs)
    request = dict(BASE, out=str(tmp_path / "w.json"), ranges={"controller.gains.K1": [0.5, 10],
                                                              "reference.radius": [0.2, 3, 0.1]},
                   labels_html={"$K_1$": html, "$q_1$ waist": "<i>unused</i>"})
    result = subprocess.run([sys.executable, "-m", "mmlab", "bake-batch", "-"], input=json.dumps([request]),
                            capture_output=True, text=True, cwd=str(ROOT), timeout=120)
    assert result.returncode == 0, result.stderr
    specs = {s["path"]: s for s in json.loads((tmp_path / "w.json").read_text())["controls"]}
    assert specs["controller.gains.K1"]["range"] == [0.5, 10.0] and specs["controller.gains.K1"]["step"] == 0.1
    assert specs["reference.radius"]["range"] == [0.2, 3.0] and specs["reference.radius"]["step"] == 0.1
    assert specs["controller.gains.K1"]["allowed"] == "> 0 and <= 20"  # the schema's limits, for the number box
    assert specs["controller.gains.K1"]["tex"] == "$K_1$" and specs["controller.gains.K1"]["label"] == "K1"
    assert specs["controller.gains.K1"]["label_html"] == html and "label_html" not in specs["reference.radius"]


def test_a_range_on_a_choice_is_refused():
    from mmlab.scenarios.load import load_file
    from mmlab.worker import ControlRangeError, control_specs

    scenario = load_file(SCENARIOS / "base_smc_cmac_circle.yaml")
    with pytest.raises(ControlRangeError, match="controller.feedforward: ranges: a choice control has no slider"):
        control_specs(scenario, ["controller.feedforward"], {"controller.feedforward": [0, 1]})


def test_integer_ranges_are_whole_numbers():
    from mmlab.scenarios.load import load_file
    from mmlab.worker import ControlRangeError, control_specs

    scenario = load_file(SCENARIOS / "team_transport.yaml")
    with pytest.raises(ControlRangeError, match="its high end 5.5 is outside .*must be a whole number >= 2"):
        control_specs(scenario, ["team.count"], {"team.count": [2, 5.5]})
    with pytest.raises(ControlRangeError, match="step 0.5 must be .*a whole number"):
        control_specs(scenario, ["team.count"], {"team.count": [2, 6, 0.5]})
    assert control_specs(scenario, ["team.count"], {"team.count": [2, 6]})[0]["step"] == 1


# --- the page's check of a typed value against Python's -------------------------------------------------------------

def edge_values(spec):
    """Numbers at and around each end of a control's schema range, whole and not, and a few beyond."""
    values = [spec["value"], 0.0, -1e300, 1e300, 0.5]
    for end in (spec["minimum"], spec["maximum"]):
        if end is None:
            continue
        gap = max(abs(end), 1.0) * 1e-9
        values += [end, end - gap, end + gap, end - 1, end + 1, end - 0.5, end + 0.5, math.nextafter(end, -math.inf)
                   if hasattr(math, "nextafter") else end - gap / 10]
    return values


NODE = shutil.which("node")


@pytest.mark.skipif(NODE is None, reason="needs node (the page's check is JavaScript)")
def test_the_pages_check_of_a_typed_value_agrees_with_pythons():
    from mmlab.scenarios.load import load_file

    cases, verdicts = [], []
    for _, _, block in WIDGETS:
        scenario = load_file(SCENARIOS / block["scenario"])
        for spec in widget_specs(block):
            if spec["type"] != "number":
                continue
            field = scenario.schema_field(spec["path"])
            for value in edge_values(spec):
                cases.append({"spec": spec, "value": value})
                verdicts.append(field.check_number(value) is None)
    script = (
        "import { checkValue } from " + json.dumps((ROOT / "lab" / "widgets" / "control_panel.js").as_uri()) + ";\n"
        "let text = ''; process.stdin.on('data', (d) => { text += d; });\n"
        "process.stdin.on('end', () => { const cases = JSON.parse(text);\n"
        "  process.stdout.write(JSON.stringify(cases.map((c) => checkValue(c.spec, c.value) === null))); });\n")
    result = subprocess.run([NODE, "--input-type=module", "-e", script], input=json.dumps(cases),
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr
    page = json.loads(result.stdout)
    disagree = [(c["spec"]["path"], c["value"], v) for c, v, p in zip(cases, verdicts, page) if v != p]
    assert len(cases) > 1000 and not disagree, disagree[:10]
