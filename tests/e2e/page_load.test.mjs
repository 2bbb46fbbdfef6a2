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

test("while the page parses only the linked step is laid out; then the step navigation takes over", async () => {
  await shared.start();
  const page = await newPage(shared.browser);
  await page.context().route("**/pyodide.asm.wasm", () => new Promise(() => {}));
  let release;
  const gate = new Promise((resolve) => { release = resolve; });
  await page.context().route("**/assets/lab/page.js", async (route) => { await gate; await route.continue(); });
  await page.goto(`${shared.site.url}${CHAPTER}?runtime=bundled#${WIDGET_STEP}`, { waitUntil: "commit" });
  await page.waitForFunction(() => document.readyState === "interactive");
  const total = await page.locator("section.step").count();
  assert.ok(total > 3, `${CHAPTER} has ${total} steps`);
  assert.equal(await page.evaluate(() => document.documentElement.className), "steps-pending");
  assert.deepEqual(await shownSteps(page), [WIDGET_STEP], "parsed, before the modules ran: only the linked step");
  release();
  await page.waitForFunction(() => !document.documentElement.classList.contains("steps-pending"));
  assert.ok(await page.locator("article.chapter.stepwise").count() === 1);
  assert.deepEqual(await shownSteps(page), [WIDGET_STEP]);
  // a link to an element inside a step shows that step; no fragment, the first
  await page.goto(`${shared.site.url}${CHAPTER}?runtime=bundled#widget-kinematic`);
  const holder = await page.locator("#widget-kinematic").evaluate((el) => el.closest("section.step").id);
  assert.deepEqual(await shownSteps(page), [holder]);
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
