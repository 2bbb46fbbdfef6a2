// Unit tests of the scripts' command lines (lab/build/options.mjs, node:util parseArgs): values,
// defaults and choices, and every script refusing an unknown option with a message that names it
// and lists the ones allowed (exit code 2), before it does anything else.

import assert from "node:assert/strict";
import { spawnSync } from "node:child_process";
import path from "node:path";
import { test } from "node:test";
import { fileURLToPath } from "node:url";

import { allowedText, integerOption, OptionError, parseOptions } from "../../lab/build/options.mjs";

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), "..", "..");
const SPEC = {
  out: { type: "string", default: "build", value: "DIR" },
  runtime: { type: "string", default: "auto", choices: ["auto", "cdn", "bundled"] },
  verbose: { type: "boolean", default: false },
};
const ALLOWED = "allowed: --out DIR, --runtime auto|cdn|bundled, --verbose";

const refused = (argv, message) => assert.throws(() => parseOptions(argv, SPEC), (error) => {
  assert.ok(error instanceof OptionError, error);
  assert.equal(error.message, message);
  return true;
});

test("parseOptions reads --name value and --name=value, with defaults", () => {
  assert.deepEqual({ ...parseOptions([], SPEC) }, { out: "build", runtime: "auto", verbose: false });
  assert.deepEqual({ ...parseOptions(["--out", "site", "--runtime=cdn", "--verbose"], SPEC) }, { out: "site", runtime: "cdn", verbose: true });
  assert.deepEqual({ ...parseOptions(["--out=-odd-name"], SPEC) }.out, "-odd-name");
  assert.equal(allowedText(SPEC), "--out DIR, --runtime auto|cdn|bundled, --verbose");
});

test("an unknown option is refused, named as typed, with the options allowed", () => {
  refused(["--outt", "site"], `unknown option --outt; ${ALLOWED}`);
  refused(["--out", "site", "--runtim=cdn"], `unknown option --runtim; ${ALLOWED}`);
  refused(["-o", "site"], `unknown option -o; ${ALLOWED}`);
});

test("a missing value, a value not allowed, a value for a flag and a stray argument are refused", () => {
  refused(["--out"], "--out needs a value (DIR)");
  refused(["--out", "--verbose"], '--out needs a value (DIR), got the option --verbose (a value that starts with "-" is written --out=VALUE)');
  refused(["--runtime", "local"], "--runtime local: allowed: auto, cdn, bundled");
  refused(["--verbose=yes"], `--verbose takes no value; ${ALLOWED}`);
  refused(["site"], `unexpected argument site; ${ALLOWED}`);
});

test("integerOption takes whole numbers in range only", () => {
  assert.equal(integerOption("port", "8000", 0, 65535), 8000);
  assert.equal(integerOption("runs", "3", 1), 3);
  assert.throws(() => integerOption("port", "80.5", 0, 65535), /^OptionError: --port must be an integer 0-65535, got 80\.5$/);
  assert.throws(() => integerOption("port", "70000", 0, 65535), /--port must be an integer 0-65535, got 70000/);
  assert.throws(() => integerOption("runs", "0", 1), /--runs must be an integer >= 1, got 0/);
  assert.throws(() => integerOption("runs", "", 1), /--runs must be an integer >= 1/);
});

// every script with options: [file, what its message starts with, the options it lists]
const SCRIPTS = [
  ["lab/build/build.mjs", "build failed: ", "--out DIR, --runtime auto|cdn|bundled, --python PATH, --pages DIR, --scenarios DIR, --exercises DIR, --cache DIR"],
  ["lab/build/serve.mjs", "serve: ", "--dir DIR, --host HOST, --port PORT"],
  ["scripts/start.mjs", "npm start failed: ", "--port N, --host HOST, --runtime auto|cdn|bundled, --no-watch"],
  ["scripts/test.mjs", "npm test: ", "--only core|e2e, --jobs N, --serial"],
  ["scripts/setup.mjs", "setup failed: ", "--browser, --sandbox"],
  ["bench/page_timing.mjs", "page_timing: ", "--runs N"],
  ["bench/exercise_timing.mjs", "exercise_timing: ", "--runs N, --repeats N, --only NAME"],
  ["bench/pyodide_runs.mjs", "pyodide_runs: ", "--repeat N, --only TEXT"],
];

for (const [script, prefix, allowed] of SCRIPTS) {
  test(`${script} refuses an unknown option, naming it and the allowed ones`, () => {
    const result = spawnSync(process.execPath, [script, "--no-such-option=1"], { cwd: ROOT, encoding: "utf8", timeout: 30000 });
    assert.equal(result.status, 2, `${script}: exit ${result.status}\n${result.stdout}${result.stderr}`);
    assert.equal(result.stderr.trim(), `${prefix}unknown option --no-such-option; allowed: ${allowed}`);
    assert.equal(result.stdout, "", "nothing was done before the command line was read");
  });
}

test("npm test refuses a value of --only it does not know, with the allowed ones", () => {
  const result = spawnSync(process.execPath, ["scripts/test.mjs", "--only", "unit"], { cwd: ROOT, encoding: "utf8", timeout: 30000 });
  assert.equal(result.status, 2);
  assert.equal(result.stderr.trim(), "npm test: --only unit: allowed: core, e2e");
});
