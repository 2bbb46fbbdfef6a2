// Shared pieces of the end-to-end tests: the built site on a local port, headless
// Chromium, console-error collection, and a pixel check that a canvas is not blank.

import { spawnSync } from "node:child_process";
import fs from "node:fs";
import path from "node:path";
import { fileURLToPath } from "node:url";

import { after, before } from "node:test";

import { chromium } from "playwright-core";
import { PNG } from "pngjs";

import { createServer, listen } from "../../lab/build/serve.mjs";

export const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), "..", "..");
export const SITE = process.env.MMLAB_SITE || path.join(ROOT, "build");
export const PYTHON = process.env.MMLAB_PYTHON || path.join(ROOT, ".venv", "bin", "python");
export const CHROMIUM = process.env.CHROMIUM_PATH || "/usr/bin/chromium";
// The chapter and step of the kinematic base's circle widget, the one the runtime tests drive (chapter 5's
// "kinematic" widget, scenario base_circle.yaml); WIDGET is its id, BAKED its baked payload in build/data.
export const CHAPTER = "base-control.html";
export const WIDGET_STEP = "try-it-the-kinematic-law-alone";
export const WIDGET = "kinematic";
export const BAKED = "base-control--kinematic.json";
export const RUNTIME_TIMEOUT = 90000;

/** The built site on a free local port, mounted at `prefix`; `url` ends with the prefix. */
export async function startSite({ prefix = "/" } = {}) {
  if (!fs.existsSync(path.join(SITE, "index.html"))) throw new Error(`no built site in ${SITE}; run npm test (it builds first)`);
  const server = createServer(SITE, { prefix });
  const address = await listen(server, { host: "127.0.0.1", port: 0 });
  return { server, url: `http://127.0.0.1:${address.port}${prefix}`, close: () => new Promise((done) => server.close(done)) };
}

export function launchBrowser() {
  return chromium.launch({
    executablePath: CHROMIUM,
    args: ["--no-sandbox", "--disable-gpu", "--disable-background-networking", "--disable-component-update",
      "--disable-sync", "--no-first-run", "--disable-quic"],
  });
}

/**
 * A new page that records console errors and uncaught exceptions in `page.problems`.  With `python: false` Python's
 * WebAssembly (either runtime's) is held until the context closes, so a test of what a page shows without Python
 * does not pay for a runtime it never uses (up to about 6 CPU-s a load, when the page stays open while it boots).
 */
export async function newPage(browser, { python = true } = {}) {
  const context = await browser.newContext({ viewport: { width: 1300, height: 1000 } });
  if (!python) await context.route("**/pyodide.asm.wasm", () => new Promise(() => {})); // held until the context closes
  const page = await context.newPage();
  page.problems = [];
  page.on("console", (message) => {
    if (message.type() === "error") page.problems.push(`console error: ${message.text()}`);
  });
  page.on("pageerror", (error) => page.problems.push(`page error: ${error.message}`));
  return page;
}

/** Statistics of a screenshot of `locator`: distinct colours and the spread of grey levels. */
export async function pixelStats(locator) {
  const png = PNG.sync.read(await locator.screenshot());
  const colours = new Set();
  let sum = 0, sumSq = 0, n = 0;
  for (let i = 0; i < png.data.length; i += 4 * 7) {
    const r = png.data[i], g = png.data[i + 1], b = png.data[i + 2];
    colours.add((r << 16) | (g << 8) | b);
    const grey = 0.3 * r + 0.59 * g + 0.11 * b;
    sum += grey; sumSq += grey * grey; n++;
  }
  const mean = sum / n;
  return { colours: colours.size, spread: Math.sqrt(Math.max(sumSq / n - mean * mean, 0)) };
}

/**
 * The pixel statistics of `locator` once `drawn(stats)` holds, polled every 100 ms: a view draws on a later
 * animation frame, and on a loaded machine that can be seconds after the page shows.  Past `timeout` ms the last
 * statistics are returned, for the caller's assertion to name.
 */
