// The cdn runtime path, as far as it can be exercised without internet: the pinned
// Pyodide's core (npm `pyodide`, the same files as its CDN's) is served in place of the
// CDN.  Python boots in the worker; NumPy, which only the real CDN has, cannot load.
// That shows the worker speaks the modern loader, that a CDN runtime which fails
// part-way is reported, and that `auto` then falls back to the bundled runtime.
//
// pymunk (lab issue 12): a page whose baked run pymunk drew loads pymunk in the cdn runtime with NumPy:
// cffi from the CDN, which the mirror lacks, and the wheel from the site.  Offline that shows the wheel
// requested from the site, the cffi failure reported, and the page working on: the baked run stays, and
// the bundled runtime re-runs with the lab engine and says why.  No chapter page carries a pair_transport
// widget yet, so the test serves one in place of chapter 5's kinematic widget: scenarios/pair_transport.yaml
// cut to 0.5 s, baked by CPython (with pymunk) here, on a page whose config says what the build writes for
// such a page (pymunk.prefetch).

import assert from "node:assert/strict";
import fs from "node:fs";
import path from "node:path";
import { test } from "node:test";

import { spawnSync } from "node:child_process";
import { createHash } from "node:crypto";

import { PYMUNK } from "../../scripts/setup.mjs";
import { BAKED, CHAPTER, newPage, PYTHON, rawScenario, ROOT, RUNTIME_TIMEOUT, setControl, SITE, siteAndBrowser, WIDGET,
  WIDGET_STEP } from "./helpers.mjs";

const config = JSON.parse(/<script type="application\/json" id="mmlab-config">(.*?)<\/script>/s
  .exec(fs.readFileSync(path.join(SITE, CHAPTER), "utf8"))[1]);
const MIRROR = path.join(ROOT, "node_modules", "pyodide");
const TYPES = { ".js": "text/javascript", ".wasm": "application/wasm", ".json": "application/json", ".zip": "application/zip" };

const shared = siteAndBrowser();

/** Serve the npm core files in place of the CDN; `tamper`: the name of a file served with one byte changed. */
async function mirrorCdn(page, { tamper = null } = {}) {
  const served = [];
  await page.context().route(`${config.cdnURL}**`, (route) => {
    const name = new URL(route.request().url()).pathname.split("/").pop();
    const file = path.join(MIRROR, name);
    if (!fs.existsSync(file)) return route.fulfill({ status: 404, body: `${name} is not in the npm core package` });
    served.push(name);
    const body = fs.readFileSync(file);
    if (name === tamper) body[body.length >> 1] ^= 0x01; // one bit of one byte, in the middle of the file
    return route.fulfill({ status: 200, body, contentType: TYPES[path.extname(name)] || "application/octet-stream",
      headers: { "Access-Control-Allow-Origin": "*" } });
  });
  return served;
}

test("the pinned CDN version is the npm mirror's version", () => {
  const pkg = JSON.parse(fs.readFileSync(path.join(MIRROR, "package.json"), "utf8"));
  assert.equal(pkg.version, config.pyodide.cdn);
  assert.ok(config.cdnURL.includes(`v${pkg.version}/`));
});

test("runtime=cdn boots the modern Pyodide in the worker and reports what failed", async () => {
  const page = await newPage(shared.browser);
  const served = await mirrorCdn(page);
  await page.goto(`${shared.site.url}${CHAPTER}?runtime=cdn#${WIDGET_STEP}`);
  await page.waitForSelector("#runtime-status[data-state='failed']", { timeout: RUNTIME_TIMEOUT });
  assert.ok(served.includes("pyodide.js") && served.includes("pyodide.asm.wasm") && served.includes("python_stdlib.zip"),
    `files served: ${served}`);
  const text = await page.locator("#runtime-status").textContent();
  // Python started (the modern loader works in the worker); then NumPy, which only the real CDN has, did not load
  assert.match(text, /NumPy did not load from https:\/\/cdn\.jsdelivr\.net\/pyodide\/v0\.29\.5\/full\/ \(ModuleNotFoundError: No module named .numpy.\)/);
  assert.match(text, /The page keeps showing the baked runs/);
  assert.equal(await page.locator(`#widget-${WIDGET}`).getAttribute("data-origin"), "baked");
  await page.context().close();
});

