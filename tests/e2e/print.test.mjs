// Printing a chapter (static/lab.css, "print and dark mode (site)"): the whole chapter prints, every step (also
// those lab/chapter/steps.js hides on screen), with its figures, plots and baked views, without the page's
// controls, navigation and header; links print as text, not as spelled-out URLs.  Python is held back (its
// WebAssembly never arrives): printing is about the baked page.

import assert from "node:assert/strict";
import { test } from "node:test";

import { newPage, siteAndBrowser } from "./helpers.mjs";

const shared = siteAndBrowser();
// chapter 5: 12 steps, three scenario widgets (3D views, plots), a figure and an exercise
const PAGE = "base-control.html";

/** The chapter on its first step, every scenario widget showing its baked run, Python held back. */
async function openChapter() {
  const page = await newPage(shared.browser);
  await page.context().route("**/pyodide/0.17.1/pyodide.asm.wasm", () => new Promise(() => {}));
  await page.goto(`${shared.site.url}${PAGE}?runtime=bundled`);
  await page.waitForFunction(() => [...document.querySelectorAll(".widget[data-widget=scenario]")]
    .every((w) => w.dataset.origin === "baked"), null, { timeout: 30000 });
  return page;
}

/** The number of pages of a PDF that Chromium wrote (its page objects). */
function pdfPages(pdf) {
  return (pdf.toString("latin1").match(/\/Type\s*\/Page(?![s\w])/g) || []).length;
}

test("print media shows every step, its figures and views, and no controls or navigation", async () => {
  const page = await openChapter();
  const steps = await page.locator("section.step").count();
  assert.equal(await page.locator("section.step:visible").count(), 1, "on screen one step shows at a time");
  // printing for real first (beforeprint fires: the 3D views make their still images; the lazy figures load), then
  // the page as print media lays it out
  await page.pdf({ format: "A4" });
  await page.emulateMedia({ media: "print" });
  assert.equal(await page.locator("section.step:visible").count(), steps, "every step prints");
  const visible = (selector) => page.locator(selector).evaluateAll((els) => els.filter((el) => el.checkVisibility()).length);
  for (const chrome of ["header.site", "footer.site", "nav.step-list", ".step-nav", ".step-progress", ".controls", ".playback",
    ".widget button", ".exercise-widget button", ".widget input", ".widget select", ".site-search"]) {
    assert.equal(await visible(chrome), 0, `${chrome} is hidden in print`);
  }
  // figures: the drawn ones (SVG images) and every view of the baked runs (plots are canvases)
  const figures = await page.locator(".figure img").evaluateAll((imgs) => imgs.map((img) => img.getBoundingClientRect().width));
  assert.ok(figures.length > 0 && figures.every((w) => w > 100), `figure widths ${figures}`);
  const plots = await page.locator(".widget figure canvas").evaluateAll((canvases) => canvases
    .filter((c) => !c.closest(".meshcat-host")).map((c) => c.getBoundingClientRect().width));
  assert.ok(plots.length >= 3 && plots.every((w) => w > 100), `plot canvas widths in print: ${plots}`);
  // the 3D views print their still image where the view has one (lab/views: .print-still), not the WebGL canvas
  const threeD = await page.locator(".meshcat-host").evaluateAll((hosts) => hosts.map((host) => {
    const still = host.querySelector(".print-still") || host.closest("figure")?.querySelector(".print-still");
    const canvas = host.querySelector("canvas");
    return { still: still ? still.checkVisibility() : null, canvas: canvas ? canvas.checkVisibility() : null };
  }));
  for (const view of threeD.filter((v) => v.still !== null)) assert.deepEqual(view, { still: true, canvas: false });
  // links print as their text: no URL spelled out after them
  const spelled = await page.locator("section.step a[href]").evaluateAll((links) => links
    .filter((a) => !["none", "normal", ""].includes(getComputedStyle(a, "::after").content)).length);
  assert.equal(spelled, 0);
  await page.context().close();
});

test("the printed chapter is every step long: its PDF has far more pages than one step's", async () => {
  const page = await openChapter();
  const all = pdfPages(await page.pdf({ format: "A4" }));
  // what printing gave before the print stylesheet: the current step only
  await page.addStyleTag({ content: "@media print { article.stepwise section.step:not(.current) { display: none !important; } }" });
  const one = pdfPages(await page.pdf({ format: "A4" }));
  // measured (A4): 14 pages for the whole chapter, 1 for its first step
  assert.ok(one >= 1 && all >= 5 * one, `${all} pages for the chapter, ${one} for one step`);
  await page.context().close();
});
