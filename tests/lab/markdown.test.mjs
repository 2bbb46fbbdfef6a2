// Unit tests of the chapter Markdown that need no browser: explicit heading anchors ({#id}), which
// let one page link to a single item of another page's step (sources.html#surface-reading).

import assert from "node:assert/strict";
import { test } from "node:test";

import { createRenderer, renderStatement, renderStep, splitSteps } from "../../lab/build/markdown.mjs";

function render(markdown, anchors = []) {
  return renderStep(createRenderer(), { markdown, bodyLine: 10 }, "pages/99-test.md", [], anchors);
}

test("a ### heading ending in {#id} gets that id, without the marker; other headings get none", () => {
  const anchors = [];
  const html = render("### The surface, $s = \\Lambda e + \\dot e$ {#surface-reading}\n\nText.\n\n### Plain heading\n", anchors);
  assert.match(html, /<h3 id="surface-reading">The surface, <span class="katex">/);
  assert.doesNotMatch(html, /\{#/);
  assert.match(html, /<h3>Plain heading<\/h3>/);
  assert.deepEqual(anchors, [{ id: "surface-reading", line: 10 }]);
  assert.match(render("#### Deeper {#deeper-item}\n"), /<h4 id="deeper-item">Deeper<\/h4>/);
});

test("an anchor must be well formed, unique in the chapter, on a ### heading and at its end", () => {
  assert.throws(() => render("### A {#Bad_Id}\n"), /pages\/99-test\.md:10: \{#Bad_Id\}: an anchor is lowercase letters/);
  assert.throws(() => render("### A {#a--b}\n"), /an anchor is lowercase letters/);
  const anchors = [];
  render("### A {#same}\n", anchors);
  assert.throws(() => render("Text.\n\n### B {#same}\n", anchors), /pages\/99-test\.md:12: \{#same\}: the anchor is used twice/);
  assert.throws(() => render("# Title {#top}\n"), /explicit anchors go on ### \(or lower\) headings/);
  assert.throws(() => splitSteps("## A step {#step-id}\n\nText.\n", 5, "pages/99-test.md"),
    /pages\/99-test\.md:5: a step's id comes from its '## ' title/);
  // the marker is only an anchor at the end of the heading; elsewhere it is text
  assert.match(render("### A {#x} in the middle\n"), /<h3>A \{#x\} in the middle<\/h3>/);
});

test("a statement's anchored headings keep their ids when they move under the chapter's", () => {
  const html = renderStatement(createRenderer(), "# Exercise\n\n## Part {#part-one}\n\nText.\n", "exercises/x/statement.md");
  assert.match(html, /<h4 id="part-one">Part<\/h4>/);
});

test("a figure widget needs a known figure, a caption and an alt text that says what it shows", () => {
  const md = createRenderer({ figures: ["base-from-above"] });
  const step = (body) => renderStep(md, { markdown: body, bodyLine: 10 }, "pages/99-test.md", []);
  const block = (lines) => "```widget\n" + lines.join("\n") + "\n```\n";
  const good = ["type: figure", "id: f", "figure: base-from-above", "caption: The base.",
    "alt: The base seen from above, with its frames."];
  const widgets = [];
  renderStep(md, { markdown: block(good), bodyLine: 10 }, "pages/99-test.md", widgets);
  assert.equal(widgets[0].figure, "base-from-above");
  assert.throws(() => step(block(good.filter((l) => !l.startsWith("alt")))), /a figure widget needs "alt"/);
  assert.throws(() => step(block(good.map((l) => (l.startsWith("figure") ? "figure: nope" : l)))),
    /no figure "nope".*known: base-from-above/);
  assert.throws(() => step(block(good.map((l) => (l.startsWith("alt") ? "alt: A base." : l)))), /alt text says what/);
  assert.throws(() => step(block([...good, "scenario: x.yaml"])), /a figure widget takes no "scenario"/);
});

test("a claims widget takes an id and an optional caption, nothing else", () => {
  const md = createRenderer();
  const block = (lines) => "```widget\n" + lines.join("\n") + "\n```\n";
  const widgets = [];
  const html = renderStep(md, { markdown: block(["type: claims", "id: verdicts", "caption: The verdicts."]), bodyLine: 10 },
    "pages/99-test.md", widgets);
  assert.equal(html.trim(), "@@WIDGET0@@");
  assert.deepEqual([widgets[0].type, widgets[0].id, widgets[0].caption], ["claims", "verdicts", "The verdicts."]);
  const step = (body) => renderStep(md, { markdown: body, bodyLine: 10 }, "pages/99-test.md", []);
  assert.throws(() => step(block(["type: claims"])), /a claims widget needs "id"/);
  assert.throws(() => step(block(["type: claims", "id: v", "scenario: base_circle.yaml"])),
    /a claims widget takes no "scenario"; its fields: type, id, caption/);
});
