// The teleoperation wing's views (lab issue 14) in the scenario widget of the built site: the top-down view with the
// environment drawn (a spring and a damper per axis, the y axis's damping negative) and the master arm view beside
// it, both on the widget's one playback.  The payload is made of synthetic specs (tests/e2e/fixtures/master/
// make_payload.py: three robots round a square plate that follows the master's swinging hand), served with the
// top-down view's harness page (tests/e2e/fixtures/topdown/index.html, harness.js) beside the site.
//
// It checks, on the pixels of the canvases and on what the views expose: each axis's spring and damper are drawn
// from the wall to the rest point while the payload is there, and to the payload centre's position along the axis
// once it has moved (positions computed here from the spec and the view's transform); the damper of the axis with
// B < 0 is drawn in the warning colour and its label (canvas and text) says "active (B < 0)"; the master arm's
// hand is drawn where the spec puts it at the playback's frame and moves when the playback moves, playing or
// scrubbed; on a 360 px phone nothing scrolls sideways.

import assert from "node:assert/strict";
import { spawnSync } from "node:child_process";
import fs from "node:fs";
import http from "node:http";
import os from "node:os";
import path from "node:path";
import { after, before, test } from "node:test";

import { PNG } from "pngjs";

import { createServer, listen } from "../../lab/build/serve.mjs";
import { launchBrowser, PYTHON, pixelStats, ROOT, SITE } from "./helpers.mjs";

const HARNESS = path.join(ROOT, "tests", "e2e", "fixtures", "topdown");
const MAKE_PAYLOAD = path.join(ROOT, "tests", "e2e", "fixtures", "master", "make_payload.py");
const ENVIRONMENT_RGB = [0x3b, 0x3f, 0x45]; // ENVIRONMENT_COLOR of lab/views/topdown_view.js
const WARNING_RGB = [0xb5, 0x48, 0x2f]; // WARNING_COLOR (static/lab.css --warn)
const LINK_RGB = [0x45, 0x52, 0x5a]; // LINK_COLOR of lab/views/master_view.js
const SIDE = 1.35, REST = 1.0, MIN_REST = 0.35; // ENVIRONMENT_SIDE, ENVIRONMENT_REST and its minimum share
const shared = {};

function fixtureServer(payloadFile) {
  const site = createServer(SITE).listeners("request")[0];
  const types = { ".html": "text/html; charset=utf-8", ".js": "text/javascript; charset=utf-8", ".json": "application/json" };
  return http.createServer((request, response) => {
    const { pathname } = new URL(request.url, "http://localhost");
    if (!pathname.startsWith("/fixture/")) return site(request, response);
    const name = pathname.slice("/fixture/".length) || "index.html";
    const file = name === "payload.json" ? payloadFile : path.join(HARNESS, path.basename(name));
    if (!fs.existsSync(file)) return response.writeHead(404).end("not found");
    response.writeHead(200, { "Content-Type": types[path.extname(file)] || "application/octet-stream", "Cache-Control": "no-cache" });
    fs.createReadStream(file).pipe(response);
  });
}

