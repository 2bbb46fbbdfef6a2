"""Scenario values quoted in the chapters' prose (mmlab.viz.quote, `{{ file.path }}` in pages/*.md; lab issue 15):
the text follows the file, and a quote that names no file or field stops the build with a message that says which."""
import json
import os
import re
import shutil
import subprocess
import sys

import pytest

from mmlab.viz.quote import QuoteError, quote

REPO = os.path.join(os.path.dirname(__file__), "..", "..")
SCENARIOS = os.path.join(REPO, "scenarios")
QUOTE = re.compile(r"\{\{\s*([A-Za-z][A-Za-z0-9_]*(?:\.[A-Za-z0-9_]+)+)\s*\}\}")  # lab/build/build.mjs's QUOTE


def test_a_quote_is_the_value_with_its_unit_as_the_file_holds_it():
    assert quote(SCENARIOS, "base_drive.robot.wheel_radius") == "0.06 m"
    assert quote(SCENARIOS, "base_drive.controller.rate_right") == "6 rad/s"
    assert quote(SCENARIOS, "teleoperation.channel.feedback") == "prediction"
    assert quote(SCENARIOS, "teleoperation.environment.stiffness") == "[50, 10] N/m"
    # a variant's extends: resolved (its changes applied)
    assert quote(SCENARIOS, "teleoperation_active.environment.damping") == "[50, -30] N s/m"


def test_the_text_follows_the_file(tmp_path):
    for name in ("base_drive.yaml", "scenario.schema.json"):
        shutil.copy(os.path.join(SCENARIOS, name), str(tmp_path / name))
    path = tmp_path / "base_drive.yaml"
    path.write_text(path.read_text().replace("wheel_radius: {value: 0.06,", "wheel_radius: {value: 0.075,"))
    assert quote(str(tmp_path), "base_drive.robot.wheel_radius") == "0.075 m"


@pytest.mark.parametrize("reference, needle", [
    ("base_drive.robot.wheel_radiu", "no field 'wheel_radiu' under robot (fields there: appearance, track_width, "
                                     "wheel_radius)"),
    ("no_such_file.robot.wheel_radius", "there is no scenarios/no_such_file.yaml"),
    ("base_drive.robot", "robot is a section of scenarios/base_drive.yaml, not a value"),
    ("base_drive.robot.wheel_radius.value", "no field 'value' under robot.wheel_radius"),
    ("../base_drive.robot.x", "a quote is a scenario file's name and a field's dotted path"),
])
def test_a_quote_that_names_nothing_says_which_file_or_field(reference, needle):
    with pytest.raises(QuoteError) as caught:
        quote(SCENARIOS, reference)
    assert needle in str(caught.value) and reference in str(caught.value)


def test_every_quote_in_the_chapters_resolves_and_the_cli_gives_the_same_texts(tmp_path):
    found = []
    for name in sorted(os.listdir(os.path.join(REPO, "pages"))):
        if name.endswith(".md"):
            found += QUOTE.findall(open(os.path.join(REPO, "pages", name), encoding="utf-8").read())
    assert len(found) >= 6   # chapter 1's table of where each number comes from
    request = tmp_path / "quotes.json"
    request.write_text(json.dumps(found + ["base_drive.nothing.here"]))
    done = subprocess.run([sys.executable, "-m", "mmlab", "quote", str(request)], cwd=REPO, capture_output=True,
                          text=True)
    assert done.returncode == 2 and "base_drive.nothing.here" in done.stderr
    out = json.loads(done.stdout)
    assert [o.get("text") for o in out[:-1]] == [quote(SCENARIOS, r) for r in found]
    assert "error" in out[-1]


def test_latex_braces_and_plain_numbers_are_not_quotes():
    text = r"$\hat{{\theta}}$ and {{ 0.5 }} and {{x}} and {{ a.b }}"
    assert QUOTE.findall(text) == ["a.b"]
