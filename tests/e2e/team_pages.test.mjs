// Chapter 11 as built (the team wing, lab issue 13): its figures render as Figures 11.1-11.2, the derivations' math
// is typeset, every scenario widget is followed by its "Things to try", the chapter closes with its limits, summary
// and sources of numbers; the default team widget shows its baked run (the lab engine, pymunk's plate as the
// outline) before Python loads, its list controls (the weights Q) render as text boxes, and a control change re-runs
// the whole 15 s live in the bundled runtime, redraws the top-down view and gives the chapter's number for it (the
// time it took is printed); a graph without a
// spanning tree typed into the consensus widget's adjacency is refused by Python, naming the robot no one hears.

import assert from "node:assert/strict";
import fs from "node:fs";
import path from "node:path";
import { test } from "node:test";

import { cpythonMetrics, metricText, newPage, pixelStats, RUNTIME_TIMEOUT, setControl, SITE, siteAndBrowser } from "./helpers.mjs";

const shared = siteAndBrowser();
const CHAPTER = "team-transport.html";
const WIDGETS = ["skewed", "squeeze", "naive", "consensus", "pinned", "team", "turning", "six"];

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

test("chapter 11: the figures are numbered, drawn by the build, and render", async () => {
  await shared.start();
  const page = await newPage(shared.browser, { python: false });
  for (const [step, id, number] of [["the-grasp-map", "team-grasp-map", "11.1"], ["the-communication-graph", "team-graph", "11.2"]]) {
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
  }
  assert.deepEqual(page.problems, []);
  await page.context().close();
});

test("chapter 11: the grasp map, operational space and consensus derivations are typeset", async () => {
  await shared.start();
  const page = await newPage(shared.browser, { python: false });
  for (const step of ["the-weighted-pseudo-inverse", "each-robot-s-own-loop-operational-space", "delayed-velocity-consensus"]) {
    await page.goto(`${shared.site.url}${CHAPTER}?runtime=bundled#${step}`);
    const current = page.locator("section.step.current");
    assert.equal(await current.getAttribute("id"), step);
    assert.ok(await current.locator(".katex").count() > 8, `${step}: the math is typeset`);
    assert.doesNotMatch(await current.innerText(), /\$/, `${step}: no raw TeX left`);
  }
  assert.deepEqual(page.problems, []);
  await page.context().close();
});

