// Dark mode (static/lab.css, "print and dark mode (site)"): with prefers-color-scheme: dark the page is dark and
// its text keeps WCAG AA contrast (4.5:1, computed here from the computed colours, and axe's color-contrast rule
// on the index and a chapter with every step shown); the widgets, whose canvases are drawn in light colours, stay
// on a light card.

import assert from "node:assert/strict";
import { test } from "node:test";

import { AxeBuilder } from "@axe-core/playwright";

import { newPage, siteAndBrowser } from "./helpers.mjs";

const shared = siteAndBrowser();
const CHAPTER = "base-control.html"; // widgets with 3D views and plots, a figure, an exercise

/** WCAG relative luminance of a CSS rgb()/rgba() colour. */
function luminance(css) {
  const [r, g, b] = css.match(/[\d.]+/g).slice(0, 3).map((v) => {
    const c = Number(v) / 255;
    return c <= 0.03928 ? c / 12.92 : ((c + 0.055) / 1.055) ** 2.4;
  });
  return 0.2126 * r + 0.7152 * g + 0.0722 * b;
}

function contrast(a, b) {
  const [hi, lo] = [luminance(a), luminance(b)].sort((x, y) => y - x);
  return (hi + 0.05) / (lo + 0.05);
}

/** The colour and the (first opaque) background behind each element of `selector`: [{color, background}]. */
function coloursOf(page, selector) {
  return page.locator(selector).evaluateAll((els) => els.map((el) => {
    let node = el;
    let background = "rgb(255, 255, 255)";
    while (node) {
      const bg = getComputedStyle(node).backgroundColor;
      if (bg && bg !== "transparent" && !/rgba\(.*,\s*0\)$/.test(bg)) {
        background = bg;
        break;
      }
      node = node.parentElement;
    }
    return { color: getComputedStyle(el).color, background };
  }));
}

async function darkPage(url) {
  const page = await newPage(shared.browser);
  await page.emulateMedia({ colorScheme: "dark" });
  await page.context().route("**/pyodide/0.17.1/pyodide.asm.wasm", () => new Promise(() => {}));
  await page.goto(url);
  return page;
}

test("in the dark scheme the page is dark and its text keeps AA contrast; widgets stay on a light card", async () => {
  const page = await darkPage(`${shared.site.url}${CHAPTER}?runtime=bundled`);
  await page.locator(".show-all").check();
  await page.waitForSelector(".widget[data-origin=baked]");
  const body = await page.evaluate(() => getComputedStyle(document.documentElement).backgroundColor);
  assert.ok(luminance(body) < 0.02, `page background ${body} is dark`);
  const samples = [
    ["body text", "section.step > p"], ["links", "section.step > p a"], ["step list", "nav.step-list a"],
    ["muted", ".chapter-number, .step-progress"], ["code", "section.step > p code"], ["header", "header.site .home"],
    ["figure captions", ".figure figcaption"], ["table cells", "section.step td"],
  ];
  for (const [what, selector] of samples) {
    const found = await coloursOf(page, selector);
    assert.ok(found.length > 0, `${what}: nothing matches ${selector}`);
    const worst = Math.min(...found.map((c) => contrast(c.color, c.background)));
    // the dark palette's pairs (static/lab.css): 14.5 for body text, 9.0 for links, 8.5 for muted text on the page
    assert.ok(worst >= 4.5, `${what}: contrast ${worst.toFixed(2)} (${JSON.stringify(found.find((c) => contrast(c.color, c.background) === worst))})`);
  }
  const card = await page.locator(".widget").first().evaluate((w) => [getComputedStyle(w).backgroundColor, getComputedStyle(w).color]);
  assert.ok(luminance(card[0]) > 0.9 && contrast(card[0], card[1]) >= 4.5, `widget card ${card}`);
  // the light scheme is the light palette
  await page.emulateMedia({ colorScheme: "light" });
  assert.ok(luminance(await page.evaluate(() => getComputedStyle(document.documentElement).backgroundColor)) > 0.9);
  await page.context().close();
});

for (const [what, url] of [["the index", ""], ["a chapter with every step shown", `${CHAPTER}?runtime=bundled`]]) {
  test(`axe's color-contrast rule passes on ${what} in the dark scheme`, async () => {
    const page = await darkPage(`${shared.site.url}${url}`);
    if (url) {
      await page.locator(".show-all").check();
      await page.waitForSelector(".widget[data-origin=baked]");
      await page.waitForSelector(".exercise-widget .cm-editor");
    }
    const results = await new AxeBuilder({ page }).withRules(["color-contrast"]).analyze();
    const found = results.violations.flatMap((v) => v.nodes.map((n) => `${n.target.join(" ")}: ${n.failureSummary}`));
    assert.deepEqual(found, []);
    assert.ok(results.passes.length > 0, "axe checked some text");
    await page.context().close();
  });
}
