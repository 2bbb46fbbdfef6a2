// The Python worker: loads Pyodide and the mmlab core, then answers run requests.
//
// A classic (not module) worker, because both runtimes ship a classic
// `pyodide.js` that loads its parts with importScripts: the bundled
// Pyodide 0.17.1 and the pinned CDN Pyodide 0.29.x.
//
// Protocol (every message carries the request id it answers):
//   main -> worker  {type: "init", id, runtime, indexURL, coreURL, pymunk}
//                                                        pymunk: null, or {version, wheelURL, prefetch} where the
//                                                        runtime can load it (cdn): see "pymunk" below
//   worker -> main  {type: "progress", stage, during}    while loading (during: "init", or "run" when a run loads
//                                                        a package first)
//                   {type: "ready", id, info}            runtime, Python and NumPy versions, and info.pymunk
//   main -> worker  {type: "run", id, request}           request: JSON text for mmlab.worker.handle_request
//                   {type: "check", id, request}         request: JSON text for mmlab.grading.page.check_request
//                                                        (an exercise's public checks on the editor's code)
//   worker -> main  {type: "run-progress", id, fraction}  while a run computes (fraction in [0, 1])
//                   {type: "result", id, response, elapsedMs}   response: JSON text (to either request)
//   worker -> main  {type: "error", id, error: {kind, message}}  anything that went wrong, as data
// Time limits and cancelling are the main thread's: it terminates the worker.
//
// pymunk (the cdn runtime only; mmlab.worker has the rule for everywhere else).  Its wheel for this
// Pyodide (cp313, pyemscripten_2025_0) comes from the site, built from PyPI's file; cffi, which it
// needs, from the Pyodide CDN.  Both are loaded once: with NumPy at start-up on a page whose baked
// runs were drawn by pymunk (`prefetch`), otherwise before the first run that asks for pymunk
// (mmlab.worker.missing_packages says which).  When either fails, the failure is recorded in Python
// (mmlab.worker.package_unavailable) and every run that asks for pymunk runs with the lab engine and
// says why in its notes: the page keeps working.

/* global importScripts, loadPyodide */
"use strict";

let pyodide = null;

function post(message) {
  self.postMessage(message);
}

function progress(stage) {
  post({ type: "progress", stage });
}

// One line for the page: a Python traceback becomes its last line ("ModuleNotFoundError: ...").
function describe(error) {
  const text = String(error && error.message ? error.message : error);
  if (!text.includes("Traceback")) return text;
  const lines = text.trim().split("\n").map((line) => line.trim()).filter(Boolean);
  const raised = lines.filter((line) => /^[A-Za-z_.]*(Error|Exception|Exit|Interrupt)\b/.test(line));
  return (raised.length ? raised[raised.length - 1] : lines[lines.length - 1]);
}

let indexBase = null; // where the runtime's own packages come from (the CDN for the cdn runtime)
let pymunkSpec = null; // {version, wheelURL, prefetch}, or null where pymunk cannot be had
let pymunkState = null; // null (not tried), or a promise of {ok, version} / {ok: false, reason}

function progressOf(during) {
  return (stage) => post({ type: "progress", stage, during });
}

// loadPackage reports a package it could not get through errorCallback (it does not throw): collect them
async function loadPackages(names) {
  const errors = [];
  try {
    const errorCallback = (text) => errors.push(String(text));
    const messageCallback = () => {};
    // Pyodide 0.17 takes the callbacks as arguments, the modern one in an options object
    const [major, minor] = String(pyodide.version).split(".").map(Number);
    if (major === 0 && minor < 22) await pyodide.loadPackage(names, messageCallback, errorCallback);
    else await pyodide.loadPackage(names, { errorCallback, messageCallback });
  } catch (error) {
    errors.push(describe(error));
  }
  return errors;
}

// Python's verdict on an import: null when it imports, else the error's last line
function importProblem(module) {
  try {
    pyodide.runPython(`import ${module}`);
    return null;
  } catch (error) {
    return describe(error);
  }
}

