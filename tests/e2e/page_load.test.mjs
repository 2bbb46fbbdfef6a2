// How a chapter page loads (issue 15's "performance does not regress"): while the HTML is parsed only the step the
// URL names is laid out (lab/chapter/parse_steps.js), and every step comes back if the page's modules cannot run;
// each widget's data and each module is fetched once, the data while the HTML is still being parsed (the build's
// preload hints, lab/build/preload.mjs); Python starts loading only once a baked run is on show.

import assert from "node:assert/strict";
import { test } from "node:test";

import { CHAPTER, newPage, siteAndBrowser, WIDGET_STEP } from "./helpers.mjs";

const shared = siteAndBrowser();

/** The ids of the steps the page lays out (display is not none). */
const shownSteps = (page) => page.evaluate(() => [...document.querySelectorAll("section.step")]
  .filter((s) => getComputedStyle(s).display !== "none").map((s) => s.id));

/**
 * A fresh load of CHAPTER at `#fragment` with page.js held back: the steps laid out once the HTML is parsed, before
 * any module ran; then page.js is let through and the page returned once the parse-time mark is gone.
 */
async function parsedThenReleased(fragment) {
  const page = await newPage(shared.browser, { python: false });
  let release;
  const gate = new Promise((resolve) => { release = resolve; });
  await page.context().route("**/assets/lab/page.js", async (route) => { await gate; await route.continue(); });
  await page.goto(`${shared.site.url}${CHAPTER}?runtime=bundled#${fragment}`, { waitUntil: "commit" });
  await page.waitForFunction(() => document.readyState === "interactive");
  const marked = await page.evaluate(() => document.documentElement.className);
  const parsed = await shownSteps(page);
  release();
  await page.waitForFunction(() => !document.documentElement.classList.contains("steps-pending"));
  return { page, marked, parsed };
}

test("while the page parses only the linked step is laid out; then the step navigation takes over", async () => {
  await shared.start();
  let { page, marked, parsed } = await parsedThenReleased(WIDGET_STEP);
  const total = await page.locator("section.step").count();
  assert.ok(total > 3, `${CHAPTER} has ${total} steps`);
  assert.equal(marked, "steps-pending");
  assert.deepEqual(parsed, [WIDGET_STEP], "parsed, before the modules ran: only the linked step");
  assert.ok(await page.locator("article.chapter.stepwise").count() === 1);
  assert.deepEqual(await shownSteps(page), [WIDGET_STEP]);
  assert.deepEqual(page.problems, []);
  await page.context().close();
  // a link to an element inside a step shows that step while parsing
  ({ page, parsed } = await parsedThenReleased("widget-kinematic"));
  const holder = await page.locator("#widget-kinematic").evaluate((el) => el.closest("section.step").id);
  assert.deepEqual(parsed, [holder], "parsed: the step holding the linked element");
  await page.context().close();
  // a fragment that is not valid percent-encoding names nothing: the first step while parsing, and the mark still goes
  ({ page, parsed } = await parsedThenReleased("%E0%A4%A"));
  const first = await page.locator("section.step").first().getAttribute("id");
  assert.deepEqual(parsed, [first]);
  assert.equal((await shownSteps(page)).length, 1, "the step navigation shows one step");
  assert.deepEqual(page.problems, []);
  await page.context().close();
});

test("the modules cannot run (here page.js is refused): every step is shown, none stays hidden", async () => {
  await shared.start();
  const page = await newPage(shared.browser);
  await page.context().route("**/assets/lab/page.js", (route) => route.fulfill({ status: 404, body: "refused by the test" }));
  await page.goto(`${shared.site.url}${CHAPTER}?runtime=bundled#${WIDGET_STEP}`);
  await page.waitForFunction(() => document.readyState === "complete");
  const total = await page.locator("section.step").count();
  assert.equal((await shownSteps(page)).length, total, "a step stayed hidden without the step navigation");
  assert.equal(await page.evaluate(() => document.documentElement.classList.contains("steps-pending")), false);
  await page.context().close();
});

test("each widget's data and each module is fetched once, the data while the HTML is parsed; Python starts after a baked run shows", async () => {
  await shared.start();
  const page = await newPage(shared.browser);
  await page.context().route("**/pyodide.asm.wasm", () => new Promise(() => {}));
  await page.goto(`${shared.site.url}${CHAPTER}?runtime=bundled#${WIDGET_STEP}`);
  await page.waitForFunction(() => performance.getEntriesByName("mmlab:runtime-start").length === 1);
  const seen = await page.evaluate(() => {
    const nav = performance.getEntriesByType("navigation")[0];
    const payloads = [...document.querySelectorAll("[data-payload]")].map((el) => new URL(el.dataset.payload, location.href).href);
    const resources = performance.getEntriesByType("resource");
    return {
      interactive: nav.domInteractive,
      payloads: payloads.map((url) => ({ url, fetches: resources.filter((r) => r.name === url).map((r) => r.startTime) })),
      modules: [...document.querySelectorAll('link[rel="modulepreload"]')].map((l) => ({ url: l.href, fetches: resources.filter((r) => r.name === l.href).length })),
      baked: performance.getEntriesByName("mmlab:baked-shown").map((m) => m.startTime),
      start: performance.getEntriesByName("mmlab:runtime-start")[0].startTime,
    };
  });
  assert.ok(seen.payloads.length >= 3, JSON.stringify(seen.payloads));
  for (const { url, fetches } of seen.payloads) {
    assert.equal(fetches.length, 1, `${url} fetched ${fetches.length} times`);
    assert.ok(fetches[0] < seen.interactive, `${url} asked for at ${fetches[0].toFixed(0)} ms, after parsing ended (${seen.interactive.toFixed(0)} ms)`);
  }
  assert.ok(seen.modules.length > 10, `${seen.modules.length} module hints`);
  for (const { url, fetches } of seen.modules) assert.ok(fetches <= 1, `${url} fetched ${fetches} times`);
  assert.ok(seen.baked.length >= 1 && seen.start >= Math.min(...seen.baked), `Python started at ${seen.start} ms, before any baked run showed (${seen.baked})`);
  assert.deepEqual(page.problems, []);
  await page.context().close();
});
