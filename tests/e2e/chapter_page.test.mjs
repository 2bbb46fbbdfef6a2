// Chapter pages in headless Chromium with the bundled runtime: the first chapter's steps, and on the
// kinematic base's circle widget (chapter 5) the baked run before Python loads, live re-runs, refused
// values, divergence, and no console errors.

import assert from "node:assert/strict";
import fs from "node:fs";
import path from "node:path";
import { test } from "node:test";

import { BAKED, CHAPTER, metricText, newPage, openReadyChapter, pixelStatsOnceDrawn, RUNTIME_TIMEOUT, setControl, SITE, siteAndBrowser, WIDGET, WIDGET_STEP } from "./helpers.mjs";

const shared = siteAndBrowser();
const baked = JSON.parse(fs.readFileSync(path.join(SITE, "data", BAKED), "utf8"));
const FIRST = "base-kinematics.html"; // the first chapter, for the tests about reading a chapter
const SELECTOR = `#widget-${WIDGET}`;

test("the index lists the chapters with links that work", async () => {
  const page = await newPage(shared.browser, { python: false });
  await page.goto(shared.site.url);
  const link = page.locator(`ol.chapters a[href="${FIRST}"]`);
  assert.match(await link.textContent(), /The tracked base: kinematics and the nonholonomic constraint/);
  await link.click();
  await page.waitForURL(`**/${FIRST}`);
  assert.deepEqual(page.problems, []);
  await page.context().close();
});

test("a chapter reads step by step: deep links, previous/next, progress", async () => {
  const page = await newPage(shared.browser, { python: false });
  await page.goto(`${shared.site.url}${FIRST}?runtime=bundled#the-nonholonomic-constraint`);
  const current = page.locator("section.step.current");
  assert.equal(await current.getAttribute("id"), "the-nonholonomic-constraint");
  assert.equal(await page.locator("section.step:visible").count(), 1);
  // the progress counts the chapter's steps (their number is the page's own, whatever the chapter holds)
  const ids = await page.locator("section.step").evaluateAll((steps) => steps.map((step) => step.id));
  const at = ids.indexOf("the-nonholonomic-constraint");
  assert.ok(at >= 0 && ids[at + 1] === "the-null-space-s-q", JSON.stringify(ids));
  assert.equal(await page.locator(".step-progress .current").textContent(), String(at + 1));
  assert.equal(await page.locator(".step-progress .total").textContent(), String(ids.length));
  assert.ok(await current.locator(".katex").count() > 0, "the step's math is rendered by KaTeX");
  await current.locator(".step-nav a.next").click();
  await page.waitForFunction(() => location.hash === "#the-null-space-s-q");
  assert.equal(await page.locator(".step-progress .current").textContent(), String(at + 2));
  await page.locator("section.step.current .step-nav a.prev").click();
  await page.waitForFunction(() => location.hash === "#the-nonholonomic-constraint");
  await page.goto(`${shared.site.url}${FIRST}?runtime=bundled#step-2`);
  assert.equal(await page.locator("section.step.current").getAttribute("id"), "track-rates-and-the-body-velocity");
  // visited steps are marked in the step list, and survive a reload
  await page.reload();
  assert.ok(await page.locator('.step-list a.visited[href="#the-null-space-s-q"]').count() === 1);
  // "show all steps" shows the whole chapter at once
  await page.locator(".show-all").check();
  assert.equal(await page.locator("section.step:visible").count(), ids.length);
  assert.deepEqual(page.problems, []);
  await page.context().close();
});