before(async () => {
  if (!fs.existsSync(path.join(SITE, "index.html"))) throw new Error(`no built site in ${SITE}`);
  shared.dir = fs.mkdtempSync(path.join(os.tmpdir(), "mmlab-master-view-"));
  const payload = path.join(shared.dir, "payload.json");
  const made = spawnSync(PYTHON, [MAKE_PAYLOAD, payload], { cwd: ROOT, encoding: "utf8" });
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

async function openHarness({ width = 1366, height = 900, dpr = 1 } = {}) {
  const context = await shared.browser.newContext({ viewport: { width, height }, deviceScaleFactor: dpr });
  const page = await context.newPage();
  page.problems = [];
  page.on("console", (m) => { if (m.type() === "error") page.problems.push(m.text()); });
  page.on("pageerror", (e) => page.problems.push(e.message));
  await page.goto(`${shared.url}fixture/index.html`);
  await page.waitForSelector("#widget-harness[data-mounted='true']", { timeout: 60000 });
  return page;
}

const widgetState = (page, source, arg) => page.evaluate(([body, a]) => {
  const widget = document.getElementById("widget-harness").mmlabWidget;
  return new Function("widget", "arg", body)(widget, a);
}, [source, arg]);

async function scrub(page, frame) {
  await page.locator(".playback .scrubber").fill(String(frame)); // as a student dragging the scrubber
  await page.waitForTimeout(50);
}

/** A canvas as pixels (CSS px at 1x DPI): {width, height, at(x, y) -> [r, g, b]}. */
async function canvasPixels(page, selector) {
  const png = PNG.sync.read(await page.locator(selector).screenshot());
  return {
    width: png.width, height: png.height,
    at(x, y) {
      const i = 4 * (Math.round(y) * png.width + Math.round(x));
      return [png.data[i], png.data[i + 1], png.data[i + 2]];
    },
  };
}

const near = (rgb, target, tolerance) => Math.hypot(rgb[0] - target[0], rgb[1] - target[1], rgb[2] - target[2]) <= tolerance;

/** The top-down canvas now, and the same frame drawn without the environment (the view's transform kept). */
async function withAndWithout(page) {
  const shown = await canvasPixels(page, ".topdown-canvas");
  await widgetState(page, `const view = widget.topdown, kept = { ...view.view };
    view.update({ ...view.spec, environment: null }); view.view = kept; view.draw();`);
  const bare = await canvasPixels(page, ".topdown-canvas");
  await widgetState(page, `const view = widget.topdown, kept = { ...view.view };
    view.update(widget.current.views.topdown); view.view = kept; view.draw();`);
  return { shown, bare };
}

/**
 * Where an axis of the environment must be drawn at frame k (screen px), computed here from the spec and the view's
 * transform: the rest point beside the payload's start, the wall behind it, the moving end at the payload centre's
 * position along the axis.
 */
function expectedAxis(spec, view, j, k) {
  const env = spec.environment, o = env.origin, half = 0.5 * Math.hypot(spec.beam.length, spec.beam.width);
  const side = j === 0 ? [0, 1] : [-1, 0], d = j === 0 ? [1, 0] : [0, 1];
  const back = Math.max(...spec.beam.pose.map((p) => o[j] - p[j]));
  const restLength = Math.max(REST * half, back + MIN_REST * REST * half);
  const rest = [o[0] + SIDE * half * side[0], o[1] + SIDE * half * side[1]];
  const moved = spec.beam.pose[k][j] - o[j];
  const screen = (p) => [view.ox + view.scale * p[0], view.oy - view.scale * p[1]];
  return { rest: screen(rest), wall: screen([rest[0] - restLength * d[0], rest[1] - restLength * d[1]]),
    end: screen([rest[0] + moved * d[0], rest[1] + moved * d[1]]), along: [d[0], -d[1]], out: [side[0], -side[1]] };
}

/** Along an axis's line from `a` to `b` (px), the share of 1 px steps with a new pixel of `rgb` within 9 px across it. */
function newInkAlong({ shown, bare }, a, b, across, rgb, tolerance = 60) {
  const length = Math.hypot(b[0] - a[0], b[1] - a[1]), u = [(b[0] - a[0]) / length, (b[1] - a[1]) / length];
  let hits = 0, steps = 0;
  for (let s = 0; s <= length; s += 1) {
    steps++;
    for (let w = -9; w <= 9; w++) {
      const x = a[0] + s * u[0] + w * across[0], y = a[1] + s * u[1] + w * across[1];
      if (near(shown.at(x, y), rgb, tolerance) && !near(bare.at(x, y), rgb, tolerance)) { hits++; break; }
    }
  }
  return hits / steps;
}

const close = (p, q, tolerance = 1e-6) => Math.hypot(p[0] - q[0], p[1] - q[1]) <= tolerance;

test("each axis's spring and damper run from a wall behind the rest point to the payload centre's position along the axis", async () => {
  const page = await openHarness();
  await scrub(page, 0);
  let { spec, view, drawn } = await widgetState(page, `const v = widget.topdown;
    return { spec: v.spec, view: v.view, drawn: v.environmentDrawn };`);
  assert.deepEqual(spec.beam.pose[0].slice(0, 2), spec.environment.origin, "the payload starts at the rest point");
  let pixels = await withAndWithout(page);
  const shares = [];
  for (const j of [0, 1]) {
    const want = expectedAxis(spec, view, j, 0), got = drawn.axes[j];
    assert.ok(close(got.rest, want.rest) && close(got.wall, want.wall), `axis ${j}: ${JSON.stringify([got, want])}`);
    assert.ok(close(got.end, want.rest), `axis ${j}: at rest the moving end is at the rest point`);
    // the spring and damper fill the line from the wall to the rest point (clear of the wall's and the end's bars)...
    const trim = (p, q, by) => { const l = Math.hypot(q[0] - p[0], q[1] - p[1]); return [p[0] + by * (q[0] - p[0]) / l, p[1] + by * (q[1] - p[1]) / l]; };
    const inside = newInkAlong(pixels, trim(want.wall, want.rest, 3), trim(want.rest, want.wall, 3), want.out, ENVIRONMENT_RGB);
    // ...and stop there: nothing of theirs along the line beyond the rest point (past the rest tick and the end bar)
    const beyond = newInkAlong(pixels, trim(want.rest, want.wall, -14), trim(want.rest, want.wall, -60), want.out, ENVIRONMENT_RGB);
    shares.push([inside, beyond]);
    // measured: 0.99 (x) and 1.00 (y) of the steps from the wall to the rest point, 0 beyond it
    assert.ok(inside >= 0.9, `axis ${j}: the spring and damper between the wall and the rest point: ${inside}`);
    assert.ok(beyond <= 0.05, `axis ${j}: nothing drawn past the rest point at rest: ${beyond}`);
  }
  console.log(`share of the line with new environment ink at rest [wall to rest point, beyond it]: ${JSON.stringify(shares)}`);
  // once the payload has moved, each end follows the payload centre along its axis: the spring stretches or shortens
  const k = 200; // t = 10 s: the plate 0.39 m right of its start and 0.18 m above it
  await scrub(page, k);
  ({ spec, view, drawn } = await widgetState(page, `const v = widget.topdown;
    return { spec: v.spec, view: v.view, drawn: v.environmentDrawn };`));
  pixels = await withAndWithout(page);
  for (const j of [0, 1]) {
    const want = expectedAxis(spec, view, j, k), got = drawn.axes[j];
    const moved = (spec.beam.pose[k][j] - spec.environment.origin[j]) * view.scale;
    assert.ok(Math.abs(moved) > 25, `axis ${j} has moved ${moved} px`);
    assert.ok(close(got.end, want.end) && close(got.rest, want.rest), `axis ${j}: ${JSON.stringify([got, want])}`);
    assert.ok(Math.abs(got.length - got.restLength - moved) < 1e-6, `axis ${j}: stretched by the displacement`);
    const inside = newInkAlong(pixels, want.wall, want.end, want.out, ENVIRONMENT_RGB);
    assert.ok(inside >= 0.9, `axis ${j}: drawn from the wall to the payload's position: ${inside}`);
  }
  assert.deepEqual(page.problems, []);
  await page.context().close();
});

test("the damper of the axis with B < 0 is drawn in the warning colour, its label saying active (B < 0)", async () => {
  const page = await openHarness();
  await scrub(page, 0);
  const { drawn, view, spec } = await widgetState(page, `const v = widget.topdown;
    return { spec: v.spec, view: v.view, drawn: v.environmentDrawn };`);
  assert.deepEqual(spec.environment.damping, [50, -30]);
  assert.deepEqual(drawn.axes.map((a) => [a.text, a.negative]), [
    ["x: K 50 N/m, B 50 N s/m", false], ["y: K 10 N/m, B −30 N s/m, active (B < 0)", true]]);
  const pixels = await withAndWithout(page);
  const warn = [0, 1].map((j) => {
    const want = expectedAxis(spec, view, j, 0);
    return newInkAlong(pixels, want.wall, want.rest, want.out, WARNING_RGB, 50);
  });
  const boxes = await widgetState(page, "return widget.topdown.environmentDrawn.axes.map((a) => a.labelBox);");
  const labels = boxes.map(([x0, y0, x1, y1]) => {
    let ink = 0;
    for (let x = Math.ceil(x0); x <= x1; x++) for (let y = Math.ceil(y0); y <= y1; y++) {
      if (near(pixels.shown.at(x, y), WARNING_RGB, 50) && !near(pixels.bare.at(x, y), WARNING_RGB, 50)) ink++;
    }
    return ink;
  });
  console.log(`share of each axis's line in the warning colour: ${warn.map((w) => w.toFixed(2))}; warning-coloured pixels at each label: ${labels}`);
  // measured: the active damper (its lead, cylinder and rod) on 0.60 of the y axis's line, nothing on the x axis's;
  // 392 new warning-coloured pixels in the y label's box, none in the x label's
  assert.ok(warn[1] >= 0.3, `the active damper is in the warning colour: ${warn[1]}`);
  assert.equal(warn[0], 0, "the passive damper is not");
  assert.ok(labels[1] >= 100 && labels[0] === 0, `the active axis's label is written in the warning colour: ${labels}`);
  // the same as text: the legend (in the warning colour), the canvas's text alternative and the readout
  const legend = page.locator("figure.view-topdown .topdown-legend");
  const active = legend.locator(".environment-active");
  assert.equal(await active.textContent(), "y: K 10 N/m, B −30 N s/m, active (B < 0)");
  assert.equal(await active.evaluate((el) => getComputedStyle(el).color), "rgb(181, 72, 47)");
  assert.match(await legend.locator(".environment-axes").textContent(), /^environment, at rest at \(0\.3, 0\.2\) m: x: K 50 N\/m, B 50 N s\/m; y: .*active \(B < 0\)$/);
  assert.match(await legend.textContent(), /environment's force on the plate \(−F_e\)/);
  assert.equal(await legend.locator(".scale-bar").count(), 1, "the environment's force and the robots' share one arrow scale");
  assert.match(await page.locator(".topdown-canvas").getAttribute("aria-label"), /the environment is drawn as springs and dampers \(.*active \(B < 0\)\)/);
  assert.match(await page.locator(".topdown-readout").textContent(), /Environment's force on the plate \(−F_e\): [\d.]+ N \(x −?[\d.]+, y −?[\d.]+ N\)\./);
  assert.deepEqual(page.problems, []);
  await page.context().close();
});

test("the master arm follows the one playback: its hand is drawn where the spec puts it and moves with the clock", async () => {
  const page = await openHarness();
  const hands = [];
  for (const k of [0, 20, 37, 60, 100, 400]) {
    await scrub(page, k);
    const state = await widgetState(page, `const m = widget.views.master;
      return { index: m.index, clock: widget.playback.index, topdown: widget.topdown.index, t: m.spec.t[m.index],
        clockT: widget.playback.times[widget.playback.index], point: m.spec.points[m.index][2], view: m.view,
        drawn: m.drawn, frame: m.readout.dataset.frame, readout: m.readout.textContent };`);
    assert.equal(state.clock, k);
    assert.equal(state.index, k, "the master arm shows the clock's frame");
    assert.equal(state.topdown, k, "and so does the top-down view");
    assert.equal(state.t, state.clockT);
    const hand = [state.view.ox + state.view.scale * state.point[0], state.view.oy - state.view.scale * state.point[1]];
    assert.ok(close(state.drawn.hand, hand), `the hand is drawn at the spec's x_m: ${JSON.stringify([state.drawn.hand, hand])}`);
    assert.equal(state.frame, String(k), "scrubbed: the readout follows at once");
    assert.match(state.readout, new RegExp(`^t = ${state.t.toFixed(2)} s\\. Hand x_m .* tracking error \\|e_m\\| = [\\d.e-]+ m\\. ` +
      "Operator's force F_h: [\\d.e-]+ N .*Felt force k_f F_fb: [\\d.e-]+ N"));
    const pixels = await canvasPixels(page, ".master-canvas");
    assert.ok(near(pixels.at(hand[0], hand[1]), LINK_RGB, 40), `the hand's dot at ${hand}: ${pixels.at(hand[0], hand[1])}`);
    hands.push(hand);
  }
  const travel = hands.slice(1).map((h, i) => Math.hypot(h[0] - hands[i][0], h[1] - hands[i][1]));
  console.log(`the hand's travel between the scrubbed frames [px]: ${travel.map((d) => d.toFixed(1))}`);
  // measured: 44 to 124 px between these frames (the hand's dot is 9 px across)
  for (const d of travel) assert.ok(d > 10, `the hand moved: ${travel}`);
  // playing: both views advance on the same clock
  const played = await widgetState(page, `return new Promise((done) => {
      const m = widget.views.master;
      widget.playback.seek(0);
      const before = m.stats().draws;
      widget.playback.play();
      setTimeout(() => {
        widget.playback.pause();
        done({ draws: m.stats().draws - before, index: m.index, clock: widget.playback.index, topdown: widget.topdown.index });
      }, 1200);
    });`);
  console.log(`master arm while playing: ${JSON.stringify(played)}`);
  assert.ok(played.draws >= 10 && played.clock > 0, `the master arm drew while playing: ${JSON.stringify(played)}`);
  assert.equal(played.index, played.clock);
  assert.equal(played.topdown, played.clock);
  const legend = await page.locator("figure.view-master_arm .master-legend").textContent();
  for (const text of ["target x_md", "operator's force F_h", "felt force k_f F_fb", "workspace (radius 0.2 m)"]) {
    assert.ok(legend.includes(text), `legend has "${text}": ${legend}`);
  }
  assert.match(legend, /arrow scale \(both forces\): [\d.]+ m = [\d.]+ N/);
  assert.equal(await page.locator(".master-readout").getAttribute("aria-live"), "polite");
  assert.match(await page.locator(".master-canvas").getAttribute("aria-label"), /side-on .*The text below the view reads out the current frame/);
  const stats = await pixelStats(page.locator(".master-canvas"));
  assert.ok(stats.colours > 10 && stats.spread > 3, `the canvas is not blank: ${JSON.stringify(stats)}`);
  assert.deepEqual(page.problems, []);
  await page.context().close();
});

test("on a 360 px phone both views fit without sideways scrolling", async () => {
  const page = await openHarness({ width: 360, height: 780, dpr: 2 });
  await scrub(page, 200);
  const widths = await page.evaluate(() => [document.documentElement.scrollWidth, document.documentElement.clientWidth]);
  assert.ok(widths[0] <= widths[1], `no sideways scroll: ${widths}`);
  const right = await page.evaluate(() => {
    const out = {};
    for (const name of ["topdown", "master_arm"]) {
      const figure = document.querySelector(`figure.view-${name}`);
      out[name] = Math.max(...[figure, ...figure.querySelectorAll("*")].map((el) => el.getBoundingClientRect().right));
    }
    return out;
  });
  console.log(`right edges at 360 px: ${JSON.stringify(right)}`);
  for (const [name, edge] of Object.entries(right)) assert.ok(edge <= 360, `${name} ends inside the screen: ${edge}`);
  const size = await page.locator(".master-canvas").evaluate((c) => [c.clientWidth, c.width, c.clientHeight]);
  assert.equal(size[1], 2 * size[0], "the backing store is scaled by devicePixelRatio");
  assert.ok(size[0] >= 250, `the master arm keeps a usable size: ${size}`);
  const drawn = await widgetState(page, `const m = widget.views.master; return { hand: m.drawn.hand, w: m.width, h: m.height };`);
  assert.ok(drawn.hand[0] > 0 && drawn.hand[0] < drawn.w && drawn.hand[1] > 0 && drawn.hand[1] < drawn.h, `the hand is in view: ${JSON.stringify(drawn)}`);
  assert.deepEqual(page.problems, []);
  await page.context().close();
});
