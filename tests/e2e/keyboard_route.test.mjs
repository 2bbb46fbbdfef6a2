// The keyboard route through a chapter (lab issue 15, item 2): from page load, on a chapter opened at its first
// simulation's step, Tab from the top of the page reaches the widget's Play button and its first control in a few
// presses, and every element focused on the way shows where the focus is (an outline or a shadow, or else a visible
// change of its pixels) and is itself on screen; the skip link is the first stop and, with Enter, takes the focus into
// the chapter's step, from where Play is a few presses further.  One chapter whose widget has a 3D view and one whose
// widget has none.  Python never loads (its WebAssembly is held back): the route is the page's, before any run.
//
// Before the fixes of issue 15 meshcat's collapsed developer panel kept 57-77 invisible inputs per 3D view in the Tab
// order: 59-79 presses to reach Play, none of those stops visible.

import assert from "node:assert/strict";
import { test } from "node:test";

import { PNG } from "pngjs";

import { siteAndBrowser } from "./helpers.mjs";

const shared = siteAndBrowser();

// The chapters and the widget each route goes to (its step is the hash), and the bounds.  Measured on the built site
// at 1366 x 900 (each run prints its stops):
const ROUTES = [
  // whole-robot.html, widget "redundancy" (3D view, matrices, plots): 17 presses to Play and 20 to the first control
  // (the skip link, home, search, show all steps, the 10 step links, the step's number link, the 3D view's menu (one
  // stop), Play, the time slider, the speed, then q1's box), and 3 to Play after the skip link.  With meshcat's
  // developer panel back in the Tab order: 88 to Play.  The bounds leave room for a link or two more before the widget.
  { page: "whole-robot.html", widget: "redundancy", threeD: true, toPlay: 20, toControl: 24, skipToPlay: 5 },
  // sliding-cmac.html, widget "cmac" (plots and values, no 3D view, so no Play): 16 presses to the first control.
  { page: "sliding-cmac.html", widget: "cmac", threeD: false, toControl: 20 },
];
const MAX_PRESSES = 150; // a route that has not arrived by then is lost

/**
 * The page at 1366 x 900 on `widget`'s step, the widget's baked run on show; Python never loads.  The step is named by
 * its number (#step-<n>, which no element has as its id), so the browser keeps the focus at the top of the page: a
 * fragment that names an element would start the Tab order there.
 */
async function openAtWidget(page, widget) {
  await shared.start();
  const context = await shared.browser.newContext({ viewport: { width: 1366, height: 900 }, deviceScaleFactor: 1 });
  const tab = await context.newPage();
  tab.problems = [];
  tab.on("pageerror", (error) => tab.problems.push(error.message));
  await context.route(/^https?:\/\/(?!127\.0\.0\.1)/, (route) => route.abort());
  await context.route("**/pyodide.asm.wasm", () => new Promise(() => {})); // held until the context closes
  const step = await stepOf(tab, page, widget);
  await tab.goto(`${shared.site.url}${page}?runtime=bundled#${step}`);
  await tab.waitForSelector(`#widget-${widget}[data-state='baked']`, { timeout: 60000 });
  await tab.evaluate(() => new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(done))));
  return tab;
}

/** "step-<n>" for the step that holds `widget` on `page` (read from the page itself). */
async function stepOf(tab, page, widget) {
  await tab.goto(`${shared.site.url}${page}?runtime=bundled`);
  const number = await tab.evaluate((id) => document.getElementById(`widget-${id}`)?.closest("section.step")?.dataset.step, widget);
  if (!number) throw new Error(`${page} has no widget "${widget}" in a step`);
  return `step-${number}`;
}

/** What has the focus, and whether it shows it: a visible box on screen with an outline or a shadow. */
function focusState() {
  const el = document.activeElement;
  if (!el || el === document.body) return { name: "body", body: true };
  const style = getComputedStyle(el);
  const box = el.getBoundingClientRect();
  const outline = style.outlineStyle !== "none" && parseFloat(style.outlineWidth) > 0 && !/rgba\(.*, 0\)$/.test(style.outlineColor);
  const shadow = style.boxShadow !== "none";
  const label = el.getAttribute("aria-label") || el.textContent.trim().slice(0, 40) || el.getAttribute("type") || "";
  return {
    name: `${el.tagName.toLowerCase()}${el.className && typeof el.className === "string" ? `.${el.className.trim().split(/\s+/).join(".")}` : ""} "${label}"`,
    onScreen: box.width >= 4 && box.height >= 4 && box.bottom > 0 && box.top < innerHeight && box.right > 0 && box.left < innerWidth &&
      el.checkVisibility({ opacityProperty: true, visibilityProperty: true }),
    indicator: outline ? `outline ${style.outlineStyle} ${style.outlineWidth}` : shadow ? "box-shadow" : null,
    box: { x: box.x, y: box.y, width: box.width, height: box.height },
  };
}

/** Whether the focused element's pixels change when it loses the focus (a focus style other than outline/shadow). */
async function looksFocused(tab, box) {
  const clip = { x: Math.max(0, box.x - 6), y: Math.max(0, box.y - 6), width: box.width + 12, height: box.height + 12 };
  const focused = PNG.sync.read(await tab.screenshot({ clip }));
  const element = await tab.evaluateHandle(() => document.activeElement);
  await tab.evaluate(() => document.activeElement.blur());
  const blurred = PNG.sync.read(await tab.screenshot({ clip }));
  await element.evaluate((el) => el.focus({ focusVisible: true }));
  let changed = 0;
  for (let i = 0; i < focused.data.length; i += 4) {
    if (Math.abs(focused.data[i] - blurred.data[i]) + Math.abs(focused.data[i + 1] - blurred.data[i + 1]) + Math.abs(focused.data[i + 2] - blurred.data[i + 2]) > 60) changed++;
  }
  return changed >= 20; // a 1 px ring around the smallest control changes far more pixels than this
}

