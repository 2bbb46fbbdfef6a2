// The site's Content-Security-Policy (lab/build/csp.mjs): every page carries it in a <meta>, the dev server sends
// the same as a header (which also covers the Python worker), and with it the pages work: the baked widgets, the
// bundled runtime's live run (Pyodide 0.17.1 without 'unsafe-eval'), the exercise editor, and the cdn runtime's
// loader (Pyodide 0.29.5, its CDN served from the npm copy of its core files) up to where only the real CDN could
// go on (NumPy).  No securitypolicyviolation event and no console CSP error on the way; and the policy is real:
// an inline script injected into a page does not run.

import assert from "node:assert/strict";
import fs from "node:fs";
import path from "node:path";
import { test } from "node:test";

import { CHAPTER, newPage, ROOT, RUNTIME_TIMEOUT, setControl, SITE, siteAndBrowser, WIDGET, WIDGET_STEP } from "./helpers.mjs";

const shared = siteAndBrowser();
const POLICY = fs.readFileSync(path.join(SITE, "content-security-policy.txt"), "utf8").trim();
const MIRROR = path.join(ROOT, "node_modules", "pyodide");
const CDN = "https://cdn.jsdelivr.net/pyodide/";
const TYPES = { ".js": "text/javascript", ".wasm": "application/wasm", ".json": "application/json", ".zip": "application/zip" };
const CSP_TEXT = /Content Security Policy|Content-Security-Policy|violates the following/i;

/** A page that records every CSP violation its document reports, and console messages about CSP (page and workers). */
async function watchedPage() {
  const page = await newPage(shared.browser);
  page.violations = [];
  await page.exposeBinding("mmlabViolation", (_, text) => page.violations.push(text));
  await page.addInitScript(() => {
    document.addEventListener("securitypolicyviolation", (e) => {
      window.mmlabViolation(`${e.violatedDirective} blocked ${e.blockedURI || "inline"} (${e.sourceFile}:${e.lineNumber})`);
    });
  });
  page.on("console", (message) => {
    if (CSP_TEXT.test(message.text())) page.violations.push(`console: ${message.text()}`);
  });
  page.on("worker", (worker) => worker.on("console", (message) => {
    if (CSP_TEXT.test(message.text())) page.violations.push(`worker console: ${message.text()}`);
  }));
  return page;
}

test("every page carries the policy, and the dev server sends the same as a header", async () => {
  const files = fs.readdirSync(SITE).filter((f) => f.endsWith(".html"));
  assert.ok(files.length > 10);
  for (const file of files) {
    const html = fs.readFileSync(path.join(SITE, file), "utf8");
    const meta = /<meta http-equiv="Content-Security-Policy" content="([^"]+)">/.exec(html);
    assert.ok(meta, `${file} has no CSP meta`);
    assert.equal(meta[1].replace(/&quot;/g, '"').replace(/&amp;/g, "&"), POLICY, file);
    assert.ok(html.indexOf(meta[0]) < html.indexOf("<script"), `${file}: the policy comes before the first script`);
    // the only inline scripts: the import map (hashed in the policy) and the page config (data)
    const inline = [...html.matchAll(/<script(?![^>]*\bsrc=)([^>]*)>/g)].map((m) => m[1].trim());
    assert.deepEqual([...new Set(inline)].sort(), ['type="application/json" id="mmlab-config"', 'type="importmap"'], file);
  }
  for (const url of ["", CHAPTER, "assets/lab/page.js"]) {
    const reply = await fetch(`${shared.site.url}${url}`);
    assert.equal(reply.headers.get("content-security-policy"), POLICY, url || "index");
  }
  assert.doesNotMatch(POLICY, /'unsafe-eval'/);
  // the Python worker's script: the same with 'unsafe-eval', which Pyodide 0.17.1 needs (lab/build/csp.mjs)
  const worker = (await fetch(`${shared.site.url}assets/lab/runtime/py_worker.js`)).headers.get("content-security-policy");
  assert.equal(worker, POLICY.replace(/(script-src [^;]*)/, "$1 'unsafe-eval'"));
  assert.match(POLICY, /script-src 'self' 'sha256-[A-Za-z0-9+/=]+' 'wasm-unsafe-eval' https:\/\/cdn\.jsdelivr\.net blob:/);
});

