// npm start's loop (lab issue 15, the instructor loop), on a temporary course of one small chapter with one cheap
// widget (the kinematic base on its circle, scenarios/base_circle.yaml, about 1 s to bake) and a quote of the
// circle's radius in its prose: the dev server in watch mode (lab/build/watch.mjs, the same pieces npm start uses),
// the chapter open in headless Chromium at one of its steps.
// - a one-field edit of the scenario file: the open page reloads by itself, keeps its step (the hash), and shows the
//   new value in the prose and in the widget's control, within RELOAD_BUDGET_MS of the save;
// - a radius of -1: the page keeps its content and shows the build's own error in a banner naming the file and the
//   field; the server goes on serving the last good site;
// - the file fixed: the banner goes, the page shows the fixed value;
// - the same site from a plain static server (no live events): the page asks for no events and logs nothing.
// Runtime: 12.7 s measured on a quiet machine (36 s with the two cores heavily shared, load average 10-16), most of
// it the cold first build and three rebuilds of 1.3-1.4 s each.

import assert from "node:assert/strict";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { after, before, test } from "node:test";

import { createServer, EVENTS_PATH, listen, LiveEvents } from "../../lab/build/serve.mjs";
import { buildInWorker, watchAndRebuild } from "../../lab/build/watch.mjs";
import { launchBrowser, newPage, ROOT } from "./helpers.mjs";

// An edit is saved, then built (one bake, one quote: 1.3-1.4 s of build on a quiet machine) and the page reloaded:
// 1.9-2.5 s measured from the save to the new value on screen (debounce 150 ms, the build, the event, the reload),
// 1.3 s to the error banner; with the two cores heavily shared (load average 10-16) 5.8-6.7 s and 3.8 s.  The budget
// leaves room for a busier machine still; a loop that rebuilt everything (minutes) or never reloaded fails it.
const RELOAD_BUDGET_MS = 20000;

const PAGE = `---
title: "A circle"
order: 1
slug: circle
---

## Before

A first step, so the widget's step is not the first.

## The circle

The reference is a circle of radius {{ base_circle.reference.radius }}.

\`\`\`widget
type: scenario
id: kinematic
scenario: base_circle.yaml
views: [metrics, path]
controls: [reference.radius]
\`\`\`
`;

let course;
let live;
let server;
let loop;
let browser;
let url;
const logged = [];

