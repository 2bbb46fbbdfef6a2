// What a browser stored for the lab (visited steps, saved exercise work) is read defensively: a corrupted value
// (not JSON, wrong types, a huge string, prototype-pollution keys) is dropped and removed, and the chapter still
// mounts every widget with no page error.  Before, a bad `mmlab:visited:*` value threw in page.js before any widget
// mounted, and a saved exercise whose savedAt was an object without a usable toString broke the exercise widget.

import assert from "node:assert/strict";
import { test } from "node:test";

import { newPage, siteAndBrowser } from "./helpers.mjs";

const shared = siteAndBrowser();
const PAGE = "arm.html"; // a chapter with steps, a scenario widget and two exercise widgets
const HUGE = "x".repeat(1_000_000); // over every limit the lab sets; three such values fit in what Chromium gives a site (9 MB did not)

// each case: the visited-steps value and the saved-work value seeded before the chapter loads (null: nothing)
const CASES = [
  ["not JSON", "[\"overview\"", "{\"code\": \"x = 1\""],
  ["wrong types", "5", "{\"code\": 5, \"version\": [], \"savedAt\": {}}"],
  ["objects, not lists", "{\"length\": 2, \"0\": \"a\"}", "[\"x = 1\", \"v\"]"],
  ["savedAt without a usable toString", "[]", null], // the saved value is built in the page (it needs the version)
  ["prototype pollution", "{\"__proto__\": [\"overview\"]}", "{\"__proto__\": {\"code\": \"polluted = 1\", \"version\": \"v\"}, \"constructor\": {\"prototype\": {\"polluted\": true}}}"],
  ["huge strings", JSON.stringify([HUGE]), JSON.stringify({ code: HUGE, version: "v", savedAt: "2024-01-01T00:00:00Z" })],
  ["lists with non-strings", "[null, 3, {\"id\": \"overview\"}]", "null"],
];

async function mountedState(page) {
  return page.evaluate(() => [...document.querySelectorAll("[data-widget]")].map((host) => ({
    id: host.id, kind: host.dataset.widget, state: host.dataset.state || "", origin: host.dataset.origin || "",
  })));
}

for (const [name, visited, saved] of CASES) {
  test(`the chapter mounts every widget with corrupted stored state: ${name}`, async () => {
    await shared.start();
    const page = await newPage(shared.browser);
    // Python is not needed: the widgets mount before it loads (its wasm is held back, so it never does)
    await page.context().route("**/pyodide/**/pyodide.asm.wasm", () => {});
    await page.goto(`${shared.site.url}index.html`);
    const article = await (await fetch(`${shared.site.url}${PAGE}`)).text();
    const [, chapter, version] = /<article class="chapter" data-chapter="([^"]+)" data-version="([^"]+)"/.exec(article);
    const exercises = [...article.matchAll(/data-exercise="([^"]+)"/g)].map((m) => m[1]);
    const keys = { visited: `mmlab:visited:${chapter}:${version}`, work: exercises.map((e) => `mmlab:exercise:${e}`) };
    await page.evaluate(([k, v, s, caseName]) => {
      localStorage.setItem(k.visited, v);
      for (const key of k.work) {
        if (caseName === "savedAt without a usable toString") {
          // a saved copy from an older starter (so the starter-changed notice shows its date) whose savedAt is {"toString": 1}
          localStorage.setItem(key, JSON.stringify({ code: "# mine\n", version: "an-older-starter", savedAt: { toString: 1 } }));
        } else if (s !== null) {
          localStorage.setItem(key, s);
        }
      }
    }, [keys, visited, saved, name]);
    await page.goto(`${shared.site.url}${PAGE}?runtime=bundled`);
    await page.waitForFunction(() => [...document.querySelectorAll("[data-widget]")].every((host) =>
      host.dataset.state === "broken" || (host.dataset.widget === "exercise" ? host.dataset.state === "idle" : host.dataset.origin === "baked")),
    null, { timeout: 20000 }).catch(() => {});
    const widgets = await mountedState(page);
    const unmounted = widgets.filter((w) => (w.kind === "exercise" ? w.state !== "idle" : w.origin !== "baked"));
    assert.deepEqual(unmounted, [], `widgets not mounted: ${JSON.stringify(unmounted)}; problems: ${JSON.stringify(page.problems)}`);
    assert.deepEqual(page.problems, []);
    // the step navigation works: one step is shown, and what is stored now is a list of this chapter's step ids
    assert.equal(await page.locator("article.chapter section.step.current").count(), 1);
    const stored = await page.evaluate((k) => ({
      visited: localStorage.getItem(k.visited), work: k.work.map((key) => localStorage.getItem(key)), polluted: ({}).polluted,
    }), keys);
    const ids = JSON.parse(stored.visited);
    assert.ok(Array.isArray(ids) && ids.length >= 1 && ids.every((id) => typeof id === "string" && !id.includes("x".repeat(100))), stored.visited);
    assert.equal(stored.polluted, undefined);
    for (const [i, work] of stored.work.entries()) {
      if (name === "savedAt without a usable toString") {
        // the work is kept (a student's code), the bad date is not shown
        const editor = await page.locator(`[data-exercise="${exercises[i]}"]`).evaluate((root) => root.mmlabWidget.editor.text);
        assert.equal(editor, "# mine\n");
        assert.ok(JSON.parse(work).code === "# mine\n");
      } else {
        assert.equal(work, null, `${exercises[i]}: a bad saved copy is removed (${String(work).slice(0, 80)})`);
        const note = await page.locator(`[data-exercise="${exercises[i]}"] .save-state`).textContent();
        assert.match(note, /could not be used .* and was removed/, exercises[i]);
      }
    }
    await page.context().close();
  });
}
