// The site build's cache (lab/build/cache.mjs, lab/build/incremental.mjs; lab issue 15, the instructor loop), on a
// temporary course built with --pages/--scenarios/--exercises/--cache: one chapter with two cheap widgets (the
// kinematic base's circle, base_circle.yaml, and a variant that extends it), a quote of another scenario's value
// and one exercise.  What it guards: a rebuild with nothing changed computes nothing and serves the same bytes; an
// edit recomputes exactly what reads the edited file (a parent's edit reaches its variant; the exercise's statement
// only the exercises' data); an edit undone reuses the first result; a bad value fails the build with the file's
// and field's own message and stores nothing; a changed py_core (a copy, put first on PYTHONPATH) redoes every bake.
// Runtime: 12.5-14.3 s measured on a quiet machine (77 s with the two cores heavily shared): eleven small builds,
// most of each starting CPython.

import assert from "node:assert/strict";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { after, before, test } from "node:test";
import { fileURLToPath } from "node:url";

import { scenarioClosure } from "../../lab/build/cache.mjs";
import { build } from "../../lab/build/build.mjs";

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), "..", "..");

const PAGE = `---
title: "Two circles"
order: 1
slug: circles
---

## The circles

The open-loop base turns its right sprocket at {{ base_drive.controller.rate_right }}.

\`\`\`widget
type: scenario
id: circle
scenario: base_circle.yaml
views: [metrics]
controls: [reference.radius]
\`\`\`

\`\`\`widget
type: scenario
id: offset
scenario: circle_offset.yaml
views: [metrics]
controls: [initial_offset.lateral]
\`\`\`

\`\`\`widget
type: exercise
id: rates
exercise: track_rates
\`\`\`
`;

const VARIANT = `extends: base_circle.yaml
title: "The circle from a larger lateral offset"
changes:
  initial_offset.lateral: {value: 0.4, source: assumed, why: "a test's variant"}
`;

let course;
const files = {};

function buildCourse(extra = []) {
  return build(["--out", files.site, "--runtime", "bundled", "--cache", files.cache,
    ...["pages", "scenarios", "exercises"].flatMap((d) => [`--${d}`, path.join(course, d)]), ...extra]);
}

const computed = (result, kind) => (result.cache[kind] || { computed: 0 }).computed;
const reused = (result, kind) => (result.cache[kind] || { reused: 0 }).reused;
const payload = (name) => JSON.parse(fs.readFileSync(path.join(files.site, "data", `circles--${name}.json`), "utf8"));
const edit = (file, from, to) => {
  const text = fs.readFileSync(file, "utf8");
  assert.ok(text.includes(from), `${file} holds ${from}`);
  fs.writeFileSync(file, text.replace(from, to));
};

before(() => {
  course = fs.mkdtempSync(path.join(os.tmpdir(), "mmlab-cache-"));
  for (const dir of ["pages", "scenarios", "exercises"]) fs.mkdirSync(path.join(course, dir));
  fs.writeFileSync(path.join(course, "pages", "01-circles.md"), PAGE);
  for (const name of ["base_circle.yaml", "base_drive.yaml"]) fs.copyFileSync(path.join(ROOT, "scenarios", name), path.join(course, "scenarios", name));
  fs.writeFileSync(path.join(course, "scenarios", "circle_offset.yaml"), VARIANT);
  fs.cpSync(path.join(ROOT, "exercises", "track_rates"), path.join(course, "exercises", "track_rates"), { recursive: true });
  // dated a minute back: an input modified within a second of a run's start is taken as saved while it ran, and its
  // output is not stored (lab/build/cache.mjs storeRecorded)
  const past = new Date(Date.now() - 60e3);
  for (const dir of ["pages", "scenarios", "exercises"]) {
    for (const name of ["", ...fs.readdirSync(path.join(course, dir), { recursive: true })]) fs.utimesSync(path.join(course, dir, name), past, past);
  }
  Object.assign(files, { site: path.join(course, "site"), cache: path.join(course, "cache"),
    circle: path.join(course, "scenarios", "base_circle.yaml"), statement: path.join(course, "exercises", "track_rates", "statement.md") });
});

after(() => fs.rmSync(course, { recursive: true, force: true }));

test("a variant's inputs are its file and every file it extends", () => {
  const closure = scenarioClosure(path.join(course, "scenarios", "circle_offset.yaml")).map(([f]) => path.basename(f));
  assert.deepEqual(closure, ["circle_offset.yaml", "base_circle.yaml"]);
});

