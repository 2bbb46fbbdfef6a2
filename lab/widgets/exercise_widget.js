// The exercise widget: the statement (rendered by the build), a Python editor holding the
// student's code, and a Check button that runs the exercise's public checks in the page's
// Python worker (mmlab.grading.page.check_request) and lists each check with its points and
// message.  Everything judged is judged in Python; this module only shows it.
//
// The student's work is saved in localStorage under the exercise's name, as {code, version,
// savedAt, check?}: `version` is the starter's version the code grew from; `check` the last Check's
// results (score and each check's line), when it ran, against which exercise version, and a hash of
// the code it judged.  After a reload they are shown as "last checked <time>" until the next Check,
// marked as older than the code when it has been edited since; results of another exercise version
// (its checks may differ) are dropped.  When the starter has
// changed since, the code is kept and a notice says so, with the new starter to look at or
// reset to.  A Check has a time limit, the sum of its checks' limits plus a margin; past it the
// worker is terminated (the editor keeps the code) and the next Check restarts Python.

import { download, escapeHtml, isPlainObject, ownField, pageStorage, readStored } from "../dom.js";
import { CodeEditor } from "../views/code_editor.js";

export const STORAGE_PREFIX = "mmlab:exercise:";
export const CHECK_MARGIN_MS = 3000; // compiling the checks and loading the student's file, on top of the checks' limits
const SAVE_DELAY_MS = 400;
// the longest code saved or read back [characters]: the longest starter has 2,428 (exercises/*/starter.py, wc -m),
// so this is over 80 times that, and a small part of the 5 MB Chromium gives a site's localStorage
export const MAX_SAVED_CODE_CHARS = 200000;
// the longest stored Check result [characters]: a check's output is cut to MAX_SAVED_OUTPUT_CHARS (a failed
// check's message and hint run to a few hundred), and an exercise has at most 12 checks (exercises/*/checks.py)
export const MAX_SAVED_OUTPUT_CHARS = 4000;
const MAX_SAVED_CHECKS = 100;
const MAX_SAVED_CHECK_CHARS = MAX_SAVED_CHECKS * (MAX_SAVED_OUTPUT_CHARS * 2 + 600) + 2 * MAX_SAVED_OUTPUT_CHARS;
const MAX_SAVED_CHARS = MAX_SAVED_CODE_CHARS * 2 + 1000 + MAX_SAVED_CHECK_CHARS; // the stored JSON (code escaped, version, date, check)

function formatPoints(value) {
  return Number.isInteger(value) ? String(value) : String(Number(value.toFixed(2)));
}

function formatSeconds(ms) {
  return String(Number((ms / 1000).toPrecision(3)));
}

/** The time limit of a Check run [ms]: the sum of the checks' limits [s] and a margin. */
export function checkTimeLimitMs(checks, marginMs = CHECK_MARGIN_MS) {
  return Math.round(checks.reduce((sum, c) => sum + c.time_limit, 0) * 1000 + marginMs);
}

/** A check's output split into its message and its hint (the grader appends "\nHint: ..." to failures). */
export function splitHint(output) {
  const at = output.lastIndexOf("\nHint: ");
  return at < 0 ? { message: output, hint: "" } : { message: output.slice(0, at), hint: output.slice(at + 7) };
}

/** A 32-bit FNV-1a hash of `text` (its UTF-16 code units) as 8 hex digits: which code a saved Check judged. */
export function codeHash(text) {
  let hash = 0x811c9dc5;
  for (let i = 0; i < text.length; i++) {
    hash ^= text.charCodeAt(i);
    hash = Math.imul(hash, 0x01000193) >>> 0;
  }
  return hash.toString(16).padStart(8, "0");
}

const isText = (value, max) => typeof value === "string" && value.length <= max;
const isNumber = (value) => typeof value === "number" && Number.isFinite(value);
const isDate = (value) => isText(value, 64) && !Number.isNaN(Date.parse(value));

/**
 * A Check's results as the page shows them (score, max_score, execution_time, output, tests [{name, status,
 * score, max_score, output}], load_error? {message, syntax? {line}}), built afresh from a parsed value; null when
 * the value is not such results.  Outputs longer than MAX_SAVED_OUTPUT_CHARS are refused (the page cuts them
 * before saving).
 */
