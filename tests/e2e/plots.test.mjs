// The plots (lab/views/plots.js, lab issue 15 item 3): titles that fit one or two lines on a phone and a desktop,
// "Expand" widening a side-column plot to the widget's width and back, the SVG and PNG exports, the text
// alternative (each series' label and final value, as in the payload), and a diverged live run drawn up to where
// it diverged.  Only the last test runs Python (the bundled runtime); the others hold its WebAssembly back.

import assert from "node:assert/strict";
import fs from "node:fs";
import path from "node:path";
import { test } from "node:test";

import { PNG } from "pngjs";

import { BAKED, CHAPTER, SITE, WIDGET, WIDGET_STEP, openReadyChapter, setControl, siteAndBrowser } from "./helpers.mjs";

const shared = siteAndBrowser();
const SELECTOR = `#widget-${WIDGET}`;
// chapters whose plots have the longest titles and the most series (whole robot, MM control, leader-follower)
const TITLE_PAGES = [CHAPTER, "whole-robot.html", "mm-control.html", "leader-follower.html"];

function baked() {
  return JSON.parse(fs.readFileSync(path.join(SITE, "data", BAKED), "utf8"));
}

/** A page at `viewport` with the baked runs on show; Python never loads (its WebAssembly is held). */
async function openBaked(file, viewport, { showAll = false, hash = "" } = {}) {
  await shared.start();
  const context = await shared.browser.newContext({ viewport, deviceScaleFactor: 1, acceptDownloads: true });
  const page = await context.newPage();
  page.problems = [];
  page.on("pageerror", (error) => page.problems.push(error.message));
  page.on("console", (message) => { if (message.type() === "error") page.problems.push(message.text()); });
  await context.route(/^https?:\/\/(?!127\.0\.0\.1)/, (route) => route.abort());
  await context.route("**/pyodide.asm.wasm", () => new Promise(() => {}));
  await page.goto(`${shared.site.url}${file}?runtime=bundled${hash}`);
  if (showAll) await page.locator(".show-all").check();
  await page.waitForFunction(() => [...document.querySelectorAll("[data-widget='scenario']")].every((w) =>
    ["baked", "broken"].includes(w.dataset.state)), null, { timeout: 60000 });
  await page.evaluate(() => new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(done))));
  return page;
}

/** A number of a text alternative ("−0.0123", "1.5e-7") as a number. */
function parseNumber(text) {
  return Number(text.replace("−", "-"));
}

async function downloaded(page, button) {
  const [file] = await Promise.all([page.waitForEvent("download"), button.click()]);
  return { name: file.suggestedFilename(), bytes: fs.readFileSync(await file.path()) };
}

/** Parse an SVG document in the page: {error, polylines: [point counts], labels, markers}. */
function parseSVG(page, text) {
  return page.evaluate((source) => {
    const doc = new DOMParser().parseFromString(source, "image/svg+xml");
    const error = doc.querySelector("parsererror");
    const polylines = [...doc.querySelectorAll("polyline")];
    return {
      error: error ? error.textContent : null,
      root: doc.documentElement.nodeName,
      counts: polylines.map((p) => p.getAttribute("points").trim().split(/\s+/).filter(Boolean).length),
      lastX: polylines.map((p) => Number(p.getAttribute("points").trim().split(/\s+/).pop().split(",")[0])),
      markerX: [...doc.querySelectorAll(".marker line")].map((l) => Number(l.getAttribute("x1"))),
      legend: [...doc.querySelectorAll(".legend text")].map((t) => t.textContent),
    };
  }, text);
}

for (const viewport of [{ width: 390, height: 844 }, { width: 1366, height: 900 }]) {
  test(`every plot's title fits one or two lines at ${viewport.width} px`, async () => {
    for (const file of TITLE_PAGES) {
      const page = await openBaked(file, viewport, { showAll: true });
      const titles = await page.evaluate(() => [...document.querySelectorAll("figure.plot .plot-title")].map((el) => {
        const style = getComputedStyle(el);
        const lines = el.getBoundingClientRect().height / parseFloat(style.lineHeight);
        return { text: el.textContent, lines, width: el.getBoundingClientRect().width };
      }));
      assert.ok(titles.length >= 2, `${file}: ${titles.length} plots`);
      for (const t of titles) {
        assert.ok(t.width > 0, `${file}: "${t.text}" is laid out`);
        // measured at 390 px: every title one line but "Configuration along the null motion" (two) and "The
        // follower's |dF| in both engines"; at 1366 px at most two lines in the side column
        assert.ok(t.lines < 2.5, `${file} at ${viewport.width} px: "${t.text}" takes ${t.lines.toFixed(1)} lines`);
      }
      assert.deepEqual(page.problems, []);
      await page.context().close();
    }
  });
}