export async function pixelStatsOnceDrawn(locator, drawn, timeout = 15000) {
  const deadline = Date.now() + timeout;
  for (;;) {
    const stats = await pixelStats(locator);
    if (drawn(stats) || Date.now() > deadline) return stats;
    await new Promise((resolve) => setTimeout(resolve, 100));
  }
}

/** A scenario file as the build sends it to the worker (read, variants resolved, by the core's own reader). */
export function rawScenario(file) {
  const result = spawnSync(PYTHON, ["-c",
    "import json, sys; from mmlab.scenarios.load import read_yaml; print(json.dumps(read_yaml(sys.argv[1])))",
    path.join(ROOT, "scenarios", file)], { encoding: "utf8" });
  if (result.status !== 0) throw new Error(`cannot read ${file}: ${result.stderr}`);
  return JSON.parse(result.stdout);
}

/** Metrics of a scenario computed by CPython: `python -m mmlab run ... --out`. */
export function cpythonMetrics(scenario, overrides = {}) {
  const out = path.join(fs.mkdtempSync(path.join(ROOT, ".cache", "e2e-")), "trace.json");
  const args = ["-m", "mmlab", "run", path.join("scenarios", scenario), "--out", out];
  for (const [key, value] of Object.entries(overrides)) args.push("--set", `${key}=${value}`);
  const result = spawnSync(PYTHON, args, { cwd: ROOT, encoding: "utf8" });
  if (result.status !== 0) throw new Error(`mmlab run failed: ${result.stderr}`);
  const trace = JSON.parse(fs.readFileSync(out, "utf8"));
  fs.rmSync(path.dirname(out), { recursive: true, force: true });
  return trace.metrics;
}

/** Set a control's number box and commit it (as a student pressing Enter); `scope` a page or a widget locator. */
export async function setControl(scope, fieldPath, value) {
  const box = scope.locator(`.control[data-path="${fieldPath}"] .number`);
  await box.fill(String(value));
  await box.press("Enter");
}

export function metricText(scope, key) {
  return scope.locator(`[data-metric="${key}"] .value`).textContent();
}

/**
 * Register before/after hooks that start the site and a browser; returns {site, browser}, filled
 * once started.  A file's own before hook may await `shared.start()` (it starts them only once).
 */
export function siteAndBrowser(options) {
  let starting = null;
  const shared = {
    start: () => (starting = starting || (async () => {
      shared.site = await startSite(options);
      shared.browser = await launchBrowser();
    })()),
  };
  before(() => shared.start());
  after(async () => {
    await shared.browser?.close();
    await shared.site?.close();
  });
  return shared;
}

/** A new page on the kinematic widget's step (CHAPTER, WIDGET_STEP), once Python is ready (bundled runtime). */
export async function openReadyChapter(shared) {
  await shared.start();
  const page = await newPage(shared.browser);
  await page.goto(`${shared.site.url}${CHAPTER}?runtime=bundled#${WIDGET_STEP}`);
  await page.waitForSelector("#runtime-status[data-state='ready']", { timeout: RUNTIME_TIMEOUT });
  return page;
}

/** Choose an option of a choice control (a select), or set a flag, and commit it; `scope` a widget locator. */
export async function setChoice(scope, fieldPath, value) {
  const row = scope.locator(`.control[data-path="${fieldPath}"]`);
  if (typeof value === "boolean") await row.locator(".flag").setChecked(value);
  else await row.locator("select").selectOption(String(value));
}

/**
 * A widget as a student meets it: the baked view (and a non-blank 3D view when it has one) before
 * Python loads, then one control changed in the bundled runtime and a live result that `c.check`
 * judges against the baked one; no console errors.  c: {page, step, widget, change: [path, value],
 * metric, check(baked, live), threeD (default true)}; a string or boolean value is a choice or flag.
 */
