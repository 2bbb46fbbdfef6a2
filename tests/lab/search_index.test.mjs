// The site's search index (lab/build/search_index.mjs, written by the build to data/search-index.json): the
// text extraction on rendered chapter Markdown, and the built site's index against the built pages: every step
// of every chapter is a document, under its chapter and anchor, and its text is words only (no HTML tags, no
// TeX, no KaTeX layout, no widget placeholders), holding the prose the page shows.

import assert from "node:assert/strict";
import fs from "node:fs";
import path from "node:path";
import { test } from "node:test";
import { fileURLToPath } from "node:url";

import { createRenderer, renderStep } from "../../lab/build/markdown.mjs";
import { plainText } from "../../lab/build/search_index.mjs";

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), "..", "..");
const SITE = process.env.MMLAB_SITE || path.join(ROOT, "build");

// what must never be left in a document's text: tags, TeX commands and groups, math delimiters, KaTeX's class
// names, the build's placeholders
const NOISE = [/<\/?[a-z][^>]*>/i, /\\[a-zA-Z]{2,}/, /[_^]\{/, /\$/, /\bkatex\b/i, /@@(WIDGET|MATH)\d+@@/, /&[a-z]+;|&#\d+;/i];

function assertClean(text, where) {
  for (const pattern of NOISE) assert.doesNotMatch(text, pattern, `${where}: ${pattern} in ${JSON.stringify(text.slice(0, 300))}`);
}

test("plainText keeps the words of rendered Markdown and drops math, code blocks and tags", () => {
  const md = createRenderer({});
  const markdown = [
    "The track rates $\\omega_R = \\frac{v}{r} + \\frac{W \\omega}{2 r}$ follow from *rolling* without slip & the axle.",
    "",
    "$$\\dot q = S(q)\\,\\nu$$",
    "",
    "```python",
    "def secret_function(): pass",
    "```",
    "",
    "| gain | value |",
    "|---|---|",
    "| $K_1$ | 2.5 |",
    "",
    "A `numpy` call and a [link](sources.html#thesis).",
  ].join("\n");
  const html = renderStep(md, { markdown, bodyLine: 1 }, "test.md", []);
  assert.match(html, /class="katex"/, "the fixture renders math with KaTeX");
  const text = plainText(html);
  assertClean(text, "fixture");
  assert.equal(text, "The track rates follow from rolling without slip & the axle. gain value 2.5 A numpy call and a link.");
});

const chapterFiles = fs.existsSync(path.join(SITE, "index.html"))
  ? fs.readdirSync(SITE).filter((f) => f.endsWith(".html") && f !== "index.html").sort() : [];

test("the built site's search index holds every step of every chapter, with clean text", { skip: !chapterFiles.length && `no site in ${SITE}` }, () => {
  const indexHtml = fs.readFileSync(path.join(SITE, "index.html"), "utf8");
  const config = JSON.parse(/<script type="application\/json" id="mmlab-config">(.*?)<\/script>/s.exec(indexHtml)[1]);
  const indexFile = path.join(SITE, config.search.indexURL.split("?")[0]);
  const bytes = fs.statSync(indexFile).size;
  assert.equal(bytes, config.search.bytes);
  const documents = JSON.parse(fs.readFileSync(indexFile, "utf8"));
  const byUrl = new Map(documents.map((d) => [d.url, d]));
  assert.equal(byUrl.size, documents.length, "one document per step");
  let steps = 0;
  for (const file of chapterFiles) {
    const html = fs.readFileSync(path.join(SITE, file), "utf8");
    const slug = file.replace(/\.html$/, "");
    for (const section of html.split('<section class="step" id="').slice(1)) {
      steps += 1;
      const anchor = section.slice(0, section.indexOf('"'));
      const doc = byUrl.get(`${file}#${anchor}`);
      assert.ok(doc, `${file}#${anchor} is not in the search index`);
      assert.equal(doc.chapter, slug);
      assert.equal(doc.anchor, anchor);
      assertClean(doc.text, `${file}#${anchor}`);
      assertClean(doc.title, `${file}#${anchor} title`);
      // the step's title (its h2, after the step number) and its first plain paragraph are in the document
      const h2 = /<h2 id="[^"]+">(.*?)<\/h2>/s.exec(section)[1];
      assert.equal(doc.title, plainText(h2.replace(/<a class="anchor"[^>]*>.*?<\/a>/, "")), `${file}#${anchor} title`);
      // (a plain paragraph of the step's own prose, before its first widget or table; widgets are indexed by caption)
      const prose = section.slice(0, (section.indexOf('<div class="') + 1 || section.length + 1) - 1);
      const paragraph = [...prose.matchAll(/<p>(.*?)<\/p>/gs)].map((m) => m[1]).find((p) => !/[<&]/.test(p) && p.length > 40);
      if (paragraph) assert.ok(doc.text.includes(paragraph.replace(/\s+/g, " ").trim()), `${file}#${anchor}: "${paragraph.slice(0, 80)}" not in its text`);
    }
  }
  assert.equal(documents.length, steps, "no document for a step that is not in the site");
  // measured: 166 steps in 14 chapters, 365 kB of JSON (see the report); a sanity bound, far above that
  assert.ok(bytes < 2e6, `the search index is ${bytes} bytes`);
});