test("expand widens a side-column plot to the widget's width and collapse puts it back", async () => {
  const page = await openBaked(CHAPTER, { width: 1366, height: 900 }, { hash: `#${WIDGET_STEP}` });
  const widget = page.locator(SELECTOR);
  const figure = widget.locator("figure[data-view='errors']");
  const button = figure.locator(".plot-expand");
  const widthOf = (locator) => locator.evaluate((el) => el.getBoundingClientRect().width);
  const before = await widthOf(figure.locator("canvas").first());
  const gridWidth = await widthOf(widget.locator(".widget-grid"));
  assert.equal(await button.getAttribute("aria-expanded"), "false");
  assert.ok(before < 0.5 * gridWidth, `side-column plot ${before} px of ${gridWidth} px`);
  await button.click();
  await page.waitForFunction((sel) => {
    const canvas = document.querySelector(`${sel} figure[data-view='errors'] canvas`);
    return canvas && canvas.getBoundingClientRect().width > 0.9 * document.querySelector(`${sel} .widget-grid`).getBoundingClientRect().width;
  }, SELECTOR);
  assert.equal(await button.getAttribute("aria-expanded"), "true");
  assert.equal(await figure.evaluate((el) => el.parentElement.className), "plots-wide");
  const wide = await widthOf(figure.locator("canvas").first());
  assert.ok(wide > 0.9 * gridWidth, `expanded ${wide} px of ${gridWidth} px`);
  assert.ok(await figure.locator(".plot-expand").evaluate((el) => el === document.activeElement), "focus stays on the button");
  await figure.locator(".plot-expand").click();
  await page.waitForFunction((sel) => document.querySelector(`${sel} .widget-side figure[data-view='errors']`), SELECTOR);
  assert.equal(await figure.locator(".plot-expand").getAttribute("aria-expanded"), "false");
  await page.waitForFunction(([sel, w]) => Math.abs(document.querySelector(`${sel} figure[data-view='errors'] canvas`)
    .getBoundingClientRect().width - w) < 2, [SELECTOR, before]);
  // back in its place: after the 3D view's column, in the order of the view list
  const order = await widget.locator(".widget-side figure").evaluateAll((els) => els.map((el) => el.dataset.view));
  assert.deepEqual(order, baked().view_order.filter((name) => !["3d"].includes(name)));
  assert.deepEqual(page.problems, []);
  await page.context().close();
});