function pymunkWanted() {
  return ["cffi", pymunkSpec.wheelURL];
}

// loadPackage's messages come as "The following error occurred while loading NAME:" and then the error: by NAME
function errorsByPackage(errors) {
  const found = {};
  let current = "";
  for (const text of errors) {
    const head = /error occurred while loading (\S+?):?\s*$/.exec(text.trim());
    if (head) current = head[1];
    else found[current] = [...(found[current] || []), text.trim()];
  }
  return found;
}

// what went wrong with cffi and the wheel, from loadPackage's messages and the imports
function pymunkVerdict(errors) {
  const pymunk = importProblem("pymunk");
  if (!pymunk) return { ok: true, version: pyodide.runPython("import pymunk\npymunk.version") };
  const byPackage = errorsByPackage(errors);
  const about = (names) => names.filter((name) => byPackage[name]).map((name) => `${name}: ${byPackage[name].join(" ")}`).join("; ");
  const parts = [];
  const cffi = importProblem("cffi");
  if (cffi) parts.push(`cffi did not load from the Pyodide CDN ${indexBase} (${about(["cffi", "pycparser"]) || cffi})`);
  const wheelName = pymunkSpec.wheelURL.split("/").pop();
  const wheelErrors = about(Object.keys(byPackage).filter((name) => name === "pymunk" || wheelName.startsWith(name) || name.includes(wheelName)));
  parts.push(wheelErrors ? `the pymunk wheel did not load from ${pymunkSpec.wheelURL} (${wheelErrors})`
    : `pymunk ${pymunkSpec.version}, whose wheel came from this site, did not import (${pymunk})`);
  return { ok: false, reason: parts.join("; ") };
}

function recordPymunk(verdict) {
  if (!verdict.ok) {
    self.mmlabReason = verdict.reason;
    try {
      pyodide.runPython("from js import mmlabReason\nimport mmlab.worker\nmmlab.worker.package_unavailable('pymunk', mmlabReason)");
    } finally {
      self.mmlabReason = undefined;
    }
  }
  return verdict;
}

/** Load pymunk once (cffi from the CDN, the wheel from the site); resolves with its verdict, never rejects. */
function ensurePymunk(during) {
  if (!pymunkState) {
    pymunkState = (async () => {
      const say = progressOf(during);
      say(`Loading pymunk ${pymunkSpec.version} (cffi from the Pyodide CDN, the pymunk wheel from this site)`);
      const verdict = recordPymunk(pymunkVerdict(await loadPackages(pymunkWanted())));
      say(verdict.ok ? `pymunk ${verdict.version} loaded` : `pymunk could not be loaded (${verdict.reason}); runs that ask for it use the lab engine`);
      return verdict;
    })();
  }
  return pymunkState;
}