test("chapter 11: a Things to try after every scenario widget; limits, summary and sources of numbers close it", () => {
  const html = fs.readFileSync(path.join(SITE, CHAPTER), "utf8");
  const ids = stepIds(html);
  assert.deepEqual(ids.slice(-3), ["limits-of-the-model-and-the-departures-from-paper-2", "summary", "where-each-number-comes-from"]);
  const seen = new Set();
  for (const section of html.split(/<section class="step/).slice(1)) {
    const found = [...section.matchAll(/id="widget-([a-z-]+)"/g)].map((m) => m[1]).filter((id) => WIDGETS.includes(id));
    if (!found.length) continue;
    found.forEach((id) => seen.add(id));
    // each widget's own list follows it in its step
    for (const id of found) {
      const after = section.slice(section.indexOf(`id="widget-${id}"`));
      assert.match(after, /Things to try/, `${id}: no Things to try after it`);
      assert.match(after, /<em>Observe:<\/em>/, `${id}: no Observe`);
    }
  }
  assert.deepEqual([...seen].sort(), [...WIDGETS].sort());
  assert.ok(fs.existsSync(path.join(SITE, "data", "team-transport--team.json")), "the default widget was baked");
});

test("chapter 11: the default team's baked run first, then a live re-run in the bundled runtime that redraws", async () => {
  await shared.start();
  const page = await newPage(shared.browser);
  let release;
  const gate = new Promise((resolve) => { release = resolve; });
  await page.context().route("**/pyodide/0.17.1/pyodide.asm.wasm", async (route) => { await gate; await route.continue(); });
  await page.goto(`${shared.site.url}${CHAPTER}?runtime=bundled#the-whole-team`);
  const widget = page.locator("#widget-team");
  await widget.locator('[data-metric="object_error_max"]').waitFor();
  assert.equal(await widget.getAttribute("data-origin"), "baked");
  // the baked run: the lab engine drew it, pymunk's plate is the outline; its metrics are the chapter's
  const title = await widget.locator(".view-topdown .view-title").first().textContent();
  assert.match(title, /3 robots carry the payload.*lab model/, title);
  assert.match(await widget.innerText(), /outline is the pymunk's payload/);
  const bakedError = Number(await metricText(widget, "object_error_max"));
  assert.ok(bakedError > 1e-6 && bakedError < 2e-5, `baked object error ${bakedError}`);   // the chapter: 8.9e-6 m
  const canvas = widget.locator(".topdown-canvas").first();
  const stats = await pixelStats(canvas);
  assert.ok(stats.colours > 20 && stats.spread > 5, `top-down view looks blank: ${JSON.stringify(stats)}`);
  // the list control of the weights renders as a text box holding the file's one weight
  const weights = widget.locator('.control[data-path="distribution.weights"] .list-text');
  assert.equal(await weights.inputValue(), "1");
  const before = await canvasPixels(canvas);
  release();
  await page.waitForSelector("#runtime-status[data-state='ready']", { timeout: RUNTIME_TIMEOUT });
  // the chapter's "payload mass" item: the whole 15 s again, with a 20 kg plate, at the scenario's live step (10 ms;
  // the chapter's 4.9e-5 m is the 5 ms run's)
  const expected = cpythonMetrics("team_transport.yaml", { "payload.mass": 20, "simulation.compare_engine": "none", "simulation.dt": 0.01 });
  const started = Date.now();
  await setControl(widget, "payload.mass", 20);
  await page.waitForSelector("#widget-team[data-origin='live']", { timeout: 90000 });
  const seconds = (Date.now() - started) / 1000;
  console.log(`chapter 11: the default team's live re-run (15 s at 10 ms, 1500 steps, 20 kg plate) took ${seconds.toFixed(1)} s in the bundled runtime`);
  const status = await widget.locator(".widget-status").textContent();
  assert.match(status, /Live run in the page \(Pyodide, Python 3\.8/, status);
  assert.match(await widget.innerText(), /pymunk needs the online runtime/i);           // the comparison left out
  assert.match(await widget.innerText(), /this live re-run used the control period dt = 10 ms over 15 s/i);
  // Pyodide (Python 3.8, NumPy 1.17) gives CPython's numbers for the same run, to the digits the metrics show
  for (const key of ["object_error_max", "object_error_rms", "force_peak", "torque_peak"]) {
    const shown = await metricText(widget, key);
    assert.ok(showsValue(shown, expected[key]), `${key}: live ${shown}, CPython ${expected[key]}`);
  }
  await page.waitForTimeout(200);
  assert.notEqual(await canvasPixels(canvas), before, "the top-down view was not drawn again");
  const live = await pixelStats(canvas);
  assert.ok(live.colours > 20 && live.spread > 5, `live top-down view looks blank: ${JSON.stringify(live)}`);
  assert.deepEqual(page.problems, []);
  await page.context().close();
});

test("chapter 11: a graph without a spanning tree, typed into the adjacency, is refused naming who is never heard", async () => {
  await shared.start();
  const page = await newPage(shared.browser);
  await page.goto(`${shared.site.url}${CHAPTER}?runtime=bundled#try-it-consensus-and-the-pinned-variant`);
  const widget = page.locator("#widget-consensus");
  await widget.locator('[data-metric="velocity_disagreement_max"]').waitFor();
  await page.waitForSelector("#runtime-status[data-state='ready']", { timeout: RUNTIME_TIMEOUT });
  // a 2 s run first, so that every re-run the next changes start is short
  await setControl(widget, "simulation.duration", 2);
  await page.waitForSelector("#widget-consensus[data-origin='live']", { timeout: 90000 });
  await widget.locator('.control[data-path="communication.topology"] select').selectOption("custom");
  const box = widget.locator('.control[data-path="communication.adjacency"] .list-text');
  await box.fill("0, 1, 0; 1, 0, 0; 0, 0, 0");
  await box.press("Enter");
  await page.waitForFunction(() => /Python refused the run/.test(document.querySelector("#widget-consensus .widget-notice").textContent),
    null, { timeout: 90000 });
  const notice = await widget.locator(".widget-notice").textContent();
  assert.match(notice, /communication\.adjacency/, notice);
  assert.match(notice, /robot 2 is never heard/, notice);
  assert.deepEqual(page.problems, []);
  await page.context().close();
});
