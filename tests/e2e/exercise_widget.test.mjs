// The exercise widgets in headless Chromium with the bundled runtime: every exercise on the pages
// graded in the page (the reference solution full marks, the starter zero with a message per
// check), an endless loop stopped at the time limit while the page stays responsive, and the
// student's work saved, restored, reset and announced when the starter changed.

import assert from "node:assert/strict";
import { describe, test } from "node:test";

import { editorText, exerciseFile, exerciseWidgets, newPage, runCheck, RUNTIME_TIMEOUT, setEditorText, siteAndBrowser } from "./helpers.mjs";

const shared = siteAndBrowser();
const WIDGETS = exerciseWidgets();
const TRACK = WIDGETS.find((w) => w.exercise === "track_rates");

async function openExercisePage(widget, { ready = true, page = null, python = true } = {}) {
  await shared.start();
  page = page || await newPage(shared.browser, { python });
  await page.goto(`${shared.site.url}${widget.page}?runtime=bundled#${widget.step}`);
  const root = page.locator(`#widget-${widget.id}`);
  await page.waitForSelector(`#widget-${widget.id}[data-state]`, { timeout: 30000 });
  if (ready) await page.waitForSelector("#runtime-status[data-state='ready']", { timeout: RUNTIME_TIMEOUT });
  return { page, root };
}

function exerciseData(root) {
  return root.evaluate((el) => el.mmlabWidget.exercise);
}

async function results(root) {
  return root.locator(".check-result").evaluateAll((items) => items.map((li) => ({
    status: li.dataset.status, name: li.querySelector(".check-name").textContent,
    points: li.querySelector(".check-points").textContent, message: li.querySelector(".check-message")?.textContent || "",
    hint: li.querySelector(".check-hint")?.textContent || "",
  })));
}

function placement() {
  assert.ok(TRACK, `no exercise widget for track_rates in the built pages: ${JSON.stringify(WIDGETS)}`);
  assert.equal(TRACK.page, "base-kinematics.html");
  assert.equal(TRACK.step, "how-the-pose-moves");
}

async function grading() {
  const byPage = new Map();
  for (const w of WIDGETS) byPage.set(w.page, [...(byPage.get(w.page) || []), w]);
  for (const [file, widgets] of byPage) {
    const { page } = await openExercisePage(widgets[0]);
    for (const w of widgets) {
      await page.evaluate((step) => { location.hash = step; }, w.step);
      const root = page.locator(`#widget-${w.id}`);
      const data = await exerciseData(root);
      const where = `${file} #widget-${w.id} (${w.exercise})`;
      // the statement is rendered into the chapter, with its math
      const statement = root.locator(".exercise-statement");
      assert.ok((await statement.textContent()).trim().length > 100, `${where}: no statement`);
      if (exerciseFile(w.exercise, "statement.md").includes("$")) assert.ok(await statement.locator(".katex").count() > 0, `${where}: math not rendered`);
      // a fresh browser shows the starter
      assert.equal(await editorText(root), exerciseFile(w.exercise, "starter.py"), `${where}: the editor does not hold the starter`);
      const total = data.checks.reduce((sum, c) => sum + c.points, 0);

      await setEditorText(root, exerciseFile(w.exercise, "solution.py"));
      const solved = await runCheck(root);
      const solvedList = await results(root);
      assert.equal(solved.state, "checked", `${where}: ${await root.locator(".exercise-error").textContent()}`);
      assert.equal(solved.score, total, `${where}: the solution scored ${solved.score}/${total}: ${JSON.stringify(solvedList)}`);
      assert.equal(solved.maxScore, total);
      assert.equal(solvedList.length, data.checks.length);
      assert.deepEqual(solvedList.map((r) => r.name), data.checks.map((c) => c.name));
      assert.ok(solvedList.every((r) => r.status === "passed"), `${where}: ${JSON.stringify(solvedList)}`);
      assert.match(await root.locator(".exercise-score").textContent(), new RegExp(`${total} / ${total} points`));

      await setEditorText(root, exerciseFile(w.exercise, "starter.py"));
      const starter = await runCheck(root);
      const starterList = await results(root);
      assert.equal(starter.state, "checked", `${where}: ${await root.locator(".exercise-error").textContent()}`);
      assert.equal(starter.score, 0, `${where}: the starter scored ${starter.score}: ${JSON.stringify(starterList)}`);
      assert.equal(starterList.length, data.checks.length, `${where}: one result per check`);
      for (const [i, r] of starterList.entries()) {
        assert.equal(r.status, "failed", `${where}: ${r.name}`);
        assert.match(r.points, new RegExp(`^0 / ${data.checks[i].points} points$`));
        assert.ok(r.message.trim().length > 10, `${where}: ${r.name}: no message (${JSON.stringify(r.message)})`);
        assert.doesNotMatch(r.message, /Traceback|check could not judge/, `${where}: ${r.name}: ${r.message}`);
      }
      assert.ok(await root.locator(".exercise-error").isHidden(), `${where}: an error is shown`);
    }
    assert.deepEqual(page.problems, [], `${file}: console problems`);
    await page.context().close();
  }
}

