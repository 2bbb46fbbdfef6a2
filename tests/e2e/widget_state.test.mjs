// State that survives a reload and travels in a link (lab/widgets/widget_state.js, lab/chapter/hash.js), and a
// widget's exports (lab/widgets/widget_exports.js), in headless Chromium.  Python is held back (its wasm never
// arrives) except for the one exercise Check: a changed control is kept when it is committed, a re-run waits for
// Python, and nothing here needs the run's result.
//
// - changed controls come back after a reload, marked changed, and a re-run is scheduled; Reset clears them and
//   the stored entry; "show all steps" is kept per chapter;
// - a corrupted or stale stored entry is dropped (a console warning), the page works, the good values stay;
// - a link with changed controls sets them over what was stored, on the link's step; a value the control refuses
//   is shown with the control's own refusal, the page works; Copy link writes a link that reproduces the state,
//   through the clipboard or, refused, in a selected box;
// - the CSV of the run on show matches its payload; the scenario variant of changed controls (numbers, choices, a
//   flag, a vector, a matrix), written beside a copy of the scenarios, passes `mmlab validate` and loads with the
//   changed values;
// - an exercise's last Check result (score and each check's line) survives a reload, as "last checked".

import assert from "node:assert/strict";
import { spawnSync } from "node:child_process";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { describe, test } from "node:test";

import { editorText, exerciseFile, newPage, PYTHON, ROOT, runCheck, RUNTIME_TIMEOUT, setControl, setEditorText, siteAndBrowser } from "./helpers.mjs";

const shared = siteAndBrowser();
const PAGE = "base-control.html";
const STEP = "try-it-the-kinematic-law-alone";
const WIDGET = "kinematic"; // scenarios/base_circle.yaml: number controls only, a cheap run
const K1 = "controller.gains.K1";
const RADIUS = "reference.radius";
const K2 = "controller.gains.K2";

/** A page whose Python never loads (its wasm request is held forever), recording console warnings too. */
async function heldBackPage() {
  await shared.start();
  const page = await newPage(shared.browser);
  await page.context().route("**/pyodide/**/pyodide.asm.wasm", () => {});
  page.warnings = [];
  page.on("console", (message) => { if (message.type() === "warning") page.warnings.push(message.text()); });
  return page;
}

async function openWidget(page, url, widget = WIDGET) {
  await page.goto(url);
  await page.waitForSelector(`#widget-${widget}[data-origin='baked']`, { state: "attached", timeout: 30000 });
  return page.locator(`#widget-${widget}`);
}

async function chapterKey(page, widget = WIDGET) {
  return page.evaluate((id) => {
    const article = document.querySelector("article.chapter");
    return `mmlab:widget:${article.dataset.chapter}:${id}:${article.dataset.version}`;
  }, widget);
}

const stored = (page, key) => page.evaluate((k) => JSON.parse(localStorage.getItem(k)), key);
const boxValue = (widget, fieldPath) => widget.locator(`.control[data-path="${fieldPath}"] .number`).inputValue();
const isChanged = (widget, fieldPath) => widget.locator(`.control[data-path="${fieldPath}"]`).evaluate((row) => row.classList.contains("changed"));
const currentStep = (page) => page.locator("article.chapter section.step.current").getAttribute("id");

