// The built site's Content-Security-Policy: every page carries it in a <meta http-equiv> (lab/build/templates.mjs),
// the build writes it to content-security-policy.txt at the site's root (for a host that sends headers), and the
// dev server sends it as a header (lab/build/serve.mjs).  A worker is not under its page's <meta> policy but under
// the one its script's response carries: the dev server sends the Python worker's script (WORKER_SCRIPT) the
// pages' policy with 'unsafe-eval' added to script-src (workerPolicy), because Pyodide 0.17.1, the bundled
// runtime, evaluates strings while it converts between Python and JavaScript (its emscripten_run_script: under
// the pages' policy it fails with "EvalError: Evaluating a string as JavaScript violates ... 'unsafe-eval'" before
// the first run).  Pyodide 0.29.5 (the cdn runtime) boots, loads packages and runs Python without it.  The worker
// has no DOM and talks to the page by messages the page reads as data; the pages themselves never allow eval.
//
// It allows exactly what the site needs (checked in headless Chromium: tests/e2e/csp.test.mjs):
// - scripts from the site itself, plus the one inline script that runs, the import map, by its sha256 (the page
//   config is a type="application/json" script: data, never executed, so no source list applies to it);
// - 'wasm-unsafe-eval': both Pyodides compile WebAssembly (the e2e test boots the bundled 0.17.1 and the CDN's
//   0.29.5, served from the npm copy, under these policies);
// - the Pyodide CDN (https://cdn.jsdelivr.net) for the cdn runtime: the reachability probe and the worker's
//   fetches (connect-src), and blob: for the core files the worker has checked and loads from memory
//   (lab/runtime/py_worker.js) and for the packages the loader fetches from the CDN (script-src, connect-src);
// - styles from the site and inline ones (KaTeX lays out math with style attributes; CodeMirror, meshcat's
//   controls and uPlot insert style elements);
// - images from the site, data: and blob: (meshcat's textures and the views' exports), fonts from the site
//   (KaTeX's are files);
// - the worker from the site; nothing else (no frames, objects, form targets or <base>).

import { createHash } from "node:crypto";
import fs from "node:fs";
import path from "node:path";

export const CDN_ORIGIN = "https://cdn.jsdelivr.net";
export const POLICY_FILE = "content-security-policy.txt";
export const WORKER_SCRIPT = "assets/lab/runtime/py_worker.js";

/** The sha256 source expression of an inline script's text, as CSP compares it. */
export function scriptHash(text) {
  return `'sha256-${createHash("sha256").update(text, "utf8").digest("base64")}'`;
}

/** The policy for pages whose only executed inline script is `inlineScripts` (their texts). */
export function contentSecurityPolicy(inlineScripts = []) {
  const hashes = inlineScripts.map(scriptHash);
  return [
    "default-src 'none'",
    `script-src 'self' ${[...hashes, "'wasm-unsafe-eval'", CDN_ORIGIN, "blob:"].join(" ")}`,
    "worker-src 'self'",
    `connect-src 'self' ${CDN_ORIGIN} blob:`,
    "style-src 'self' 'unsafe-inline'",
    "img-src 'self' data: blob:",
    "font-src 'self'",
    "manifest-src 'self'",
    "base-uri 'none'",
    "form-action 'none'",
    "object-src 'none'",
  ].join("; ");
}

/** The Python worker's policy: the pages' with 'unsafe-eval' in script-src (Pyodide 0.17.1 needs it, see above). */
export function workerPolicy(policy) {
  return policy.replace(/(^|; )(script-src [^;]*)/, "$1$2 'unsafe-eval'");
}

const cached = new Map(); // site folder -> {mtimeMs, policy}

/**
 * The policy for the site file at `relative` ("/"-separated): the one the built site carries (its
 * content-security-policy.txt), for the Python worker's script its workerPolicy; null for a site built without one.
 */
export function sitePolicy(siteDir, relative = "") {
  const policy = pagesPolicy(siteDir);
  return policy && relative === WORKER_SCRIPT ? workerPolicy(policy) : policy;
}

function pagesPolicy(siteDir) {
  const file = path.join(siteDir, POLICY_FILE);
  let stat;
  try {
    stat = fs.statSync(file);
  } catch (error) {
    return null;
  }
  const known = cached.get(siteDir);
  if (known && known.mtimeMs === stat.mtimeMs) return known.policy;
  const policy = fs.readFileSync(file, "utf8").trim();
  cached.set(siteDir, { mtimeMs: stat.mtimeMs, policy });
  return policy;
}
