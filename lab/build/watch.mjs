// npm start's dev loop (lab issue 15, the instructor loop): build, serve, watch the course's folders and rebuild on
// every change, telling the open pages (lab/chapter/live_reload.js, through the dev server's event stream).
//
// - Watching: node's fs.watch, recursive (Linux has it from Node 20), on pages/, scenarios/, exercises/, static/, the
//   lab's browser files (lab/, without the builder in lab/build/) and py_core/mmlab.  Editors' scratch files,
//   __pycache__ and compiled files (Python writes them during every bake) are ignored.
// - Debounced: a build starts DEBOUNCE_MS after the last change, so an editor's several writes, or a save of several
//   files, make one build.  One build at a time: changes during a build queue exactly one more, which starts when it
//   ends.
// - Each build runs build.mjs's build() in a worker thread (a fresh one per build), so the server goes on answering
//   while CPython bakes; the build stages its site and swaps it in only when it succeeds (lab/build/build.mjs), and
//   reuses what its cache holds (lab/build/cache.mjs), so a one-field scenario edit recomputes one bake.
// - After each build the dev server's LiveEvents (lab/build/serve.mjs) says how it went: the open pages reload after a
//   good build, and show a failed build's message in a banner over the last good content.

import fs from "node:fs";
import path from "node:path";
import { fileURLToPath } from "node:url";
import { isMainThread, parentPort, Worker, workerData } from "node:worker_threads";

import { statsText } from "./cache.mjs";

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), "..", "..");
export const DEBOUNCE_MS = 150;

/** The folders npm start watches, for a build of `options` (its --pages, --scenarios, --exercises). */
export function watchedFolders({ pages = "pages", scenarios = "scenarios", exercises = "exercises" } = {}) {
  return [pages, scenarios, exercises, "static", "lab", path.join("py_core", "mmlab")].map((d) => path.resolve(ROOT, d));
}

const BUILDER = path.join(ROOT, "lab", "build") + path.sep;

