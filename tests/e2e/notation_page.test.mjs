// The notation chapter: its tables carry their anchors, every chapter points to it, and every
// link between pages of the built site (a step or an item of another chapter) names an element there.

import assert from "node:assert/strict";
import fs from "node:fs";
import path from "node:path";
import { test } from "node:test";

import { SITE } from "./helpers.mjs";

const html = (name) => fs.readFileSync(path.join(SITE, name), "utf8");
const pages = () => fs.readdirSync(SITE).filter((f) => f.endsWith(".html"));
const idsOf = (name) => new Set([...html(name).matchAll(/\sid="([^"]+)"/g)].map((m) => m[1]));

test("the notation chapter has one anchored table per topic", () => {
  const ids = idsOf("notation.html");
  for (const id of ["notation-base", "notation-arm", "notation-robot", "notation-dynamics", "notation-control",
    "notation-torque-loop", "notation-mm-control", "notation-cmac", "notation-runs", "notation-thesis"]) {
    assert.ok(ids.has(id), `notation.html has no #${id}`);
  }
  assert.ok((html("notation.html").match(/<table/g) || []).length >= 10, "the notation chapter's tables are missing");
});

test("every chapter points to the notation table", () => {
  const chapters = pages().filter((p) => p !== "index.html" && p !== "notation.html" && html(p).includes('class="step'));
  assert.ok(chapters.length >= 9, `only ${chapters.length} chapters`);
  const without = chapters.filter((p) => !html(p).includes('href="notation.html"'));
  assert.deepEqual(without, []);
});

test("every link to a step or an item of another page names an element of that page", () => {
  const ids = Object.fromEntries(pages().map((p) => [p, idsOf(p)]));
  const broken = [];
  for (const page of pages()) {
    for (const [, target, id] of html(page).matchAll(/\shref="([a-z0-9-]+\.html)#([^"]+)"/g)) {
      if (!ids[target]) broken.push(`${page}: ${target} (no such page)`);
      else if (!ids[target].has(decodeURIComponent(id))) broken.push(`${page}: ${target}#${id}`);
    }
  }
  assert.deepEqual(broken, []);
});
