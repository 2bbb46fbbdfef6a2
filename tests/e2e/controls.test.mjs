// The widget controls as a student meets them (issue 15, item 4), with no live run: the page's Python worker is
// replaced by a stand-in that reports ready at once and records each run request the page sends.
//
// - every number control's slider spans the teaching range its widget block declares (pages/*.md `ranges:`);
// - arrow keys on a slider give values on its step with no float noise, in the slider and in the number box;
// - a typed value beyond the slider but inside the schema is accepted and sent; one beyond the schema is refused,
//   and the "allowed" text is the schema's range (scenarios/scenario.schema.json, read here independently);
// - the labels with symbols are KaTeX markup, and each input's accessible name stays plain text;
// - a select shows its whole option text at 390 px and at 1366 px.

import assert from "node:assert/strict";
import fs from "node:fs";
import path from "node:path";
import { test } from "node:test";

import * as yaml from "js-yaml";

import { ROOT, newPage, siteAndBrowser } from "./helpers.mjs";

const shared = siteAndBrowser();

// A stand-in for lab/runtime/py_worker.js: ready at once; a run request is answered with an error (the page keeps
// the baked result) and is recorded, by the page's side, in window.__runRequests.
const FAKE_WORKER = `self.onmessage = (event) => {
  const m = event.data;
  if (m.type === "init") self.postMessage({ type: "ready", id: m.id, info: { runtime: "bundled", distribution: "0.17.1",
    python: "3.8.2", numpy: "1.17.5", pyodide: "0.17.1" } });
  else if (m.type === "run") self.postMessage({ type: "error", id: m.id, error: { kind: "python", message: "stand-in worker" } });
};`;
const RECORD_RUNS = `(() => {
  window.__runRequests = [];
  const post = Worker.prototype.postMessage;
  Worker.prototype.postMessage = function (message, ...rest) {
    if (message && message.type === "run") window.__runRequests.push(JSON.parse(message.request));
    return post.call(this, message, ...rest);
  };
})();`;

// Each chapter is opened once for the whole file (its baked payloads are megabytes); the tests that type into a
// widget's controls use widgets that no other test reads.
const opened = new Map();

/** A chapter of the site with the stand-in worker, 1366 px wide, its baked widgets drawn and every step shown. */
function openPage(file) {
  if (!opened.has(file)) opened.set(file, loadPage(file));
  return opened.get(file);
}

async function loadPage(file) {
  await shared.start();
  const page = await newPage(shared.browser);
  await page.setViewportSize({ width: 1366, height: 900 });
  await page.addInitScript(RECORD_RUNS);
  await page.route("**/assets/lab/runtime/py_worker.js*", (route) => route.fulfill({ contentType: "text/javascript", body: FAKE_WORKER }));
  await page.goto(`${shared.site.url}${file}?runtime=bundled`);
  // every scenario widget drawn from its baked run, and every step shown (as "show all steps" does)
  await page.waitForFunction(() => [...document.querySelectorAll('.widget[data-widget="scenario"]')]
    .every((w) => w.querySelector(".controls .control")), null, { timeout: 60000 });
  await page.evaluate(() => document.querySelectorAll(".stepwise").forEach((a) => a.classList.remove("stepwise")));
  return page;
}

/** The scenario widget blocks of a chapter source: {id: block}. */
function widgetBlocks(chapter) {
  const text = fs.readFileSync(path.join(ROOT, "pages", chapter), "utf8");
  const blocks = {};
  for (const match of text.matchAll(/```widget\n([\s\S]*?)```/g)) {
    const block = yaml.load(match[1]);
    if (block.type === "scenario") blocks[block.id] = block;
  }
  return blocks;
}

/** A field of scenarios/scenario.schema.json (the kind's entry, then the dotted path): its value's JSON Schema. */
function schemaValue(kind, dotted) {
  const schema = JSON.parse(fs.readFileSync(path.join(ROOT, "scenarios", "scenario.schema.json"), "utf8"));
  let node = schema.oneOf.find((entry) => entry.properties.kind.enum.includes(kind));
  for (const part of dotted.split(".")) node = node.properties[part];
  return { value: node.properties.value, unit: node["x-unit"] };
}

