// The 2D top-down view (lab/views/topdown_view.js) in the scenario widget of the built site, on a real 50 s run
// of the two-robot world (tests/e2e/fixtures/topdown/make_payload.py: pymunk at 60 steps per second, 3001
// frames, the lab engine's beam as the ghost), served with a harness page beside the site.  Until the chapter
// with the pair_transport widget exists the harness is the route; the last test opens that chapter when the
// built site has it.
//
// It checks: the view draws (not blank) with its legend and readout; it follows the widget's one playback clock
// together with the 3D view and the plot's marker; pan, zoom, fit and the keyboard; the focus ring; the
// readout's pace; high-DPI and a 390 px phone; and it measures the draw time while playing (the figures are
// printed; the bound asserted is generous, see below).

import assert from "node:assert/strict";
import { spawnSync } from "node:child_process";
import fs from "node:fs";
import http from "node:http";
import os from "node:os";
import path from "node:path";
import { after, before, test } from "node:test";

import { createServer, listen } from "../../lab/build/serve.mjs";
import { launchBrowser, PYTHON, pixelStats, ROOT, SITE } from "./helpers.mjs";

const FIXTURE = path.join(ROOT, "tests", "e2e", "fixtures", "topdown");
const CHAPTER = "leader-follower.html";
const shared = {};

function fixtureServer(payloadFile) {
  const site = createServer(SITE).listeners("request")[0];
  const types = { ".html": "text/html; charset=utf-8", ".js": "text/javascript; charset=utf-8", ".json": "application/json" };
  return http.createServer((request, response) => {
    const { pathname } = new URL(request.url, "http://localhost");
    if (!pathname.startsWith("/fixture/")) return site(request, response);
    const name = pathname.slice("/fixture/".length) || "index.html";
    const file = name === "payload.json" ? payloadFile : path.join(FIXTURE, path.basename(name));
    if (!fs.existsSync(file)) return response.writeHead(404).end("not found");
    response.writeHead(200, { "Content-Type": types[path.extname(file)] || "application/octet-stream", "Cache-Control": "no-cache" });
    fs.createReadStream(file).pipe(response);
  });
}

before(async () => {
  if (!fs.existsSync(path.join(SITE, "index.html"))) throw new Error(`no built site in ${SITE}`);
  shared.dir = fs.mkdtempSync(path.join(os.tmpdir(), "mmlab-topdown-"));
  const payload = path.join(shared.dir, "payload.json");
  const made = spawnSync(PYTHON, [path.join(FIXTURE, "make_payload.py"), payload], { cwd: ROOT, encoding: "utf8" });
  if (made.status !== 0) throw new Error(`make_payload.py failed: ${made.stderr}`);
  shared.server = fixtureServer(payload);
  const address = await listen(shared.server, { host: "127.0.0.1", port: 0 });
  shared.url = `http://127.0.0.1:${address.port}/`;
  shared.browser = await launchBrowser();
});

after(async () => {
  await shared.browser?.close();
  if (shared.server) await new Promise((done) => shared.server.close(done));
  if (shared.dir) fs.rmSync(shared.dir, { recursive: true, force: true });
});

async function openHarness({ width = 1366, height = 900, dpr = 1, views = "" } = {}) {
  const context = await shared.browser.newContext({ viewport: { width, height }, deviceScaleFactor: dpr });
  const page = await context.newPage();
  page.problems = [];
  page.on("console", (m) => { if (m.type() === "error") page.problems.push(m.text()); });
  page.on("pageerror", (e) => page.problems.push(e.message));
  await page.goto(`${shared.url}fixture/index.html${views ? `?views=${views}` : ""}`);
  await page.waitForSelector("#widget-harness[data-mounted='true']", { timeout: 60000 });
  return page;
}

const widgetState = (page, fn, arg) => page.evaluate(([source, a]) => {
  const widget = document.getElementById("widget-harness").mmlabWidget;
  return new Function("widget", "arg", source)(widget, a);
}, [fn, arg]);

