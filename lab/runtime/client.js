// The page's handle on the Python worker: picks the runtime, loads it, runs requests.
//
// Runtimes (README.md, "In-browser runtime"):
//   cdn      the pinned modern Pyodide from its official CDN
//   bundled  the offline Pyodide 0.17.1 served with the site
//   auto     cdn when its CDN answers within `probeTimeoutMs`, else bundled;
//            a cdn runtime that then fails to load also falls back to bundled.
// The build sets the default; `?runtime=auto|cdn|bundled` in the URL overrides it.
//
// Every run has a time limit (an exercise check's is the sum of its checks' limits);
// a run over it, or a cancel, terminates the worker (Python cannot be interrupted
// otherwise without cross-origin isolation), and the runtime restarts on the next run.
//
// pymunk ({version, wheelURL, prefetch}, from the build's page config: the option, else the page's
// #mmlab-config) goes to the cdn runtime only; the worker loads it (py_worker.js), and where it cannot,
// mmlab.worker runs the lab engine instead and says so in the run's notes.  A run that loads it first
// reports "progress" while it does, then the state returns to "ready".
//
// cdnIntegrity ({file: "sha384-<base64>"} of the CDN's core files, pinned by the build: the option, else the page's
// #mmlab-config) goes to the cdn runtime's worker, which checks every core file against it before it starts Python
// (py_worker.js, "integrity"); a file that differs is a load failure naming the file, so `auto` falls back to bundled.
//
// Events (EventTarget): "progress" {detail: {stage, during}}, "state" {detail: {state, info, error}}.

export const RUNTIMES = ["auto", "cdn", "bundled"];

export class RuntimeError extends Error {
  constructor(kind, message) {
    super(message);
    this.kind = kind;
  }
}

export function chooseRuntime(buildDefault, search) {
  const asked = new URLSearchParams(search).get("runtime");
  if (asked === null) return { runtime: buildDefault, notice: null };
  if (RUNTIMES.includes(asked)) return { runtime: asked, notice: null };
  return {
    runtime: buildDefault,
    notice: `Unknown runtime "${asked}" in the URL; allowed: ${RUNTIMES.join(", ")}. Using "${buildDefault}".`,
  };
}

function pageConfig() {
  const element = typeof document !== "undefined" && document.getElementById("mmlab-config");
  try {
    return element ? JSON.parse(element.textContent) : {};
  } catch (error) {
    return {};
  }
}

export class PythonRuntime extends EventTarget {
  constructor({ runtime, cdnURL, bundledURL, coreURL, workerURL, versions = {}, runTimeLimitMs = 20000, probeTimeoutMs = 3000,
    loadTimeLimitMs = 120000, pymunk = pageConfig().pymunk || null, cdnIntegrity = pageConfig().cdnIntegrity || null }) {
    super();
    this.cdnIntegrity = cdnIntegrity;
    this.pymunk = pymunk; // {version, wheelURL, prefetch} where the build shipped the wheel (cdn and auto sites)
    this.loadedDuringRun = false;
    this.versions = versions; // {bundled, cdn}: the distribution versions the build pinned
    this.requested = runtime;
    this.urls = { cdn: cdnURL, bundled: bundledURL, core: coreURL, worker: workerURL };
    this.runTimeLimitMs = runTimeLimitMs;
    this.probeTimeoutMs = probeTimeoutMs;
    this.loadTimeLimitMs = loadTimeLimitMs; // a runtime that has not loaded by then is given up (auto: the next one is tried)
    this.state = "idle"; // idle | loading | ready | failed
    this.info = null;
    this.error = null;
    this.worker = null;
    this.nextId = 1;
    this.pending = new Map();
    this.loading = null;
  }

  setState(state, extra = {}) {
    this.state = state;
    Object.assign(this, extra);
    this.dispatchEvent(new CustomEvent("state", { detail: { state, info: this.info, error: this.error } }));
  }

  progress(stage, during = "init") {
    this.dispatchEvent(new CustomEvent("progress", { detail: { stage, during } }));
  }

  /** Load the runtime (once); resolves with its info, rejects with a RuntimeError. */
  start() {
    if (this.state === "ready") return Promise.resolve(this.info);
    if (!this.loading) {
      this.loading = this.load().finally(() => { this.loading = null; });
    }
    return this.loading;
  }

  async load() {
    this.setState("loading", { error: null });
    const failures = [];
    for (const runtime of await this.candidates()) {
      try {
        const info = await this.boot(runtime);
        info.distribution = this.versions[runtime];
        this.setState("ready", { info });
        return info;
      } catch (error) {
        failures.push(`${runtime}: ${error.message}`);
        if (runtime === "cdn" && this.requested === "auto") {
          this.progress(`The CDN runtime did not load (${error.message}); falling back to the bundled runtime`);
        }
      }
    }
    const error = new RuntimeError("load", `no Python runtime could be loaded (${failures.join("; ")})`);
    this.setState("failed", { error });
    throw error;
  }