export function cleanResults(value) {
  if (!isPlainObject(value)) return null;
  const field = (name) => ownField(value, name);
  const tests = field("tests");
  if (!isNumber(field("score")) || !isNumber(field("max_score")) || !isNumber(field("execution_time"))) return null;
  if (!isText(field("output"), MAX_SAVED_OUTPUT_CHARS) || !Array.isArray(tests) || tests.length > MAX_SAVED_CHECKS) return null;
  const clean = { score: field("score"), max_score: field("max_score"), execution_time: field("execution_time"), output: field("output"), tests: [] };
  for (const test of tests) {
    if (!isPlainObject(test)) return null;
    const [name, status, score, maxScore, output] = ["name", "status", "score", "max_score", "output"].map((k) => ownField(test, k));
    if (!isText(name, 500) || (status !== "passed" && status !== "failed") || !isNumber(score) || !isNumber(maxScore)
      || !isText(output, MAX_SAVED_OUTPUT_CHARS)) return null;
    clean.tests.push({ name, status, score, max_score: maxScore, output });
  }
  const loadError = field("load_error");
  if (loadError !== undefined && loadError !== null) {
    if (!isPlainObject(loadError) || !isText(ownField(loadError, "message"), MAX_SAVED_OUTPUT_CHARS)) return null;
    clean.load_error = { message: ownField(loadError, "message") };
    const syntax = ownField(loadError, "syntax");
    if (isPlainObject(syntax) && Number.isInteger(ownField(syntax, "line")) && ownField(syntax, "line") > 0) {
      clean.load_error.syntax = { line: ownField(syntax, "line") };
    }
  }
  return clean;
}

/** A saved Check ({results, checkedAt, codeHash, exerciseVersion}) built afresh, or null when it is not one. */
export function cleanCheck(value) {
  if (!isPlainObject(value)) return null;
  const results = cleanResults(ownField(value, "results"));
  const [checkedAt, hash, exerciseVersion] = ["checkedAt", "codeHash", "exerciseVersion"].map((k) => ownField(value, k));
  if (!results || !isDate(checkedAt) || !isText(hash, 16) || !isText(exerciseVersion, 200)) return null;
  return { results, checkedAt, codeHash: hash, exerciseVersion };
}

/** A Check's results cut to what is saved: each output at most MAX_SAVED_OUTPUT_CHARS characters. */
export function resultsToSave(results) {
  const cut = (text) => (String(text).length > MAX_SAVED_OUTPUT_CHARS ? `${String(text).slice(0, MAX_SAVED_OUTPUT_CHARS - 1)}…` : String(text));
  const saved = { score: results.score, max_score: results.max_score, execution_time: results.execution_time, output: cut(results.output),
    tests: results.tests.slice(0, MAX_SAVED_CHECKS).map((t) => ({ name: cut(t.name).slice(0, 500), status: t.status, score: t.score,
      max_score: t.max_score, output: cut(t.output) })) };
  if (results.load_error) {
    saved.load_error = { message: cut(results.load_error.message) };
    if (results.load_error.syntax) saved.load_error.syntax = { line: results.load_error.syntax.line };
  }
  return saved;
}

/**
 * A saved copy ({code, version, savedAt?, check?}: code a string of at most MAX_SAVED_CODE_CHARS characters, version a
 * non-empty string of at most 200, savedAt an ISO date string, dropped when it is not one; check the last Check,
 * dropped when it is not one) built afresh from a parsed stored value, or null when the value is not one of ours.
 * Only own fields are read.
 */
export function cleanSaved(value) {
  if (!isPlainObject(value)) return null;
  const code = ownField(value, "code");
  const version = ownField(value, "version");
  const savedAt = ownField(value, "savedAt");
  if (typeof code !== "string" || code.length > MAX_SAVED_CODE_CHARS) return null;
  if (typeof version !== "string" || !version || version.length > 200) return null;
  const saved = { code, version };
  if (typeof savedAt === "string" && savedAt.length <= 64 && !Number.isNaN(Date.parse(savedAt))) saved.savedAt = savedAt;
  const check = cleanCheck(ownField(value, "check"));
  if (check) saved.check = check;
  else if (ownField(value, "check") !== undefined) saved.checkDropped = true;
  return saved;
}