async function reloadAndReset() {
  const page = await heldBackPage();
  let widget = await openWidget(page, `${shared.site.url}${PAGE}?runtime=bundled#${STEP}`);
  const key = await chapterKey(page);
  const defaults = { k1: await boxValue(widget, K1), radius: await boxValue(widget, RADIUS) };
  assert.deepEqual(defaults, { k1: "2", radius: "1" });
  await setControl(widget, K1, 3.5);
  await setControl(widget, RADIUS, 1.25);
  assert.deepEqual((await stored(page, key)).controls, { [K1]: 3.5, [RADIUS]: 1.25 });
  await page.locator(".show-all").check();

  await page.reload();
  widget = await openWidget(page, page.url());
  assert.equal(await boxValue(widget, K1), "3.5");
  assert.equal(await boxValue(widget, RADIUS), "1.25");
  assert.ok(await isChanged(widget, K1) && await isChanged(widget, RADIUS), "restored values are not marked changed");
  assert.equal(await isChanged(widget, K2), false);
  // one re-run is asked for, as a change would (it waits for Python, held back here)
  assert.equal(await widget.getAttribute("data-state"), "running");
  assert.match(await widget.locator(".widget-status").textContent(), /Waiting for the Python runtime/);
  assert.match(await widget.locator(".tools-status").textContent(), /Your changes from an earlier visit are back \(K1, circle radius\)/);
  // "show all steps" is kept for the chapter
  assert.ok(await page.locator(".show-all").isChecked(), "show all steps was not kept");
  assert.ok(await page.locator("section.step:visible").count() > 5, "the steps are not all shown after a reload");

  await widget.locator("button.reset-controls").click();
  assert.equal(await boxValue(widget, K1), defaults.k1);
  assert.equal(await isChanged(widget, K1), false);
  assert.equal(await page.evaluate((k) => localStorage.getItem(k), key), null, "Reset left the stored entry");
  await page.locator(".show-all").uncheck();
  await page.reload();
  widget = await openWidget(page, page.url());
  assert.equal(await boxValue(widget, RADIUS), defaults.radius);
  assert.equal(await widget.getAttribute("data-state"), "baked", "a re-run was scheduled with nothing changed");
  assert.equal(await page.locator(".show-all").isChecked(), false, "unticking show all steps was not kept");
  assert.equal(await page.locator("section.step:visible").count(), 1);
  assert.deepEqual(page.problems, []);
  await page.context().close();
}

async function corrupted() {
  const page = await heldBackPage();
  await openWidget(page, `${shared.site.url}${PAGE}?runtime=bundled#${STEP}`);
  // one case per widget of the chapter: [widget, what is stored, what is kept of it]
  const cases = [
    ["kinematic", JSON.stringify({ controls: { [K1]: "3.5", "gone.path": 1, [RADIUS]: 99, [K2]: 5 } }), { [K2]: 5 }], // wrong type, gone, out of range
    ["baseline", "{\"controls\": {", {}], // not JSON
    ["circle", "[3.5]", {}], // not an object
  ];
  const keys = {};
  for (const [id, text] of cases) {
    keys[id] = await chapterKey(page, id);
    const older = keys[id].replace(/:[^:]*$/, ":an-older-build");
    await page.evaluate(([k, v, o]) => { localStorage.setItem(k, v); localStorage.setItem(o, "{\"controls\": {}}"); }, [keys[id], text, older]);
  }
  await page.reload();
  for (const [id] of cases) await openWidget(page, page.url(), id);
  for (const [id, , kept] of cases) {
    assert.ok(page.warnings.some((w) => /mmlab: .*dropped/.test(w) && w.includes(id === "kinematic" ? `widget "${id}"` : keys[id])),
      `${id}: no warning (${JSON.stringify(page.warnings)})`);
    assert.deepEqual((await stored(page, keys[id]))?.controls || {}, kept, `${id}: what is stored now`);
    assert.equal(await page.evaluate((o) => localStorage.getItem(o), keys[id].replace(/:[^:]*$/, ":an-older-build")), null,
      `${id}: an older build's entry stayed`);
  }
  const widget = page.locator(`#widget-${WIDGET}`);
  assert.equal(await boxValue(widget, RADIUS), "1", "a refused stored value reached the control");
  assert.equal(await widget.locator(`.control[data-path="${RADIUS}"] .problem`).isHidden(), true, "a stale value shows as a refusal");
  assert.equal(await boxValue(widget, K1), "2");
  assert.equal(await boxValue(widget, K2), "5", "the good stored value was lost with the bad ones");
  assert.equal(await page.locator("article.chapter section.step.current").count(), 1);
  assert.deepEqual(page.problems, []);
  await page.context().close();
}