function setRadius(text) {
  const file = path.join(course, "scenarios", "base_circle.yaml");
  const before = fs.readFileSync(file, "utf8");
  const after = before.replace(/^( {2}radius: \{value: )[^,]+,/m, `$1${text},`);
  assert.notEqual(after, before, "the radius line was found");
  fs.writeFileSync(file, after);
  return Date.now();
}

before(async () => {
  course = fs.mkdtempSync(path.join(os.tmpdir(), "mmlab-live-"));
  for (const dir of ["pages", "scenarios", "exercises"]) fs.mkdirSync(path.join(course, dir));
  fs.writeFileSync(path.join(course, "pages", "01-circle.md"), PAGE);
  fs.copyFileSync(path.join(ROOT, "scenarios", "base_circle.yaml"), path.join(course, "scenarios", "base_circle.yaml"));
  const buildArgs = ["--out", path.join(course, "site"), "--runtime", "bundled", "--cache", path.join(course, "cache"),
    ...["pages", "scenarios", "exercises"].flatMap((d) => [`--${d}`, path.join(course, d)])];
  const first = await buildInWorker(buildArgs);
  assert.ok(first.ok, JSON.stringify(first.error));
  live = new LiveEvents();
  server = createServer(path.join(course, "site"), { live });
  const address = await listen(server, { host: "127.0.0.1", port: 0 });
  url = `http://127.0.0.1:${address.port}/`;
  loop = watchAndRebuild({ buildArgs, folders: ["pages", "scenarios", "exercises"].map((d) => path.join(course, d)), live,
    log: (text) => logged.push(text) });
  browser = await launchBrowser();
});

after(async () => {
  if (loop) await loop.close();
  if (live) live.close();
  if (server) await new Promise((done) => server.close(done));
  if (browser) await browser.close();
  if (course) fs.rmSync(course, { recursive: true, force: true });
});

test("an edit reloads the open page at its step; a failed build shows its error over the old content until fixed", async () => {
  const page = await newPage(browser);
  const events = [];
  page.on("request", (request) => { if (request.url().includes(EVENTS_PATH)) events.push(request.url()); });
  await page.goto(`${url}circle.html#the-circle`);
  const prose = page.locator("#the-circle p", { hasText: "The reference is a circle of radius" });
  const control = page.locator('#widget-kinematic .control[data-path="reference.radius"] .number');
  assert.equal(await prose.textContent(), "The reference is a circle of radius 1 m.");
  await page.waitForFunction(() => document.querySelector("#widget-kinematic .control .number"));
  assert.equal(Number(await control.inputValue()), 1);
  await page.waitForFunction(() => window.performance.getEntriesByType("navigation")[0].serverTiming.length > 0);
  assert.equal(events.length, 1, "the page subscribed to the dev server's events");

  // a one-field edit: the page reloads by itself and shows the new value, at the same step
  let saved = setRadius("1.5");
  await page.locator("#the-circle p", { hasText: "circle of radius 1.5 m." }).waitFor({ timeout: RELOAD_BUDGET_MS });
  const reloadMs = Date.now() - saved;
  console.log(`save -> new value on screen: ${reloadMs} ms`);
  assert.ok(reloadMs < RELOAD_BUDGET_MS);
  assert.equal(new URL(page.url()).hash, "#the-circle", "the page kept its step");
  await page.waitForFunction(() => Number(document.querySelector('#widget-kinematic .control[data-path="reference.radius"] .number')?.value) === 1.5);
  assert.equal(await page.locator("#mmlab-build-banner").count(), 0);

  // a mistake: the banner names the file and the field; the old content stays; the server keeps serving
  saved = setRadius("-1");
  const banner = page.locator("#mmlab-build-banner");
  await banner.waitFor({ timeout: RELOAD_BUDGET_MS });
  const bannerText = await banner.textContent();
  console.log(`save -> error banner: ${Date.now() - saved} ms`);
  assert.match(bannerText, /The last build failed/);
  assert.match(bannerText, /base_circle\.yaml: reference\.radius: -1: must be >= 0\.2/);
  assert.equal(await prose.textContent(), "The reference is a circle of radius 1.5 m.", "the old content stays");
  const still = await page.request.get(`${url}circle.html`);
  assert.equal(still.status(), 200);
  assert.match(await still.text(), /circle of radius 1\.5 m\./, "the last good site is still served");
  assert.ok(logged.some((line) => /^build failed after [\d.]+ s: .*reference\.radius: -1/s.test(line)), logged.join("\n"));

  // fixed: the page reloads with the new value and without the banner
  saved = setRadius("2.0");
  await page.locator("#the-circle p", { hasText: "circle of radius 2 m." }).waitFor({ timeout: RELOAD_BUDGET_MS });
  console.log(`save of the fix -> new value on screen: ${Date.now() - saved} ms`);
  assert.equal(await page.locator("#mmlab-build-banner").count(), 0, "the banner went with the good build");
  assert.ok(logged.some((line) => /^rebuilt in [\d.]+ s \(computed under CPython: .*1 of 1 bakes/.test(line)), logged.join("\n"));
  assert.deepEqual(page.problems, []);
  await page.context().close();
});

test("served by a plain static server, the page asks for no events and logs nothing", async () => {
  const plain = createServer(path.join(course, "site"));
  const address = await listen(plain, { host: "127.0.0.1", port: 0 });
  const page = await newPage(browser);
  const asked = [];
  page.on("request", (request) => asked.push(new URL(request.url()).pathname));
  page.on("response", (response) => { if (response.status() >= 400) asked.push(`${response.status()} ${response.url()}`); });
  await page.goto(`http://127.0.0.1:${address.port}/circle.html#the-circle`);
  await page.waitForFunction(() => document.querySelector("#widget-kinematic .control .number"));
  await page.waitForTimeout(300);
  assert.deepEqual(asked.filter((p) => p.includes("__mmlab") || /^\d{3} /.test(p)), []);
  assert.equal(await page.locator("#mmlab-build-banner").count(), 0);
  assert.deepEqual(page.problems, []);
  await page.context().close();
  await new Promise((done) => plain.close(done));
});