test("the SVG and PNG exports, named after the chapter, widget and view; the text alternative from the data", async () => {
  const payload = baked();
  const page = await openBaked(CHAPTER, { width: 1366, height: 900 }, { hash: `#${WIDGET_STEP}` });
  const widget = page.locator(SELECTOR);
  const chapter = CHAPTER.replace(/\.html$/, "");
  for (const name of ["errors", "path"]) {
    const spec = payload.views[name];
    const figure = widget.locator(`figure[data-view='${name}']`);
    const series = spec.type === "line" ? spec.series : spec.paths;
    const length = payload.series[spec.type === "line" ? spec.x : spec.paths[0].x].length;

    // the figure's accessible name is its title; its description names each series and its final value
    assert.equal(await page.getByRole("figure", { name: spec.title, exact: true }).count(), 1, spec.title);
    const description = await figure.locator(".plot-description").textContent();
    const describedBy = await figure.getAttribute("aria-describedby");
    assert.ok(describedBy.split(" ").includes(await figure.locator(".plot-description").getAttribute("id")));
    for (const s of series) {
      assert.ok(description.includes(s.label), `${name}: "${s.label}" in "${description}"`);
      if (spec.type === "line") {
        const final = new RegExp(`${s.label.replace(/[.*+?^${}()|[\]\\]/g, "\\$&")}[^:]*: from \\S+ to \\S+, final (\\S+)\\.`).exec(description);
        assert.ok(final, `${name}: ${s.label}'s final value in "${description}"`);
        const expected = payload.series[s.key].at(-1);
        assert.ok(Math.abs(parseNumber(final[1]) - expected) <= 5e-4 * Math.abs(expected) + 1e-12,
          `${name}: ${s.label} final ${final[1]} against the payload's ${expected}`);
      } else {
        const final = new RegExp(`${s.label}[^:]*:.*?final \\((\\S+), (\\S+)\\)`).exec(description);
        assert.ok(final, `${name}: ${s.label}'s end point in "${description}"`);
        [s.x, s.y].forEach((key, k) => {
          const expected = payload.series[key].at(-1);
          assert.ok(Math.abs(parseNumber(final[k + 1]) - expected) <= 5e-4 * Math.abs(expected) + 1e-12, `${name}: ${key}`);
        });
      }
    }

    // SVG: a valid document, one polyline per series with every sample (no decimation), the legend's labels
    const svg = await downloaded(page, figure.getByRole("button", { name: /^SVG/ }));
    assert.equal(svg.name, `${chapter}-${WIDGET}-${name}.svg`);
    const parsed = await parseSVG(page, svg.bytes.toString("utf8"));
    assert.equal(parsed.error, null, parsed.error);
    assert.equal(parsed.root, "svg");
    assert.deepEqual(parsed.counts, series.map(() => length), `${name}: points per polyline`);
    assert.equal(parsed.legend.length, series.length);

    // PNG: a real image with the plot's colours in it
    const png = await downloaded(page, figure.getByRole("button", { name: /^PNG/ }));
    assert.equal(png.name, `${chapter}-${WIDGET}-${name}.png`);
    const image = PNG.sync.read(png.bytes);
    const colours = new Set();
    for (let i = 0; i < image.data.length; i += 4) colours.add((image.data[i] << 16) | (image.data[i + 1] << 8) | image.data[i + 2]);
    assert.ok(image.width >= 200 && image.height >= 200 && colours.size > 50, `PNG ${image.width}x${image.height}, ${colours.size} colours`);
  }
  assert.deepEqual(page.problems, []);
  await page.context().close();
});

test("a diverged live run is drawn up to where it diverged, with the notice kept", async () => {
  const page = await openReadyChapter(shared);
  const widget = page.locator(SELECTOR);
  const figure = widget.locator("figure[data-view='errors']");
  await setControl(widget, "simulation.dt", 0.2);
  await page.waitForSelector(`${SELECTOR}[data-origin='live']`, { timeout: 30000 });
  await setControl(widget, "controller.gains.K1", 15); // diverges at t = 1.60 s (tests/core/test_plot_views.py)
  await page.waitForSelector(`${SELECTOR}[data-diverged='true']`, { timeout: 30000 });
  assert.match(await widget.locator(".widget-notice").textContent(),
    /This run diverged at t = 1\.60 s: .* Showing the last good result\. The plots draw the diverged run up to t = 1\.60 s/);
  assert.equal(await figure.getAttribute("data-diverged"), "true");
  assert.match(await figure.locator("figcaption").textContent(), /Diverged at t = 1\.60 s: drawn up to there\./);
  assert.match(await figure.locator(".plot-description").textContent(), /diverged at t = 1\.60 s/);
  const svg = await downloaded(page, figure.getByRole("button", { name: /^SVG/ }));
  const parsed = await parseSVG(page, svg.bytes.toString("utf8"));
  assert.equal(parsed.error, null);
  // t = 0, 0.2, ..., 1.4 s: the 8 samples before the divergence, each series ending left of the marker at 1.60 s
  assert.deepEqual(parsed.counts, [8, 8, 8]);
  assert.equal(parsed.markerX.length, 1);
  parsed.lastX.forEach((x) => assert.ok(x < parsed.markerX[0], `a series ends at x = ${x}, the marker at ${parsed.markerX[0]}`));
  assert.equal(await widget.locator("figure[data-view='path']").getAttribute("data-diverged"), "true");
  assert.deepEqual(page.problems, []);
  await page.context().close();
});