async function linkOpened() {
  const page = await heldBackPage();
  await openWidget(page, `${shared.site.url}${PAGE}?runtime=bundled`);
  const key = await chapterKey(page);
  await page.evaluate((k) => localStorage.setItem(k, JSON.stringify({ controls: { "controller.gains.K2": 6 } })), key);
  const link = `${shared.site.url}${PAGE}?runtime=bundled#${STEP}&w=${WIDGET}&${encodeURIComponent(K1)}=4.5&${encodeURIComponent(RADIUS)}=1.5`;
  let widget = await openWidget(page, link);
  assert.equal(await currentStep(page), STEP, "the link's step is not the one shown");
  assert.equal(await boxValue(widget, K1), "4.5");
  assert.equal(await boxValue(widget, RADIUS), "1.5");
  assert.equal(await boxValue(widget, K2), "4", "a control the link leaves out keeps the scenario's value");
  assert.deepEqual((await stored(page, key)).controls, { [K1]: 4.5, [RADIUS]: 1.5 });
  assert.match(await widget.locator(".tools-status").textContent(), /Set by the link: K1 = 4\.5, circle radius = 1\.5/);
  // the step keys still work, and leave the widget's values alone
  await page.locator("article.chapter h1").click();
  await page.keyboard.press("ArrowRight");
  await page.waitForFunction((s) => document.querySelector("section.step.current").id !== s, STEP);
  assert.equal(await boxValue(widget, K1), "4.5");
  // a link pasted into the open page: its values, the others back to the scenario's
  await page.evaluate(([s, w, k]) => { location.hash = `${s}&w=${w}&${k}=6`; }, [STEP, WIDGET, encodeURIComponent(K1)]);
  await page.waitForFunction((el) => el.querySelector(".control[data-path='controller.gains.K1'] .number").value === "6", await widget.elementHandle());
  assert.equal(await boxValue(widget, RADIUS), "1");
  assert.equal(await currentStep(page), STEP);

  // a value the control refuses (out of range, not a number), with the control's own words; the good one is set
  const bad = `${shared.site.url}${PAGE}?runtime=bundled#&w=${WIDGET}&${encodeURIComponent(K1)}=-2&${encodeURIComponent(K2)}=abc&` +
    `${encodeURIComponent(RADIUS)}=2&no.such.field=1`;
  const fresh = await heldBackPage();
  widget = await openWidget(fresh, bad);
  assert.equal(await currentStep(fresh), STEP, "a link naming only the widget opens on the widget's step");
  const notice = await widget.locator(".widget-notice").textContent();
  for (const fieldPath of [K1, K2]) {
    const own = (await widget.locator(`.control[data-path="${fieldPath}"] .problem`).textContent()).replace(/^Refused: /, "");
    assert.ok(own.length > 10 && notice.includes(own), `the notice lacks ${fieldPath}'s own refusal "${own}": ${notice}`);
  }
  assert.match(notice, /-2 is outside the allowed range/);
  assert.match(notice, /no\.such\.field\) was refused: no such control on this widget/);
  assert.equal(await widget.getAttribute("data-link-refused"), "3");
  assert.equal(await boxValue(widget, K1), "2", "a refused link value reached the control");
  assert.equal(await boxValue(widget, RADIUS), "2");
  assert.deepEqual(fresh.problems, []);
  // changing a control lets go of the link: the address bar keeps the step, a reload shows the student's state
  await setControl(widget, RADIUS, 2.5);
  assert.ok(!fresh.url().includes("w="), fresh.url());
  await fresh.reload();
  widget = await openWidget(fresh, fresh.url());
  assert.equal(await boxValue(widget, RADIUS), "2.5");
  assert.deepEqual(page.problems, []);
  await page.context().close();
  await fresh.context().close();
}

