// npm test: set up (with Chromium), then run every test suite.
//
//   npm test [-- --only core|e2e]
//
// 1. pytest over the Python core (tests/core);
// 2. build the site into build/ (as npm start does);
// 3. end-to-end tests in headless Chromium with the bundled Pyodide (tests/e2e, node --test).

import { spawnSync } from "node:child_process";
import path from "node:path";

import { OptionError, parseOptions } from "../lab/build/options.mjs";
import { chromiumPath, ROOT, setup, VENV_PYTHON } from "./setup.mjs";

let only;
try {
  ({ only } = parseOptions(process.argv.slice(2), { only: { type: "string", choices: ["core", "e2e"] } }));
} catch (error) {
  if (!(error instanceof OptionError)) throw error;
  console.error(`npm test: ${error.message}`);
  process.exit(2);
}

function step(name, command, args, env = {}) {
  console.log(`\n== ${name}: ${command} ${args.join(" ")}`);
  const started = Date.now();
  const result = spawnSync(command, args, { cwd: ROOT, stdio: "inherit", env: { ...process.env, ...env } });
  const seconds = ((Date.now() - started) / 1000).toFixed(1);
  const ok = result.status === 0;
  console.log(`== ${name}: ${ok ? "passed" : `FAILED (exit ${result.status ?? result.error?.message})`} in ${seconds} s`);
  return ok;
}

try {
  setup({ withBrowser: only !== "core", withSandbox: only !== "e2e" });
} catch (error) {
  console.error(`npm test: setup failed: ${error.message}`);
  process.exit(1);
}

const results = [];
if (only !== "e2e") results.push(step("core tests", VENV_PYTHON, ["-m", "pytest", "-q", "tests/core"]));
if (only !== "core") {
  const built = step("site build", process.execPath, [path.join("lab", "build", "build.mjs")]);
  results.push(built);
  if (built) {
    results.push(step("browser tests", process.execPath, ["--test", "--test-concurrency=1", "--test-reporter=spec", "tests/lab/", "tests/e2e/"],
      { MMLAB_SITE: path.join(ROOT, "build"), CHROMIUM_PATH: chromiumPath(), MMLAB_PYTHON: VENV_PYTHON }));
  }
}
const failed = results.filter((ok) => !ok).length;
console.log(`\nnpm test: ${results.length - failed} of ${results.length} suites passed`);
process.exit(failed ? 1 : 0);
