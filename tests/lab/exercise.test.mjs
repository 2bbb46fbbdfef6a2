// Unit tests of the exercise widget's pieces that need no browser: the exercise directive and the
// statement rendering of the build, the import map of the npm modules (one copy of each package),
// and the widget's time limit, hint split and saved-work rules.

import assert from "node:assert/strict";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { test } from "node:test";
import { fileURLToPath } from "node:url";

import { createRenderer, renderStatement, renderStep } from "../../lab/build/markdown.mjs";
import { collectVendorModules, importsOf, isBare, VendorError } from "../../lab/build/vendor_modules.mjs";
import { checkTimeLimitMs, initialWork, parseSaved, splitHint } from "../../lab/widgets/exercise_widget.js";

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), "..", "..");
const EXERCISES = { track_rates: {}, arm_kinematics: {} };

function renderWidget(block) {
  const md = createRenderer({ exercises: EXERCISES });
  const widgets = [];
  renderStep(md, { markdown: `Text.\n\n\`\`\`widget\n${block}\n\`\`\`\n`, bodyLine: 10 }, "pages/99-test.md", widgets);
  return widgets;
}

test("an exercise widget names an exercise folder; an unknown name fails with file:line and the known names", () => {
  const [widget] = renderWidget("type: exercise\nid: tr\nexercise: track_rates");
  assert.equal(widget.exercise, "track_rates");
  assert.equal(widget.line, 12);
  assert.throws(() => renderWidget("type: exercise\nid: tr\nexercise: track_rate"),
    /^Error: pages\/99-test\.md:12: no exercise "track_rate" in exercises\/; known: arm_kinematics, track_rates$/);
  assert.throws(() => renderWidget("type: exercise\nid: tr"), /pages\/99-test\.md:12: an exercise widget needs "exercise"/);
  assert.throws(() => renderWidget("type: exercise\nid: tr\nexercise: track_rates\nscenario: base_circle.yaml"),
    /an exercise widget takes no "scenario"; its fields: type, id, exercise, caption/);
  const plain = createRenderer();
  assert.throws(() => renderStep(plain, { markdown: "```widget\ntype: exercise\nid: a\nexercise: track_rates\n```\n", bodyLine: 1 }, "x.md", []),
    /exercise widgets are not allowed here/);
});

test("a statement renders with KaTeX, without its title, its headings under the chapter's", () => {
  const md = createRenderer({ exercises: EXERCISES });
  const html = renderStatement(md, "# Exercise: rates\n\nThe speed is $v = r\\omega$.\n\n## Part one\n\n$$x = 1$$\n", "exercises/x/statement.md");
  assert.doesNotMatch(html, /Exercise: rates/);
  assert.match(html, /<h4>Part one<\/h4>/);
  assert.match(html, /class="katex"/);
  assert.match(html, /<div class="math-display">/);
  assert.throws(() => renderStatement(md, "# T\n\nBad $x\n", "exercises/x/statement.md"), /exercises\/x\/statement\.md:3: unclosed \$ math/);
  assert.throws(() => renderStatement(md, "Text\n\n```widget\ntype: exercise\nid: a\nexercise: track_rates\n```\n", "exercises/x/statement.md"),
    /exercises\/x\/statement\.md:3: an exercise statement cannot hold widget blocks/);
});

test("the import map sends every package CodeMirror needs to one file, one version each", () => {
  assert.deepEqual(importsOf('import { a,\n  b } from "@codemirror/state";\nexport * from \'./x.js\';\nimport "side";\nconst m = import("lazy");\n// see `@context x from "module"`'),
    ["@codemirror/state", "./x.js", "side", "lazy"]);
  assert.ok(isBare("@codemirror/view") && isBare("crelt") && !isBare("./a.js") && !isBare("../a.js") && !isBare("https://x/y.js"));
  const collected = collectVendorModules(ROOT, [path.join(ROOT, "lab", "views", "code_editor.js")]);
  for (const name of ["@codemirror/state", "@codemirror/view", "@codemirror/language", "@codemirror/commands", "@codemirror/lang-python", "@lezer/python"]) {
    assert.ok(collected.imports[name], `${name} is not in the import map`);
    assert.match(collected.imports[name], new RegExp(`^\\./assets/vendor/npm/${name}@\\d+\\.\\d+\\.\\d+/`));
  }
  const stateFiles = collected.files.filter((f) => f.url.startsWith("@codemirror/state@"));
  assert.equal(stateFiles.length, 1, "one copy of @codemirror/state");
  assert.ok(collected.files.every((f) => !f.from.endsWith(".cjs")), "only ES modules are served");
});

