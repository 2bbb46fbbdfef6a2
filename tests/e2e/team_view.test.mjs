// The top-down view for a team (lab issue 13) in the scenario widget of the built site: three robots round a
// square plate, their communication ring (both ways, 0.2 s each), each grasp force split into a moving part (solid)
// and an internal part (dashed).  The payload is a synthetic spec (tests/e2e/fixtures/team/make_payload.py), served
// with the top-down view's harness page (tests/e2e/fixtures/topdown/index.html, harness.js) beside the site.
//
// It checks, on the pixels of the canvas and on what the view exposes: each directed edge is drawn from its
// sender's node to its receiver's (nodes computed here from the spec and the view's transform), in the edge colour,
// and the two directions of a pair bend apart; each edge's delay label is written (pixels of the label ink) and the
// legend lists the links with their delays as text; the legend has one line per kind of arrow, not one per arrow,
// and the readout one sentence per kind; the internal part is drawn dashed and the moving part solid.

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
const MAKE_PAYLOAD = path.join(ROOT, "tests", "e2e", "fixtures", "team", "make_payload.py");
const FRAME = 200; // t = 10 s of the 401-frame spec
const EDGE_RGB = [0x56, 0x60, 0x6b]; // GRAPH_COLOR of lab/views/topdown_view.js
const INK_RGB = [0x1d, 0x2a, 0x30]; // GRAPH_LABEL_COLOR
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
  shared.dir = fs.mkdtempSync(path.join(os.tmpdir(), "mmlab-team-view-"));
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

async function openHarness() {
  const context = await shared.browser.newContext({ viewport: { width: 1366, height: 900 }, deviceScaleFactor: 1 });
  const page = await context.newPage();
  page.problems = [];
  page.on("console", (m) => { if (m.type() === "error") page.problems.push(m.text()); });
  page.on("pageerror", (e) => page.problems.push(e.message));
  await page.goto(`${shared.url}fixture/index.html`);
  await page.waitForSelector("#widget-harness[data-mounted='true']", { timeout: 60000 });
  await page.locator(".playback .scrubber").fill(String(FRAME));
  await page.waitForTimeout(100);
  return page;
}

const viewState = (page, source, arg) => page.evaluate(([body, a]) => {
  const view = document.getElementById("widget-harness").mmlabWidget.topdown;
  return new Function("view", "arg", body)(view, a);
}, [source, arg]);

/** The canvas as pixels (CSS px at 1x DPI): {width, height, at(x, y) -> [r, g, b]}. */
async function canvasPixels(page) {
  const png = PNG.sync.read(await page.locator(".topdown-canvas").screenshot());
  return {
    width: png.width, height: png.height,
    at(x, y) {
      const i = 4 * (Math.round(y) * png.width + Math.round(x));
      return [png.data[i], png.data[i + 1], png.data[i + 2]];
    },
  };
}

const near = (rgb, target, tolerance) => Math.hypot(rgb[0] - target[0], rgb[1] - target[1], rgb[2] - target[2]) <= tolerance;

/** The same frame drawn without the graph, the view's transform kept: what the graph alone adds. */
async function withoutGraph(page) {
  await viewState(page, `const kept = { ...view.view }; view.update({ ...view.spec, graph: null });
    view.view = kept; view.draw();`);
  return canvasPixels(page);
}

function bezier(p0, c, p1, t) {
  const a = (1 - t) * (1 - t), m = 2 * t * (1 - t), z = t * t;
  return [a * p0[0] + m * c[0] + z * p1[0], a * p0[1] + m * c[1] + z * p1[1]];
}

