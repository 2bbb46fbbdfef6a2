// The exercise widget: the statement (rendered by the build), a Python editor holding the
// student's code, and a Check button that runs the exercise's public checks in the page's
// Python worker (mmlab.grading.page.check_request) and lists each check with its points and
// message.  Everything judged is judged in Python; this module only shows it.
//
// The student's work is saved in localStorage under the exercise's name, as {code, version,
// savedAt}: `version` is the starter's version the code grew from.  When the starter has
// changed since, the code is kept and a notice says so, with the new starter to look at or
// reset to.  A Check has a time limit, the sum of its checks' limits plus a margin; past it the
// worker is terminated (the editor keeps the code) and the next Check restarts Python.

import { escapeHtml, isPlainObject, ownField, pageStorage, readStored } from "../dom.js";
import { CodeEditor } from "../views/code_editor.js";

export const STORAGE_PREFIX = "mmlab:exercise:";
export const CHECK_MARGIN_MS = 3000; // compiling the checks and loading the student's file, on top of the checks' limits
const SAVE_DELAY_MS = 400;
// the longest code saved or read back [characters]: the longest starter has 2,428 (exercises/*/starter.py, wc -m),
// so this is over 80 times that, and a small part of the 5 MB Chromium gives a site's localStorage
export const MAX_SAVED_CODE_CHARS = 200000;
const MAX_SAVED_CHARS = MAX_SAVED_CODE_CHARS * 2 + 1000; // the stored JSON (code escaped, version, date)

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

/**
 * A saved copy ({code, version, savedAt?}: code a string of at most MAX_SAVED_CODE_CHARS characters, version a
 * non-empty string of at most 200, savedAt an ISO date string, dropped when it is not one) built afresh from a
 * parsed stored value, or null when the value is not one of ours.  Only own fields are read.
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
    const work = initialWork(this.readSaved(), this.exercise.starter, this.exercise.version);
    this.baseVersion = work.baseVersion;
    this.build(work);
    if (work.starterChanged) this.showStarterChanged(work.savedAt);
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
      <section class="exercise-results" aria-label="Results of the checks">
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

  edited() {
    this.el.saveState.textContent = "unsaved changes…";
    if (this.root.dataset.score !== undefined) this.el.results.classList.add("stale"); // the results shown are of older code
    clearTimeout(this.saveTimer);
    this.saveTimer = setTimeout(() => this.saveNow(), SAVE_DELAY_MS);
  }

  /** Save the editor's code now (a pending debounced save included); false when the browser refused. */
  saveNow() {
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
      if (code === this.exercise.starter && this.baseVersion === this.exercise.version) {
        this.storage.removeItem(this.storageKey); // nothing of the student's to keep
        this.el.saveState.textContent = "the starter code (nothing to save)";
      } else {
        const savedAt = new Date().toISOString();
        this.storage.setItem(this.storageKey, JSON.stringify({ code, version: this.baseVersion, savedAt }));
        this.el.saveState.textContent = `saved in this browser at ${new Date(savedAt).toLocaleTimeString()}`;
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
    const blob = new Blob([this.editor.text], { type: "text/x-python" });
    const url = URL.createObjectURL(blob);
    const link = document.createElement("a");
    link.href = url;
    link.download = `${this.exercise.name}.py`;
    document.body.appendChild(link);
    link.click();
    link.remove();
    setTimeout(() => URL.revokeObjectURL(url), 1000);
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

  showResults(results, elapsedMs) {
    const refused = results.load_error || null;
    const syntax = refused && refused.syntax;
    this.editor.markLine(syntax ? syntax.line : null);
    this.root.dataset.errorLine = syntax ? String(syntax.line) : "";
    // a file that does not load is one error for the whole file, said once, above the checks
    if (refused) this.setError(refused.message);
    const passed = results.tests.filter((t) => t.status === "passed").length;
    this.el.results.classList.remove("stale");
    this.el.score.innerHTML = `<strong>${formatPoints(results.score)} / ${formatPoints(results.max_score)} points</strong>, ` +
      `${passed} of ${results.tests.length} checks passed <span class="check-time">(${results.execution_time.toFixed(2)} s in Python)</span>` +
      "<span class=\"stale-note\"> — checked before your last edit</span>";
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
    this.setStatus(`Checked in ${formatSeconds(elapsedMs)} s: ${results.output}.`);
  }
}