test("the cache recomputes what an edit touches, and only that, and never serves a stale result", () => {
  const cold = buildCourse();
  assert.equal(computed(cold, "bake"), 2);
  assert.equal(computed(cold, "quote"), 1);
  assert.equal(computed(cold, "exercises"), 1);
  const first = { circle: payload("circle"), offset: payload("offset"), html: fs.readFileSync(path.join(files.site, "circles.html"), "utf8") };
  assert.equal(first.circle.request.scenario.reference.radius.value, 1);
  assert.equal(first.offset.request.scenario.initial_offset.lateral.value, 0.4);

  const again = buildCourse();
  for (const kind of Object.keys(again.cache)) assert.equal(computed(again, kind), 0, `nothing changed, yet a ${kind} was computed`);
  assert.deepEqual(payload("circle"), first.circle, "the same payload");
  assert.equal(fs.readFileSync(path.join(files.site, "circles.html"), "utf8"), first.html);

  // the parent's radius: both bakes (the variant extends it), the quote (another file) and the exercises untouched
  edit(files.circle, "radius: {value: 1.0,", "radius: {value: 1.5,");
  const edited = buildCourse();
  assert.equal(computed(edited, "bake"), 2);
  assert.equal(computed(edited, "quote"), 0);
  assert.equal(computed(edited, "exercises"), 0);
  assert.equal(payload("circle").request.scenario.reference.radius.value, 1.5);
  assert.equal(payload("offset").request.scenario.reference.radius.value, 1.5, "the variant follows its parent");
  assert.notDeepEqual(payload("circle").series, first.circle.series, "the run itself changed");

  // the exercise's statement: only the exercises' data (a recorded entry: the files mmlab exercises read)
  edit(files.statement, "Model the tracks", "Edited: model the tracks");
  const statement = buildCourse();
  assert.equal(computed(statement, "exercises"), 1);
  assert.equal(computed(statement, "bake"), 0);
  assert.match(fs.readFileSync(path.join(files.site, "circles.html"), "utf8"), /Edited: /);

  // undone: the first results come back from the cache, byte for byte
  edit(files.circle, "radius: {value: 1.5,", "radius: {value: 1.0,");
  const undone = buildCourse();
  assert.equal(computed(undone, "bake"), 0);
  assert.equal(reused(undone, "bake"), 2);
  assert.deepEqual(payload("circle"), first.circle);

  // a bad value: the build fails with the scenario's own message, the site stays, nothing is stored for it
  edit(files.circle, "radius: {value: 1.0,", "radius: {value: -1,");
  assert.throws(() => buildCourse(), (error) => {
    assert.match(error.message, /^baking the widgets: mmlab bake-batch failed \(exit 2\)/);
    assert.ok(error.details.some((line) => /base_circle\.yaml: reference\.radius: -1: must be >= 0\.2/.test(line)), error.details.join("\n"));
    assert.ok(!error.details.some((line) => /^warning: /.test(line)), "warnings are not part of the error");
    return true;
  });
  assert.deepEqual(payload("circle"), first.circle, "the last good site stays");
  edit(files.circle, "radius: {value: -1,", "radius: {value: 1.0,");
  assert.equal(computed(buildCourse(), "bake"), 0, "the good bakes were kept");
});

test("a changed py_core (a copy first on PYTHONPATH) redoes every bake, and says so", () => {
  const core = path.join(course, "core");
  fs.cpSync(path.join(ROOT, "py_core", "mmlab"), path.join(core, "mmlab"), { recursive: true,
    filter: (source) => !source.includes("__pycache__") });
  const saved = process.env.PYTHONPATH;
  const lines = [];
  const log = console.log;
  buildCourse(); // with the lab's own core (so that this test alone has a cache to start from)
  process.env.PYTHONPATH = core;
  try {
    // the same sources in another folder: the same key (the sources' bytes and paths inside the package)
    assert.equal(computed(buildCourse(), "bake"), 0);
    fs.appendFileSync(path.join(core, "mmlab", "sim", "__init__.py"), "\n# an edit of the core (tests/lab/build_cache.test.mjs)\n");
    console.log = (text) => lines.push(String(text));
    const changed = buildCourse();
    console.log = log;
    assert.equal(computed(changed, "bake"), 2);
    assert.equal(computed(changed, "quote"), 1);
    assert.equal(changed.coreChanged, true);
    assert.ok(lines.some((l) => /py_core\/mmlab .* changed since the last build: every bake, table and figure is computed again/.test(l)), lines.join("\n"));
  } finally {
    console.log = log;
    if (saved === undefined) delete process.env.PYTHONPATH;
    else process.env.PYTHONPATH = saved;
  }
});