test("the top-down view draws the run, with a legend, an arrow scale and a readout for screen readers", async () => {
  const page = await openHarness();
  const figure = page.locator("figure.view-topdown");
  await page.waitForTimeout(200);
  const stats = await pixelStats(figure.locator("canvas"));
  assert.ok(stats.colours > 20 && stats.spread > 5, `the canvas is not blank: ${JSON.stringify(stats)}`);
  const spec = await widgetState(page, "return widget.current.views.topdown;");
  assert.equal(spec.t.length, 3001, "a 50 s trace at 60 frames per second");
  const legend = await figure.locator(".topdown-legend").textContent();
  for (const text of ["leader", "follower", "beam", "lab engine's beam", "snapshots at 0 s, 13 s, 50 s", "beam on the leader's wrist"]) {
    assert.ok(legend.includes(text), `legend has "${text}": ${legend}`);
  }
  assert.match(legend, /arrow scale: [\d.]+ m = [\d.]+ N/);
  assert.equal(await figure.locator(".scale-bar").count(), 1, "one scale for both grasp forces");
  const readout = figure.locator(".topdown-readout");
  assert.equal(await readout.getAttribute("aria-live"), "polite");
  const text = await readout.textContent();
  assert.match(text, /^t = \d+\.\d\d s\. Beam: centre \(-?[\d.]+, -?[\d.]+\) m, axis -?[\d.e-]+ rad/);
  assert.match(text, /Leader: axle midpoint .* m, heading .* rad .*Follower: .*Beam on the follower's wrist: force [\d.e-]+ N, moment -?[\d.e-]+ N m\./);
  assert.match(await figure.locator("canvas").getAttribute("aria-label"), /Arrow keys pan/);
  assert.deepEqual(page.problems, []);
  await page.context().close();
});

test("one playback clock: the top-down frame, the 3D frame and the plot's marker agree", async () => {
  const page = await openHarness();
  await widgetState(page, `
    widget.meshcatFrames = [];
    const setFrame = widget.meshcat.setFrame.bind(widget.meshcat);
    widget.meshcat.setFrame = (i) => { widget.meshcatFrames.push(i); setFrame(i); };`);
  for (const k of [0, 1, 777, 1500, 2999, 3000]) {
    await page.locator(".playback .scrubber").fill(String(k)); // as a student dragging the scrubber
    const state = await widgetState(page, `
      const view = widget.topdown, t = widget.playback.times[widget.playback.index];
      const plot = Object.values(widget.views).find((v) => v.setMarker);
      return { index: widget.playback.index, t, view: view.index, viewT: view.spec.t[view.index],
        readout: view.readout.textContent, readoutFrame: view.readout.dataset.frame,
        meshcat: widget.meshcatFrames[widget.meshcatFrames.length - 1], meshcatT: widget.current.meshcat.frames.t,
        marker: plot.markerValue };`);
    assert.equal(state.index, k);
    assert.equal(state.view, k, "the top-down view shows the clock's frame");
    assert.equal(state.viewT, state.t);
    assert.equal(state.readoutFrame, String(k), "scrubbed: the readout follows at once");
    assert.ok(state.readout.startsWith(`t = ${state.t.toFixed(2)} s.`), state.readout.slice(0, 40));
    const m = state.meshcat;
    assert.ok(state.meshcatT[m] <= state.t + 1e-9 && (m === state.meshcatT.length - 1 || state.meshcatT[m + 1] > state.t),
      `the 3D view shows its last frame at or before t = ${state.t}: frame ${m} at ${state.meshcatT[m]}`);
    assert.equal(state.marker, state.t, "the plot's marker is at the same time");
  }
  assert.deepEqual(page.problems, []);
  await page.context().close();
});

test("pan, zoom, fit and follow: buttons, wheel, drag and the keyboard on the focused canvas", async () => {
  const page = await openHarness();
  const figure = page.locator("figure.view-topdown");
  const canvas = figure.locator("canvas");
  const view = () => widgetState(page, "const v = widget.topdown.view; return { ...v, moved: widget.topdown.userMoved };");
  const fitted = await view();
  await figure.locator("button.zoom-in").click();
  assert.ok(Math.abs((await view()).scale / fitted.scale - 1.25) < 1e-9, "+ zooms by 1.25");
  await figure.locator("button.zoom-out").click();
  assert.ok(Math.abs((await view()).scale / fitted.scale - 1) < 1e-9);
  // keyboard: the canvas is reached with Tab from the control before it, and shows a focus ring
  await page.locator("figure.view-meshcat .playback select").focus();
  await page.keyboard.press("Tab");
  assert.equal(await page.evaluate(() => document.activeElement.className), "topdown-canvas");
  const ring = await canvas.evaluate((el) => { const s = getComputedStyle(el); return [s.outlineStyle, s.outlineWidth]; });
  assert.deepEqual(ring, ["solid", "3px"], "a visible focus ring");
  const before = await view();
  await page.keyboard.press("ArrowLeft");
  await page.keyboard.press("ArrowUp");
  let now = await view();
  assert.equal(now.ox - before.ox, 40);
  assert.equal(now.oy - before.oy, 40);
  await page.keyboard.press("+");
  assert.ok((await view()).scale > now.scale);
  await page.keyboard.press("-");
  await page.keyboard.press("-");
  assert.ok((await view()).scale < now.scale);
  await page.keyboard.press("0");
  now = await view();
  assert.ok(Math.abs(now.scale - fitted.scale) < 1e-9 && Math.abs(now.ox - fitted.ox) < 1e-9 && !now.moved, "0 fits the run");
  // the wheel zooms about the pointer: the world point under it stays put
  const box = await canvas.boundingBox();
  const [px, py] = [Math.round(box.x + 0.3 * box.width), Math.round(box.y + 0.4 * box.height)]; // mouse events land on whole pixels
  await page.mouse.move(px, py);
  const worldBefore = await widgetState(page, "const v = widget.topdown.view; return [(arg[0] - v.ox) / v.scale, (v.oy - arg[1]) / v.scale];",
    [px - box.x, py - box.y]);
  await page.mouse.wheel(0, -240);
  await page.waitForTimeout(100);
  now = await view();
  assert.ok(now.scale > fitted.scale * 1.2, "wheel up zooms in");
  const worldAfter = [(px - box.x - now.ox) / now.scale, (now.oy - (py - box.y)) / now.scale];
  assert.ok(Math.hypot(worldAfter[0] - worldBefore[0], worldAfter[1] - worldBefore[1]) < 1e-6,
    `about the pointer: ${JSON.stringify([worldBefore, worldAfter, box, await canvas.boundingBox()])}`);
  // drag pans by the pointer's travel
  await page.mouse.down();
  await page.mouse.move(px + 50, py - 30, { steps: 5 });
  await page.mouse.up();
  const dragged = await view();
  assert.ok(Math.abs(dragged.ox - now.ox - 50) < 1e-6 && Math.abs(dragged.oy - now.oy + 30) < 1e-6, JSON.stringify([now, dragged]));
  // fit frames the whole run; follow keeps the beam in the middle as the clock moves
  await figure.locator("button.fit").click();
  assert.ok(Math.abs((await view()).scale - fitted.scale) < 1e-9);
  await figure.locator("button.follow").click();
  assert.equal(await figure.locator("button.follow").getAttribute("aria-pressed"), "true");
  await page.locator(".playback .scrubber").fill("2400");
  const centred = await widgetState(page, `const v = widget.topdown; const b = v.spec.beam.pose[v.index];
    return [v.view.ox + v.view.scale * b[0] - 0.5 * v.width, v.view.oy - v.view.scale * b[1] - 0.5 * v.height];`);
  assert.ok(Math.hypot(...centred) < 1e-6, `the beam is in the middle: ${centred}`);
  assert.deepEqual(page.problems, []);
  await page.context().close();
});

test("the readout changes at most about once a second while playing, and at once when scrubbed", async () => {
  const page = await openHarness({ views: "topdown,forces" });
  const changes = await widgetState(page, `
    return new Promise((done) => {
      const readout = widget.topdown.readout;
      let count = 0;
      new MutationObserver(() => count++).observe(readout, { childList: true, characterData: true, subtree: true });
      widget.playback.seek(0);
      count = 0;
      widget.playback.play();
      setTimeout(() => { widget.playback.pause(); done(count); }, 2500);
    });`);
  assert.ok(changes >= 1 && changes <= 4, `${changes} readout changes in 2.5 s of play`);
  // the top-down view carries the playback itself when there is no 3D view
  assert.equal(await page.locator("figure.view-topdown .playback").count(), 1);
  await page.locator(".playback .scrubber").fill("1234");
  assert.equal(await page.locator(".topdown-readout").getAttribute("data-frame"), "1234");
  assert.deepEqual(page.problems, []);
  await page.context().close();
});

// The draw figures.  Measured on this 2-core machine (headless Chromium, software rendering), 1366 x 900, the
// 3001-frame trace played at speed 1 for 2 s: a draw takes 0.4-0.5 ms (median), under 1 ms (95th percentile),
// 5 ms at worst (the first frames); with the top-down view alone the page drew about 57 frames per second, with the
// 3D view beside it about 25 (meshcat's software WebGL takes the rest of each frame).  The bound asserted, a
// median under 8 ms, is 16 times the measured figure, so it holds on a loaded machine and still fails a view that
// does per-frame work of the wrong order (say, re-stroking every trail point by point at 2x DPI).
for (const [label, options] of [["alone, 1x", { views: "topdown,forces" }], ["alone, 2x DPI", { views: "topdown,forces", dpr: 2 }],
  ["beside the 3D view, 1x", {}]]) {
  test(`draw time while playing a 3001-frame trace (${label})`, async () => {
    const page = await openHarness(options);
    const result = await widgetState(page, `
      return new Promise((done) => {
        const view = widget.topdown;
        widget.playback.speed = 1;
        widget.playback.seek(0);
        const before = view.stats().draws;
        let frameTime = 0, frames = 0;
        const onFrame = widget.onFrame.bind(widget);
        widget.onFrame = (i, t) => { const s = performance.now(); onFrame(i, t); frameTime = Math.max(frameTime, performance.now() - s); frames++; };
        widget.playback.onFrame = widget.onFrame;
        const start = performance.now();
        widget.playback.play();
        setTimeout(() => {
          widget.playback.pause();
          const s = view.stats();
          const times = s.times.slice(-(s.draws - before)).sort((a, b) => a - b);
          done({ seconds: (performance.now() - start) / 1000, draws: s.draws - before, frames, index: widget.playback.index,
            median: times[times.length >> 1], p95: times[Math.floor(0.95 * (times.length - 1))], worst: times[times.length - 1],
            worstWidgetFrame: frameTime, canvas: [view.canvas.width, view.canvas.height] });
        }, 2000);
      });`);
    console.log(`top-down view ${label}: ${JSON.stringify(result)}`);
    assert.ok(result.draws >= 10, `the view drew while playing: ${result.draws}`);
    assert.ok(result.median < 8, `median draw ${result.median} ms`);
    if (options.dpr === 2) assert.equal(result.canvas[0], 2 * (await page.locator(".topdown-canvas").evaluate((c) => c.clientWidth)));
    assert.deepEqual(page.problems, []);
    await page.context().close();
  });
}

test("on a 390 px phone the widget fits without sideways scrolling, and the canvas follows its container", async () => {
  const page = await openHarness({ width: 390, height: 844, dpr: 3 });
  const widths = await page.evaluate(() => [document.documentElement.scrollWidth, document.documentElement.clientWidth]);
  assert.ok(widths[0] <= widths[1], `no sideways scroll: ${widths}`);
  const canvas = page.locator(".topdown-canvas");
  const size = await canvas.evaluate((c) => [c.clientWidth, c.width, c.getBoundingClientRect().right]);
  assert.ok(size[2] <= 390, `the canvas ends inside the screen: ${size}`);
  assert.equal(size[1], 3 * size[0], "the backing store is scaled by devicePixelRatio");
  await page.setViewportSize({ width: 340, height: 844 });
  await page.waitForFunction(() => document.querySelector(".topdown-canvas").clientWidth < 300);
  await page.waitForTimeout(100);
  const smaller = await canvas.evaluate((c) => [c.clientWidth, c.width]);
  assert.equal(smaller[1], 3 * smaller[0], `resized with its container: ${smaller}`);
  const stats = await pixelStats(canvas);
  assert.ok(stats.colours > 20, "still drawn after the resize");
  assert.deepEqual(page.problems, []);
  await page.context().close();
});

/** The chapter's first step with a scenario widget whose baked payload has a top-down view: {step, widget}, or null. */
function chapterWidget() {
  const file = path.join(SITE, CHAPTER);
  if (!fs.existsSync(file)) return null;
  const html = fs.readFileSync(file, "utf8");
  for (const section of html.split('<section class="step" id="').slice(1)) {
    const step = section.slice(0, section.indexOf('"'));
    for (const match of section.matchAll(/data-widget="scenario" data-payload="([^"]+)" id="widget-([^"]+)"/g)) {
      const payload = JSON.parse(fs.readFileSync(path.join(SITE, match[1]), "utf8"));
      if (Object.values(payload.views).some((v) => v.type === "topdown")) return { step, widget: match[2] };
    }
  }
  return null;
}

const found = chapterWidget();

test("the leader-follower chapter's widget shows the top-down view on the same clock", { skip: !found && `no ${CHAPTER} with a top-down view in ${SITE} yet` }, async () => {
  const context = await shared.browser.newContext({ viewport: { width: 1366, height: 900 } });
  const page = await context.newPage();
  const problems = [];
  page.on("pageerror", (e) => problems.push(e.message));
  // no runtime is needed for the baked run (an unreachable CDN would only add console noise)
  await page.route(/^https?:\/\/(?!127\.0\.0\.1)/, (route) => route.abort());
  await page.goto(`${shared.url}${CHAPTER}?runtime=bundled#${found.step}`);
  const widget = page.locator(`#widget-${found.widget}`);
  const figure = widget.locator("figure.view-topdown");
  await figure.locator(".topdown-readout").waitFor({ timeout: 60000 });
  await page.waitForTimeout(300);
  const stats = await pixelStats(figure.locator("canvas"));
  assert.ok(stats.colours > 20 && stats.spread > 5, `not blank: ${JSON.stringify(stats)}`);
  const scrubber = widget.locator(".playback .scrubber");
  const last = Number(await scrubber.getAttribute("max"));
  await scrubber.fill(String(Math.round(last / 2)));
  const state = await figure.evaluate((el) => {
    const view = el.closest(".widget");
    return { readout: el.querySelector(".topdown-readout").textContent, frame: el.querySelector(".topdown-readout").dataset.frame,
      time: view.querySelector(".playback .time").textContent };
  });
  assert.equal(state.frame, String(Math.round(last / 2)), "the view shows the playback's frame");
  const t = state.time.match(/= ([\d.]+) s/)[1];
  assert.ok(state.readout.startsWith(`t = ${t} s. Beam: centre`), `${state.readout.slice(0, 60)} vs ${state.time}`);
  assert.equal(await figure.locator(".topdown-readout").getAttribute("aria-live"), "polite");
  assert.deepEqual(problems, []);
  await context.close();
});
