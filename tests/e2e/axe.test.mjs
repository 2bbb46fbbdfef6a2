// axe-core (through @axe-core/playwright) on every page of the built site (lab issue 15, item 2): the index and
// every chapter (the sources and the notation among them) at 1366 x 900, with all steps shown and every widget's
// baked run mounted.  No violation of impact "serious" or "critical" may remain, and every other violation must
// be one the ALLOWED list below names (rule, where, and why it is acceptable); an unlisted one fails.  Python
// never loads (its WebAssembly is held back): axe checks the page a reader meets before and without it.
// One browser, the pages one after the other; each page's summary is printed.

import assert from "node:assert/strict";
import fs from "node:fs";
import path from "node:path";
import { after, test } from "node:test";

import { AxeBuilder } from "@axe-core/playwright";

import { SITE, siteAndBrowser } from "./helpers.mjs";

const shared = siteAndBrowser();

/** The index, then the pages the index links to, in order (the chapters, the sources and the notation). */
function sitePages() {
  const file = path.join(SITE, "index.html");
  if (!fs.existsSync(file)) return [];
  const html = fs.readFileSync(file, "utf8");
  return ["index.html", ...[...html.matchAll(/<li>\s*<a href="([^"]+\.html)"><span class="chapter-number">/g)].map((m) => m[1])];
}

const PAGES = sitePages();

/**
 * The violations accepted, each with the rule, where it is (a CSS selector: the flagged element matches it or lies
 * inside it; `pages` limits it to some pages), and why.  An entry marked `temporary` is work in progress that must
 * land before the issue closes (the run says when it no longer matches).  Serious and critical violations are accepted
 * only as temporary entries.  The list is empty: the last two entries (an exercise's results section named like every
 * other's, a matrix view's empty top-left header cell) were mended in lab/widgets/exercise_widget.js and tables.js.
 */
const ALLOWED = [];

/** The allow-list entry that accepts `node` of violation `rule` on `file` (looked up in the page), or null. */
async function allowedBy(page, file, rule, node) {
  const candidates = ALLOWED.filter((entry) => entry.rule === rule && (!entry.pages || entry.pages.includes(file)));
  if (!candidates.length) return null;
  const selector = node.target[node.target.length - 1]; // the flagged element itself (no frames or shadow roots here)
  const index = await page.evaluate(([target, wheres]) => {
    const element = document.querySelector(target);
    return element ? wheres.findIndex((where) => element.closest(where)) : -1;
  }, [typeof selector === "string" ? selector : selector.join(" "), candidates.map((entry) => entry.where)]);
  return index >= 0 ? candidates[index] : null;
}

/** A page at 1366 x 900 with all steps shown and every widget out of its loading state; Python never loads. */
async function openPage(file) {
  await shared.start();
  const context = await shared.browser.newContext({ viewport: { width: 1366, height: 900 }, deviceScaleFactor: 1 });
  const page = await context.newPage();
  page.problems = [];
  page.on("pageerror", (error) => page.problems.push(error.message));
  await context.route(/^https?:\/\/(?!127\.0\.0\.1)/, (route) => route.abort());
  await context.route("**/pyodide.asm.wasm", () => new Promise(() => {})); // held until the context closes
  await page.goto(`${shared.site.url}${file}?runtime=bundled`);
  const showAll = page.locator(".show-all");
  if (await showAll.count()) await showAll.check();
  // a scenario widget leaves "loading" for its baked run (or "broken"); an exercise widget gets a state once its
  // editor is mounted
  await page.waitForFunction(() => [...document.querySelectorAll("[data-widget]")].every((w) =>
    (w.dataset.widget === "scenario" && ["baked", "broken"].includes(w.dataset.state)) ||
    (w.dataset.widget === "exercise" && w.dataset.state)), null, { timeout: 60000 });
  await page.evaluate(() => new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(done))));
  return page;
}

const used = new Set();
const seconds = [];

for (const file of PAGES) {
  test(`${file}: no serious or critical axe violation, and every other one allowed`, async () => {
    const started = performance.now();
    const page = await openPage(file);
    const widgets = await page.locator("[data-widget]").count();
    const broken = await page.locator("[data-widget][data-state='broken']").count();
    const frames = await page.locator("iframe, frame").count(); // legacy mode would not look inside them
    // axe inside the page itself (legacy mode: the page has no frames to cross) and only the violations gathered: on
    // the notation chapter (28 000 elements, most of them KaTeX's) 51 s against 170 s for the default partial run
    // with every passing node serialised (measured with 20+ other processes on 2 cores)
    const results = await new AxeBuilder({ page }).setLegacyMode(true).options({ resultTypes: ["violations"] }).analyze();
    const unlisted = [];
    const counts = {}; // "rule (impact)": [allowed, unlisted]
    for (const violation of results.violations) {
      for (const node of violation.nodes) {
        const entry = await allowedBy(page, file, violation.id, node);
        const impact = node.impact || violation.impact;
        const acceptable = entry && (entry.temporary || !["serious", "critical"].includes(impact));
        const key = `${violation.id} (${impact})`;
        counts[key] = counts[key] || [0, 0];
        if (acceptable) {
          used.add(entry);
          counts[key][0] += 1;
        } else {
          counts[key][1] += 1;
          unlisted.push(`${violation.id} (${impact}) at ${JSON.stringify(node.target)}: ${node.failureSummary.replace(/\s+/g, " ").slice(0, 300)}`);
        }
      }
    }
    await page.context().close();
    const took = (performance.now() - started) / 1000;
    seconds.push(took);
    const summary = Object.entries(counts).map(([key, [ok, bad]]) => `${key}: ${ok} allowed${bad ? `, ${bad} NOT` : ""}`);
    console.log(`axe ${file}: ${widgets} widgets, ${results.passes.length} rules passed, ${results.violations.length} violated` +
      `${summary.length ? ` [${summary.join("; ")}]` : ""}, ${took.toFixed(1)} s`);
    assert.equal(broken, 0, "every widget mounted");
    assert.equal(frames, 0, "no frames on the page (axe runs in the page only)");
    assert.deepEqual(page.problems, [], "no errors in the page");
    assert.deepEqual(unlisted, [], `${file}: ${unlisted.length} violations not allowed:\n${unlisted.slice(0, 30).join("\n")}`);
  });
}

test("every permanent allow-list entry still matches a violation (a stale entry hides nothing and must go)", () => {
  const stale = ALLOWED.filter((entry) => !used.has(entry));
  for (const entry of stale.filter((e) => e.temporary)) console.log(`axe: the temporary entry ${entry.rule} at ${entry.where} matched nothing: remove it`);
  assert.deepEqual(stale.filter((e) => !e.temporary).map((e) => `${e.rule} at ${e.where}`), []);
});

after(() => {
  const total = seconds.reduce((a, b) => a + b, 0);
  console.log(`axe: ${seconds.length} pages in ${total.toFixed(1)} s (slowest ${Math.max(0, ...seconds).toFixed(1)} s)`);
});
