// Chapter 12 as built (the teleoperation wing, lab issue 14): its figures render as Figures 12.1-12.3, drawn by the
// build; the derivations' math is typeset; every scenario widget is followed by its "Things to try", and the chapter
// closes with its limits, summary and sources of numbers; the whole system's widget shows its baked run (the slaves
// from above, the master arm side-on, the metrics) before Python loads, and a control change (the chapter's "delay T
// to 1 s") re-runs the whole 15 s live in the bundled runtime, gives CPython's numbers and redraws both animated views
// (the time it took is printed); the estimator's widget re-runs live and shows the preflight's warning.

import assert from "node:assert/strict";
import fs from "node:fs";
import path from "node:path";
import { test } from "node:test";

import { cpythonMetrics, metricText, newPage, pixelStats, RUNTIME_TIMEOUT, setControl, SITE, siteAndBrowser } from "./helpers.mjs";

const shared = siteAndBrowser();
const CHAPTER = "teleoperation.html";
const WIDGETS = ["reflection", "rich", "poor", "noisy", "whole", "active"];

function stepIds(html) {
  return [...html.matchAll(/<section class="step[^"]*" id="([^"]+)"/g)].map((m) => m[1]);
}

/** Whether `text` (a metric as the widget shows it: "1.43", "5.499e-5") is `value` rounded to the digits shown. */
function showsValue(text, value) {
  const [mantissa, exponent] = text.trim().split("e");
  const decimals = mantissa.includes(".") ? mantissa.split(".")[1].length : 0;
  const unit = 10 ** -decimals * (exponent ? 10 ** Number(exponent) : 1);
  return Math.abs(Number(text) - value) <= 0.5 * unit * (1 + 1e-9);
}

/** A canvas's pixels, to tell whether it was drawn again. */
async function canvasPixels(locator) {
  return locator.evaluate((canvas) => canvas.toDataURL());
}

test("chapter 12: the figures are numbered, drawn by the build, and render", async () => {
  await shared.start();
  const page = await newPage(shared.browser, { python: false });
  for (const [step, id, number] of [["one-operator-one-master-a-team-far-away", "teleoperation-architecture", "12.1"],
    ["why-delay-breaks-force-feedback", "teleoperation-delay-boundary", "12.2"],
    ["estimating-the-environment-least-squares-with-forgetting-and-bounds", "teleoperation-rls-excitation", "12.3"]]) {
    await page.goto(`${shared.site.url}${CHAPTER}?runtime=bundled#${step}`);
    const image = page.locator(`#figure-${id} img`);
    await image.scrollIntoViewIfNeeded();
    await page.waitForFunction((sel) => {
      const img = document.querySelector(sel);
      return img && img.complete && img.naturalWidth > 0;
    }, `#figure-${id} img`);
    assert.match(await page.locator(`#figure-${id} figcaption`).innerText(), new RegExp(`^Figure ${number.replace(".", "\\.")}\\. `));
    assert.ok((await image.getAttribute("alt")).length >= 200, `${id}: the alt text says what the figure shows`);
    assert.ok(fs.existsSync(path.join(SITE, "figures", `${id}.svg`)), `${id}.svg was not drawn by the build`);
    const stats = await pixelStats(image);
    assert.ok(stats.colours > 10 && stats.spread > 5, `${id} looks blank: ${JSON.stringify(stats)}`);
  }
  assert.deepEqual(page.problems, []);
  await page.context().close();
});

test("chapter 12: the master's law, the delayed damper and the estimator's law are typeset", async () => {
  await shared.start();
  const page = await newPage(shared.browser, { python: false });
  for (const step of ["the-master-a-target-model-and-an-adaptive-robust-law", "why-delay-breaks-force-feedback",
    "sending-the-environment-instead-of-its-force", "estimating-the-environment-least-squares-with-forgetting-and-bounds"]) {
    await page.goto(`${shared.site.url}${CHAPTER}?runtime=bundled#${step}`);
    const current = page.locator("section.step.current");
    assert.equal(await current.getAttribute("id"), step);
    assert.ok(await current.locator(".katex").count() > 8, `${step}: the math is typeset`);
    assert.doesNotMatch(await current.innerText(), /\$/, `${step}: no raw TeX left`);
  }
  assert.deepEqual(page.problems, []);
  await page.context().close();
});

test("chapter 12: a Things to try after every scenario widget; limits, summary and sources of numbers close it", () => {
  const html = fs.readFileSync(path.join(SITE, CHAPTER), "utf8");
  const ids = stepIds(html);
  assert.deepEqual(ids.slice(-3), ["limits-of-the-model-and-the-departures-from-paper-2", "summary", "where-each-number-comes-from"]);
  const seen = new Set();
  for (const section of html.split(/<section class="step/).slice(1)) {
    const found = [...section.matchAll(/id="widget-([a-z-]+)"/g)].map((m) => m[1]).filter((id) => WIDGETS.includes(id));
    for (const id of found) {
      seen.add(id);
      const after = section.slice(section.indexOf(`id="widget-${id}"`));
      assert.match(after, /Things to try/, `${id}: no Things to try after it`);
      assert.match(after, /<em>Observe:<\/em>/, `${id}: no Observe`);
    }
  }
  assert.deepEqual([...seen].sort(), [...WIDGETS].sort());
  for (const id of WIDGETS) assert.ok(fs.existsSync(path.join(SITE, "data", `teleoperation--${id}.json`)), `${id} was not baked`);
  assert.ok(/id="widget-rls-update"/.test(html), "the rls_update exercise is on the page");
});

test("chapter 12: the whole system's baked run first, then a live re-run in the bundled runtime that redraws", async () => {
  await shared.start();
  const page = await newPage(shared.browser);
  let release;
  const gate = new Promise((resolve) => { release = resolve; });
  await page.context().route("**/pyodide/0.17.1/pyodide.asm.wasm", async (route) => { await gate; await route.continue(); });
  await page.goto(`${shared.site.url}${CHAPTER}?runtime=bundled#the-whole-system`);
  const widget = page.locator("#widget-whole");
  await widget.locator('[data-metric="master_error_max"]').waitFor();
  assert.equal(await widget.getAttribute("data-origin"), "baked");
  assert.notEqual(await page.locator("#runtime-status").getAttribute("data-state"), "ready");
  // the baked run: the slaves from above and the master side-on, both drawn; the chapter's metrics
  const topdown = widget.locator(".topdown-canvas").first();
  const master = widget.locator(".master-canvas").first();
  await page.waitForTimeout(300);
  for (const [name, canvas] of [["top-down", topdown], ["master", master]]) {
    const stats = await pixelStats(canvas);
    assert.ok(stats.colours > 20 && stats.spread > 5, `baked ${name} view looks blank: ${JSON.stringify(stats)}`);
  }
  assert.match(await widget.locator(".view-topdown .view-title").first().textContent(), /3 robots press the payload/);
  assert.match(await widget.locator(".view-master_arm .view-title").first().textContent(), /The master/);
  const baked = cpythonMetrics("teleoperation.yaml", { "simulation.compare_engine": "none" });
  for (const key of ["felt_force_error", "prediction_lead_2", "K2_hat_end"]) {
    const shown = await metricText(widget, key);
    assert.ok(showsValue(shown, baked[key]), `baked ${key}: ${shown}, CPython ${baked[key]}`);
  }
  const before = [await canvasPixels(topdown), await canvasPixels(master)];
  release();
  await page.waitForSelector("#runtime-status[data-state='ready']", { timeout: RUNTIME_TIMEOUT });
  // the chapter's "delay T to 1 s": the whole 15 s again at the file's 5 ms step, the lab's engine alone
  const expected = cpythonMetrics("teleoperation.yaml", { "channel.delay": 1, "simulation.compare_engine": "none" });
  const started = Date.now();
  await setControl(widget, "channel.delay", 1);
  await page.waitForSelector("#widget-whole[data-origin='live']", { timeout: 120000 });
  const seconds = (Date.now() - started) / 1000;
  console.log(`chapter 12: the whole system's live re-run (15 s at 5 ms, 3000 steps, T = 1 s) took ${seconds.toFixed(1)} s in the bundled runtime`);
  const status = await widget.locator(".widget-status").textContent();
  assert.match(status, /Live run in the page \(Pyodide, Python 3\.8/, status);
  assert.match(await widget.innerText(), /pymunk needs the online runtime/i);          // the comparison left out
  // Pyodide (Python 3.8, NumPy 1.17) gives CPython's numbers for the same run, to the digits the metrics show
  // (not the peak tracking errors: the slaves' 5 ms chatter makes them hang on the last bits of the arithmetic, as
  // the chapter's limits say; measured live 9.26e-5 m against CPython's 8.19e-5 m for the master's)
  for (const key of ["felt_force_error", "prediction_lead_1", "prediction_lead_2", "K2_hat_end", "target_excursion",
    "environment_force_peak"]) {
    const shown = await metricText(widget, key);
    assert.ok(showsValue(shown, expected[key]), `${key}: live ${shown}, CPython ${expected[key]}`);
  }
  const peak = Number(await metricText(widget, "master_error_max"));
  assert.ok(peak > 0.5 * expected.master_error_max && peak < 2 * expected.master_error_max, `master_error_max ${peak}`);
  assert.ok(Math.abs(Number(await metricText(widget, "prediction_lead_1")) - 1.01) < 0.011, "the lead is about T");
  await page.waitForTimeout(200);
  const after = [await canvasPixels(topdown), await canvasPixels(master)];
  assert.notEqual(after[0], before[0], "the top-down view was not drawn again");
  assert.notEqual(after[1], before[1], "the master view was not drawn again");
  for (const [name, canvas] of [["top-down", topdown], ["master", master]]) {
    const stats = await pixelStats(canvas);
    assert.ok(stats.colours > 20 && stats.spread > 5, `live ${name} view looks blank: ${JSON.stringify(stats)}`);
  }
  assert.deepEqual(page.problems, []);
  await page.context().close();
});

test("chapter 12: the estimator's widget re-runs live: a covariance started at the cap freezes the stiffnesses", async () => {
  await shared.start();
  const page = await newPage(shared.browser);
  await page.goto(`${shared.site.url}${CHAPTER}?runtime=bundled#try-it-rich-and-poor-excitation`);
  const widget = page.locator("#widget-rich");
  await widget.locator('[data-metric="K1_final"]').waitFor();
  await page.waitForSelector("#runtime-status[data-state='ready']", { timeout: RUNTIME_TIMEOUT });
  // the chapter's "covariance start c from 1000 to 5000"
  const expected = cpythonMetrics("contact_estimation.yaml", { "estimator.covariance0": 5000 });
  await setControl(widget, "estimator.covariance0", 5000);
  await page.waitForSelector("#widget-rich[data-origin='live']", { timeout: 60000 });
  const shown = await metricText(widget, "K1_final");
  assert.ok(showsValue(shown, expected.estimate_final[2]), `K1 at the end: live ${shown}, CPython ${expected.estimate_final[2]}`);
  assert.ok(Math.abs(Number(shown) - 50) > 2.5, `Gamma frozen at the cap should leave K1 outside 5 %: ${shown}`);
  assert.match(await widget.innerText(), /at or near the cap/);                         // the preflight's warning
  assert.deepEqual(page.problems, []);
  await page.context().close();
});
