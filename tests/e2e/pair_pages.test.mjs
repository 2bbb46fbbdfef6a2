// Chapters 9 and 10 as built (the two-robot wing): their figures render as Figures 9.1-9.2 and 10.1-10.2, the
// derivations' math is typeset, every scenario widget is followed by its "Things to try", each chapter closes
// with "Limits of the model" and "Summary", the widgets show their baked pymunk run before Python loads, and a
// control change re-runs in the bundled runtime with the lab's engine, the page saying which engine drew what.

import assert from "node:assert/strict";
import fs from "node:fs";
import path from "node:path";
import { test } from "node:test";

import { bakedThenLive, metricText, newPage, pixelStats, RUNTIME_TIMEOUT, setControl, SITE, siteAndBrowser } from "./helpers.mjs";

const shared = siteAndBrowser();

function stepIds(html) {
  return [...html.matchAll(/<section class="step[^"]*" id="([^"]+)"/g)].map((m) => m[1]);
}

const FIGURES = [
  ["closed-chain.html", "the-planar-robot", "planar-robot", "9.1"],
  ["closed-chain.html", "the-grasp-three-equations-per-robot", "closed-chain", "9.2"],
  ["leader-follower.html", "the-leader-and-the-follower", "follower-loop", "10.1"],
  ["leader-follower.html", "the-run-from-above", "pair-snapshots", "10.2"],
];

test("chapters 9 and 10: the figures are numbered, drawn by the build, and render", async () => {
  await shared.start();
  const page = await newPage(shared.browser, { python: false });
  for (const [file, step, id, number] of FIGURES) {
    await page.goto(`${shared.site.url}${file}?runtime=bundled#${step}`);
    const image = page.locator(`#figure-${id} img`);
    await image.scrollIntoViewIfNeeded();
    await page.waitForFunction((sel) => {
      const img = document.querySelector(sel);
      return img && img.complete && img.naturalWidth > 0;
    }, `#figure-${id} img`);
    assert.match(await page.locator(`#figure-${id} figcaption`).innerText(), new RegExp(`^Figure ${number.replace(".", "\\.")}\\. `));
    assert.ok((await image.getAttribute("alt")).length >= 20);
    assert.ok(fs.existsSync(path.join(SITE, "figures", `${id}.svg`)), `${id}.svg was not drawn by the build`);
  }
  assert.deepEqual(page.problems, []);
  await page.context().close();
});

test("chapter 9: the closed chain's KKT system and the wrist frame are typeset", async () => {
  await shared.start();
  const page = await newPage(shared.browser, { python: false });
  for (const step of ["the-closed-chain-s-dynamics", "what-a-wrist-sensor-measures", "counting-the-closed-chain-s-freedoms"]) {
    await page.goto(`${shared.site.url}closed-chain.html?runtime=bundled#${step}`);
    const current = page.locator("section.step.current");
    assert.equal(await current.getAttribute("id"), step);
    assert.ok(await current.locator(".katex").count() > 5, `${step}: the math is typeset`);
    assert.doesNotMatch(await current.innerText(), /\$/, `${step}: no raw TeX left`);
  }
  assert.deepEqual(page.problems, []);
  await page.context().close();
});

test("chapters 9 and 10: a Things to try after every scenario widget; Limits and Summary close each", () => {
  for (const [file, last] of [["closed-chain.html", ["limits-of-the-model", "summary", "where-each-number-comes-from"]],
    ["leader-follower.html", ["limits-of-the-model", "summary"]]]) {
    const html = fs.readFileSync(path.join(SITE, file), "utf8");
    const ids = stepIds(html);
    assert.deepEqual(ids.slice(-last.length), last, `${file}: ${ids.join(", ")}`);
    let widgets = 0;
    for (const section of html.split(/<section class="step/).slice(1)) {
      const count = (section.match(/id="widget-(chain|pair|pair-turn)"/g) || []).length;
      if (!count) continue;
      widgets += count;
      assert.match(section, /Things to try/, `${file}: a scenario step without Things to try`);
      assert.match(section, /<em>Observe:<\/em>/);
      assert.match(section, /<em>Why:<\/em>/);
    }
    assert.ok(widgets >= 1, `${file}: no scenario widget found`);
  }
});

test("chapter 9: the baked pymunk run first; live, the lab's engine stands in and the page says so", () => bakedThenLive(shared, {
  page: "closed-chain.html", step: "try-it-the-grasp-wrenches-in-two-engines", widget: "chain",
  change: ["simulation.duration", 2], metric: "dF_rms", threeD: false,
  check: async (baked, live, widget) => {
    // a new run: 2 s, the start's transient included, against the baked 50 s
    assert.ok(Number(baked) > 5 && Number(live) > 0 && live !== baked, `${baked} against ${live}`);
    const title = await widget.locator(".view-topdown .view-title").first().textContent();
    assert.match(title, /lab model/, title);
    assert.match(await widget.innerText(), /pymunk needs the online runtime/i);
    const canvas = await pixelStats(widget.locator(".topdown-canvas").first());
    assert.ok(canvas.colours > 20 && canvas.spread > 5, `top-down view looks blank: ${JSON.stringify(canvas)}`);
  },
}));

test("chapter 9: the baked widget says pymunk drew the run and the lab's engine the outline", async () => {
  await shared.start();
  const page = await newPage(shared.browser);
  await page.route("**/pyodide/0.17.1/pyodide.asm.wasm", () => new Promise(() => {}));  // Python never loads here
  await page.goto(`${shared.site.url}closed-chain.html?runtime=bundled#try-it-the-grasp-wrenches-in-two-engines`);
  const widget = page.locator("#widget-chain");
  await widget.locator('[data-metric="dF_rms"]').waitFor();
  assert.equal(await widget.getAttribute("data-origin"), "baked");
  const text = await widget.innerText();
  assert.match(text, /\(pymunk\)/, "a view names pymunk as the engine that drew it");
  assert.match(text, /lab model/, "the comparison names the lab's engine");
  await page.context().close();
});

test("chapter 10: a far too large admittance gain drops the beam, live in the bundled runtime", async () => {
  await shared.start();
  const page = await newPage(shared.browser);
  let release;
  const gate = new Promise((resolve) => { release = resolve; });
  await page.context().route("**/pyodide/0.17.1/pyodide.asm.wasm", async (route) => { await gate; await route.continue(); });
  await page.goto(`${shared.site.url}leader-follower.html?runtime=bundled#try-it-the-pair-carries-the-beam`);
  const widget = page.locator("#widget-pair");
  await widget.locator('[data-metric="wrench_peak"]').waitFor();
  assert.equal(await widget.getAttribute("data-origin"), "baked");
  assert.ok(Number(await metricText(widget, "wrench_peak")) < 20);      // the default run: 15.5 N
  assert.match(await widget.locator(".view-topdown .view-title").first().textContent(), /\(pymunk\)/);
  release();
  await page.waitForSelector("#runtime-status[data-state='ready']", { timeout: RUNTIME_TIMEOUT });
  await setControl(widget, "follower.force_gain", 0.05);
  // the sampled loop rings past the 100 N drop limit within a fifth of a second, as chapter 10's Things to try says
  await page.waitForFunction(() => /the object was dropped at t = 0\.\d+ s/.test(document.querySelector("#widget-pair").innerText),
    null, { timeout: 90000 });
  assert.deepEqual(page.problems, []);
  await page.context().close();
});

test("chapter 10: a re-run longer than half a second shows its progress, then the result", async () => {
  await shared.start();
  const page = await newPage(shared.browser);
  await page.goto(`${shared.site.url}leader-follower.html?runtime=bundled#try-it-the-pair-carries-the-beam`);
  const widget = page.locator("#widget-pair");
  await widget.locator('[data-metric="wrench_peak"]').waitFor();
  await page.waitForSelector("#runtime-status[data-state='ready']", { timeout: RUNTIME_TIMEOUT });
  // record every value the progress bar shows while it is visible (the live run: 20 s at 10 ms, about 1.5 s)
  await page.evaluate(() => {
    const bar = document.querySelector("#widget-pair .run-progress");
    window.seenProgress = [];
    new MutationObserver(() => { if (!bar.hidden) window.seenProgress.push(Number(bar.value)); })
      .observe(bar, { attributes: true, attributeFilter: ["hidden", "value"] });
  });
  await setControl(widget, "leader.amplitude", 0.08);
  await page.waitForFunction(() => document.querySelector("#widget-pair").dataset.origin === "live", null, { timeout: 90000 });
  const seen = await page.evaluate(() => window.seenProgress);
  assert.ok(seen.length >= 2, `progress shown ${seen.length} times`);
  assert.ok(seen.every((v, i) => i === 0 || v >= seen[i - 1]), `progress goes forward: ${seen}`);
  assert.ok(seen[seen.length - 1] > 0.5 && seen[seen.length - 1] <= 1, `progress reached ${seen[seen.length - 1]}`);
  assert.equal(await widget.locator(".run-progress").isHidden(), true); // gone with the result
  assert.deepEqual(page.problems, []);
  await page.context().close();
});
