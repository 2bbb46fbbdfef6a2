// Every chapter page from a 320 px phone to a desktop screen (lab issue 15, item 1): at 390 x 844 and 320 x 640,
// with all steps shown and every widget's baked run on show, nothing scrolls sideways, every widget lies inside
// the screen with no content sticking out of its parts and no two parts over each other, every slider and number
// box can be reached, and a table wider than the page scrolls inside its own box (a keyboard-focusable, named
// region with a shadow at the edge that hides more).  At 1366 x 900 the desktop layout keeps its two columns.
// No live runs: Python's WebAssembly is held back, so this only loads and measures.

import assert from "node:assert/strict";
import fs from "node:fs";
import path from "node:path";
import { test } from "node:test";

import { PNG } from "pngjs";

import { SITE, siteAndBrowser } from "./helpers.mjs";

const shared = siteAndBrowser();

/** The chapter pages the built site's index links to, in order. */
function chapterPages() {
  const file = path.join(SITE, "index.html");
  if (!fs.existsSync(file)) return [];
  const html = fs.readFileSync(file, "utf8");
  return [...html.matchAll(/<li>\s*<a href="([^"]+\.html)"><span class="chapter-number">/g)].map((m) => m[1]);
}

const PAGES = chapterPages();
const PHONES = [{ width: 390, height: 844 }, { width: 320, height: 640 }];

/** A chapter page at `viewport`, all steps shown, every widget mounted; Python never loads (its wasm is held). */
async function openChapter(file, viewport, hash = "") {
  await shared.start();
  const context = await shared.browser.newContext({ viewport, deviceScaleFactor: 1 });
  const page = await context.newPage();
  page.problems = [];
  page.on("pageerror", (error) => page.problems.push(error.message));
  await context.route(/^https?:\/\/(?!127\.0\.0\.1)/, (route) => route.abort());
  await context.route("**/pyodide.asm.wasm", () => new Promise(() => {})); // held until the context closes
  await page.goto(`${shared.site.url}${file}?runtime=bundled${hash}`);
  await page.locator(".show-all").check();
  await page.waitForFunction(() => [...document.querySelectorAll("[data-widget]")].every((w) =>
    (w.dataset.widget === "scenario" && ["baked", "broken"].includes(w.dataset.state)) ||
    (w.dataset.widget === "exercise" && w.dataset.state)), null, { timeout: 60000 });
  // plots and the 3D view follow their containers through ResizeObservers: let them run
  await page.evaluate(() => new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(done))));
  return page;
}

/** Everything on the page that breaks the phone layout, as readable lines (empty when it fits). */
function layoutProblems() {
  const problems = [];
  const width = innerWidth;
  const round = (x) => Math.round(x);
  const name = (el) => `${el.tagName.toLowerCase()}${el.id ? `#${el.id}` : ""}${el.classList.length ? `.${[...el.classList].join(".")}` : ""}`;
  const visible = (el) => { const box = el.getBoundingClientRect(); return box.width > 0 && box.height > 0; };
  const scrolls = (el) => ["auto", "scroll"].includes(getComputedStyle(el).overflowX);
  const page = document.scrollingElement.scrollWidth;
  if (page > width + 1) problems.push(`the page is ${page} px wide at a ${width} px viewport`);
  const widgets = [...document.querySelectorAll(".widget, .exercise-widget, .results-table, .claims-table")].filter(visible);
  for (const widget of widgets) {
    const box = widget.getBoundingClientRect();
    if (box.left < -1 || box.right > width + 1) problems.push(`${name(widget)} spans ${round(box.left)}..${round(box.right)} px`);
    // the parts of a widget (and of its grid and columns): each holds its content, and none lies over another
    const levels = [widget, ...widget.querySelectorAll(":scope > .widget-grid, :scope > .widget-grid > div")];
    for (const parent of levels) {
      const parts = [...parent.children].filter(visible);
      for (const part of parts) {
        // 3 px of slack: KaTeX ends a sub- or superscript with an invisible 2 px strut cell (.vlist-s), which may hang
        // over the end of a line (measured: 272 px of content in a 270 px exercise statement at 320 px)
        if (!scrolls(part) && part.scrollWidth > part.clientWidth + 3) {
          problems.push(`${name(widget)}: the content of ${name(part)} is ${part.scrollWidth} px wide in its ${part.clientWidth} px box`);
        }
      }
      // a part's extent is its box grown by any content that sticks out of it (what is drawn, not just the box)
      const extent = (el) => {
        const b = el.getBoundingClientRect();
        if (scrolls(el)) return b;
        return { left: b.left, top: b.top, right: b.left + Math.max(b.width, el.scrollWidth), bottom: b.top + Math.max(b.height, el.scrollHeight) };
      };
      for (let i = 0; i < parts.length; i++) {
        for (let j = i + 1; j < parts.length; j++) {
          const a = extent(parts[i]), b = extent(parts[j]);
          const overlap = Math.min(a.right, b.right) - Math.max(a.left, b.left);
          const overlapHeight = Math.min(a.bottom, b.bottom) - Math.max(a.top, b.top);
          if (overlap > 1 && overlapHeight > 1) problems.push(`${name(widget)}: ${name(parts[i])} and ${name(parts[j])} overlap by ${round(overlap)} x ${round(overlapHeight)} px`);
        }
      }
    }
  }
  for (const input of document.querySelectorAll("input[type=range], input[type=number]")) {
    if (!visible(input)) continue;
    const box = input.getBoundingClientRect();
    if (box.left < 0 || box.right > width) problems.push(`${name(input.closest("[data-widget]") || input)}: ${name(input)} ${input.getAttribute("aria-label") || input.id} spans ${round(box.left)}..${round(box.right)} px`);
  }
  // a box that scrolls sideways (a table wider than the page) is a region a keyboard can reach and a reader can name
  for (const el of document.querySelectorAll("main *")) {
    if (!visible(el) || !scrolls(el) || el.scrollWidth <= el.clientWidth + 1 || el.closest(".cm-editor")) continue;
    if (el.matches(".math-display, .exercise-starter, pre, pre *")) continue; // display math and code: their own rules
    const label = el.getAttribute("aria-label") || (el.getAttribute("aria-labelledby") || "").split(" ")
      .map((id) => document.getElementById(id)?.textContent.trim() || "").join(" ").trim();
    if (el.tabIndex < 0 || el.getAttribute("role") !== "region" || !label) {
      problems.push(`${name(el)} scrolls sideways (${el.scrollWidth} px in ${el.clientWidth} px) but is not a named, focusable region`);
    }
  }
  return problems;
}

