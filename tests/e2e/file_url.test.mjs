// A chapter opened from disk (a file:// URL) cannot load its modules, baked runs, editor or Python (Chromium
// refuses module scripts, fetch and workers to file:// pages; checked: lab/page.js is blocked by CORS and the
// baked runs' "Loading…" stays for ever).  The page says what happened and how to serve it (npm start) in place
// of every "Loading…", and the runtime status line says Python cannot run; the text stays readable.

import assert from "node:assert/strict";
import path from "node:path";
import { pathToFileURL } from "node:url";
import { after, before, test } from "node:test";

import { launchBrowser, newPage, SITE } from "./helpers.mjs";

let browser;
before(async () => { browser = await launchBrowser(); });
after(async () => { await browser?.close(); });

test("a chapter opened from file:// says why nothing loads and how to serve it", async () => {
  const page = await newPage(browser);
  await page.goto(pathToFileURL(path.join(SITE, "arm.html")).href); // a scenario widget and two exercises
  await page.waitForSelector("html[data-file-notice='shown']", { timeout: 10000 });
  const banner = await page.locator(".file-notice").textContent();
  assert.match(banner, /opened from a file on disk \(file:\/\/\)/);
  assert.match(banner, /npm start/);
  assert.equal(await page.locator(".widget-loading, .exercise-loading").count(), 0, "a Loading… placeholder is left");
  const hosts = await page.locator("[data-widget]").count();
  assert.ok(hosts >= 3);
  assert.equal(await page.locator("[data-widget][data-state='file'] .widget-notice").count(), hosts);
  assert.equal(await page.locator("#runtime-status").getAttribute("data-state"), "file");
  assert.match(await page.locator("#runtime-status").textContent(), /npm start/);
  assert.ok((await page.locator("article.chapter").textContent()).length > 1000, "the chapter's text is shown");
  // the only problems are the browser's refusals of file:// loads, never an error of the page's own code
  assert.deepEqual(page.problems.filter((p) => p.startsWith("page error")), []);
  await page.context().close();
});