/**
 * Press Tab until `done()` holds for the focused element (evaluated in the page); returns the presses and every stop,
 * each with whether it was on screen and showed the focus.
 */
async function tabUntil(tab, isTarget, arg) {
  const stops = [];
  for (let presses = 1; presses <= MAX_PRESSES; presses++) {
    await tab.keyboard.press("Tab");
    const state = await tab.evaluate(focusState);
    if (!state.body && state.onScreen && !state.indicator) state.indicator = (await looksFocused(tab, state.box)) ? "pixels" : null;
    stops.push(state);
    if (await tab.evaluate(isTarget, arg)) return { presses, stops };
  }
  return { presses: Infinity, stops };
}

const isPlay = (id) => document.activeElement === document.querySelector(`#widget-${id} .playback .play`);
const isFirstControl = (id) => document.activeElement === document.querySelector(`#widget-${id} .controls-host :is(input, select, textarea, button)`);

function badStops(stops) {
  return stops.filter((s) => !s.body && (!s.onScreen || !s.indicator)).map((s) => `${s.name}: ${!s.onScreen ? "not on screen" : "no visible focus"}`);
}

for (const route of ROUTES) {
  test(`${route.page}: Tab from the top reaches widget "${route.widget}"'s ${route.threeD ? "Play button and " : ""}first control in a few presses, each stop visibly focused`, async () => {
    const tab = await openAtWidget(route.page, route.widget);
    const first = await tab.evaluate(() => document.activeElement === document.body);
    assert.ok(first, "the page starts with the focus at the top");
    const stops = [];
    let toPlay = null;
    if (route.threeD) {
      const leg = await tabUntil(tab, isPlay, route.widget);
      toPlay = leg.presses;
      stops.push(...leg.stops);
    }
    const leg = await tabUntil(tab, isFirstControl, route.widget);
    const toControl = (toPlay || 0) + leg.presses;
    stops.push(...leg.stops);
    const problems = tab.problems;
    await tab.context().close();
    console.log(`keyboard route ${route.page} -> ${route.widget}: ${route.threeD ? `Play after ${toPlay} presses, ` : ""}first control after ${toControl}; ` +
      `stops: ${stops.map((s) => `${s.name} [${s.indicator}]`).join(" | ")}`);
    assert.ok(stops[0].name.startsWith("a.skip-link"), `the first Tab stop is the skip link, not ${stops[0].name}`);
    if (route.threeD) assert.ok(toPlay <= route.toPlay, `Play after ${toPlay} presses (bound ${route.toPlay})`);
    assert.ok(toControl <= route.toControl, `the first control after ${toControl} presses (bound ${route.toControl})`);
    assert.deepEqual(badStops(stops), [], "every stop on the way is on screen and shows the focus");
    assert.deepEqual(problems, []);
  });
}

test("the skip link is the first Tab stop, shows when focused, and Enter takes the focus into the chapter's step", async () => {
  const route = ROUTES.find((r) => r.threeD);
  const tab = await openAtWidget(route.page, route.widget);
  const hiddenBefore = await tab.evaluate(() => document.querySelector("a.skip-link").getBoundingClientRect().bottom <= 0);
  assert.ok(hiddenBefore, "without the focus the skip link is out of sight");
  await tab.keyboard.press("Tab");
  const skip = await tab.evaluate(focusState);
  const text = await tab.evaluate(() => document.activeElement.textContent.trim());
  assert.equal(text, "Skip to the chapter");
  assert.ok(skip.onScreen && skip.indicator, `the focused skip link is on screen with a focus mark: ${JSON.stringify(skip)}`);
  await tab.keyboard.press("Enter");
  const landed = await tab.evaluate(() => {
    const el = document.activeElement;
    const step = el.closest("section.step");
    return { inChapter: !!el.closest("article.chapter"), step: step && step.id, current: step && step.classList.contains("current"),
      onScreen: el.getBoundingClientRect().top < innerHeight && el.getBoundingClientRect().bottom > 0 };
  });
  const widgetStep = await tab.evaluate((id) => document.getElementById(`widget-${id}`).closest("section.step").id, route.widget);
  // the step on show stays (the skip link's own fragment is step 1, for a page without JavaScript)
  assert.ok(landed.inChapter && landed.current && landed.step === widgetStep && landed.onScreen,
    `Enter on the skip link focuses the step on show (${widgetStep}), scrolled into view: ${JSON.stringify(landed)}`);
  const leg = await tabUntil(tab, isPlay, route.widget);
  const problems = tab.problems;
  await tab.context().close();
  console.log(`keyboard route ${route.page}: skip link, Enter, then Play after ${leg.presses} presses: ${leg.stops.map((s) => s.name).join(" | ")}`);
  assert.ok(leg.presses <= route.skipToPlay, `Play ${leg.presses} presses after the skip link (bound ${route.skipToPlay})`);
  assert.deepEqual(badStops(leg.stops), []);
  assert.deepEqual(problems, []);
});