test("auto falls back to the bundled runtime when the CDN runtime fails to load", async () => {
  const page = await newPage(shared.browser);
  await mirrorCdn(page);
  await page.goto(`${shared.site.url}${CHAPTER}#${WIDGET_STEP}`);
  await page.waitForSelector("#runtime-status[data-state='ready']", { timeout: RUNTIME_TIMEOUT });
  assert.equal(await page.locator("#runtime-status").getAttribute("data-runtime"), "bundled");
  await page.context().close();
});

// ---- integrity of the CDN's core files ------------------------------------------------------------------

test("the page pins the sha384 of each CDN core file, from the npm copy of the pinned release", () => {
  assert.deepEqual(Object.keys(config.cdnIntegrity).sort(),
    ["pyodide-lock.json", "pyodide.asm.js", "pyodide.asm.wasm", "pyodide.js", "python_stdlib.zip"]);
  for (const [file, pin] of Object.entries(config.cdnIntegrity)) {
    assert.equal(pin, `sha384-${createHash("sha384").update(fs.readFileSync(path.join(MIRROR, file))).digest("base64")}`, file);
  }
});

const REFUSED = /integrity check failed for pyodide\.asm\.js: the copy at https:\/\/cdn\.jsdelivr\.net\/pyodide\/v0\.29\.5\/full\/pyodide\.asm\.js is not the pinned release's \(its sha384 is [A-Za-z0-9+/=]+, the site expects [A-Za-z0-9+/=]+\)/;

test("runtime=cdn refuses a CDN whose pyodide.asm.js differs by one byte, naming the file", async () => {
  const page = await newPage(shared.browser);
  const served = await mirrorCdn(page, { tamper: "pyodide.asm.js" });
  await page.goto(`${shared.site.url}${CHAPTER}?runtime=cdn#${WIDGET_STEP}`);
  await page.waitForSelector("#runtime-status[data-state='failed']", { timeout: RUNTIME_TIMEOUT });
  assert.ok(served.includes("pyodide.asm.js"), `files served: ${served}`);
  const text = await page.locator("#runtime-status").textContent();
  assert.match(text, REFUSED);
  assert.doesNotMatch(text, /NumPy/, "Python was never started from the tampered file");
  assert.equal(await page.locator(`#widget-${WIDGET}`).getAttribute("data-origin"), "baked");
  await page.context().close();
});

test("auto falls back to the bundled runtime when a CDN core file fails its check", async () => {
  const page = await newPage(shared.browser);
  await mirrorCdn(page, { tamper: "pyodide.asm.js" });
  const stages = [];
  await page.exposeBinding("mmlabStage", (_, stage) => stages.push(stage));
  await page.addInitScript(() => {
    const watch = setInterval(() => {
      if (!window.mmlabRuntime) return;
      clearInterval(watch);
      window.mmlabRuntime.addEventListener("progress", (event) => window.mmlabStage(event.detail.stage));
    }, 5);
  });
  await page.goto(`${shared.site.url}${CHAPTER}#${WIDGET_STEP}`);
  await page.waitForSelector("#runtime-status[data-state='ready']", { timeout: RUNTIME_TIMEOUT });
  assert.equal(await page.locator("#runtime-status").getAttribute("data-runtime"), "bundled");
  const fallback = stages.find((s) => s.startsWith("The CDN runtime did not load"));
  assert.ok(fallback && REFUSED.test(fallback) && /falling back to the bundled runtime$/.test(fallback), stages.join("\n"));
  await page.context().close();
});

// ---- pymunk ------------------------------------------------------------------------------------------

