// npm test: set up (with Chromium), then run every test suite.
//
//   npm test [-- --only core|e2e] [-- --serial]
//
// Two chains run side by side, one per core of a two-core machine (the CI's):
//   A. pytest over the Python core (tests/core);
//   B. build the site into build/ (as npm start does), then the end-to-end tests in headless Chromium with the
//      bundled Pyodide (tests/lab and tests/e2e, node --test).
// Each chain's output goes to a log file and is printed whole when the chain ends (never interleaved), with a
// line every minute while they run.  --serial runs A, then B, streaming their output (the old way; use it to
// read a failure as it happens).

import { spawn, spawnSync } from "node:child_process";
import fs from "node:fs";
import path from "node:path";

import { OptionError, parseOptions } from "../lab/build/options.mjs";
import { chromiumPath, ROOT, setup, VENV_PYTHON } from "./setup.mjs";

let only, serial;
try {
  ({ only, serial } = parseOptions(process.argv.slice(2), {
    only: { type: "string", choices: ["core", "e2e"] }, serial: { type: "boolean" } }));
} catch (error) {
  if (!(error instanceof OptionError)) throw error;
  console.error(`npm test: ${error.message}`);
  process.exit(2);
}

const seconds = (started) => ((Date.now() - started) / 1000).toFixed(1);
const verdict = (name, status, started) => `== ${name}: ${status === 0 ? "passed" : `FAILED (exit ${status})`} in ${seconds(started)} s`;

/** One step, its output streamed: true when it passed. */
function streamed(name, command, args, env = {}) {
  console.log(`\n== ${name}: ${command} ${args.join(" ")}`);
  const started = Date.now();
  const result = spawnSync(command, args, { cwd: ROOT, stdio: "inherit", env: { ...process.env, ...env } });
  console.log(verdict(name, result.status ?? result.error?.message, started));
  return result.status === 0;
}

/** One step, its output appended to ``log``: a promise of true when it passed. */
function logged(name, command, args, log, env = {}) {
  return new Promise((resolve) => {
    const started = Date.now();
    fs.appendFileSync(log, `\n== ${name}: ${command} ${args.join(" ")}\n`);
    const out = fs.openSync(log, "a");
    const child = spawn(command, args, { cwd: ROOT, stdio: ["ignore", out, out], env: { ...process.env, ...env } });
    child.on("error", (error) => {
      fs.closeSync(out);
      fs.appendFileSync(log, `${verdict(name, error.message, started)}\n`);
      resolve(false);
    });
    child.on("close", (status, signal) => {
      fs.closeSync(out);
      fs.appendFileSync(log, `${verdict(name, status ?? signal, started)}\n`);
      resolve(status === 0);
    });
  });
}

try {
  setup({ withBrowser: only !== "core", withSandbox: only !== "e2e" });
} catch (error) {
  console.error(`npm test: setup failed: ${error.message}`);
  process.exit(1);
}

const CORE = ["core tests", VENV_PYTHON, ["-m", "pytest", "-q", "tests/core"]];
const BUILD = ["site build", process.execPath, [path.join("lab", "build", "build.mjs")]];
const BROWSER = ["browser tests", process.execPath,
  ["--test", "--test-concurrency=1", "--test-reporter=spec", "tests/lab/", "tests/e2e/"],
  { MMLAB_SITE: path.join(ROOT, "build"), CHROMIUM_PATH: chromiumPath(), MMLAB_PYTHON: VENV_PYTHON }];

const results = [];
const started = Date.now();
if (serial || only) {
  if (only !== "e2e") results.push(streamed(...CORE));
  if (only !== "core") {
    const built = streamed(...BUILD);
    results.push(built);
    if (built) results.push(streamed(...BROWSER));
  }
} else {
  const logs = path.join(ROOT, ".cache", "test-logs");
  fs.mkdirSync(logs, { recursive: true });
  const coreLog = path.join(logs, "core.log");
  const siteLog = path.join(logs, "site-and-browser.log");
  for (const log of [coreLog, siteLog]) fs.writeFileSync(log, "");
  console.log(`npm test: the core tests and the site build + browser tests run side by side; their output is in\n  ${coreLog}\n  ${siteLog}\nand is printed whole as each ends.`);
  const running = new Set(["core tests", "site build and browser tests"]);
  const ticker = setInterval(() => console.log(`npm test: ${seconds(started)} s, still running: ${[...running].join(", ")}`), 60000);
  const finish = (name, log) => (ok) => {
    running.delete(name);
    console.log(`\n======== ${name} (${log}) ========`);
    process.stdout.write(fs.readFileSync(log, "utf-8"));
    return ok;
  };
  const core = logged(...CORE.slice(0, 3), coreLog).then(finish("core tests", coreLog));
  const site = logged(...BUILD.slice(0, 3), siteLog)
    .then(async (built) => [built, built ? await logged(...BROWSER.slice(0, 3), siteLog, BROWSER[3]) : null])
    .then(finish("site build and browser tests", siteLog));
  const [coreOk, [builtOk, browserOk]] = await Promise.all([core, site]);
  clearInterval(ticker);
  results.push(coreOk, builtOk);
  if (browserOk !== null) results.push(browserOk);
}
const failed = results.filter((ok) => !ok).length;
console.log(`\nnpm test: ${results.length - failed} of ${results.length} suites passed in ${seconds(started)} s`);
process.exit(failed ? 1 : 0);