test("two installed versions of one package fail the build", () => {
  const root = fs.mkdtempSync(path.join(os.tmpdir(), "mmlab-vendor-"));
  const pkg = (dir, name, version, source, deps = "") => {
    fs.mkdirSync(dir, { recursive: true });
    fs.writeFileSync(path.join(dir, "package.json"), JSON.stringify({ name, version, exports: { import: "./index.js" } }));
    fs.writeFileSync(path.join(dir, "index.js"), deps + source);
  };
  pkg(path.join(root, "node_modules", "core"), "core", "1.0.0", "export const a = 1;\n");
  pkg(path.join(root, "node_modules", "ext"), "ext", "1.0.0", "export const b = 1;\n", 'import { a } from "core";\n');
  pkg(path.join(root, "node_modules", "ext", "node_modules", "core"), "core", "2.0.0", "export const a = 2;\n");
  fs.mkdirSync(path.join(root, "lab"));
  fs.writeFileSync(path.join(root, "lab", "main.js"), 'import { a } from "core";\nimport { b } from "ext";\n');
  assert.throws(() => collectVendorModules(root, [path.join(root, "lab", "main.js")]),
    (error) => error instanceof VendorError && /two versions of core are installed \(1\.0\.0 .*2\.0\.0/.test(error.message));
  fs.writeFileSync(path.join(root, "lab", "main.js"), 'import { z } from "missing";\n');
  assert.throws(() => collectVendorModules(root, [path.join(root, "lab", "main.js")]), /lab\/main\.js: imports "missing", which is not installed/);
  fs.rmSync(root, { recursive: true, force: true });
});

test("a Check's time limit is the sum of its checks' limits and a margin", () => {
  assert.equal(checkTimeLimitMs([{ time_limit: 5 }, { time_limit: 10 }], 3000), 18000);
  assert.equal(checkTimeLimitMs([{ time_limit: 0.5 }]), 3500);
});

test("a failed check's output splits into its message and its hint", () => {
  assert.deepEqual(splitHint("f(1) returned 2; expected 3\nHint: add one"), { message: "f(1) returned 2; expected 3", hint: "add one" });
  assert.deepEqual(splitHint("passed"), { message: "passed", hint: "" });
  assert.deepEqual(splitHint("a\nHint: b\nHint: c"), { message: "a\nHint: b", hint: "c" });
});

test("saved work: kept as it was saved, and a changed starter announced unless the copy is the starter", () => {
  assert.equal(parseSaved(null), null);
  assert.equal(parseSaved("not json"), null);
  assert.equal(parseSaved('{"code": 3}'), null);
  const saved = parseSaved('{"code": "x = 1\\n", "version": "aaa", "savedAt": "2024-01-01T00:00:00Z"}');
  assert.deepEqual(initialWork(null, "starter", "bbb"), { code: "starter", baseVersion: "bbb", starterChanged: false });
  assert.deepEqual(initialWork(saved, "starter", "aaa"),
    { code: "x = 1\n", baseVersion: "aaa", starterChanged: false, savedAt: "2024-01-01T00:00:00Z" });
  assert.deepEqual(initialWork(saved, "starter", "bbb"),
    { code: "x = 1\n", baseVersion: "aaa", starterChanged: true, savedAt: "2024-01-01T00:00:00Z" });
  assert.equal(initialWork({ ...saved, code: "starter" }, "starter", "bbb").starterChanged, false);
});