async function copyLink() {
  const page = await heldBackPage();
  await page.context().grantPermissions(["clipboard-read", "clipboard-write"], { origin: new URL(shared.site.url).origin });
  let widget = await openWidget(page, `${shared.site.url}${PAGE}?runtime=bundled#${STEP}`);
  await setControl(widget, K1, 7.25);
  await setControl(widget, RADIUS, 0.75);
  await widget.locator("button.copy-link").click();
  await page.waitForSelector(`#widget-${WIDGET}[data-link-copied]`);
  assert.equal(await widget.getAttribute("data-link-copied"), "clipboard");
  assert.match(await widget.locator(".tools-status").textContent(), /Link copied to the clipboard.*2 changed controls/);
  const copied = await page.evaluate(() => navigator.clipboard.readText());
  assert.ok(copied.startsWith(`${shared.site.url}${PAGE}`), copied);

  // the link in a browser that has nothing stored: the same values, on the widget's step
  const other = await heldBackPage();
  widget = await openWidget(other, copied);
  assert.equal(await currentStep(other), STEP);
  assert.equal(await boxValue(widget, K1), "7.25");
  assert.equal(await boxValue(widget, RADIUS), "0.75");
  assert.equal(await isChanged(widget, K2), false);
  await other.context().close();

  // a browser that refuses the clipboard: the link is shown in a box, selected
  const refusing = await heldBackPage();
  await refusing.addInitScript(() => {
    Object.defineProperty(navigator, "clipboard", { value: { writeText: () => Promise.reject(new DOMException("Write permission denied.", "NotAllowedError")) } });
  });
  widget = await openWidget(refusing, copied);
  assert.ok(await widget.locator(".link-box").isHidden(), "the link box shows before it is needed");
  assert.ok(await widget.locator(".variant-panel").isHidden(), "the variant panel shows before it is asked for");
  await widget.locator("button.copy-link").click();
  await refusing.waitForSelector(`#widget-${WIDGET}[data-link-copied='selected']`);
  const box = widget.locator(".link-text");
  assert.ok(await box.isVisible());
  assert.equal(await box.inputValue(), copied, "the box's link differs from the clipboard's for the same state");
  assert.ok(await box.evaluate((input) => document.activeElement === input && input.selectionStart === 0 && input.selectionEnd === input.value.length),
    "the link is not selected");
  assert.match(await widget.locator(".tools-status").textContent(), /did not let this page copy \(Write permission denied\.\).*Ctrl-C/);
  assert.deepEqual([...page.problems, ...refusing.problems], []);
  await refusing.context().close();
  await page.context().close();
}

async function downloadText(page, button) {
  const [download] = await Promise.all([page.waitForEvent("download"), button.click()]);
  const chunks = [];
  for await (const chunk of await download.createReadStream()) chunks.push(chunk);
  return { name: download.suggestedFilename(), text: Buffer.concat(chunks).toString("utf8") };
}

async function csvExport() {
  const page = await heldBackPage();
  const widget = await openWidget(page, `${shared.site.url}${PAGE}?runtime=bundled#${STEP}&w=${WIDGET}&${encodeURIComponent(K1)}=3`);
  const payload = await (await fetch(`${shared.site.url}data/base-control--${WIDGET}.json`)).json();
  const { name, text } = await downloadText(page, widget.locator("button.export-csv"));
  assert.equal(name, `base-control--${WIDGET}-baked.csv`);
  const lines = text.trimEnd().split("\n");
  // the run on show is the baked one (the change waits for Python): the header says so, not the pending change
  assert.equal(lines[0], `# ${payload.scenario.title} (${payload.request.source}), baked run of the widget "${WIDGET}" of the chapter ` +
    `"${(await page.locator("article.chapter h1").textContent()).trim()}" (base-control.html#widget-${WIDGET}), the scenario's own values`);
  const keys = Object.keys(payload.series);
  assert.equal(lines[1], ["t", ...keys.filter((k) => k !== "t")].map((k) => `${k} [${payload.units[k]}]`).join(","));
  const rows = lines.slice(2);
  assert.equal(rows.length, payload.series.t.length);
  // every number as the payload holds it (-0 written as 0)
  const order = ["t", ...keys.filter((k) => k !== "t")];
  for (const i of [0, 1, rows.length - 1]) {
    const cells = rows[i].split(",").map(Number);
    assert.ok(cells.length === order.length && cells.every((x, c) => x === payload.series[order[c]][i]), `row ${i}: ${rows[i]}`);
  }
  assert.match(await widget.locator(".tools-status").textContent(), new RegExp(`${payload.series.t.length} rows of ${keys.length} columns`));
  assert.deepEqual(page.problems, []);
  await page.context().close();
}