/** A saved copy as stored (the text), or null when there is none or it is not one of ours. */
export function parseSaved(text) {
  if (typeof text !== "string" || !text || text.length > MAX_SAVED_CHARS) return null;
  try {
    return cleanSaved(JSON.parse(text));
  } catch (error) {
    return null; // not JSON: not ours
  }
}

/** What a page opening should show, from the saved copy and the current starter. */
export function initialWork(saved, starter, version) {
  if (!saved) return { code: starter, baseVersion: version, starterChanged: false };
  const starterChanged = saved.version !== version && saved.code !== starter;
  return { code: saved.code, baseVersion: starterChanged ? saved.version : version, starterChanged, savedAt: saved.savedAt };
}

export class ExerciseWidget {
  constructor(root, { runtime, storage = pageStorage() }) {
    this.root = root;
    this.runtime = runtime;
    this.storage = storage;
    this.payloadURL = root.dataset.payload;
    this.checking = false;
    this.saveTimer = null;
    this.runs = 0;
  }

  async mount() {
    const reply = await fetch(this.payloadURL);
    if (!reply.ok) throw new Error(`cannot load the exercise ${this.payloadURL}: HTTP ${reply.status}`);
    this.exercise = await reply.json();
    this.storageKey = STORAGE_PREFIX + this.exercise.name;
    this.timeLimitMs = checkTimeLimitMs(this.exercise.checks);
    const saved = this.readSaved();
    const work = initialWork(saved, this.exercise.starter, this.exercise.version);
    this.baseVersion = work.baseVersion;
    this.build(work);
    if (work.starterChanged) this.showStarterChanged(work.savedAt);
    this.restoreCheck(saved, work.code);
    if (this.storageProblem) this.el.saveState.textContent = this.storageProblem;
    this.runtime.addEventListener("state", () => this.showRuntime());
    this.runtime.addEventListener("progress", (event) => {
      if (!this.checking) this.setStatus(`Python: ${event.detail.stage}…`);
    });
    this.showRuntime();
    // an edit not saved yet is saved when the page goes away (only then: another tab may have saved since)
    window.addEventListener("pagehide", () => { if (this.saveTimer) this.saveNow(); });
    document.addEventListener("visibilitychange", () => { if (document.visibilityState === "hidden" && this.saveTimer) this.saveNow(); });
    this.root.mmlabWidget = this; // for the console and the end-to-end tests
    this.root.dataset.state = "idle";
  }

  build(work) {
    const { name, title, checks } = this.exercise;
    const host = this.root.querySelector(".exercise-work");
    host.innerHTML = `
      <div class="exercise-changed" role="alert" hidden>
        <p class="exercise-changed-text"></p>
        <div class="exercise-changed-actions">
          <button type="button" class="show-starter" aria-expanded="false">Show the new starter</button>
          <button type="button" class="reset-new">Reset to the new starter</button>
          <button type="button" class="keep-mine">Keep my code</button>
        </div>
        <pre class="new-starter" hidden><code></code></pre>
      </div>
      <p class="exercise-python"></p>
      <div class="exercise-editor"></div>
      <p class="exercise-keys">Tab indents, Shift-Tab dedents; Esc then Tab leaves the editor. Ctrl-Z undoes, also a reset.
        Your code is saved in this browser as you type.</p>
      <div class="exercise-actions">
        <button type="button" class="check">Check</button>
        <button type="button" class="stop-check" hidden>Stop</button>
        <button type="button" class="reset">Reset to starter</button>
        <button type="button" class="download">Download ${escapeHtml(name)}.py</button>
        <span class="save-state" aria-live="polite"></span>
      </div>
      <p class="exercise-status" role="status" aria-live="polite"></p>
      <div class="exercise-error" role="alert" hidden></div>
      <section class="exercise-results" aria-label="Results of the checks of ${escapeHtml(name)}.py">
        <p class="exercise-score">Not checked yet: ${checks.length} checks, ${formatPoints(checks.reduce((s, c) => s + c.points, 0))} points.</p>
        <ol class="check-list">${checks.map((c) => `
          <li class="check-result" data-status="pending">
            <span class="check-mark">not run</span> <span class="check-name">${escapeHtml(c.name)}</span>
            <span class="check-points">${formatPoints(c.points)} points</span>
          </li>`).join("")}
        </ol>
      </section>`;
    const $ = (selector) => host.querySelector(selector);
    this.el = {
      changed: $(".exercise-changed"), changedText: $(".exercise-changed-text"), newStarter: $(".new-starter"),
      showStarter: $(".show-starter"), check: $(".check"), stop: $(".stop-check"), status: $(".exercise-status"),
      error: $(".exercise-error"), results: $(".exercise-results"), score: $(".exercise-score"), list: $(".check-list"),
      saveState: $(".save-state"), python: $(".exercise-python"),
    };
    this.editor = new CodeEditor($(".exercise-editor"), {
      doc: work.code,
      label: `Python code for the exercise "${title}" (${this.exercise.functions.join(", ")})`,
      onChange: () => this.edited(),
    });
    this.el.check.addEventListener("click", () => this.check());
    this.el.stop.addEventListener("click", () => this.runtime.cancel());
    $(".reset").addEventListener("click", () => this.reset());
    $(".reset-new").addEventListener("click", () => this.reset());
    $(".keep-mine").addEventListener("click", () => this.keepMine());
    $(".download").addEventListener("click", () => this.download());
    this.el.showStarter.addEventListener("click", () => {
      const show = this.el.newStarter.hidden;
      this.el.newStarter.hidden = !show;
      this.el.showStarter.setAttribute("aria-expanded", String(show));
      this.el.showStarter.textContent = show ? "Hide the new starter" : "Show the new starter";
    });
  }

