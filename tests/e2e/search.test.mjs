// The search box in the site header (lab/chapter/search.js over the build's data/search-index.json): nothing of
// it loads before the box is focused; a word of one step's prose (taken from the built chapter page, the rarest
// word of its paragraphs across all chapter pages) finds that step's link, reached and followed with the keyboard;
// a word that is nowhere says "no results"; Escape closes the results.

import assert from "node:assert/strict";
import fs from "node:fs";
import path from "node:path";
import { test } from "node:test";

import { newPage, SITE, siteAndBrowser } from "./helpers.mjs";

const shared = siteAndBrowser();
// the console problems but the one a chapter page has offline: its runtime's probe of the CDN, which this machine cannot reach
const offline = (problems) => problems.filter((p) => !/Failed to load resource: net::ERR_NAME_NOT_RESOLVED/.test(p));

const pages = fs.readdirSync(SITE).filter((f) => f.endsWith(".html") && f !== "index.html")
  .map((file) => ({ file, html: fs.readFileSync(path.join(SITE, file), "utf8") }));
const wordsOf = (html) => html.replace(/<[^>]*>/g, " ").toLowerCase().match(/[a-z]{7,}/g) || [];

/** A word of a step of `file`'s paragraphs (their text before any math) that no other step has, and the step's id. */
function rareWord(file) {
  const counts = new Map();
  const sections = pages.flatMap((p) => p.html.split('<section class="step" id="').slice(1).map((s) => ({ file: p.file, s })));
  for (const { s } of sections) for (const w of new Set(wordsOf(s))) counts.set(w, (counts.get(w) || 0) + 1);
  for (const { file: f, s } of sections.filter((x) => x.file === file)) {
    const prose = [...s.matchAll(/<p>(.*?)<\/p>/gs)].map((m) => m[1].split('<span class="katex')[0]).join(" ");
    const word = wordsOf(prose).find((w) => counts.get(w) === 1);
    if (word) return { word, step: s.slice(0, s.indexOf('"')) };
  }
  throw new Error(`no step of ${file} has a word of its own`);
}

test("the search loads on first focus, finds a step by a word of its text, and is keyboard usable", async () => {
  const { word, step } = rareWord("base-kinematics.html");
  const page = await newPage(shared.browser, { python: false });
  const fetched = [];
  page.on("request", (request) => fetched.push(new URL(request.url()).pathname));
  await page.goto(shared.site.url);
  const box = page.getByLabel("Search", { exact: true });
  await page.waitForTimeout(300);
  assert.ok(!fetched.some((p) => /search-index|minisearch/.test(p)), "nothing of the search loads before the box is used");
  await box.focus();
  await page.waitForSelector(".site-search[data-state=ready]");
  assert.ok(fetched.some((p) => p.endsWith("/data/search-index.json")) && fetched.some((p) => p.includes("/minisearch@7.2.0/")), fetched.join(" "));
  await box.fill(word);
  await box.press("Enter"); // searches at once and moves to the first result
  const results = page.locator("#site-search-results a");
  await results.first().waitFor();
  const hrefs = await results.evaluateAll((links) => links.map((a) => a.getAttribute("href")));
  assert.ok(hrefs.includes(`base-kinematics.html#${step}`), `"${word}" found ${hrefs}`);
  assert.match(await page.locator("#site-search-status").textContent(), /^\d+ results?/);
  // the arrow keys walk the results, from the box and back to it
  assert.equal(await page.evaluate(() => document.activeElement.getAttribute("href")), hrefs[0]);
  await page.keyboard.press("ArrowUp");
  assert.equal(await page.evaluate(() => document.activeElement.id), "site-search-box");
  await page.keyboard.press("ArrowDown");
  for (let i = 0; i < hrefs.indexOf(`base-kinematics.html#${step}`); i++) await page.keyboard.press("ArrowDown");
  assert.equal(await page.evaluate(() => document.activeElement.getAttribute("href")), `base-kinematics.html#${step}`);
  await page.keyboard.press("Enter");
  await page.waitForURL(`**/base-kinematics.html#${step}`);
  assert.equal(await page.locator("section.step.current").getAttribute("id"), step);
  assert.deepEqual(offline(page.problems), []);
  await page.context().close();
});

test("a word that is nowhere says no results; Escape closes the results", async () => {
  const page = await newPage(shared.browser, { python: false });
  await page.goto(`${shared.site.url}arm.html`); // (a chapter: its runtime's CDN probe fails offline, below)
  const box = page.getByLabel("Search", { exact: true });
  await box.fill("qxzvwkjplm");
  await page.waitForFunction(() => /No results/.test(document.getElementById("site-search-status").textContent));
  assert.equal(await page.locator("#site-search-status").textContent(), "No results for “qxzvwkjplm”");
  assert.equal(await page.locator("#site-search-results a").count(), 0);
  // a word that is everywhere, then Escape: the results close and the focus is the box's
  await box.fill("robot");
  await page.locator("#site-search-results a").first().waitFor();
  await box.press("Tab");
  assert.ok(await page.evaluate(() => document.activeElement.closest("#site-search-results") !== null), "Tab reaches the results");
  await page.keyboard.press("Escape");
  assert.equal(await page.locator(".search-panel").isVisible(), false);
  assert.equal(await page.evaluate(() => document.activeElement.id), "site-search-box");
  assert.deepEqual(offline(page.problems), []);
  await page.context().close();
});