test("each directed edge is a curved arrow in the edge colour from the sender's node to the receiver's, the two directions apart", async () => {
  const page = await openHarness();
  const state = await viewState(page, `return { spec: view.spec, index: view.index, view: view.view, drawn: view.graphDrawn };`);
  assert.equal(state.index, FRAME);
  const { spec, view, drawn } = state;
  assert.equal(spec.graph.edges.length, 6, "a ring both ways round three robots");
  // the nodes where the spec puts them (the bases' look-ahead points), on the screen by the view's own transform
  const nodes = spec.graph.points[FRAME].map(([x, y]) => [view.ox + view.scale * x, view.oy - view.scale * y]);
  assert.equal(drawn.edges.length, 6, "every edge is drawn");
  const byPair = new Map(drawn.edges.map((e) => [`${e.from}>${e.to}`, e]));
  for (const edge of spec.graph.edges) {
    const e = byPair.get(`${edge.from}>${edge.to}`);
    assert.ok(e, `edge ${edge.from} -> ${edge.to} drawn`);
    const fromNode = nodes[edge.from], toNode = nodes[edge.to];
    // it leaves the sender and its tip ends at the receiver (7 px short of each node's mark)
    assert.ok(Math.abs(Math.hypot(e.start[0] - fromNode[0], e.start[1] - fromNode[1]) - 7) < 0.5, JSON.stringify([e.start, fromNode]));
    assert.ok(Math.abs(Math.hypot(e.end[0] - toNode[0], e.end[1] - toNode[1]) - 7) < 0.5, JSON.stringify([e.end, toNode]));
    // and the edge back bends to the other side of the line joining the nodes: the two middles are apart
    const back = byPair.get(`${edge.to}>${edge.from}`);
    const side = (p) => Math.sign((toNode[0] - fromNode[0]) * (p[1] - fromNode[1]) - (toNode[1] - fromNode[1]) * (p[0] - fromNode[0]));
    assert.equal(side(e.mid), -side(back.mid), `${edge.from} -> ${edge.to} and back bend to opposite sides`);
    assert.ok(Math.hypot(e.mid[0] - back.mid[0], e.mid[1] - back.mid[1]) >= 16, "their middles at least twice the smallest bend apart");
  }
  // pixels: along each curve, the edge colour appears where it was not without the graph
  const shown = await canvasPixels(page);
  const bare = await withoutGraph(page);
  const counts = drawn.edges.map((e) => {
    let hits = 0;
    for (let i = 0; i <= 16; i++) {
      const [x, y] = bezier(e.start, e.control, e.end, 0.1 + 0.8 * i / 16);
      let found = false;
      for (let dx = -1; dx <= 1 && !found; dx++) {
        for (let dy = -1; dy <= 1 && !found; dy++) {
          found = near(shown.at(x + dx, y + dy), EDGE_RGB, 60) && !near(bare.at(x + dx, y + dy), EDGE_RGB, 60);
        }
      }
      if (found) hits++;
    }
    return hits;
  });
  console.log(`edge-coloured samples along each edge (of 17): ${counts.join(", ")}`);
  // measured: 13 to 16 of 17 at this frame (the edges run under the bases and the plate, which hide parts of them)
  for (const [k, hits] of counts.entries()) assert.ok(hits >= 6, `edge ${k}: ${hits} of 17 samples show the edge colour`);
  const stats = await pixelStats(page.locator(".topdown-canvas"));
  assert.ok(stats.colours > 20 && stats.spread > 5, `the canvas is not blank: ${JSON.stringify(stats)}`);
  assert.deepEqual(page.problems, []);
  await page.context().close();
});

test("every edge's delay is written beside it, and the legend lists the links with their delays as text", async () => {
  const page = await openHarness();
  const { spec, drawn } = await viewState(page, `return { spec: view.spec, drawn: view.graphDrawn };`);
  assert.deepEqual(drawn.edges.map((e) => e.text), Array(6).fill("0.2 s"));
  assert.deepEqual(drawn.edges.map((e) => e.labelShown), Array(6).fill(true), "no label of the ring overlaps another");
  // the same as text, for screen readers and for anyone who cannot read the canvas
  const legend = page.locator("figure.view-topdown .topdown-legend");
  const links = await legend.locator(".graph-edges").textContent();
  for (const edge of spec.graph.edges) {
    const text = `${spec.robots[edge.from].name} → ${spec.robots[edge.to].name}: 0.2 s`;
    assert.ok(links.includes(text), `"${text}" in "${links}"`);
  }
  assert.match(links, /nodes at the look-ahead points$/);
  assert.match(await legend.textContent(), /communication \(delay\)/);
  assert.match(await page.locator(".topdown-canvas").getAttribute("aria-label"), /the plate and the robots .*communication links and their delays/);
  const shown = await canvasPixels(page);
  const bare = await withoutGraph(page);
  const inks = [];
  for (const e of drawn.edges) {
    let ink = 0;
    for (let dx = -10; dx <= 10; dx++) {
      for (let dy = -4; dy <= 4; dy++) {
        const x = e.label[0] + dx, y = e.label[1] + dy;
        if (near(shown.at(x, y), INK_RGB, 110) && !near(bare.at(x, y), INK_RGB, 110)) ink++;
      }
    }
    inks.push(ink);
  }
  console.log(`new ink pixels at each label: ${inks.join(", ")}`);
  // measured: 18 to 21 new pixels of the label ink in each label's 21 x 9 px box ("0.2 s" at 10 px); none without it
  for (const [k, ink] of inks.entries()) assert.ok(ink >= 8, `label of edge ${k}: ${ink} ink pixels`);
  // a label and the one of the edge back are on their own sides, not on top of each other
  const gaps = drawn.edges.map((e) => {
    const back = drawn.edges.find((b) => b.from === e.to && b.to === e.from);
    return Math.hypot(e.label[0] - back.label[0], e.label[1] - back.label[1]);
  });
  console.log(`distance between the labels of an edge and the edge back [px]: ${gaps.map((g) => g.toFixed(1)).join(", ")}`);
  // each label stands 9 px beyond its curve's middle, the middles at least 16 px apart: at least 34 px
  for (const gap of gaps) assert.ok(gap >= 34 - 1e-6, `labels of an edge and the edge back apart: ${gap}`);
  assert.deepEqual(page.problems, []);
  await page.context().close();
});