  async candidates() {
    if (this.requested === "cdn") return ["cdn"];
    if (this.requested === "bundled") return ["bundled"];
    this.progress("Checking whether the Pyodide CDN is reachable");
    return (await this.cdnReachable()) ? ["cdn", "bundled"] : ["bundled"];
  }

  async cdnReachable() {
    const controller = new AbortController();
    const timer = setTimeout(() => controller.abort(), this.probeTimeoutMs);
    try {
      const reply = await fetch(this.urls.cdn + "pyodide.js", { method: "HEAD", cache: "no-store", signal: controller.signal });
      return reply.ok;
    } catch (error) {
      return false;
    } finally {
      clearTimeout(timer);
    }
  }

  boot(runtime) {
    this.terminate();
    const worker = new Worker(this.urls.worker);
    this.worker = worker;
    worker.onmessage = (event) => this.receive(event.data);
    worker.onerror = (event) => {
      event.preventDefault();
      this.failAll(new RuntimeError("worker", event.message || "the worker failed"));
    };
    const indexURL = new URL(runtime === "cdn" ? this.urls.cdn : this.urls.bundled, document.baseURI).href;
    const coreURL = new URL(this.urls.core, document.baseURI).href;
    const pymunk = runtime === "cdn" && this.pymunk && this.pymunk.wheelURL
      ? { ...this.pymunk, wheelURL: new URL(this.pymunk.wheelURL, document.baseURI).href } : null;
    const integrity = runtime === "cdn" ? this.cdnIntegrity : null;
    return this.send({ type: "init", runtime, indexURL, coreURL, pymunk, integrity }, this.loadTimeLimitMs, "loading");
  }

  receive(message) {
    if (message.type === "progress") {
      if (message.during === "run") this.loadedDuringRun = true;
      this.progress(message.stage, message.during);
      return;
    }
    if (this.loadedDuringRun && (message.type === "result" || message.type === "error") && this.state === "ready") {
      this.loadedDuringRun = false;
      this.setState("ready", { info: this.info }); // the status line showed the run's loading; it is ready again
    }
    const waiting = this.pending.get(message.id);
    if (!waiting) return;
    if (message.type === "run-progress") {
      if (waiting.onProgress) waiting.onProgress(message.fraction);
      return;
    }
    this.pending.delete(message.id);
    clearTimeout(waiting.timer);
    if (message.type === "error") waiting.reject(new RuntimeError(message.error.kind, message.error.message));
    else if (message.type === "ready") waiting.resolve(message.info);
    else waiting.resolve({ response: JSON.parse(message.response), elapsedMs: message.elapsedMs });
  }

  send(message, timeLimitMs, what = "run", onProgress = null) {
    const id = this.nextId++;
    return new Promise((resolve, reject) => {
      const waiting = { resolve, reject, timer: null, onProgress };
      waiting.timer = setTimeout(() => {
        this.pending.delete(id);
        // the worker is stopped, and with it whatever else waited in its queue
        this.terminate(new RuntimeError("stopped", "the Python runtime was restarted: another run went over its time limit"));
        if (what === "run") this.setState("idle", { info: null });
        reject(new RuntimeError("timeout", `went over the ${Number((timeLimitMs / 1000).toPrecision(3))} s time limit` +
          (what === "run" ? "" : " for loading")));
      }, timeLimitMs);
      this.pending.set(id, waiting);
      this.worker.postMessage({ ...message, id });
    });
  }

  /**
   * Run a request (see mmlab.worker.handle_request) within the time limit.
   * Resolves with {response, elapsedMs}; rejects with RuntimeError (kind: load, timeout, cancelled, python...).
   * `onProgress(fraction)` is called as the run reports how far it is (the kinds whose runs can take seconds).
   */
  async run(request, { onProgress = null } = {}) {
    await this.start();
    return this.send({ type: "run", request: JSON.stringify(request) }, this.runTimeLimitMs, "run", onProgress);
  }

  /**
   * Run an exercise's public checks (see mmlab.grading.page.check_request: {exercise, checks_source,
   * code}) within `timeLimitMs` (the runtime's loading does not count); resolves and rejects as run().
   */
  async check(request, { timeLimitMs }) {
    await this.start();
    return this.send({ type: "check", request: JSON.stringify(request) }, timeLimitMs);
  }

  /** Stop whatever runs now; the runtime reloads on the next run. */
  cancel() {
    const wasBusy = this.pending.size > 0;
    this.failAll(new RuntimeError("cancelled", "cancelled"));
    this.terminate();
    if (this.state === "ready") this.setState("idle", { info: null });
    return wasBusy;
  }

  failAll(error) {
    for (const waiting of this.pending.values()) {
      clearTimeout(waiting.timer);
      waiting.reject(error);
    }
    this.pending.clear();
  }

  /** Stop the worker; requests still waiting for it are rejected with `error`. */
  terminate(error = new RuntimeError("stopped", "the Python runtime was stopped")) {
    if (this.worker) {
      this.worker.terminate();
      this.worker = null;
    }
    this.failAll(error);
  }
}
