// The pure parts of a widget's kept state, links and exports (lab/chapter/hash.js, lab/widgets/widget_state.js,
// lab/widgets/widget_exports.js): the hash format round-trips any value text and leaves the step where the step
// navigation looks for it; a stored entry keeps only this widget's controls with the right JSON types; the CSV has
// the time first, units in the header, one row per time step and no series of another length in its columns; the
// scenario variant is the shape read_yaml reads (a quantity whole with its provenance, a choice or flag bare).
// The browser side (reloads, links opened, downloads) is tests/e2e/widget_state.test.mjs.

import assert from "node:assert/strict";
import { test } from "node:test";

import { buildHash, parseHash, stepOfHash, withoutWidget } from "../../lab/chapter/hash.js";
import { runCsv, seriesUnit, timeKey, variantFileName, variantOf, variantYaml } from "../../lab/widgets/widget_exports.js";
import { cleanStoredState, valueText } from "../../lab/widgets/widget_state.js";

const SPECS = [
  { path: "controller.gains.K1", type: "number", label: "K1", value: 2 },
  { path: "distribution.weights", type: "vector", label: "weights", value: [1] },
  { path: "communication.adjacency", type: "matrix", label: "adjacency", value: [[0, 1], [1, 0]] },
  { path: "bases.law", type: "choice", label: "law", value: "tracking", options: ["tracking", "consensus"] },
  { path: "controller.cmac.online", type: "flag", label: "online", value: true, options: [true, false] },
];

test("a hash carries the step first and each widget's values, any text round-tripping", () => {
  const values = [["controller.gains.K1", "2.5"], ["odd&key=x", "a=b&c #d %25 ü"], ["communication.adjacency", "0, 1; 1, 0"]];
  const hash = buildHash("try-it-the-kinematic-law-alone", [["kinematic", values], ["other", []]]);
  assert.equal(hash.split("&")[0], "try-it-the-kinematic-law-alone");
  assert.equal(stepOfHash(`#${hash}`), "try-it-the-kinematic-law-alone");
  const parsed = parseHash(`#${hash}`);
  assert.deepEqual(parsed.widgets.get("kinematic"), values);
  assert.deepEqual(parsed.widgets.get("other"), []);
  // no step, a plain step, a step-number hash, and parts before any widget
  assert.equal(parseHash("#&w=kinematic&a=1").step, "");
  assert.deepEqual(parseHash("#&w=kinematic&a=1").widgets.get("kinematic"), [["a", "1"]]);
  assert.equal(stepOfHash("#step-3"), "step-3");
  assert.equal(parseHash("#w=kinematic&a=1").step, "", "a hash opening on a widget part has no step");
  assert.deepEqual(parseHash("#s&x=1&w=k").stray, [["x", "1"]]);
  assert.equal(parseHash("#s&w=k&a=%E0%A4%A").widgets.get("k")[0][1], "%E0%A4%A", "bad percent-encoding is kept as written");
  // dropping one widget's group keeps the step and the others
  assert.equal(withoutWidget(`#${hash}`, "kinematic"), "try-it-the-kinematic-law-alone&w=other");
  assert.equal(withoutWidget("#s&w=k&a=1", "k"), "s");
});

test("values as typed text: lists joined as a student would type them, exactly", () => {
  assert.equal(valueText(SPECS[0], 0.1 + 0.2), "0.30000000000000004");
  assert.equal(valueText(SPECS[1], [1, 2.5]), "1, 2.5");
  assert.equal(valueText(SPECS[2], [[0, 1], [1, 0]]), "0, 1; 1, 0");
  assert.equal(valueText(SPECS[4], false), "false");
});

test("a stored entry keeps only this widget's controls, each with its control's JSON type", () => {
  assert.equal(cleanStoredState([1, 2], SPECS), null);
  assert.equal(cleanStoredState({ controls: [1] }, SPECS), null);
  assert.equal(cleanStoredState(JSON.parse('{"__proto__": {"controls": {"controller.gains.K1": 3}}}'), SPECS), null);
  // as JSON.parse gives it: "__proto__" an own key
  const stored = '{"controls": {"controller.gains.K1": 3, "distribution.weights": [1, 2], "communication.adjacency": [[0, 1], [1, "x"]], ' +
    '"bases.law": 4, "controller.cmac.online": false, "gone.path": 1, "__proto__": 2}}';
  const clean = cleanStoredState(JSON.parse(stored), SPECS);
  assert.deepEqual(clean.controls, { "controller.gains.K1": 3, "distribution.weights": [1, 2], "controller.cmac.online": false });
  assert.deepEqual(clean.dropped.map((d) => d.split(":")[0]).sort(), ["__proto__", "bases.law", "communication.adjacency", "gone.path"]);
  assert.equal(cleanStoredState({ controls: { "controller.gains.K1": Infinity } }, SPECS).dropped.length, 1);
});

