// The Python worker: loads Pyodide and the mmlab core, then answers run requests.
//
// A classic (not module) worker, because both runtimes ship a classic
// `pyodide.js` that loads its parts with importScripts: the bundled
// Pyodide 0.17.1 and the pinned CDN Pyodide 0.29.x.
//
// Protocol (every message carries the request id it answers):
//   main -> worker  {type: "init", id, runtime, indexURL, coreURL}
//   worker -> main  {type: "progress", stage}            while loading
//                   {type: "ready", id, info}            runtime, Python and NumPy versions
//   main -> worker  {type: "run", id, request}           request: JSON text for mmlab.worker.handle_request
//                   {type: "check", id, request}         request: JSON text for mmlab.grading.page.check_request
//                                                        (an exercise's public checks on the editor's code)
//   worker -> main  {type: "result", id, response, elapsedMs}   response: JSON text (to either request)
//   worker -> main  {type: "error", id, error: {kind, message}}  anything that went wrong, as data
// Time limits and cancelling are the main thread's: it terminates the worker.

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

async function init({ id, runtime, indexURL, coreURL }) {
  if (pyodide) {
    post({ type: "error", id, error: { kind: "state", message: "the runtime is already loaded" } });
    return;
  }
  try {
    progress(`Downloading the Python runtime (${runtime === "cdn" ? "Pyodide CDN" : "bundled Pyodide"})`);
    importScripts(indexURL + "pyodide.js");
    progress("Starting Python (compiling WebAssembly)");
    pyodide = await loadPyodide({ indexURL });
    progress("Loading NumPy");
    await pyodide.loadPackage(["numpy"]);
    try {
      pyodide.runPython("import numpy");
    } catch (error) {
      throw new Error(`NumPy did not load from ${indexURL} (${describe(error)})`);
    }
    progress("Loading the lab core (mmlab)");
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

function call({ id, type, request }) {
  if (!pyodide) {
    post({ type: "error", id, error: { kind: "state", message: "the runtime is not loaded yet" } });
    return;
  }
  const [module, entry] = ENTRIES[type];
  const started = performance.now();
  try {
    self.mmlabRequest = request;
    const response = pyodide.runPython(`from js import mmlabRequest\nimport ${module}\n${module}.${entry}(mmlabRequest)`);
    post({ type: "result", id, response, elapsedMs: performance.now() - started });
  } catch (error) {
    post({ type: "error", id, error: { kind: "python", message: describe(error) } });
  } finally {
    self.mmlabRequest = undefined;
  }
}

self.onmessage = (event) => {
  const message = event.data || {};
  if (message.type === "init") init(message);
  else if (Object.prototype.hasOwnProperty.call(ENTRIES, message.type)) call(message);
  else post({ type: "error", id: message.id, error: { kind: "protocol", message: `unknown message type ${message.type}` } });
};
