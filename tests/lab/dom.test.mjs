// Unit tests of the shared DOM helper (lab/dom.js): HTML escaping, and that it is the only copy.

import assert from "node:assert/strict";
import fs from "node:fs";
import path from "node:path";
import { test } from "node:test";
import { fileURLToPath } from "node:url";

import { escapeHtml } from "../../lab/dom.js";

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), "..", "..");

test("escapeHtml makes text safe as HTML text and in a double-quoted attribute", () => {
  assert.equal(escapeHtml(`<script>alert("x")</script>`), "&lt;script&gt;alert(&quot;x&quot;)&lt;/script&gt;");
  assert.equal(escapeHtml("a & b"), "a &amp; b");
  assert.equal(escapeHtml("&amp;"), "&amp;amp;", "an entity in the text is shown as typed, not decoded");
  // a value cannot close its attribute and add another
  assert.equal(`<span title="${escapeHtml('x" onmouseover="steal()')}">`, '<span title="x&quot; onmouseover=&quot;steal()">');
  // text without special characters is unchanged, and so are quotes the lab never uses around attributes
  assert.equal(escapeHtml("K1 [1/s] ≥ 0, it's"), "K1 [1/s] ≥ 0, it's");
});

test("escapeHtml takes any value as String gives it", () => {
  assert.equal(escapeHtml(3.5), "3.5");
  assert.equal(escapeHtml(null), "null");
  assert.equal(escapeHtml(undefined), "undefined");
  assert.equal(escapeHtml(["<a>", "b"]), "&lt;a&gt;,b");
  assert.equal(escapeHtml(""), "");
});

test("the page modules and the builder use lab/dom.js, with no copy of their own", () => {
  const files = fs.readdirSync(path.join(ROOT, "lab"), { recursive: true })
    .filter((f) => /\.m?js$/.test(f) && path.join("lab", f) !== path.join("lab", "dom.js"));
  const copies = files.filter((f) => {
    const source = fs.readFileSync(path.join(ROOT, "lab", f), "utf8");
    return /function escapeHtml\b|const escape\w* = |\.replace\(\/\[&<>/.test(source);
  });
  assert.deepEqual(copies, [], `escaping written again in: ${copies.join(", ")}`);
  const users = files.filter((f) => /\bescapeHtml\(/.test(fs.readFileSync(path.join(ROOT, "lab", f), "utf8")));
  assert.ok(users.length >= 6, `escapeHtml used in ${users}`);
  for (const f of users) {
    assert.match(fs.readFileSync(path.join(ROOT, "lab", f), "utf8"), /import \{[^}]*\bescapeHtml\b[^}]*\} from "(\.\.?\/)+dom\.js"/, f);
  }
});
