// The local viewer (python -m mmlab view, lab issue 16 part 2) and its recordings (python -m mmlab record), in
// headless Chromium with every request off this machine refused: viser's own client (from the viser wheel) draws
// the scenario's robot, the GUI holds a control per chosen field (label and unit from the schema), a change re-runs
// the scenario under CPython and redraws, the timeline moves the robot, and Ctrl-C stops the server cleanly.  A
// recording written by `mmlab record` plays in viser's client served as plain files, offline.

import assert from "node:assert/strict";
import { spawn, spawnSync } from "node:child_process";
import fs from "node:fs";
import http from "node:http";
import net from "node:net";
import os from "node:os";
import path from "node:path";
import { after, before, test } from "node:test";

import { PNG } from "pngjs";

import { launchBrowser, pixelStats, pixelStatsOnceDrawn, PYTHON, ROOT } from "./helpers.mjs";

const SCENARIO = "scenarios/base_circle.yaml";
let browser;
before(async () => { browser = await launchBrowser(); });
after(async () => { await browser?.close(); });

function freePort() {
  return new Promise((resolve, reject) => {
    const probe = net.createServer();
    probe.on("error", reject);
    probe.listen(0, "127.0.0.1", () => { const { port } = probe.address(); probe.close(() => resolve(port)); });
  });
}

/** `python -m mmlab view` on a free port; resolves once it prints its URL.  `lines` collects its output. */
async function startViewer(args) {
  const port = await freePort();
  const child = spawn(PYTHON, ["-m", "mmlab", "view", SCENARIO, "--port", String(port), ...args], { cwd: ROOT });
  const viewer = { child, port, lines: [], exited: new Promise((done) => child.on("exit", (code, signal) => done({ code, signal }))) };
  const collect = (chunk) => viewer.lines.push(...String(chunk).split("\n").filter(Boolean));
  child.stdout.on("data", collect);
  child.stderr.on("data", collect);
  viewer.url = (await waitForLine(viewer, / at (http:\/\/\S+) \(Ctrl-C stops\)/, 60000))[1];
  return viewer;
}

/** Resolves with the first output line matching `pattern` (its match), or rejects after `timeout` ms saying what came. */
function waitForLine(viewer, pattern, timeout) {
  const deadline = Date.now() + timeout;
  return new Promise((resolve, reject) => {
    const look = () => {
      for (const line of viewer.lines) { const m = line.match(pattern); if (m) return resolve(m); }
      if (Date.now() > deadline) return reject(new Error(`no line matching ${pattern} in ${timeout} ms; the viewer said:\n${viewer.lines.join("\n")}`));
      setTimeout(look, 100);
    };
    look();
  });
}

async function offlinePage(url) {
  const context = await browser.newContext({ viewport: { width: 1300, height: 900 }, deviceScaleFactor: 1 });
  const page = await context.newPage();
  page.outside = [];
  page.errors = [];
  await context.route(/^https?:\/\/(?!127\.0\.0\.1)/, (route) => { page.outside.push(route.request().url()); route.abort(); });
  page.on("pageerror", (error) => page.errors.push(error.message));
  await page.goto(url);
  return page;
}

const drawn = (stats) => stats.colours > 40 && stats.spread > 5;

/** The share of pixels whose colour differs by more than 40 (of 255) in a channel between two screenshots. */
function changedShare(a, b) {
  const [x, y] = [PNG.sync.read(a), PNG.sync.read(b)];
  assert.equal(x.data.length, y.data.length, "the view changed size");
  let changed = 0;
  for (let i = 0; i < x.data.length; i += 4) {
    if (Math.max(Math.abs(x.data[i] - y.data[i]), Math.abs(x.data[i + 1] - y.data[i + 1]), Math.abs(x.data[i + 2] - y.data[i + 2])) > 40) changed++;
  }
  return changed / (x.data.length / 4);
}
// a real change of the scene moves thousands of pixels.  Measured (1300 x 900, SwiftShader): the radius 1 -> 2.5 m re-run
// changes 1.25 % of them, frame 0 -> 400 2.87 %, 3 s of the recording's playback 0.52 %; the same scene shot twice 0.00 %
const MIN_CHANGE = 0.002;

/** The number box beside a GUI control's label (viser puts the label and the input in one row). */
function controlInput(page, label) {
  return page.locator("div.mantine-Flex-root", { has: page.locator("label", { hasText: label }) })
    .locator("input.mantine-NumberInput-input").first();
}