// each case: a widget, the values a link gives it (text as typed), and the values the loaded variant must hold
const VARIANTS = [
  { page: "base-control.html", widget: "kinematic", set: { [K1]: "3.5", [RADIUS]: "1.25" }, expect: { [K1]: 3.5, [RADIUS]: 1.25, [K2]: 4 } },
  { page: "sliding-cmac.html", widget: "cmac",
    set: { "controller.feedforward": "none", "controller.cmac.online": "false", "controller.cmac.layers": "100", "plant.mass_scale": "1.5" },
    expect: { "controller.feedforward": "none", "controller.cmac.online": false, "controller.cmac.layers": 100, "plant.mass_scale": 1.5,
      "initial_offset.along": -0.2 } }, // the last from the file the widget's scenario extends in turn
  { page: "team-transport.html", widget: "consensus",
    set: { "communication.topology": "custom", "communication.adjacency": "0, 1, 1; 1, 0, 1; 1, 1, 0", "communication.delay": "0.35" },
    expect: { "communication.topology": "custom", "communication.adjacency": [[0, 1, 1], [1, 0, 1], [1, 1, 0]], "communication.delay": 0.35 } },
  { page: "team-transport.html", widget: "six", set: { "distribution.weights": "1, 2, 1, 2, 1, 2.5" },
    expect: { "distribution.weights": [1, 2, 1, 2, 1, 2.5] } },
];