const WHEEL_PATH = config.pymunk && config.pymunk.wheelURL;

/** scenarios/pair_transport.yaml cut to 0.5 s, baked by CPython (pymunk draws it) with a leader-speed control. */
function bakePairFixture() {
  const dir = fs.mkdtempSync(path.join(ROOT, ".cache", "e2e-"));
  const scenario = rawScenario("pair_transport.yaml");
  scenario.simulation.duration.value = 0.5; // a short run: the engine rule, not the run, is under test
  const file = path.join(dir, "pair_transport_short.yaml"); // JSON is YAML
  fs.writeFileSync(file, JSON.stringify(scenario));
  const out = path.join(dir, "baked.json");
  const result = spawnSync(PYTHON, ["-m", "mmlab", "bake", file, "--control", "leader.speed", "--out", out], { cwd: ROOT, encoding: "utf8" });
  if (result.status !== 0) throw new Error(`baking the pair_transport fixture failed: ${result.stderr}`);
  const baked = fs.readFileSync(out);
  fs.rmSync(dir, { recursive: true, force: true });
  return baked;
}

let pairBaked = null;

/** Chapter 5's kinematic widget becomes the pair_transport fixture; the page's config that of a page pymunk drew. */
async function servePairFixture(page) {
  pairBaked = pairBaked || bakePairFixture();
  assert.deepEqual(JSON.parse(pairBaked).engine.packages, ["pymunk"], "the fixture's baked run is pymunk's");
  await page.context().route(`**/data/${BAKED}*`, (route) => route.fulfill({ status: 200, body: pairBaked, contentType: "application/json" }));
  await page.context().route(`**/${CHAPTER}*`, async (route) => {
    const reply = await route.fetch();
    const html = await reply.text();
    assert.ok(html.includes('"prefetch":false'), "the page config names the pymunk wheel");
    return route.fulfill({ response: reply, body: html.replace('"prefetch":false', '"prefetch":true') });
  });
  const fromSite = [];
  page.on("request", (request) => {
    if (request.url().startsWith(shared.site.url)) fromSite.push(new URL(request.url()).pathname);
  });
  return fromSite;
}

test("a site for the cdn runtime carries the pymunk wheel PyPI publishes for that Pyodide, and names it", () => {
  assert.equal(config.runtime, "auto", "the e2e site is built for auto (cdn with a bundled fallback)");
  assert.deepEqual(Object.keys(config.pymunk).sort(), ["bytes", "prefetch", "version", "wheelURL"]);
  assert.equal(WHEEL_PATH, `assets/wheels/${PYMUNK.wheel}`);
  const wheel = fs.readFileSync(path.join(SITE, WHEEL_PATH));
  assert.equal(createHash("sha256").update(wheel).digest("hex"), PYMUNK.sha256);
  assert.equal(wheel.length, config.pymunk.bytes);
  // the wheel's tags are the cdn Pyodide's (cp313, pyemscripten_2025_0: node_modules/pyodide's lock file)
  const lock = JSON.parse(fs.readFileSync(path.join(MIRROR, "pyodide-lock.json"), "utf8")).info;
  assert.ok(PYMUNK.wheel.includes(`-cp${lock.python.split(".").slice(0, 2).join("")}-`), PYMUNK.wheel);
  assert.ok(PYMUNK.wheel.endsWith(`-pyemscripten_${lock.abi_version}_${lock.arch}.whl`), PYMUNK.wheel);
});

