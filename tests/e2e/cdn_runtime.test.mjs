// The cdn runtime path, as far as it can be exercised without internet: the pinned
// Pyodide's core (npm `pyodide`, the same files as its CDN's) is served in place of the
// CDN.  Python boots in the worker; NumPy, which only the real CDN has, cannot load.
// That shows the worker speaks the modern loader, that a CDN runtime which fails
// part-way is reported, and that `auto` then falls back to the bundled runtime.

import assert from "node:assert/strict";
import fs from "node:fs";
import path from "node:path";
import { test } from "node:test";

import { CHAPTER, newPage, ROOT, RUNTIME_TIMEOUT, SITE, siteAndBrowser, WIDGET, WIDGET_STEP } from "./helpers.mjs";

const config = JSON.parse(/<script type="application\/json" id="mmlab-config">(.*?)<\/script>/s
  .exec(fs.readFileSync(path.join(SITE, CHAPTER), "utf8"))[1]);
const MIRROR = path.join(ROOT, "node_modules", "pyodide");
const TYPES = { ".js": "text/javascript", ".wasm": "application/wasm", ".json": "application/json", ".zip": "application/zip" };

const shared = siteAndBrowser();

async function mirrorCdn(page) {
  const served = [];
  await page.context().route(`${config.cdnURL}**`, (route) => {
    const name = new URL(route.request().url()).pathname.split("/").pop();
    const file = path.join(MIRROR, name);
    if (!fs.existsSync(file)) return route.fulfill({ status: 404, body: `${name} is not in the npm core package` });
    served.push(name);
    return route.fulfill({ status: 200, body: fs.readFileSync(file), contentType: TYPES[path.extname(name)] || "application/octet-stream",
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