async function variantExport() {
  const folder = fs.mkdtempSync(path.join(os.tmpdir(), "mmlab-variant-"));
  fs.cpSync(path.join(ROOT, "scenarios"), folder, { recursive: true });
  try {
    const page = await heldBackPage();
    const files = [];
    for (const c of VARIANTS) {
      const hash = `&w=${c.widget}&${Object.entries(c.set).map(([k, v]) => `${encodeURIComponent(k)}=${encodeURIComponent(v)}`).join("&")}`;
      const widget = await openWidget(page, `${shared.site.url}${c.page}?runtime=bundled#${hash}`, c.widget);
      assert.equal(await widget.getAttribute("data-link-refused"), null, `${c.widget}: ${await widget.locator(".widget-notice").textContent()}`);
      await widget.locator("button.export-variant").click();
      const why = widget.locator(".variant-why");
      assert.match(await why.inputValue(), new RegExp(`^chosen in the widget "${c.widget}" of the chapter "`));
      await why.fill(`tried in class: ${c.widget} "quoted" yes`);
      const { name, text } = await downloadText(page, widget.locator("button.download-variant"));
      // the preview (written as the reason is typed) comes to show the file
      await page.waitForFunction(([el, file]) => el.querySelector(".variant-preview code").textContent === file,
        [await widget.elementHandle(), text], { timeout: 5000 }).catch(() => {});
      assert.equal(await widget.locator(".variant-preview code").textContent(), text, `${c.widget}: the preview is not the file`);
      const file = path.join(folder, name);
      fs.writeFileSync(file, text);
      files.push(file);
    }
    assert.deepEqual(page.problems, []);
    await page.context().close();
    // every variant at once: the validator, then the loader
    const validate = spawnSync(PYTHON, ["-m", "mmlab", "validate", ...files], { cwd: ROOT, encoding: "utf8" });
    assert.equal(validate.status, 0, `mmlab validate refused a variant:\n${validate.stdout}${validate.stderr}`);
    const loaded = spawnSync(PYTHON, ["-c", [
      "import json, sys",
      "from mmlab.scenarios.load import load_file",
      "out = []",
      "for file, paths in json.loads(sys.argv[1]):",
      "    s = load_file(file)",
      "    out.append({'values': {p: s.get(p) for p in paths}, 'provenance': s.provenance, 'title': s.values['title']})",
      "print(json.dumps(out))",
    ].join("\n"), JSON.stringify(VARIANTS.map((c, i) => [files[i], Object.keys(c.expect)]))], { cwd: ROOT, encoding: "utf8" });
    assert.equal(loaded.status, 0, loaded.stderr);
    for (const [i, scenario] of JSON.parse(loaded.stdout).entries()) {
      const c = VARIANTS[i];
      assert.deepEqual(scenario.values, c.expect, `${c.widget}: the variant's values`);
      for (const fieldPath of Object.keys(c.set)) {
        if (!(fieldPath in scenario.provenance)) continue; // a choice or flag carries no provenance
        assert.deepEqual(scenario.provenance[fieldPath], { source: "assumed", why: `tried in class: ${c.widget} "quoted" yes` }, fieldPath);
      }
      assert.match(scenario.title, /\(changed in the page: /);
    }
  } finally {
    fs.rmSync(folder, { recursive: true, force: true });
  }
}

async function lastCheck() {
  await shared.start();
  const page = await newPage(shared.browser);
  const exercise = "track_rates";
  await page.goto(`${shared.site.url}base-kinematics.html?runtime=bundled#how-the-pose-moves`);
  const root = page.locator(`[data-exercise="${exercise}"]`);
  await page.waitForSelector(`[data-exercise="${exercise}"][data-state='idle']`, { timeout: 30000 });
  await setEditorText(root, exerciseFile(exercise, "solution.py"));
  const outcome = await runCheck(root, { timeout: RUNTIME_TIMEOUT });
  assert.equal(outcome.state, "checked");
  const lines = () => root.locator(".check-result").evaluateAll((items) => items.map((li) => li.textContent.replace(/\s+/g, " ").trim()));
  const before = { score: await root.getAttribute("data-score"), lines: await lines() };
  assert.ok(before.lines.length > 1 && before.lines.every((l) => l.includes("passed")), JSON.stringify(before.lines));

  // after a reload, with Python held back: the same results, from the browser's storage
  await page.context().route("**/pyodide/**/pyodide.asm.wasm", () => {});
  await page.reload();
  await page.waitForSelector(`[data-exercise="${exercise}"][data-state='idle']`, { timeout: 30000 });
  assert.equal(await editorText(root), exerciseFile(exercise, "solution.py"));
  assert.equal(await root.getAttribute("data-score"), before.score);
  assert.deepEqual(await lines(), before.lines);
  assert.match(await root.locator(".exercise-score").textContent(), /last checked/);
  assert.ok(!Number.isNaN(Date.parse(await root.getAttribute("data-last-checked"))));
  assert.ok(await root.locator(".exercise-score .stale-note").isHidden(), "fresh results marked as older than the code");
  // an edit since the Check: the results are marked as older than the code, after a reload too
  await root.locator(".cm-content").click();
  await page.keyboard.press("Control+End");
  await page.keyboard.type("\n# edited");
  await page.waitForFunction((name) => (localStorage.getItem(`mmlab:exercise:${name}`) || "").includes("# edited"), exercise);
  await page.reload();
  await page.waitForSelector(`[data-exercise="${exercise}"][data-state='idle']`, { timeout: 30000 });
  assert.ok(await root.locator(".exercise-score .stale-note").isVisible(), "results of older code not marked as such");
  assert.match(await root.locator(".exercise-score").textContent(), /last checked/);
  assert.deepEqual(page.problems, []);
  await page.context().close();
}

// The exercise's Check waits for Python to load; the other tests, which hold Python back, run meanwhile.
describe("widget state, links and exports", { concurrency: true }, () => {
  test("an exercise's last Check result survives a reload, shown as last checked", lastCheck);
  test("kept state, links and exports", async (t) => {
    await t.test("changed controls survive a reload and re-run; Reset clears them and the stored entry; show-all is kept", reloadAndReset);
    await t.test("a corrupted or stale stored entry is dropped with a warning; the good values stay and the page works", corrupted);
    await t.test("a link sets the widget's controls over stored ones, on its step; a refused value is shown, the page works", linkOpened);
    await t.test("Copy link writes a link that reproduces the widget's state, through the clipboard or a selected box", copyLink);
    await t.test("the run as CSV matches its payload: time first, a unit per column, a row per time step", csvExport);
    await t.test("the scenario variant of changed controls passes mmlab validate and loads with the changed values", variantExport);
  });
});