  // --- saved work -------------------------------------------------------------------------

  /** The saved copy, or null; a stored value that is not one (or too long) is removed, and storageProblem says so. */
  readSaved() {
    const { value, problem, dropped } = readStored(this.storage, this.storageKey, cleanSaved, { maxChars: MAX_SAVED_CHARS });
    if (dropped) this.storageProblem = `A saved copy of this exercise could not be used (${dropped}) and was removed; the starter is shown.`;
    else if (problem) this.storageProblem = problem;
    return value;
  }

  /**
   * The last Check saved with the code, shown as "last checked <time>" (marked as older than the code when it has
   * been edited since); one of another exercise version, or not one at all, is dropped with a console warning.
   */
  restoreCheck(saved, code) {
    this.lastCheck = null;
    if (!saved) return;
    let dropped = saved.checkDropped ? "it is not in the form this page saves" : "";
    const check = saved.check;
    if (check) {
      const names = this.exercise.checks.map((c) => c.name);
      if (check.exerciseVersion !== this.exercise.version) dropped = "it was checked against another version of this exercise";
      else if (check.results.tests.length !== names.length || check.results.tests.some((t, i) => t.name !== names[i])) {
        dropped = "its checks are not this exercise's checks";
      } else {
        this.lastCheck = check;
        this.showResults(check.results, null, { checkedAt: check.checkedAt, stale: check.codeHash !== codeHash(code) });
      }
    }
    if (dropped) {
      console.warn(`mmlab: the saved Check result of exercise "${this.exercise.name}" was dropped: ${dropped}`);
      this.saveNow({ quiet: true });
    }
  }

  edited() {
    this.el.saveState.textContent = "unsaved changes…";
    if (this.root.dataset.score !== undefined) this.el.results.classList.add("stale"); // the results shown are of older code
    clearTimeout(this.saveTimer);
    this.saveTimer = setTimeout(() => this.saveNow(), SAVE_DELAY_MS);
  }