/** Whether a changed file (absolute path) is one a build reads: not an editor's scratch file, cache or the builder. */
export function mattersToBuild(file) {
  const name = path.basename(file);
  if (file.startsWith(BUILDER)) return false;
  if (file.split(path.sep).includes("__pycache__") || /\.py[co]$/.test(name)) return false;
  if (/^\.|~$|^#.*#$|\.sw[a-p]$|\.tmp$|^4913$/.test(name)) return false; // hidden, backups, vim/emacs scratch files
  return true;
}

/** Watch `folders`; `onChange(files)` with the absolute paths changed since the last call. Returns {close()}. */
export function watchFolders(folders, onChange) {
  const watchers = [];
  for (const folder of folders) {
    if (!fs.existsSync(folder)) continue;
    const watcher = fs.watch(folder, { recursive: true }, (event, name) => {
      const file = name ? path.join(folder, name.toString()) : folder;
      if (mattersToBuild(file)) onChange([file]);
    });
    watcher.on("error", (error) => console.error(`watch: ${folder}: ${error.message}`));
    watchers.push(watcher);
  }
  return { close: () => watchers.forEach((w) => w.close()) };
}

/**
 * One build (build.mjs's build(argv)) in a fresh worker thread: resolves to {ok, ms, stats, coreChanged} or
 * {ok: false, ms, error: {message, details}}.
 */
export function buildInWorker(argv) {
  const started = Date.now();
  return new Promise((resolve) => {
    const worker = new Worker(fileURLToPath(import.meta.url), { workerData: { mmlabBuild: argv } });
    let answered = false;
    worker.once("message", (message) => {
      answered = true;
      resolve({ ...message, ms: Date.now() - started });
    });
    worker.once("error", (error) => {
      answered = true;
      resolve({ ok: false, ms: Date.now() - started, error: { message: error.message, details: [] } });
    });
    worker.once("exit", (code) => {
      if (!answered) resolve({ ok: false, ms: Date.now() - started, error: { message: `the build stopped (exit ${code})`, details: [] } });
    });
  });
}

if (!isMainThread && workerData && workerData.mmlabBuild) {
  const { build } = await import("./build.mjs");
  try {
    const result = build(workerData.mmlabBuild);
    parentPort.postMessage({ ok: true, stats: result.cache, coreChanged: result.coreChanged });
  } catch (error) {
    parentPort.postMessage({ ok: false, error: { message: error.message, details: error.details || [] } });
  }
}

/**
 * Rebuild on change: `schedule(files)` after a change; builds run one at a time, DEBOUNCE_MS after the last change;
 * `onResult(result, files)` after each.  `run(argv)` is the build (buildInWorker).
 */
export class Rebuilder {
  constructor({ argv, run = buildInWorker, onStart = () => {}, onResult = () => {}, debounceMs = DEBOUNCE_MS }) {
    Object.assign(this, { argv, run, onStart, onResult, debounceMs });
    this.pending = new Set();
    this.timer = null;
    this.running = null;
  }

  schedule(files) {
    for (const f of files) this.pending.add(f);
    if (this.running) return; // started again when the running build ends
    clearTimeout(this.timer);
    this.timer = setTimeout(() => this.start(), this.debounceMs);
  }

  start() {
    this.timer = null;
    if (this.running || !this.pending.size) return;
    const files = [...this.pending];
    this.pending.clear();
    this.onStart(files);
    this.running = this.run(this.argv).then((result) => {
      this.running = null;
      this.onResult(result, files);
      if (this.pending.size) this.timer = setTimeout(() => this.start(), this.debounceMs);
      return result;
    });
  }

  /** Resolves when no build runs or waits (for tests and shutdown). */
  async idle() {
    while (this.running || this.timer) {
      await (this.running || new Promise((r) => setTimeout(r, this.debounceMs)));
    }
  }

  close() {
    clearTimeout(this.timer);
    this.timer = null;
    this.pending.clear();
  }
}

const relative = (file) => path.relative(ROOT, file) || file;

/** "scenarios/base_circle.yaml" or "scenarios/a.yaml and 2 more": what changed, for the log. */
export function changedText(files) {
  const names = [...new Set(files.map(relative))].sort();
  return names.length > 1 ? `${names[0]} and ${names.length - 1} more` : names[0] || "nothing";
}

/** The log line of a finished build. */
export function resultText(result) {
  const seconds = (result.ms / 1000).toFixed(1);
  if (!result.ok) return `build failed after ${seconds} s: ${[result.error.message, ...result.error.details].join("\n  ")}`;
  const core = result.coreChanged ? "; py_core changed, so every bake was redone" : "";
  return `rebuilt in ${seconds} s (computed under CPython: ${statsText(result.stats || {}) || "nothing"}; the rest from the cache${core})`;
}

/**
 * Serve `out` with live events and rebuild it on every change of the watched folders.  `buildArgs` are build.mjs's
 * options (the site is `out`); `server`/`live` the dev server and its LiveEvents (lab/build/serve.mjs).  Returns
 * {rebuilder, close()}.
 */
export function watchAndRebuild({ buildArgs, folders, live, log = (text) => console.log(text) }) {
  const rebuilder = new Rebuilder({
    argv: buildArgs,
    onStart: (files) => {
      log(`\nchanged: ${changedText(files)}; rebuilding`);
      live.update({ building: true });
    },
    onResult: (result) => {
      log(resultText(result));
      if (result.ok) live.update({ building: false, ok: true, error: null, build: live.newBuildId() });
      else {
        log("  the last good site is still served; the open pages show this error until a build succeeds");
        live.update({ building: false, ok: false, error: result.error });
      }
    },
  });
  const watcher = watchFolders(folders, (files) => rebuilder.schedule(files));
  return {
    rebuilder,
    close: async () => {
      watcher.close();
      rebuilder.close();
      await rebuilder.idle();
    },
  };
}