const PAYLOAD = {
  scenario: { title: "A circle", source: "scenarios/base_circle.yaml", overrides: { "controller.gains.K1": 3, "distribution.weights": [1, 2] } },
  series: { t: [0, 0.5, 1], x: [1, null, 3], "a,b": [4, 5, 6], layer: [1, 2], phi: [0.25, 0.5] },
  units: { t: "s", x: "m" },
  views: { errors: { type: "line", x: "t", x_unit: "s", series: [{ key: "a,b", unit: "rad" }] } },
  view_order: ["errors"],
};

test("the CSV of a run: time first, units in the header, one row per time step, other lengths named not tabled", () => {
  const csv = runCsv(PAYLOAD, { origin: "live", specs: SPECS });
  const lines = csv.text.trimEnd().split("\n");
  assert.equal(lines[0], "# A circle (scenarios/base_circle.yaml), live run, changes: controller.gains.K1 = 3, distribution.weights = 1, 2");
  assert.equal(lines[1], "# not in the columns (not one value per time step): layer (2 values), phi (2 values)");
  assert.equal(lines[2], 't [s],x [m],"a,b [rad]"', "the unit comes from the payload's units or a plot's series; a comma quotes the cell");
  assert.deepEqual(lines.slice(3), ["0,1,4", "0.5,,5", "1,3,6"], "a missing value is an empty cell");
  assert.deepEqual([csv.rows, csv.columns], [3, 3]);
  // a sweep (no t): the first line plot's x axis comes first
  const sweep = { scenario: { title: "Arm", source: "s.yaml", overrides: {} }, series: { w: [1, 2], sweep: [0, 1] }, units: {},
    views: { w: { type: "line", x: "sweep", x_unit: "rad", series: [{ key: "w", unit: "" }] } }, view_order: ["w"] };
  assert.equal(timeKey(sweep), "sweep");
  assert.equal(seriesUnit(sweep, "sweep"), "rad");
  assert.equal(runCsv(sweep).text.split("\n")[1], "sweep [rad],w");
  assert.match(runCsv(sweep).text.split("\n")[0], /baked run, the scenario's own values$/);
});

test("the scenario variant: extends the file, each quantity whole with its reason, choices and flags bare", async () => {
  const overrides = { "controller.gains.K1": 3, "distribution.weights": [1, 2], "bases.law": "consensus", "controller.cmac.online": false };
  const variant = variantOf({ source: "scenarios/base_circle.yaml", title: "A circle", specs: SPECS, overrides, why: "  tried in\nclass " });
  assert.deepEqual(variant, {
    extends: "base_circle.yaml",
    title: "A circle (changed in the page: K1 = 3, weights = 1, 2, law = consensus, online = false)",
    changes: {
      "controller.gains.K1": { value: 3, source: "assumed", why: "tried in class" },
      "distribution.weights": { value: [1, 2], source: "assumed", why: "tried in class" },
      "bases.law": "consensus",
      "controller.cmac.online": false,
    },
  });
  assert.throws(() => variantOf({ source: "s.yaml", title: "t", specs: SPECS, overrides, why: " " }), /need a reason/);
  const text = await variantYaml(variant, { fileName: variantFileName("scenarios/base_circle.yaml", "kinematic") });
  assert.match(text, /^# A variant of base_circle\.yaml\.\n# Put it beside base_circle\.yaml \(in scenarios\/\) and check it: python -m mmlab validate scenarios\/base_circle_kinematic\.yaml\n/);
  assert.match(text, /\n {2}controller\.gains\.K1: \{value: 3, source: assumed, why: tried in class\}\n/);
  assert.match(text, /\n {2}controller\.cmac\.online: false\n/);
});