  /** Save the editor's code (and the last Check) now, a pending debounced save included; false when the browser refused. */
  saveNow({ quiet = false } = {}) {
    clearTimeout(this.saveTimer);
    this.saveTimer = null;
    const code = this.editor.text;
    if (code.length > MAX_SAVED_CODE_CHARS) {
      this.el.saveState.textContent = `not saved: the code has ${code.length} characters, more than the ${MAX_SAVED_CODE_CHARS} ` +
        "this page keeps in the browser; download your file to keep it";
      this.el.saveState.classList.add("problem");
      return false;
    }
    try {
      if (code === this.exercise.starter && this.baseVersion === this.exercise.version && !this.lastCheck) {
        this.storage.removeItem(this.storageKey); // nothing of the student's to keep
        if (!quiet) this.el.saveState.textContent = "the starter code (nothing to save)";
      } else {
        const savedAt = new Date().toISOString();
        const record = { code, version: this.baseVersion, savedAt };
        if (this.lastCheck) record.check = this.lastCheck;
        this.storage.setItem(this.storageKey, JSON.stringify(record));
        if (!quiet) this.el.saveState.textContent = `saved in this browser at ${new Date(savedAt).toLocaleTimeString()}`;
      }
      this.el.saveState.classList.remove("problem");
      return true;
    } catch (error) {
      this.el.saveState.textContent = `not saved: your browser refused to store it (${error.message}); download your file to keep it`;
      this.el.saveState.classList.add("problem");
      return false;
    }
  }

  showStarterChanged(savedAt) {
    const when = typeof savedAt === "string" && !Number.isNaN(Date.parse(savedAt)) ? ` on ${new Date(savedAt).toLocaleString()}` : "";
    this.el.changedText.textContent = `The starter code of this exercise has changed since your copy was saved${when}. ` +
      "Your code is kept in the editor; compare it with the new starter, or reset to it.";
    this.el.newStarter.querySelector("code").textContent = this.exercise.starter;
    this.el.changed.hidden = false;
    this.root.dataset.starterChanged = "true";
  }

  hideStarterChanged() {
    this.el.changed.hidden = true;
    this.root.dataset.starterChanged = "false";
  }

  keepMine() {
    this.baseVersion = this.exercise.version;
    this.hideStarterChanged();
    this.saveNow();
    this.editor.focus();
  }

  reset() {
    this.baseVersion = this.exercise.version;
    this.editor.setText(this.exercise.starter);
    this.hideStarterChanged();
    this.saveNow();
    this.setStatus("Reset to the starter code. Ctrl-Z in the editor brings your code back.");
    this.editor.focus();
  }

  download() {
    download(new Blob([this.editor.text], { type: "text/x-python" }), `${this.exercise.name}.py`);
  }

  // --- status -----------------------------------------------------------------------------

  setStatus(text) {
    this.el.status.textContent = text;
  }

  setError(text, detail = "") {
    this.el.error.hidden = !text;
    this.el.error.innerHTML = text ? `<p>${escapeHtml(text)}</p>${detail ? `<details><summary>Details</summary><pre>${escapeHtml(detail)}</pre></details>` : ""}` : "";
  }

  /** The editor's header: which Python runs the code here (from the runtime once it has loaded). */
  showPython() {
    const { info, versions = {}, requested } = this.runtime;
    const floor = "the checks accept Python 3.8 syntax, here and in the course's grader";
    if (info) {
      const python = String(info.python).split(".").slice(0, 2).join(".");
      this.el.python.textContent = `Python ${python} (Pyodide ${info.distribution || info.pyodide}) runs your code in this page; ${floor}.`;
    } else if (requested === "bundled" && versions.bundled) {
      this.el.python.textContent = `Pyodide ${versions.bundled} will run your code in this page; ${floor}.`;
    } else {
      this.el.python.textContent = `The Python that runs your code in this page is named once it has loaded; ${floor}.`;
    }
  }

  showRuntime() {
    this.showPython();
    if (this.checking) return;
    const { state, info, error } = this.runtime;
    if (state === "ready") this.setStatus(`Python is ready (Pyodide ${info.distribution || info.pyodide}, Python ${info.python}); Check runs ${this.exercise.checks.length} checks, time limit ${formatSeconds(this.timeLimitMs)} s.`);
    else if (state === "loading") this.setStatus("Python is loading; Check waits for it.");
    else if (state === "failed") this.setStatus(`Python could not be loaded (${error.message}); Check tries again.`);
    else this.setStatus("Python is not running; Check starts it.");
  }

  // --- checks -----------------------------------------------------------------------------