/** The allowed text a student should read for a schema value: "> 0 and ≤ 20 1/s", as the schema states it. */
function allowedText({ value, unit }) {
  const parts = [];
  if ("minimum" in value) parts.push(`≥ ${value.minimum}`);
  if ("exclusiveMinimum" in value) parts.push(`> ${value.exclusiveMinimum}`);
  if ("maximum" in value) parts.push(`≤ ${value.maximum}`);
  if ("exclusiveMaximum" in value) parts.push(`< ${value.exclusiveMaximum}`);
  return `${value.type === "integer" ? "a whole number " : ""}${parts.join(" and ")} ${unit.replace(/\^2/g, "²")}`.trim();
}

test("every number control's slider spans the teaching range its widget block declares", async () => {
  for (const [file, chapter] of [["base-control.html", "05-base-control.md"], ["arm.html", "02-arm.md"],
    ["team-transport.html", "11-team-transport.md"]]) {
    const page = await openPage(file);
    const blocks = widgetBlocks(chapter);
    for (const [id, block] of Object.entries(blocks)) {
      const sliders = await page.locator(`#widget-${id} .control .slider`).evaluateAll((inputs) =>
        inputs.map((s) => ({ path: s.closest(".control").dataset.path, min: Number(s.min), max: Number(s.max) })));
      assert.ok(sliders.length >= 1, `${file} ${id}: no sliders`);
      for (const slider of sliders) {
        const declared = block.ranges && block.ranges[slider.path];
        assert.ok(declared, `${chapter} ${id}: ${slider.path} has a slider but no teaching range`);
        assert.deepEqual([slider.min, slider.max], declared.slice(0, 2), `${chapter} ${id}: ${slider.path}`);
      }
    }
  }
});

test("arrow keys on a slider give values on its step, with no float noise in the slider or the box", async () => {
  const page = await openPage("arm.html");
  const row = page.locator('#widget-arm .control[data-path="configuration.q1"]');
  const slider = row.locator(".slider");
  const box = row.locator(".number");
  assert.equal(await slider.getAttribute("step"), "0.01");
  await slider.focus();
  const seen = [];
  for (const key of ["Home", "ArrowRight", "ArrowRight", "ArrowRight", "ArrowLeft", "PageDown", "End", "ArrowLeft"]) {
    await slider.press(key);
    seen.push([await slider.inputValue(), await box.inputValue()]);
  }
  for (const [sliderText, boxText] of seen) {
    assert.equal(boxText, sliderText);
    assert.match(boxText, /^-?\d+(\.\d{1,2})?$/, `float noise: ${boxText}`); // at most the step's two decimals
    assert.ok(Math.abs(Number(boxText) * 100 - Math.round(Number(boxText) * 100)) < 1e-9, boxText);
  }
  assert.equal(seen[0][1], "-3.14"); // Home: the teaching range's low end
  assert.equal(seen[1][1], "-3.13");
  assert.equal(seen[6][1], "3.14");
  // each change went to the worker as the box shows it
  const sent = await page.evaluate(() => window.__runRequests.map((r) => r.overrides["configuration.q1"]));
  assert.ok(sent.length >= 1 && sent.every((v) => /^-?\d+(\.\d{1,2})?$/.test(String(v))), JSON.stringify(sent));
});

test("a typed value beyond the slider but inside the schema is sent; beyond the schema it is refused with the schema's range", async () => {
  const page = await openPage("base-control.html");
  const row = page.locator('#widget-baseline .control[data-path="controller.kp.v"]');
  const box = row.locator(".number");
  const slider = row.locator(".slider");
  const expected = allowedText(schemaValue("base_dynamic", "controller.kp.v"));
  assert.equal(expected, "≥ 0 and ≤ 100000 N s/m");
  assert.equal((await row.locator(".range").textContent()).trim(), `allowed ${expected}`);
  await box.fill("5000");
  await box.press("Enter");
  await box.blur();
  await page.waitForFunction(() => window.__runRequests.some((r) => r.overrides && r.overrides["controller.kp.v"] === 5000));
  assert.equal(await row.getAttribute("class"), "control changed");
  assert.equal(await slider.inputValue(), "2000"); // pinned at the teaching range's top
  await box.fill("100001");
  await box.press("Enter");
  await box.blur();
  const problem = (await row.locator(".problem").textContent()).trim();
  assert.equal(problem, `Refused: 100001 is outside the allowed range: ${expected}`);
  const requests = await page.evaluate(() => window.__runRequests);
  assert.ok(!requests.some((r) => r.overrides["controller.kp.v"] === 100001), "a refused value was sent");
  // an exclusive bound and a whole-number field: the box refuses exactly what Python refuses
  const k1 = page.locator('#widget-kinematic .control[data-path="controller.gains.K1"]');
  assert.equal((await k1.locator(".range").textContent()).trim(), `allowed ${allowedText(schemaValue("base_kinematic", "controller.gains.K1"))}`);
  await k1.locator(".number").fill("0");
  await k1.locator(".number").press("Enter");
  assert.match(await k1.locator(".problem").textContent(), /0 is outside the allowed range: > 0 and ≤ 20 1\/s/);
  const team = await openPage("team-transport.html");
  const count = team.locator('#widget-team .control[data-path="team.count"]');
  assert.equal((await count.locator(".range").textContent()).trim(), `allowed ${allowedText(schemaValue("team_transport", "team.count"))}`);
  await count.locator(".number").fill("3.5");
  await count.locator(".number").press("Enter");
  assert.match(await count.locator(".problem").textContent(), /3\.5 is not a whole number; allowed: a whole number ≥ 2 and ≤ 6/);
});