async function endlessLoop() {
  const { page, root } = await openExercisePage(TRACK);
  const data = await exerciseData(root);
  const limitMs = await root.evaluate((el) => el.mmlabWidget.timeLimitMs);
  assert.equal(limitMs, data.checks.reduce((sum, c) => sum + c.time_limit, 0) * 1000 + 3000);
  const loop = `${exerciseFile(TRACK.exercise, "solution.py")}\n\ndef ${data.functions[0]}(*args, **kwargs):\n    while True:\n        pass\n`;
  await setEditorText(root, loop);
  const started = Date.now();
  const outcome = runCheck(root, { timeout: limitMs + 30000 });
  await page.waitForSelector(`#widget-${TRACK.id}[data-state='checking']`);
  await page.waitForTimeout(1500);
  // Python is busy in its worker; the page is not
  assert.equal(await root.getAttribute("data-state"), "checking");
  assert.ok(await root.locator("button.check").isDisabled());
  assert.ok(await root.locator("button.stop-check").isVisible());
  const frame = await page.evaluate(() => new Promise((resolve) => {
    const t0 = performance.now();
    requestAnimationFrame(() => requestAnimationFrame(() => resolve(performance.now() - t0)));
  }));
  assert.ok(frame < 500, `two animation frames took ${frame} ms while the check ran`);
  await page.locator(".show-all").check();
  assert.ok(await page.locator("section.step:visible").count() > 3, "the step list did not respond to a click");
  await page.mouse.move(600, 500);
  await page.mouse.wheel(0, 1500);
  await page.waitForFunction(() => window.scrollY > 0, null, { timeout: 5000 });
  assert.ok(Date.now() - started < limitMs - 1000, "the responsiveness checks took too long to mean anything");

  const result = await outcome;
  const elapsed = Date.now() - started;
  assert.equal(result.state, "stopped");
  assert.ok(elapsed >= limitMs - 200, `stopped after ${elapsed} ms, before the ${limitMs} ms limit`);
  assert.ok(elapsed < limitMs + 5000, `stopped after ${elapsed} ms, long past the ${limitMs} ms limit`);
  const seconds = limitMs / 1000;
  assert.match(await root.locator(".exercise-error").textContent(),
    new RegExp(`Stopped after ${seconds} s: your code did not finish \\(an endless loop\\?\\)`));
  assert.equal(await editorText(root), loop, "the editor lost the code");
  assert.match(await page.locator("#runtime-status").textContent(), /stopped; it reloads on the next run/);

  // the next Check restarts Python and grades the corrected code
  await setEditorText(root, exerciseFile(TRACK.exercise, "solution.py"));
  const again = await runCheck(root, { timeout: RUNTIME_TIMEOUT });
  assert.equal(again.state, "checked", await root.locator(".exercise-error").textContent());
  assert.equal(again.score, again.maxScore);
  assert.ok(await root.locator(".exercise-error").isHidden());
  assert.equal(await page.locator("#runtime-status").getAttribute("data-state"), "ready");
  assert.deepEqual(page.problems, []);
  await page.context().close();
}