  async check() {
    if (this.checking) return;
    this.checking = true;
    this.saveNow();
    const code = this.editor.text;
    this.root.dataset.state = "checking";
    this.el.check.disabled = true;
    this.el.stop.hidden = false;
    this.setError("");
    this.setStatus(this.runtime.state === "ready" ? `Running the checks (time limit ${formatSeconds(this.timeLimitMs)} s)…`
      : "Loading Python, then running the checks…");
    let outcome = "error";
    try {
      const { response, elapsedMs } = await this.runtime.check(
        { exercise: this.exercise.name, checks_source: this.exercise.checks_source, code }, { timeLimitMs: this.timeLimitMs });
      if (response.ok) {
        this.showResults(response.results, elapsedMs);
        outcome = "checked";
        // kept with the code it judged, and shown after a reload as the last Check
        this.lastCheck = { results: resultsToSave(response.results), checkedAt: new Date().toISOString(), codeHash: codeHash(code),
          exerciseVersion: this.exercise.version };
        this.saveNow();
      } else {
        this.setError(`The checks could not run (${response.error.kind}): ${response.error.message}`, response.error.traceback || "");
        this.setStatus("No result: see the message above.");
      }
    } catch (error) {
      outcome = error.kind === "timeout" || error.kind === "cancelled" ? "stopped" : "error";
      if (error.kind === "timeout") {
        this.setError(`Stopped after ${formatSeconds(this.timeLimitMs)} s: your code did not finish (an endless loop?). ` +
          "Your code is still in the editor; the next Check restarts Python.");
      } else if (error.kind === "cancelled") {
        this.setError("You stopped the check. Your code is still in the editor; the next Check restarts Python.");
      } else if (error.kind === "load") {
        this.setError(`Python could not be loaded, so the checks did not run: ${error.message}`);
      } else {
        this.setError(`The check failed (${error.kind || "error"}): ${error.message}`);
      }
      this.setStatus("No result this time.");
    } finally {
      this.checking = false;
      this.el.check.disabled = false;
      this.el.stop.hidden = true;
      this.runs += 1;
      this.root.dataset.checks = String(this.runs);
      this.root.dataset.state = outcome;
      performance.mark("mmlab:check-done");
    }
  }

  /**
   * Show a Check's results: those of a Check just run (elapsedMs), or the last one saved (checkedAt, the ISO time it
   * ran; stale when the code has been edited since).
   */
  showResults(results, elapsedMs, { checkedAt = null, stale = false } = {}) {
    const refused = results.load_error || null;
    const syntax = refused && refused.syntax;
    this.editor.markLine(syntax && !stale ? syntax.line : null);
    this.root.dataset.errorLine = syntax ? String(syntax.line) : "";
    // a file that does not load is one error for the whole file, said once, above the checks
    if (refused) this.setError(refused.message);
    const passed = results.tests.filter((t) => t.status === "passed").length;
    this.el.results.classList.toggle("stale", stale);
    const when = checkedAt ? new Date(checkedAt) : null;
    const last = when ? ` <span class="last-checked">— last checked ${escapeHtml(when.toLocaleString())}</span>` : "";
    this.el.score.innerHTML = `<strong>${formatPoints(results.score)} / ${formatPoints(results.max_score)} points</strong>, ` +
      `${passed} of ${results.tests.length} checks passed <span class="check-time">(${results.execution_time.toFixed(2)} s in Python)</span>` +
      `${last}<span class="stale-note"> — checked before your last edit</span>`;
    this.el.list.innerHTML = results.tests.map((test) => {
      const ok = test.status === "passed";
      const { message, hint } = ok ? { message: test.output, hint: "" } : splitHint(test.output);
      return `<li class="check-result" data-status="${ok ? "passed" : "failed"}">
          <span class="check-mark">${ok ? "✓ passed" : "✗ failed"}</span> <span class="check-name">${escapeHtml(test.name)}</span>
          <span class="check-points">${formatPoints(test.score)} / ${formatPoints(test.max_score)} points</span>
          <pre class="check-message">${escapeHtml(message)}</pre>${hint ? `<p class="check-hint"><strong>Hint:</strong> ${escapeHtml(hint)}</p>` : ""}
        </li>`;
    }).join("");
    this.root.dataset.score = String(results.score);
    this.root.dataset.maxScore = String(results.max_score);
    this.root.dataset.lastChecked = checkedAt || "";
    if (!checkedAt) this.setStatus(`Checked in ${formatSeconds(elapsedMs)} s: ${results.output}.`);
  }
}
