// The build's markup for screen readers (lab issue 15, item 2), without a browser: a table header that holds only math
// is named with the formula's spoken form, an exercise statement's headings move under the heading they sit below,
// table regions get names no other region of the page has, and every step's previous/next navigation its own name.
// tests/e2e/axe.test.mjs checks the same on the built pages with axe-core.

import assert from "node:assert/strict";
import { test } from "node:test";

import { createRenderer, renderStatement, renderStep, shiftHeadings, spokenMath } from "../../lab/build/markdown.mjs";
import { chapterPage, scrollableTables } from "../../lab/build/templates.mjs";

const render = (markdown) => renderStep(createRenderer(), { markdown, bodyLine: 1 }, "pages/99-test.md", []);
const headerCells = (html) => [...html.matchAll(/<th\b[^>]*>([\s\S]*?)<\/th>/g)].map((m) => m[1]);

test("a header cell holding only math names its formula (aria-label on <math>, KaTeX's spoken form); others are left alone", () => {
  const html = render("| $i$ | $\\alpha_i$ | $a$ [m] | plain |\n|---|---|---|---|\n| 1 | $\\pi/2$ | 0 | x |\n");
  const [i, alpha, withText, plain] = headerCells(html);
  assert.match(i, /<math aria-label="i" xmlns=/);
  assert.match(alpha, /<math aria-label="alpha, start subscript, i, end subscript" xmlns=/);
  assert.doesNotMatch(withText, /aria-label/, "a header with text beside its math has a name already");
  assert.equal(plain, "plain");
  assert.doesNotMatch(html.slice(html.indexOf("<tbody>")), /aria-label/, "data cells keep their MathML as it is");
  // the spoken form reads the TeX from the MathML annotation, entities decoded, TeX's backslashes dropped
  assert.equal(spokenMath('<math><annotation encoding="application/x-tex">\\vartheta_i &lt; 1</annotation></math>'),
    "vartheta, start subscript, i, end subscript, is less than, 1");
});

test("an exercise statement's headings: two levels under the chapter's, or one where the step is the exercise", () => {
  const html = renderStatement(createRenderer(), "# Exercise: rates\n\n## Task {#task}\n\n### Hint\n", "exercises/x/statement.md");
  assert.match(html, /<h4 id="task">Task<\/h4>/);
  assert.match(html, /<h5>Hint<\/h5>/);
  // the build moves them up one level when the widget repeats no title (lab/build/build.mjs, exerciseHtml)
  assert.equal(shiftHeadings(html, -1).match(/<\/?h\d/g).join(" "), "<h3 </h3 <h4 </h4");
  assert.equal(shiftHeadings("<h1>a</h1><h6>b</h6>", -1), "<h1>a</h1><h5>b</h5>", "kept within h1..h6");
  assert.equal(shiftHeadings("<h6>b</h6><hr>", 2), "<h6>b</h6><hr>");
});

test("table regions are named 'Table [n] under <heading>', unique on the page and unlike their step's name", () => {
  const html = scrollableTables('<table><tr><td>1</td></tr></table><h3 id="part">Part</h3><table></table><table></table>', "s-title");
  const regions = [...html.matchAll(/role="region" tabindex="0" aria-labelledby="([^"]+)">(<span id="([^"]+)" hidden>([^<]*)<\/span>)?/g)];
  assert.deepEqual(regions.map((m) => m[1]), ["s-title-table-1 s-title", "part-table-1 part", "part-table-2 part"]);
  assert.deepEqual(regions.map((m) => [m[3], m[4]]), [["s-title-table-1", "Table under"], ["part-table-1", "Table under"], ["part-table-2", "Table 2 under"]]);
});

test("a chapter page: the skip link comes first, each step's navigation has its own name", () => {
  const steps = [1, 2, 3].map((n) => ({ id: `s${n}`, number: n, titleHtml: `Step ${n}`, html: "<p>text</p>" }));
  const chapter = { htmlSteps: steps, front: { title: "T" }, titleHtml: "T", slug: "t", version: "v", hasWidgets: false, hasMeshcat: false };
  const html = chapterPage({ chapter, index: 0, chapters: [chapter], config: {}, importMap: null });
  const body = html.slice(html.indexOf("<body>"));
  assert.match(body, /^<body>\s*<a class="skip-link" href="#s1">Skip to the chapter<\/a>/, "the first thing in the body");
  assert.equal(body.indexOf("<a "), body.indexOf('<a class="skip-link"'), "no link before it");
  const names = [...html.matchAll(/<nav class="step-nav" aria-label="([^"]+)"/g)].map((m) => m[1]);
  assert.deepEqual(names, ["Step 1: previous and next", "Step 2: previous and next", "Step 3: previous and next"]);
});