test("symbol labels are typeset math, and each input's accessible name stays plain text", async () => {
  const page = await openPage("sliding-cmac.html");
  const cases = [["controller.slope.v", "Λ", "Lambda v"], ["controller.feedback_gain.v", "K", "K_s v"],
    ["disturbance.amplitude.tau_R", "τ", "disturbance amplitude tau_R"], ["controller.d_max", "d", "d_max"]];
  for (const [fieldPath, letter, name] of cases) {
    const row = page.locator(`#widget-cmac .control[data-path="${fieldPath}"]`);
    const label = row.locator("label");
    assert.equal(await label.locator(".katex .katex-html").count(), 1, `${fieldPath}: no KaTeX in its label`);
    assert.ok((await label.locator(".katex-html").textContent()).includes(letter), fieldPath);
    assert.equal(await row.locator(".number").getAttribute("aria-label"), name);
    const accessible = await page.evaluate((p) => {
      const input = document.querySelector(`#widget-cmac .control[data-path="${p}"] .number`);
      return input.getAttribute("aria-label") || input.labels[0].textContent;
    }, fieldPath);
    assert.equal(accessible, name);
  }
  assert.equal(await page.locator("script[src*='katex']").count(), 0); // typeset at build time: no KaTeX script
  // units spelled out in ASCII are shown with their symbols: N s^2/m, "m per unit of nu"
  const base = await openPage("base-control.html");
  assert.equal(await base.locator('#widget-baseline .control[data-path="controller.kd.v"] .unit').textContent(), "N s²/m");
  const robot = await openPage("whole-robot.html");
  assert.match(await robot.locator("#widget-redundancy figcaption").allTextContents().then((t) => t.join(" | ")), /\[m per unit of ν\]/);
});

test("selects show their whole option text at 390 px and at 1366 px", async () => {
  for (const file of ["sliding-cmac.html", "mm-control.html", "leader-follower.html", "team-transport.html", "teleoperation.html"]) {
    const page = await openPage(file);
    for (const width of [390, 1366]) {
      await page.setViewportSize({ width, height: 900 });
      const cut = await page.evaluate(() => new Promise((done) => requestAnimationFrame(() => {
        const found = [];
        const probe = document.createElement("span");
        probe.style.cssText = "position:absolute;visibility:hidden;white-space:pre";
        document.body.appendChild(probe);
        const selects = document.querySelectorAll(".controls select");
        for (const select of selects) {
          const style = getComputedStyle(select);
          probe.style.font = style.font;
          const room = select.clientWidth - parseFloat(style.paddingLeft) - parseFloat(style.paddingRight);
          for (const option of select.options) {
            probe.textContent = option.textContent;
            // the closed select draws its chosen option's text in `room`, beside its arrow (about 20 px); measured:
            // every option fits with 20-21 px to spare
            if (probe.getBoundingClientRect().width + 20 > room + 0.5 || select.scrollWidth > select.clientWidth) {
              found.push(`${select.closest(".control").dataset.path}: "${option.textContent}" ${Math.round(probe.getBoundingClientRect().width)} px in ${Math.round(room)} px`);
            }
          }
        }
        probe.remove();
        done({ found, count: selects.length });
      })));
      assert.ok(cut.count >= 1, `${file}: no selects`);
      assert.deepEqual(cut.found, [], `${file} at ${width} px`);
    }
  }
});