async function savedWork() {
  // no Check here: Python is held back (its page reloads five times)
  const { page, root } = await openExercisePage(TRACK, { ready: false, python: false });
  const data = await exerciseData(root);
  const key = `mmlab:exercise:${TRACK.exercise}`;
  const stored = () => page.evaluate((k) => localStorage.getItem(k), key);
  const starter = exerciseFile(TRACK.exercise, "starter.py");
  assert.equal(await stored(), null);

  // type at the end of the file with the keyboard
  await root.locator(".cm-content").click();
  await page.keyboard.press("Control+End");
  await page.keyboard.press("Enter");
  await page.keyboard.type("# my note: v is the mean track speed");
  const typed = await editorText(root);
  assert.ok(typed.startsWith(starter.trimEnd()) && typed.includes("# my note: v is the mean track speed"), typed);
  await page.waitForFunction((k) => (localStorage.getItem(k) || "").includes("my note"), key, { timeout: 5000 });
  const record = JSON.parse(await stored());
  assert.equal(record.code, typed);
  assert.equal(record.version, data.version);
  assert.ok(!Number.isNaN(Date.parse(record.savedAt)), record.savedAt);
  assert.match(await root.locator(".save-state").textContent(), /saved in this browser/);

  await page.reload();
  await page.waitForSelector(`#widget-${TRACK.id}[data-state='idle']`);
  assert.equal(await editorText(root), typed, "the saved code did not come back after a reload");
  assert.ok(await root.locator(".exercise-changed").isHidden());

  // Reset restores the starter (and Ctrl-Z in the editor undoes it)
  await root.locator("button.reset").click();
  assert.equal(await editorText(root), starter);
  assert.equal(await stored(), null, "an unchanged starter is not kept as saved work");
  await page.keyboard.press("Control+z");
  assert.equal(await editorText(root), typed, "Ctrl-Z did not undo the reset");
  await root.locator("button.reset").click();
  await page.reload();
  await page.waitForSelector(`#widget-${TRACK.id}[data-state='idle']`);
  assert.equal(await editorText(root), starter);

  // a copy saved from an older starter: kept, and announced
  const mine = "def body_velocity(rate_right, rate_left, wheel_radius, track_width):\n    return [0.0, 0.0]\n";
  const old = { code: mine, version: "0123456789ab", savedAt: "2024-03-01T10:00:00.000Z" };
  await page.evaluate(([k, v]) => localStorage.setItem(k, v), [key, JSON.stringify(old)]);
  await page.reload();
  await page.waitForSelector(`#widget-${TRACK.id}[data-state='idle']`);
  const notice = root.locator(".exercise-changed");
  assert.ok(await notice.isVisible(), "no notice of the changed starter");
  assert.match(await notice.textContent(), /The starter code of this exercise has changed since your copy was saved/);
  assert.equal(await root.getAttribute("data-starter-changed"), "true");
  assert.equal(await editorText(root), mine, "the student's code was not kept");
  assert.ok(await notice.locator(".new-starter").isHidden());
  await notice.locator("button.show-starter").click();
  assert.equal(await notice.locator(".new-starter").textContent(), starter);
  // keeping it records the new starter's version: no notice after the next reload
  await notice.locator("button.keep-mine").click();
  assert.ok(await notice.isHidden());
  assert.equal(JSON.parse(await stored()).version, data.version);
  await page.reload();
  await page.waitForSelector(`#widget-${TRACK.id}[data-state='idle']`);
  assert.ok(await notice.isHidden());
  assert.equal(await editorText(root), mine);
  // or reset to the new starter from the notice
  await page.evaluate(([k, v]) => localStorage.setItem(k, v), [key, JSON.stringify(old)]);
  await page.reload();
  await page.waitForSelector(`#widget-${TRACK.id}[data-state='idle']`);
  await notice.locator("button.reset-new").click();
  assert.equal(await editorText(root), starter);
  assert.ok(await notice.isHidden());
  assert.equal(await stored(), null);

  // Download: the editor's text as <exercise>.py
  await setEditorText(root, mine);
  const [download] = await Promise.all([page.waitForEvent("download"), root.locator("button.download").click()]);
  assert.equal(download.suggestedFilename(), `${TRACK.exercise}.py`);
  const chunks = [];
  for await (const chunk of await download.createReadStream()) chunks.push(chunk);
  assert.equal(Buffer.concat(chunks).toString("utf8"), mine);
  assert.deepEqual(page.problems, []);
  await page.context().close();
}

async function keyboard() {
  const { page, root } = await openExercisePage(TRACK, { ready: false, python: false });
  assert.ok(await root.locator(".cm-gutters .cm-lineNumbers").count() === 1, "no line numbers");
  // Python highlighting: the keywords are styled differently from the names
  const colours = await root.locator(".cm-line").first().evaluate(() => {
    const spans = [...document.querySelectorAll(".exercise-editor .cm-line span")];
    return new Set(spans.map((s) => getComputedStyle(s).color)).size;
  });
  assert.ok(colours >= 2, `the code is not highlighted (${colours} colours)`);
  await root.locator("button.check").focus();
  await page.keyboard.press("Shift+Tab");
  assert.ok(await page.evaluate(() => document.activeElement.classList.contains("cm-content")), "Shift-Tab from Check does not reach the editor");
  const editor = root.locator(".cm-editor");
  await page.waitForSelector(`#widget-${TRACK.id} .cm-editor.cm-focused`, { timeout: 2000 });
  assert.equal(await editor.evaluate((el) => getComputedStyle(el).outlineStyle), "solid", "the focused editor shows no outline");
  await page.keyboard.press("Control+Home");
  await page.keyboard.press("Tab");
  await page.keyboard.type("x");
  assert.ok((await editorText(root)).startsWith("    x"), "Tab did not indent");
  await page.keyboard.press("Escape");
  await page.keyboard.press("Tab");
  assert.ok(await page.evaluate(() => document.activeElement.matches("button.check")), "Esc then Tab did not leave the editor");
  assert.deepEqual(page.problems, []);
  await page.context().close();
}