test("runtime=cdn on a page pymunk drew: the wheel comes from the site, the cffi failure is reported, the baked run stays", async () => {
  const page = await newPage(shared.browser);
  const served = await mirrorCdn(page);
  const fromSite = await servePairFixture(page);
  await page.goto(`${shared.site.url}${CHAPTER}?runtime=cdn#${WIDGET_STEP}`);
  await page.waitForSelector("#runtime-status[data-state='failed']", { timeout: RUNTIME_TIMEOUT });
  assert.ok(fromSite.includes(`/${WHEEL_PATH}`), `requests to the site: ${fromSite.filter((p) => !p.includes("/vendor/"))}`);
  assert.ok(served.includes("pyodide.js"), `files served as the CDN: ${served}`);
  const text = await page.locator("#runtime-status").textContent();
  assert.match(text, /NumPy did not load from https:\/\/cdn\.jsdelivr\.net\/pyodide\/v0\.29\.5\/full\//);
  // cffi from the CDN failed (the mirror has only the core); the wheel from the site was installed but cannot import without it
  assert.match(text, /pymunk did not load either: cffi did not load from the Pyodide CDN https:\/\/cdn\.jsdelivr\.net\/pyodide\/v0\.29\.5\/full\/ \(cffi: [^)]+\)/);
  assert.match(text, /pymunk 7\.4\.0, whose wheel came from this site, did not import \(ModuleNotFoundError: No module named '_cffi_backend'\)/);
  assert.match(text, /The page keeps showing the baked runs/);
  const widget = page.locator(`#widget-${WIDGET}`);
  assert.equal(await widget.getAttribute("data-origin"), "baked");
  assert.match(await widget.locator('figure[data-view="metrics"]').textContent(), /^Result \(pymunk\)/);
  assert.deepEqual(page.problems.filter((p) => !/Failed to load resource/.test(p)), []);
  await page.context().close();
});

/** Change the leader's speed and wait for the live re-run; returns the widget. */
async function rerun(page) {
  const widget = page.locator(`#widget-${WIDGET}`);
  await setControl(widget, "leader.speed", 0.06);
  await page.waitForSelector(`#widget-${WIDGET}[data-origin='live']`, { timeout: RUNTIME_TIMEOUT });
  return widget;
}

const LAB_NOTE = /Pymunk needs the online runtime \(this Python has no pymunk\), so this re-run used the lab engine \(the lab's own planar model\) instead of pymunk; the baked result, computed when the site was built, was drawn by pymunk\./;

test("the bundled runtime re-runs a pymunk scenario with the lab engine, says so, and asks the site for no wheel", async () => {
  const page = await newPage(shared.browser);
  const fromSite = await servePairFixture(page);
  await page.goto(`${shared.site.url}${CHAPTER}?runtime=bundled#${WIDGET_STEP}`);
  await page.waitForSelector("#runtime-status[data-state='ready']", { timeout: RUNTIME_TIMEOUT });
  const widget = await rerun(page);
  assert.match(await widget.locator(".widget-notice").textContent(), LAB_NOTE);
  assert.match(await widget.locator(".widget-status").textContent(), /Live run in the page \(Pyodide, Python 3\.8\.2, NumPy 1\.17\.5\)/);
  assert.match(await widget.locator('figure[data-view="metrics"]').textContent(), /^Result \(lab\b/);
  assert.ok(!fromSite.some((p) => p.includes("/assets/wheels/")), "the bundled runtime has no use for the wheel");
  assert.deepEqual(page.problems.filter((p) => !/Failed to load resource/.test(p)), []);
  await page.context().close();
});

test("auto on a page pymunk drew: the CDN runtime fails on cffi and NumPy, the bundled one re-runs with the lab engine", async () => {
  const page = await newPage(shared.browser);
  await mirrorCdn(page);
  const fromSite = await servePairFixture(page);
  await page.goto(`${shared.site.url}${CHAPTER}#${WIDGET_STEP}`);
  await page.waitForSelector("#runtime-status[data-state='ready']", { timeout: RUNTIME_TIMEOUT });
  assert.equal(await page.locator("#runtime-status").getAttribute("data-runtime"), "bundled");
  assert.ok(fromSite.includes(`/${WHEEL_PATH}`), "the CDN runtime asked the site for the wheel before it failed");
  const widget = await rerun(page);
  assert.match(await widget.locator(".widget-notice").textContent(), LAB_NOTE);
  await page.context().close();
});