// Each chapter is loaded once, at the first phone size (its widgets mount at that width), then narrowed to the
// second (its views follow through their ResizeObservers, as on a phone turned or a window narrowed): both sizes
// are checked for the cost of one page load.
for (const file of PAGES) {
  const sizes = PHONES.map((v) => `${v.width} x ${v.height}`).join(" and ");
  test(`${file} at ${sizes}: no sideways scroll, widgets fit, no overlaps, inputs reachable`, async () => {
    const page = await openChapter(file, PHONES[0]);
    for (const [k, viewport] of PHONES.entries()) {
      if (k > 0) {
        await page.setViewportSize(viewport);
        await page.evaluate(() => new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(done))));
      }
      const problems = await page.evaluate(layoutProblems);
      const broken = await page.locator("[data-widget][data-state='broken']").count();
      assert.equal(broken, 0, "every widget mounted");
      assert.deepEqual(problems, [], `${file} at ${viewport.width} px:\n${problems.slice(0, 25).join("\n")}`);
    }
    await page.context().close();
  });
}

/** Mean grey level of a one-pixel-wide column of a PNG screenshot, `x` from its left edge. */
function columnGrey(buffer, x) {
  const png = PNG.sync.read(buffer);
  let sum = 0;
  for (let y = 0; y < png.height; y++) {
    const i = 4 * (y * png.width + x);
    sum += 0.3 * png.data[i] + 0.59 * png.data[i + 1] + 0.11 * png.data[i + 2];
  }
  return sum / png.height;
}

test("at 390 px the task Jacobian scrolls inside its own box: a shadow marks the hidden side, Tab reaches it",
  { skip: !PAGES.includes("whole-robot.html") && "no whole-robot.html in the site" }, async () => {
    const page = await openChapter("whole-robot.html", PHONES[0]);
    const figure = page.locator("#widget-redundancy figure[data-view='task_jacobian']");
    const region = figure.locator("[role='region']");
    assert.equal(await region.count(), 1, "the matrix sits in one scroll region");
    const name = await region.evaluate((el) => el.getAttribute("aria-label") || "");
    assert.match(name, /Task Jacobian/, "the region is named after the matrix");
    const sizes = await region.evaluate((el) => ({ scroll: el.scrollWidth, client: el.clientWidth, right: el.getBoundingClientRect().right,
      widget: el.closest(".widget").getBoundingClientRect().right }));
    assert.ok(sizes.scroll > sizes.client + 8, `the 5-column matrix is wider than the phone's column: ${JSON.stringify(sizes)}`);
    assert.ok(sizes.right <= sizes.widget, `the region ends inside the widget: ${JSON.stringify(sizes)}`);
    await region.evaluate((el) => { el.style.minHeight = "3rem"; }); // a taller strip, so the edge column is mostly not text
    const start = await region.screenshot();
    const { width } = PNG.sync.read(start);
    const startEdges = [columnGrey(start, 1), columnGrey(start, width - 2)];
    // a keyboard reaches it: Tab from the element before it lands on the region
    await region.focus();
    await page.keyboard.press("Shift+Tab");
    await page.keyboard.press("Tab");
    assert.equal(await region.evaluate((el) => el === document.activeElement), true, "Tab reaches the region");
    await region.evaluate((el) => { el.scrollLeft = el.scrollWidth; });
    await page.waitForTimeout(50);
    await page.evaluate(() => document.activeElement.blur()); // no focus ring in the screenshot
    const end = await region.screenshot();
    const endEdges = [columnGrey(end, 1), columnGrey(end, width - 2)];
    console.log(`task Jacobian region ${JSON.stringify(sizes)}; edge grey (left, right) at the start ${startEdges.map(Math.round)}, at the end ${endEdges.map(Math.round)}`);
    // the shadow sits on the side that hides columns: the right at the start, the left at the end.  Measured at
    // 390 px: edge grey (left, right) 254, 217 at the start and 231, 254 at the end (255 is the widget's white),
    // so 23 to 37 grey levels between an edge with its shadow and without.  With the shadows taken out of lab.css:
    // 254, 238 and 254, 254 (the right edge darkened by a cut-off number, the left edge not at all), so the left-edge
    // check fails.  8 levels is the bar.
    assert.ok(startEdges[1] < endEdges[1] - 8, `a shadow on the right while columns hide there: ${startEdges[1]} vs ${endEdges[1]}`);
    assert.ok(endEdges[0] < startEdges[0] - 8, `a shadow on the left once scrolled: ${endEdges[0]} vs ${startEdges[0]}`);
    await page.context().close();
  });