async function errorsShown() {
  // no runtime: the widget says so, and so does a Check
  await shared.start();
  let page = await newPage(shared.browser);
  await page.context().route("**/pyodide/0.17.1/pyodide.asm.wasm", (route) => route.abort());
  let { root } = await openExercisePage(TRACK, { ready: false, page });
  await page.waitForSelector("#runtime-status[data-state='failed']", { timeout: RUNTIME_TIMEOUT });
  assert.match(await root.locator(".exercise-status").textContent(), /Python could not be loaded/);
  const failed = await runCheck(root, { timeout: RUNTIME_TIMEOUT });
  assert.equal(failed.state, "error");
  assert.match(await root.locator(".exercise-error").textContent(), /Python could not be loaded, so the checks did not run: no Python runtime could be loaded/);
  await page.context().close();
  // checks that cannot run (here: a checks file that is not Python) come back from Python as an error, shown
  page = await newPage(shared.browser);
  await page.context().route("**/data/exercise--track_rates.json*", async (route) => {
    const data = await (await route.fetch()).json();
    await route.fulfill({ json: { ...data, checks_source: "def broken(:\n" } });
  });
  ({ root } = await openExercisePage(TRACK, { page }));
  const refused = await runCheck(root);
  assert.equal(refused.state, "error");
  assert.match(await root.locator(".exercise-error").textContent(), /The checks could not run \(exercise\): exercises\/track_rates\/checks\.py: SyntaxError/);
  assert.deepEqual(page.problems, []);
  await page.context().close();
}

async function syntaxOnce() {
  // a correct solution but for a match statement (Python 3.10): the page's Python 3.8 refuses it, once, and marks its line
  const { page, root } = await openExercisePage(TRACK);
  const header = await root.locator(".exercise-python").textContent();
  const info = await page.evaluate(() => window.mmlabRuntime.info);
  assert.match(header, new RegExp(`^Python ${info.python.split(".").slice(0, 2).join("\\.")} \\(Pyodide ${info.distribution.replace(/\./g, "\\.")}\\) runs your code in this page`));
  assert.match(header, /^Python 3\.8 \(Pyodide 0\.17\.1\) runs your code in this page/);
  const solution = exerciseFile(TRACK.exercise, "solution.py");
  const source = solution.replace("    theta = pose[2]\n", "    match pose:\n        case [_, _, theta]:\n            pass\n");
  const line = source.split("\n").findIndex((l) => l.includes("match pose:")) + 1;
  await setEditorText(root, source);
  const outcome = await runCheck(root);
  assert.equal(outcome.state, "checked");
  assert.equal(outcome.score, 0);
  const message = `your file has a syntax error at line ${line}, column 5: a match statement needs Python 3.10`;
  const shown = await root.locator(".exercise-work").textContent();
  assert.equal(shown.split(message).length - 1, 1, `the syntax error is not shown once: ${shown}`);
  assert.match(await root.locator(".exercise-error").textContent(), new RegExp(message.replace(/[().]/g, "\\$&")));
  assert.equal(await root.getAttribute("data-error-line"), String(line));
  const marked = root.locator(".cm-line.cm-error-line");
  assert.equal(await marked.count(), 1);
  assert.equal(await marked.textContent(), "    match pose:");
  assert.equal(await root.locator(".cm-gutterElement.cm-error-gutter").textContent(), String(line));
  // an edit clears the mark
  await root.locator(".cm-content").click();
  await page.keyboard.type(" ");
  assert.equal(await root.locator(".cm-error-line").count(), 0);
  assert.deepEqual(page.problems, []);
  await page.context().close();
}

// The endless loop waits out its time limit (half a minute); the other tests run meanwhile.
describe("exercise widgets", { concurrency: true }, () => {
  test("an endless loop is stopped at the time limit; the page stays responsive and the editor keeps the code", endlessLoop);
  test("grading, saved work and the keyboard", async (t) => {
    await t.test("the pages hold an exercise widget for track_rates, in the step on how the pose moves", placement);
    await t.test("every exercise on the pages: the solution scores full marks and the starter zero, in the page", grading);
    await t.test("work is saved as it is typed, survives a reload, resets to the starter, and a changed starter is announced", savedWork);
    await t.test("the editor works from the keyboard: Python highlighting, a visible focus, Tab indents, Esc then Tab leaves", keyboard);
    await t.test("a runtime that does not load, and checks that cannot run, are shown as errors", errorsShown);
    await t.test("syntax the page's Python 3.8 cannot parse is reported once, its line marked; the header names the Python", syntaxOnce);
  });
});
