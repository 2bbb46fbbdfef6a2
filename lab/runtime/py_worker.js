// The Python worker: loads Pyodide and the mmlab core, then answers run requests.
//
// A classic (not module) worker, because both runtimes ship a classic
// `pyodide.js` that loads its parts with importScripts: the bundled
// Pyodide 0.17.1 and the pinned CDN Pyodide 0.29.x.
//
// Protocol (every message carries the request id it answers):
//   main -> worker  {type: "init", id, runtime, indexURL, coreURL, pymunk, integrity}
//                                                        pymunk: null, or {version, wheelURL, prefetch} where the
//                                                        runtime can load it (cdn): see "pymunk" below
//                                                        integrity: null, or {file: "sha384-<base64>"} of the CDN
//                                                        core files (cdn): see "integrity" below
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
//
// integrity (the cdn runtime).  The build pins the sha384 of each core file of the CDN's Pyodide (pyodide.js,
// pyodide.asm.js, pyodide.asm.wasm, python_stdlib.zip, pyodide-lock.json) from the npm package of the same
// release (lab/build/build.mjs, CDN_CORE_FILES).  The worker fetches each from the CDN, hashes it
// (crypto.subtle) and refuses the runtime, naming the file, when one differs: a "load" error, after which `auto`
// falls back to the bundled runtime as it does when the CDN fails.  Then Pyodide starts from the checked bytes
// only: pyodide.js and pyodide.asm.js are run from blob: URLs (the loader skips fetching pyodide.asm.js once its
// _createPyodideModule is defined), the lock file is passed as lockFileContents and the standard library as a
// blob: stdLibURL (loadPyodide's options), and the loader's one request for pyodide.asm.wasm is answered from
// memory.  The packages (NumPy, cffi) still come from the CDN: the loader checks each against the sha256 the
// (checked) lock file lists.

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

const HASHES = { sha256: "SHA-256", sha384: "SHA-384", sha512: "SHA-512" };

function base64(buffer) {
  let text = "";
  const bytes = new Uint8Array(buffer);
  for (let i = 0; i < bytes.length; i += 0x8000) text += String.fromCharCode.apply(null, bytes.subarray(i, i + 0x8000));
  return btoa(text);
}

/** `file` from `indexURL`, its bytes checked against `pinned` ("sha384-<base64>"); rejects naming the file when they differ. */
async function fetchChecked(indexURL, file, pinned) {
  const [algorithm, expected] = [pinned.slice(0, pinned.indexOf("-")), pinned.slice(pinned.indexOf("-") + 1)];
  if (!HASHES[algorithm]) throw new Error(`the pin of ${file} is not sha256-, sha384- or sha512-<base64>: ${pinned}`);
  if (!self.crypto || !self.crypto.subtle) {
    throw new Error("this page is not a secure context (https, or http on localhost), so the browser cannot check the " +
      `CDN's files (${file} first) against the hashes the site pins; the CDN runtime is not used unchecked`);
  }
  const url = indexURL + file;
  const reply = await fetch(url);
  if (!reply.ok) throw new Error(`cannot fetch ${url}: HTTP ${reply.status}`);
  const bytes = await reply.arrayBuffer();
  const found = base64(await crypto.subtle.digest(HASHES[algorithm], bytes));
  if (found !== expected) {
    throw new Error(`integrity check failed for ${file}: the copy at ${url} is not the pinned release's (its ${algorithm} is ` +
      `${found}, the site expects ${expected}); the runtime was not started from it`);
  }
  return bytes;
}

/**
 * Fetch and check every core file (side by side), run pyodide.js and pyodide.asm.js from their checked bytes, and
 * return loadPyodide's options that make it use the other checked files.
 */
async function checkedCore(indexURL, integrity) {
  const files = Object.keys(integrity);
  const needed = ["pyodide.js", "pyodide.asm.js", "pyodide.asm.wasm", "python_stdlib.zip", "pyodide-lock.json"];
  const missing = needed.filter((file) => !files.includes(file));
  if (missing.length) throw new Error(`the page pins no hash for ${missing.join(", ")}: rebuild the site`);
  const bytes = Object.fromEntries(await Promise.all(needed.map(async (file) => [file, await fetchChecked(indexURL, file, integrity[file])])));
  const blobURL = (file, type) => URL.createObjectURL(new Blob([bytes[file]], { type }));
  const scripts = [blobURL("pyodide.js", "text/javascript"), blobURL("pyodide.asm.js", "text/javascript")];
  try {
    importScripts(...scripts);
  } finally {
    scripts.forEach((url) => URL.revokeObjectURL(url));
  }
  // the loader's one request for the WebAssembly (it has no option for it) is answered with the checked bytes
  const wasmURL = indexURL + "pyodide.asm.wasm";
  const networkFetch = self.fetch;
  self.fetch = (input, init) => {
    const url = typeof input === "string" ? input : input && input.url;
    if (url !== wasmURL || !bytes["pyodide.asm.wasm"]) return networkFetch.call(self, input, init);
    const body = bytes["pyodide.asm.wasm"];
    bytes["pyodide.asm.wasm"] = null;
    return Promise.resolve(new Response(body, { status: 200, headers: { "Content-Type": "application/wasm" } }));
  };
  const stdLibURL = blobURL("python_stdlib.zip", "application/zip");
  return {
    options: { lockFileContents: new TextDecoder().decode(bytes["pyodide-lock.json"]), packageBaseUrl: indexURL, stdLibURL },
    release: () => {
      URL.revokeObjectURL(stdLibURL);
      self.fetch = networkFetch;
    },
  };
}

async function init({ id, runtime, indexURL, coreURL, pymunk = null, integrity = null }) {
  if (pyodide) {
    post({ type: "error", id, error: { kind: "state", message: "the runtime is already loaded" } });
    return;
  }
  const progressInit = progressOf("init");
  try {
    indexBase = indexURL;
    pymunkSpec = pymunk && pymunk.wheelURL ? pymunk : null;
    progressInit(`Downloading the Python runtime (${runtime === "cdn" ? "Pyodide CDN" : "bundled Pyodide"})` +
      (integrity ? " and checking its files against the hashes the site pins" : ""));
    const core = integrity ? await checkedCore(indexURL, integrity) : null;
    if (!core) importScripts(indexURL + "pyodide.js");
    progressInit("Starting Python (compiling WebAssembly)");
    try {
      pyodide = await loadPyodide({ indexURL, ...(core ? core.options : {}) });
    } finally {
      if (core) core.release();
    }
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