export async function bakedThenLive(shared, c) {
  await shared.start();
  const page = await newPage(shared.browser);
  let release;
  const gate = new Promise((resolve) => { release = resolve; });
  await page.context().route("**/pyodide/0.17.1/pyodide.asm.wasm", async (route) => { await gate; await route.continue(); });
  await page.goto(`${shared.site.url}${c.page}?runtime=bundled#${c.step}`);
  const widget = page.locator(`#widget-${c.widget}`);
  await widget.locator(`[data-metric="${c.metric}"]`).waitFor();
  if (await widget.getAttribute("data-origin") !== "baked") throw new Error("the widget did not show its baked run first");
  if (await page.locator("#runtime-status").getAttribute("data-state") === "ready") throw new Error("Python was ready too soon");
  if (c.threeD !== false) {
    const looksDrawn = (stats) => stats.colours > 50 && stats.spread > 5;
    const view = await pixelStatsOnceDrawn(widget.locator(".meshcat-host canvas"), looksDrawn);
    if (!looksDrawn(view)) throw new Error(`3D view looks blank: ${JSON.stringify(view)}`);
  }
  const baked = await metricText(widget, c.metric);
  release();
  await page.waitForSelector("#runtime-status[data-state='ready']", { timeout: RUNTIME_TIMEOUT });
  const [fieldPath, value] = c.change;
  if (typeof value === "number") await setControl(widget, fieldPath, value);
  else await setChoice(widget, fieldPath, value);
  await page.waitForSelector(`#widget-${c.widget}[data-origin='live']`, { timeout: 90000 });
  await c.check(baked, await metricText(widget, c.metric), widget);
  const status = await widget.locator(".widget-status").textContent();
  if (!/Live run in the page \(Pyodide, Python 3\.8/.test(status)) throw new Error(`status: ${status}`);
  if (page.problems.length) throw new Error(`console problems: ${JSON.stringify(page.problems)}`);
  await page.context().close();
}

/**
 * The exercise widgets of the built site, as the pages hold them: [{page, id, exercise, step}],
 * `step` the id of the chapter step the widget sits in.
 */
export function exerciseWidgets() {
  const found = [];
  for (const file of fs.readdirSync(SITE).filter((f) => f.endsWith(".html")).sort()) {
    const html = fs.readFileSync(path.join(SITE, file), "utf8");
    for (const section of html.split('<section class="step" id="').slice(1)) {
      const step = section.slice(0, section.indexOf('"'));
      for (const match of section.matchAll(/<div class="exercise-widget" data-widget="exercise" data-exercise="([^"]+)"[^>]*id="widget-([^"]+)"/g)) {
        found.push({ page: file, id: match[2], exercise: match[1], step });
      }
    }
  }
  return found;
}

/** A file of an exercise folder (exercises/NAME/FILE), as the repository holds it. */
export function exerciseFile(name, file) {
  return fs.readFileSync(path.join(ROOT, "exercises", name, file), "utf8");
}

/** Replace the text of an exercise widget's editor through CodeMirror's API (one undoable edit). */
export function setEditorText(widget, text) {
  return widget.evaluate((root, code) => {
    const view = root.mmlabWidget.editor.view;
    view.dispatch({ changes: { from: 0, to: view.state.doc.length, insert: code } });
  }, text);
}

/** The text in an exercise widget's editor, read from CodeMirror's state. */
export function editorText(widget) {
  return widget.evaluate((root) => root.mmlabWidget.editor.view.state.doc.toString());
}

/**
 * Click an exercise widget's Check button and wait for its outcome; returns {state, score, maxScore}.
 * `timeout` in ms.
 */
export async function runCheck(widget, { timeout = 60000 } = {}) {
  const before = Number(await widget.getAttribute("data-checks") || 0);
  await widget.locator("button.check").click();
  await widget.page().waitForFunction(([el, n]) => Number(el.dataset.checks || 0) > n,
    [await widget.elementHandle(), before], { timeout });
  return {
    state: await widget.getAttribute("data-state"),
    score: Number(await widget.getAttribute("data-score")),
    maxScore: Number(await widget.getAttribute("data-max-score")),
  };
}