test("mmlab view: the robot drawn offline, a control per field, a change re-runs and redraws, Ctrl-C stops", async () => {
  const viewer = await startViewer(["--control", "reference.radius", "--control", "controller.gains.K1"]);
  try {
    const page = await offlinePage(viewer.url);
    await page.getByText("Connected").waitFor({ timeout: 30000 });
    await page.getByText(/^Run 1 in [\d.]+ s \(CPython\)$/).waitFor({ timeout: 30000 });
    const canvas = page.locator("canvas").first();
    const first = await pixelStatsOnceDrawn(canvas, drawn);
    assert.ok(drawn(first), `the 3D view looks blank: ${JSON.stringify(first)}`);
    const nodes = Number((await waitForLine(viewer, /^run 1: .* (\d+) scene nodes$/, 5000))[1]);
    assert.ok(nodes >= 8, `run 1 drew ${nodes} scene nodes (the base, its tracks and nose, the reference, the paths)`);
    // the controls asked for, labelled from the schema (label and unit), holding the file's values
    const radius = controlInput(page, "circle radius [m]");
    assert.equal(await radius.inputValue(), "1");
    assert.equal(await controlInput(page, "K1 [1/s]").inputValue(), "2");
    const before = await canvas.screenshot();
    await page.waitForTimeout(500);
    console.log(`the same scene shot twice: ${(100 * changedShare(before, await canvas.screenshot())).toFixed(2)} % of the pixels changed`);
    // a change: the scenario re-runs under CPython with the field set, and the scene is redrawn
    await radius.fill("2.5");
    await radius.press("Enter");
    await waitForLine(viewer, /^set reference\.radius = 2\.5$/, 15000);
    await waitForLine(viewer, /^run 2: /, 30000);
    await page.getByText(/^Run 2 in [\d.]+ s \(CPython\)$/).waitFor({ timeout: 30000 });
    await page.waitForTimeout(500);
    const radiusChange = changedShare(before, await canvas.screenshot());
    console.log(`radius 1 -> 2.5 m: ${(100 * radiusChange).toFixed(2)} % of the pixels changed`);
    assert.ok(radiusChange > MIN_CHANGE, `the 3D view did not change after the radius went from 1 to 2.5 m (${radiusChange})`);
    // the timeline moves the robot: a later frame, a later time, another picture
    const shown = await canvas.screenshot();
    const frame = controlInput(page, "frame");
    await frame.fill("400");
    await frame.press("Enter");
    await page.getByText(/^t = (?!0\.00 )[\d.]+ s$/).waitFor({ timeout: 15000 });
    await page.waitForTimeout(500);
    const frameChange = changedShare(shown, await canvas.screenshot());
    console.log(`frame 0 -> 400: ${(100 * frameChange).toFixed(2)} % of the pixels changed`);
    assert.ok(frameChange > MIN_CHANGE, `frame 400 looks like frame 0 (${frameChange})`);
    assert.deepEqual(page.outside, [], "the viewer asked for something off this machine");
    assert.deepEqual(page.errors, []);
    await page.context().close();
  } finally {
    viewer.child.kill("SIGINT");
  }
  const { code } = await viewer.exited;
  assert.equal(code, 0, `Ctrl-C: exit ${code}\n${viewer.lines.join("\n")}`);
  assert.ok(viewer.lines.some((l) => l === "mmlab view: stopped"), viewer.lines.join("\n"));
  assert.ok(!viewer.lines.some((l) => /Traceback/.test(l)), viewer.lines.join("\n"));
});

test("mmlab view refuses a field the scenario does not have, naming it, before serving", () => {
  const done = spawnSync(PYTHON, ["-m", "mmlab", "view", SCENARIO, "--control", "reference.no_such_field", "--port", "1"],
    { cwd: ROOT, encoding: "utf8", timeout: 60000 });
  assert.equal(done.status, 1, done.stdout + done.stderr);
  assert.match(done.stderr, /reference\.no_such_field/);
  assert.doesNotMatch(done.stdout + done.stderr, /Traceback|viser/);
});

test("mmlab record writes a recording that viser's own client plays offline", async () => {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), "mmlab-record-"));
  const server = http.createServer();
  try {
    const out = path.join(dir, "run.viser");
    const done = spawnSync(PYTHON, ["-m", "mmlab", "record", SCENARIO, "--set", "reference.radius=1.5", "--out", out],
      { cwd: ROOT, encoding: "utf8", timeout: 120000 });
    assert.equal(done.status, 0, done.stdout + done.stderr);
    assert.match(done.stdout, /recording of .*base_circle\.yaml \(\d+ frames, [\d.]+ s\) written to .*run\.viser \(\d+ bytes\)/);
    assert.ok(fs.statSync(out).size > 10000, "the recording is nearly empty");
    // viser's client as plain files (index.html from the wheel) beside the recording
    const client = spawnSync(PYTHON, ["-c", "import os, viser; print(os.path.join(os.path.dirname(viser.__file__), 'client', 'build'))"],
      { encoding: "utf8" }).stdout.trim();
    const files = { "/index.html": path.join(client, "index.html"), "/run.viser": out };
    server.on("request", (request, response) => {
      const file = files[new URL(request.url, "http://x").pathname];
      if (!file) return response.writeHead(404).end();
      response.writeHead(200, { "Content-Type": file.endsWith(".html") ? "text/html" : "application/octet-stream" });
      fs.createReadStream(file).pipe(response);
    });
    await new Promise((done2) => server.listen(0, "127.0.0.1", done2));
    const page = await offlinePage(`http://127.0.0.1:${server.address().port}/index.html?playbackPath=/run.viser`);
    const canvas = page.locator("canvas").first();
    await canvas.waitFor({ timeout: 30000 });
    const stats = await pixelStatsOnceDrawn(canvas, drawn, 30000);
    assert.ok(drawn(stats), `the recording shows nothing: ${JSON.stringify(stats)}`);
    const start = await canvas.screenshot();
    await page.waitForTimeout(3000); // it plays: the robot moves on the circle
    const later = await pixelStats(canvas);
    assert.ok(drawn(later));
    const playChange = changedShare(start, await canvas.screenshot());
    console.log(`3 s of playback: ${(100 * playChange).toFixed(2)} % of the pixels changed`);
    assert.ok(playChange > MIN_CHANGE, `the recording did not play (the picture did not change in 3 s: ${playChange})`);
    assert.deepEqual(page.outside, [], "the player asked for something off this machine");
    assert.deepEqual(page.errors, []);
    await page.context().close();
  } finally {
    server.close();
    fs.rmSync(dir, { recursive: true, force: true });
  }
});