test("under the policy: baked widgets, the bundled runtime's live run, and the exercise editor", async () => {
  const page = await watchedPage();
  await page.goto(`${shared.site.url}${CHAPTER}?runtime=bundled#${WIDGET_STEP}`);
  await page.waitForSelector(`#widget-${WIDGET}[data-origin=baked]`);
  await page.waitForSelector("#runtime-status[data-state='ready']", { timeout: RUNTIME_TIMEOUT });
  const widget = page.locator(`#widget-${WIDGET}`);
  await setControl(widget, "controller.gains.K1", 0.5);
  await page.waitForSelector(`#widget-${WIDGET}[data-origin='live']`, { timeout: RUNTIME_TIMEOUT });
  await page.locator(".show-all").check();
  await page.waitForSelector(".exercise-widget .cm-editor .cm-content");
  await page.waitForTimeout(500);
  assert.deepEqual(page.violations, []);
  assert.deepEqual(page.problems, []);
  await page.context().close();
});

/** Serve the Python worker's script under the pages' own policy (without the worker's 'unsafe-eval'). */
async function workerUnderPagesPolicy(page) {
  await page.context().route("**/assets/lab/runtime/py_worker.js", async (route) => {
    const reply = await route.fetch();
    return route.fulfill({ response: reply, headers: { ...reply.headers(), "content-security-policy": POLICY } });
  });
}

test("the bundled Pyodide 0.17.1 needs the worker's 'unsafe-eval': under the pages' policy it fails", async () => {
  const page = await watchedPage();
  await workerUnderPagesPolicy(page);
  await page.goto(`${shared.site.url}${CHAPTER}?runtime=bundled#${WIDGET_STEP}`);
  await page.waitForSelector("#runtime-status[data-state='failed']", { timeout: RUNTIME_TIMEOUT });
  assert.match(await page.locator("#runtime-status").textContent(), /EvalError: Evaluating a string as JavaScript violates the following Content Security Policy directive because 'unsafe-eval' is not an allowed source/);
  await page.context().close();
});

test("under the pages' policy, without 'unsafe-eval': the cdn runtime's loader boots Pyodide 0.29.5 from the (mirrored) CDN", async () => {
  const page = await watchedPage();
  await workerUnderPagesPolicy(page);
  await page.context().route(`${CDN}**`, (route) => {
    const name = new URL(route.request().url()).pathname.split("/").pop();
    const file = path.join(MIRROR, name);
    if (!fs.existsSync(file)) return route.fulfill({ status: 404, body: `${name} is not in the npm core package` });
    return route.fulfill({ status: 200, body: fs.readFileSync(file), contentType: TYPES[path.extname(name)] || "application/octet-stream",
      headers: { "Access-Control-Allow-Origin": "*" } });
  });
  await page.goto(`${shared.site.url}${CHAPTER}?runtime=cdn#${WIDGET_STEP}`);
  await page.waitForSelector("#runtime-status[data-state='failed']", { timeout: RUNTIME_TIMEOUT });
  // Python started (the loader ran under the policy); only NumPy, which the mirror lacks, failed
  assert.match(await page.locator("#runtime-status").textContent(), /NumPy did not load from https:\/\/cdn\.jsdelivr\.net\/pyodide\/v0\.29\.5\/full\/ \(ModuleNotFoundError/);
  assert.deepEqual(page.violations, []);
  await page.context().close();
});

test("the policy is real: an inline script injected into a page does not run", async () => {
  const page = await watchedPage();
  await page.goto(shared.site.url);
  const ran = await page.evaluate(async () => {
    const script = document.createElement("script");
    script.textContent = "window.mmlabInjected = true;";
    document.head.append(script);
    const div = document.createElement("div");
    div.innerHTML = '<img src="x:y" onerror="window.mmlabInjected = true">';
    document.body.append(div);
    await new Promise((resolve) => setTimeout(resolve, 200));
    return window.mmlabInjected === true;
  });
  assert.equal(ran, false);
  assert.ok(page.violations.some((v) => /^script-src(-elem)? blocked inline/.test(v)), page.violations.join("\n"));
  await page.context().close();
});