async function init({ id, runtime, indexURL, coreURL, pymunk = null }) {
  if (pyodide) {
    post({ type: "error", id, error: { kind: "state", message: "the runtime is already loaded" } });
    return;
  }
  const progressInit = progressOf("init");
  try {
    indexBase = indexURL;
    pymunkSpec = pymunk && pymunk.wheelURL ? pymunk : null;
    progressInit(`Downloading the Python runtime (${runtime === "cdn" ? "Pyodide CDN" : "bundled Pyodide"})`);
    importScripts(indexURL + "pyodide.js");
    progressInit("Starting Python (compiling WebAssembly)");
    pyodide = await loadPyodide({ indexURL });
    // on a page whose baked runs pymunk drew, its packages come in the same load as NumPy's (fetched side by side)
    const prefetch = Boolean(pymunkSpec && pymunkSpec.prefetch);
    progressInit(prefetch ? `Loading NumPy and pymunk ${pymunkSpec.version} (cffi from the Pyodide CDN, the pymunk wheel from this site)`
      : "Loading NumPy");
    const errors = await loadPackages(prefetch ? ["numpy", ...pymunkWanted()] : ["numpy"]);
    const numpy = importProblem("numpy");
    if (numpy) {
      const pymunkToo = prefetch ? pymunkVerdict(errors) : { ok: true };
      throw new Error(`NumPy did not load from ${indexURL} (${numpy})` +
        (pymunkToo.ok ? "" : `; pymunk did not load either: ${pymunkToo.reason}`));
    }
    progressInit("Loading the lab core (mmlab)");
    const reply = await fetch(coreURL);
    if (!reply.ok) throw new Error(`cannot fetch the lab core ${coreURL}: HTTP ${reply.status}`);
    const bytes = new Uint8Array(await reply.arrayBuffer());
    const fs = pyodide.FS || pyodide._module.FS; // 0.17 keeps FS on the module object
    fs.writeFile("/tmp/mmlab.zip", bytes);
    const infoJson = pyodide.runPython([
      "import sys, json",
      "sys.path.insert(0, '/tmp/mmlab.zip')",
      "import mmlab, mmlab.worker",
      "json.dumps(dict(mmlab.worker.runtime_info(), mmlab=mmlab.__version__))",
    ].join("\n"));
    const info = JSON.parse(infoJson);
    info.runtime = runtime;
    info.pyodide = pyodide.version;
    if (prefetch) {
      const verdict = recordPymunk(pymunkVerdict(errors));
      pymunkState = Promise.resolve(verdict);
      if (!verdict.ok) progressInit(`pymunk could not be loaded (${verdict.reason}); runs that ask for it use the lab engine`);
    }
    const verdict = pymunkState ? await pymunkState : null;
    // what a run asking for pymunk gets: its version, "not loaded yet", or why there is none here
    info.pymunk = !pymunkSpec ? { available: false, reason: "this runtime has no pymunk (it needs the cdn runtime)" }
      : !verdict ? { available: null, reason: "loaded before the first run that asks for it" }
      : verdict.ok ? { available: true, version: verdict.version } : { available: false, reason: verdict.reason };
    post({ type: "ready", id, info });
  } catch (error) {
    post({ type: "error", id, error: { kind: "load", message: describe(error) } });
  }
}

// The Python entry of each request type: a function of one JSON text that returns JSON text.
const ENTRIES = {
  run: ["mmlab.worker", "handle_request"],
  check: ["mmlab.grading.page", "check_request"],
};

async function call({ id, type, request }) {
  if (!pyodide) {
    post({ type: "error", id, error: { kind: "state", message: "the runtime is not loaded yet" } });
    return;
  }
  const [module, entry] = ENTRIES[type];
  const started = performance.now();
  try {
    self.mmlabRequest = request;
    if (type === "run" && pymunkSpec) {
      // the first run that asks for pymunk loads it (its time counts toward the run's); others wait for that load
      const missing = JSON.parse(pyodide.runPython("from js import mmlabRequest\nimport mmlab.worker\nmmlab.worker.missing_packages(mmlabRequest)"));
      if (missing.includes("pymunk")) await ensurePymunk("run");
    }
    self.mmlabRequest = request; // again: another request may have used it while this one waited
    // a run reports how far it is (mmlab.sim's kinds that report progress call it, about a hundred times)
    self.mmlabProgress = (fraction) => post({ type: "run-progress", id, fraction: Number(fraction) });
    const args = type === "run" ? "mmlabRequest, mmlabProgress" : "mmlabRequest";
    const response = pyodide.runPython(`from js import mmlabRequest, mmlabProgress\nimport ${module}\n${module}.${entry}(${args})`);
    post({ type: "result", id, response, elapsedMs: performance.now() - started });
  } catch (error) {
    post({ type: "error", id, error: { kind: "python", message: describe(error) } });
  } finally {
    self.mmlabRequest = undefined;
    self.mmlabProgress = undefined;
  }
}

self.onmessage = (event) => {
  const message = event.data || {};
  if (message.type === "init") init(message);
  else if (Object.prototype.hasOwnProperty.call(ENTRIES, message.type)) call(message);
  else post({ type: "error", id: message.id, error: { kind: "protocol", message: `unknown message type ${message.type}` } });
};
