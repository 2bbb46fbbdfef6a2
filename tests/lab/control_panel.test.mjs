// The control panel's arithmetic (values on the slider's step, typed values tidied, the slider's span) and the
// widget block's `ranges:` field as the chapter parser takes it.

import assert from "node:assert/strict";
import { test } from "node:test";

import { createRenderer, renderStep } from "../../lab/build/markdown.mjs";
import { decimals, onStep, rangeText, sliderSpan, tidy } from "../../lab/widgets/control_panel.js";

test("a slider value is put on its step's grid and written with the step's decimals, never float noise", () => {
  assert.equal(decimals(0.005), 3);
  assert.equal(decimals(2.5e-7), 8);
  assert.equal(decimals(250), 0);
  // -3.14 + 63 * 0.05 is 0.010000000000000231 in floating point; on the grid it is 0.01
  assert.equal(-3.14 + 63 * 0.05 === 0.01, false);
  assert.equal(onStep(-3.14 + 63 * 0.05, -3.14, 0.05), 0.01);
  // the issue's -0.001592653589793 (a slider from -pi on 0.01): the nearest grid point of a clean range
  assert.equal(onStep(-0.001592653589793, -3.14, 0.01), 0);
  assert.equal(onStep(0.30000000000000004, 0, 0.1), 0.3);
  assert.equal(onStep(2001, 0, 1), 2001); // the grid goes on past the slider's ends; the slider itself pins there
  assert.equal(String(onStep(0.0025 + 1e-17, 0.0005, 0.0005)), "0.0025");
});

test("a typed value keeps what was typed, to 12 significant digits", () => {
  assert.equal(tidy(0.123456), 0.123456);
  assert.equal(tidy(0.1 + 0.2), 0.3);
  assert.equal(tidy(5000), 5000);
  assert.ok(Number.isNaN(tidy(NaN)));
});

test("the slider spans the teaching range; without one, the schema's limits with exclusive ends one step in", () => {
  assert.deepEqual(sliderSpan({ range: [0, 2000], step: 1, minimum: 0, maximum: 1e5 }), { low: 0, high: 2000, step: 1 });
  assert.deepEqual(sliderSpan({ range: null, step: 0.1, minimum: 0, maximum: 20, exclusive_minimum: true, value: 2 }),
    { low: 0.1, high: 20, step: 0.1 });
});

test("the allowed text is Python's own words for the schema's limits, with the unit", () => {
  assert.equal(rangeText({ allowed: "> 0 and <= 20", unit: "1/s" }), "> 0 and ≤ 20 1/s");
  assert.equal(rangeText({ allowed: "a whole number >= 2 and <= 6", unit: "" }), "a whole number ≥ 2 and ≤ 6");
  assert.equal(rangeText({ minimum: 0, maximum: 100, integer: true, unit: "N s^2/m" }), "a whole number ≥ 0 and ≤ 100 N s²/m");
});

function widgetsOf(block) {
  const md = createRenderer();
  const widgets = [];
  renderStep(md, { markdown: "```widget\n" + block + "```\n", bodyLine: 1 }, "pages/x.md", widgets);
  return widgets;
}

test("a scenario widget block takes ranges: a mapping, passed on to the bake; another widget type refuses it", () => {
  const [widget] = widgetsOf("type: scenario\nid: w\nscenario: base_circle.yaml\ncontrols: [controller.gains.K1]\n" +
    "ranges:\n  controller.gains.K1: [0.5, 10]   # a comment\n");
  assert.deepEqual(widget.ranges, { "controller.gains.K1": [0.5, 10] });
  assert.throws(() => widgetsOf("type: scenario\nid: w\nscenario: a.yaml\nranges: [0, 1]\n"), /"ranges" must be a object/);
  assert.throws(() => widgetsOf("type: scenario\nid: w\nscenario: a.yaml\nranges:\n"), /"ranges" must be a mapping/);
  assert.throws(() => widgetsOf("type: claims\nid: c\nranges: {a: [0, 1]}\n"), /a claims widget takes no "ranges"/);
});