// The arrow keys in a focused table region scroll it; the chapter's step navigation (lab/chapter/steps.js) takes
// ArrowLeft/ArrowRight only outside such regions (before it did, it moved to another step instead).
test("at 390 px the arrow keys scroll a focused table region", {
  skip: !PAGES.includes("whole-robot.html") && "no whole-robot.html in the site",
}, async () => {
  const page = await openChapter("whole-robot.html", PHONES[0]);
  const region = page.locator("#widget-redundancy figure[data-view='task_jacobian'] [role='region']");
  await region.focus();
  await page.keyboard.press("Shift+Tab");
  await page.keyboard.press("Tab");
  await page.keyboard.press("ArrowRight");
  await page.waitForTimeout(300);
  const scrolled = await region.evaluate((el) => el.scrollLeft);
  await page.context().close();
  assert.ok(scrolled > 0, `ArrowRight scrolled the region by ${scrolled} px`);
});

test("at 1366 x 900 the desktop layout keeps its columns: controls under the 3D view beside the plots, or beside them",
  { skip: !PAGES.includes("base-control.html") && "no base-control.html in the site" }, async () => {
    const page = await openChapter("base-control.html", { width: 1366, height: 900 });
    const layout = await page.evaluate(() => {
      const box = (el) => { const b = el.getBoundingClientRect(); return { left: b.left, right: b.right, top: b.top, bottom: b.bottom, width: b.width }; };
      const parts = (id) => {
        const widget = document.getElementById(id);
        return { main: box(widget.querySelector(".widget-main")), side: box(widget.querySelector(".widget-side")),
          controls: box(widget.querySelector(".widget-main > .controls-host")),
          threeD: widget.querySelector(".widget-main > .view-meshcat") && box(widget.querySelector(".widget-main > .view-meshcat")) };
      };
      return { kinematic: parts("widget-kinematic"), baseline: parts("widget-baseline"), scrollWidth: document.scrollingElement.scrollWidth };
    });
    await page.context().close();
    assert.ok(layout.scrollWidth <= 1366, `no sideways scroll: ${layout.scrollWidth}`);
    for (const [id, w] of Object.entries(layout)) {
      if (id === "scrollWidth") continue;
      // measured before the phone fix: main 396..873 and side 889..1242 (kinematic), 396..811 and 827..1242 (baseline)
      assert.ok(w.main.right <= w.side.left, `${id}: the main column is left of the side column: ${JSON.stringify(w)}`);
      assert.ok(Math.abs(w.main.top - w.side.top) < 1, `${id}: the two columns start level`);
      assert.ok(w.controls.left >= w.main.left - 1 && w.controls.right <= w.main.right + 1, `${id}: the controls sit in the main column`);
    }
    // the circle widget: controls under its 3D view, in the wider column (1.35 : 1 in the grid)
    const k = layout.kinematic;
    assert.ok(k.threeD && k.controls.top >= k.threeD.bottom - 1, "the controls come under the 3D view");
    assert.ok(Math.abs(k.main.width / k.side.width - 1.35) < 0.05, `column ratio ${k.main.width / k.side.width}`);
    // the baseline widget (no 3D view): controls and plots in two equal columns
    const b = layout.baseline;
    assert.equal(b.threeD, null);
    assert.ok(Math.abs(b.main.width / b.side.width - 1) < 0.05, `column ratio ${b.main.width / b.side.width}`);
  });