test("the baked run shows before Python loads; a control change re-runs it live", async () => {
  const page = await newPage(shared.browser);
  let release;
  const gate = new Promise((resolve) => { release = resolve; });
  // hold the runtime's WebAssembly until the baked view has been checked
  let held = 0;
  await page.context().route("**/pyodide/0.17.1/pyodide.asm.wasm", async (route) => { held++; await gate; await route.continue(); });
  await page.goto(`${shared.site.url}${CHAPTER}?runtime=bundled#${WIDGET_STEP}`);
  const widget = page.locator(SELECTOR);
  await widget.locator("[data-metric='tracking_error_final']").waitFor();
  assert.equal(await widget.getAttribute("data-origin"), "baked");
  assert.notEqual(await page.locator("#runtime-status").getAttribute("data-state"), "ready");
  // Python starts loading once a widget of the page has shown its baked run (lab/page.js); the WebAssembly is
  // held, so it says it is loading and the baked run stays on show meanwhile
  await page.waitForFunction(() => document.getElementById("runtime-status").dataset.state === "loading");
  assert.match(await page.locator("#runtime-status").textContent(), /loading/);
  assert.equal(await widget.getAttribute("data-origin"), "baked");
  // the metrics shown are the baked payload's
  const bakedFinal = await metricText(widget, "tracking_error_final");
  assert.equal(Number(bakedFinal), Number(Number(baked.metrics.tracking_error_final).toExponential(3)));
  // the error plot and the 3D view have drawn something
  const plot = await pixelStatsOnceDrawn(widget.locator("[data-view='errors'] canvas").first(), (s) => s.colours > 5);
  assert.ok(plot.colours > 5, `error plot looks blank: ${JSON.stringify(plot)}`);
  const view = await pixelStatsOnceDrawn(widget.locator(".meshcat-host canvas"), (s) => s.colours > 50 && s.spread > 5);
  assert.ok(view.colours > 50 && view.spread > 5, `3D view looks blank: ${JSON.stringify(view)}`);
  // controls carry unit, range and provenance from the schema and the scenario
  const k1 = widget.locator(".control[data-path='controller.gains.K1']");
  assert.match(await k1.locator(".range").textContent(), /> 0 and ≤ 20 1\/s/);
  assert.match(await k1.locator(".provenance").textContent(), /^assumed: /);
  assert.match(await widget.locator(".control[data-path='reference.radius'] .provenance").textContent(), /^assumed/);

  release();
  await page.waitForSelector("#runtime-status[data-state='ready']", { timeout: RUNTIME_TIMEOUT });
  assert.equal(held, 1, "the runtime's WebAssembly was held back while the baked view was checked");
  const status = await page.locator("#runtime-status").textContent();
  assert.match(status, /Pyodide 0\.17\.1 \(bundled runtime\), Python 3\.8\.\d+, NumPy 1\.17\.\d+/);

  await setControl(widget, "controller.gains.K1", 0.5);
  await page.waitForSelector(`${SELECTOR}[data-origin='live']`, { timeout: 30000 });
  const liveFinal = await metricText(widget, "tracking_error_final");
  assert.notEqual(liveFinal, bakedFinal);
  assert.match(await widget.locator(".widget-status").textContent(), /Live run in the page \(Pyodide, Python 3\.8/);
  assert.match(await k1.locator("label").textContent(), /K1/);
  assert.ok(await k1.evaluate((row) => row.classList.contains("changed")));

  // playback moves the 3D view and the time marker
  await widget.locator(".playback .scrubber").fill("400");
  assert.match(await widget.locator(".playback .time").textContent(), /t = \d+\.\d\d s/);
  assert.notEqual(await widget.locator(".playback .time").textContent(), "t = 0.00 s");
  assert.deepEqual(page.problems, []);
  await page.context().close();
});

test("out-of-range values are refused with the allowed range; divergence is reported", async () => {
  const page = await openReadyChapter(shared);
  const widget = page.locator(SELECTOR);
  const k1 = widget.locator(".control[data-path='controller.gains.K1']");
  await setControl(widget, "controller.gains.K1", 25);
  assert.equal(await k1.locator(".problem").isVisible(), true);
  assert.match(await k1.locator(".problem").textContent(), /25 is outside the allowed range: > 0 and ≤ 20 1\/s/);
  assert.equal(await widget.getAttribute("data-origin"), "baked", "a refused value must not start a run");

  const goodFinal = await metricText(widget, "tracking_error_final");
  await setControl(widget, "simulation.dt", 0.2);
  await page.waitForSelector(`${SELECTOR}[data-origin='live']`, { timeout: 30000 });
  const stableFinal = await metricText(widget, "tracking_error_final");
  assert.notEqual(stableFinal, goodFinal);
  await setControl(widget, "controller.gains.K1", 15);
  await page.waitForSelector(`${SELECTOR}[data-diverged='true']`, { timeout: 30000 });
  const notice = await widget.locator(".widget-notice").textContent();
  assert.match(notice, /This run diverged at t = 1\.60 s: the position error .* exceeded the bound of 50 m\. Showing the last good result\./);
  assert.equal(await metricText(widget, "tracking_error_final"), stableFinal, "the last good result stays");
  assert.deepEqual(page.problems, []);
  await page.context().close();
});

test("a stopped run keeps the last good result and the runtime comes back", async () => {
  const page = await openReadyChapter(shared);
  const widget = page.locator(SELECTOR);
  const before = await metricText(widget, "tracking_error_final");
  // a long, fine-stepped run (130000 steps) that a click stops long before it ends
  await setControl(widget, "simulation.dt", 0.0002);
  await widget.locator(".stop-run").click();
  await page.waitForSelector(`${SELECTOR}[data-state='idle']`);
  assert.match(await widget.locator(".widget-notice").textContent(), /The run was stopped\. Showing the last good result\./);
  assert.equal(await metricText(widget, "tracking_error_final"), before);
  await setControl(widget, "simulation.dt", 0.02);
  await page.waitForSelector(`${SELECTOR}[data-origin='live']`, { timeout: RUNTIME_TIMEOUT });
  assert.equal(await page.locator("#runtime-status").getAttribute("data-state"), "ready");
  // a run over the time limit is stopped the same way, and says so
  await page.evaluate(() => { window.mmlabRuntime.runTimeLimitMs = 1500; });
  await setControl(widget, "simulation.dt", 0.0002);
  await page.waitForSelector(`${SELECTOR} .widget-notice:has-text('time limit')`, { timeout: 30000 });
  assert.match(await widget.locator(".widget-notice").textContent(),
    /The run went over the 1\.5 s time limit and was stopped\. Showing the last good result\./);
  assert.equal(await widget.getAttribute("data-origin"), "live");
  assert.deepEqual(page.problems, []);
  await page.context().close();
});

test("without any runtime the page keeps the baked run and says so", async () => {
  const page = await newPage(shared.browser);
  await page.context().route("**/pyodide/0.17.1/pyodide.js", (route) => route.fulfill({ status: 404, body: "gone" }));
  await page.goto(`${shared.site.url}${CHAPTER}?runtime=bundled#${WIDGET_STEP}`);
  await page.waitForSelector("#runtime-status[data-state='failed']", { timeout: RUNTIME_TIMEOUT });
  assert.match(await page.locator("#runtime-status").textContent(), /unavailable .* The page keeps showing the baked runs\./);
  assert.equal(await page.locator(SELECTOR).getAttribute("data-origin"), "baked");
  assert.equal(Number(await metricText(page.locator(SELECTOR), "tracking_error_final")),
    Number(Number(baked.metrics.tracking_error_final).toExponential(3)));
  await page.context().close();
});

test("auto falls back to the bundled runtime within seconds when the CDN is unreachable", async () => {
  const page = await newPage(shared.browser);
  await page.context().route("https://cdn.jsdelivr.net/**", (route) => route.abort("internetdisconnected"));
  const started = Date.now();
  const bundledRequested = page.waitForRequest("**/pyodide/0.17.1/pyodide.js", { timeout: RUNTIME_TIMEOUT });
  await page.goto(`${shared.site.url}${CHAPTER}#${WIDGET_STEP}`);
  await bundledRequested;
  const fallbackMs = Date.now() - started;
  assert.ok(fallbackMs < 5000, `the bundled runtime was requested only after ${fallbackMs} ms`);
  await page.waitForSelector("#runtime-status[data-state='ready']", { timeout: RUNTIME_TIMEOUT });
  assert.equal(await page.locator("#runtime-status").getAttribute("data-runtime"), "bundled");
  await page.context().close();
});

test("an unknown runtime in the URL is named, and the build's default is used", async () => {
  const page = await newPage(shared.browser);
  await page.context().route("https://cdn.jsdelivr.net/**", (route) => route.abort("internetdisconnected"));
  await page.goto(`${shared.site.url}${CHAPTER}?runtime=fast#${WIDGET_STEP}`);
  assert.match(await page.locator("#runtime-status .notice").textContent(),
    /Unknown runtime "fast" in the URL; allowed: auto, cdn, bundled\. Using "auto"\./);
  await page.context().close();
});