test("six split arrows make two legend lines and two readout sentences, under one arrow scale", async () => {
  const page = await openHarness();
  const legend = page.locator("figure.view-topdown .topdown-legend");
  const items = await legend.locator("li").allTextContents();
  const arrowItems = await legend.locator("li:has(svg path[d^='M27 5'])").allTextContents();
  assert.deepEqual(arrowItems, ["moving part (solid)", "internal part (dashed)"], `one line per kind: ${JSON.stringify(items)}`);
  assert.equal(items.length, 10, `robots 3, plate, trail, 2 arrow kinds, graph key and links, scale bar: ${JSON.stringify(items)}`);
  const dashes = await legend.locator("li:has(svg path[d^='M27 5']) line").evaluateAll((lines) => lines.map((l) => l.getAttribute("stroke-dasharray")));
  assert.deepEqual(dashes, [null, "6 4"], "the internal part's swatch is dashed");
  assert.equal(await legend.locator("li[title='robot 1, robot 2, robot 3']").count(), 2, "each kind names its arrows");
  assert.equal(await legend.locator(".scale-bar").count(), 1);
  const readout = await page.locator(".topdown-readout").textContent();
  assert.match(readout, /Plate: centre \(-?[\d.]+, -?[\d.]+\) m/);
  assert.match(readout, /Moving part \(solid\): robot 1 [\d.]+ N; robot 2 [\d.]+ N; robot 3 [\d.]+ N\. Internal part \(dashed\): robot 1 2\.00 N; robot 2 2\.00 N; robot 3 2\.00 N\.$/);
  assert.deepEqual(page.problems, []);
  await page.context().close();
});

test("the internal part is drawn dashed in the robot's colour and the moving part solid", async () => {
  const page = await openHarness();
  for (let i = 0; i < 3; i++) await page.locator("figure.view-topdown button.zoom-in").click(); // longer arrows
  await page.waitForTimeout(100);
  const { spec, view } = await viewState(page, `return { spec: view.spec, view: view.view };`);
  const pixels = await canvasPixels(page);
  const rgb = (hex) => [1, 3, 5].map((i) => parseInt(hex.slice(i, i + 2), 16));
  const coverage = spec.arrows.map((a) => {
    const at = a.at[FRAME], f = a.vector[FRAME];
    const x0 = view.ox + view.scale * at[0], y0 = view.oy - view.scale * at[1];
    const dx = view.scale * a.scale * f[0], dy = -view.scale * a.scale * f[1];
    const length = Math.hypot(dx, dy);
    // the shaft's centre line from 25 % to 75 % of the arrow (clear of the grasp's ring and of the head)
    let on = 0, samples = 0;
    for (let s = 0.25 * length; s <= 0.75 * length; s += 1) {
      samples++;
      if (near(pixels.at(x0 + dx * s / length, y0 + dy * s / length), rgb(a.color), 70)) on++;
    }
    return { group: a.group, name: a.name, length, share: on / samples };
  });
  console.log(`arrow shafts in their colour: ${JSON.stringify(coverage.map((c) => [c.group, c.name, Math.round(c.length), c.share.toFixed(2)]))}`);
  // measured: the moving parts 0.91 to 1.00 (robot 3's crosses robot 1's arm), the internal parts (6 px on, 4 px off)
  // 0.59 to 0.62; with round caps closing the gaps they were 0.80 to 0.83
  for (const c of coverage) {
    if (c.group === "moving part") assert.ok(c.share >= 0.9, `${c.name}'s moving part is solid: ${c.share}`);
    else {
      assert.ok(c.length > 40, `${c.name}'s internal part is long enough to show its dashes: ${c.length} px`);
      assert.ok(c.share > 0.35 && c.share < 0.75, `${c.name}'s internal part is dashed: ${c.share}`);
    }
  }
  assert.deepEqual(page.problems, []);
  await page.context().close();
});

// Measured on this 2-core machine (headless Chromium, software rendering, 1366 x 900): a draw of the team (three
// robots, six arrows, six edges) takes 0.7 to 0.9 ms (median) while playing; the bound, the pair's (8 ms), is about
// ten times that.
test("draw time while playing the team", async () => {
  const page = await openHarness();
  const result = await viewState(page, `
    return new Promise((done) => {
      const widget = document.getElementById("widget-harness").mmlabWidget;
      widget.playback.seek(0);
      const before = view.stats().draws;
      widget.playback.play();
      setTimeout(() => {
        widget.playback.pause();
        const s = view.stats();
        const times = s.times.slice(-(s.draws - before)).sort((a, b) => a - b);
        done({ draws: s.draws - before, median: times[times.length >> 1], worst: times[times.length - 1] });
      }, 1500);
    });`);
  console.log(`team view draw: ${JSON.stringify(result)}`);
  assert.ok(result.draws >= 10, `the view drew while playing: ${result.draws}`);
  assert.ok(result.median < 8, `median draw ${result.median} ms`);
  assert.deepEqual(page.problems, []);
  await page.context().close();
});
