// Sets up what the lab needs on a fresh clone; each step is skipped when already done.
//
//   node scripts/setup.mjs [--browser] [--sandbox]
//
//   1. npm packages (npm ci), including the offline Pyodide 0.17.1;
//   2. a Python virtual environment in .venv with py_core installed (editable, with test tools);
//   3. the meshcat viewer (main.min.js from the meshcat wheel on PyPI, checked by sha256);
//   3b. the pymunk wheel for the cdn runtime's Pyodide (PyPI, checked by sha256) in .cache/wheels,
//       which the build copies into cdn and auto sites;
//   4. with --sandbox: bubblewrap (the grader's sandbox) and gcc (its tests), Debian packages, when missing;
//   5. with --browser: Chromium for the end-to-end tests (Debian package, when missing).
//
// Only Node's built-in modules are used here (and lab/build/options.mjs, which uses only them),
// because this runs before npm install.

import { spawnSync } from "node:child_process";
import { createHash } from "node:crypto";
import fs from "node:fs";
import path from "node:path";
import { fileURLToPath } from "node:url";

import { OptionError, parseOptions } from "../lab/build/options.mjs";

export const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), "..");
export const VENV_PYTHON = path.join(ROOT, ".venv", "bin", "python");
const MESHCAT = {
  version: "0.3.2",
  wheel: "meshcat-0.3.2-py3-none-any.whl",
  sha256: "cba0465d0e29658c48bb65d27f5c8e04ff0a1ac8ce916d65621146c06258a1c7",
  files: { "meshcat/viewer/dist/main.min.js": "main.min.js", "meshcat/viewer/LICENSE": "LICENSE" },
};

// pymunk for the cdn runtime (Pyodide 0.29.5: Python 3.13, platform pyemscripten_2025_0 in its
// pyodide-lock.json).  The version is the pin of py_core's test extra and of
// mmlab.sim.pymunk_world.PYMUNK_VERSION (tests/core/test_worker_engine.py holds the three equal); the
// digest is PyPI's for this file (its simple index, https://pypi.org/simple/pymunk/ as JSON: 240202 bytes).
export const PYMUNK = {
  version: "7.4.0",
  platform: "pyemscripten_2025_0_wasm32",
  python: "3.13",
  wheel: "pymunk-7.4.0-cp313-cp313-pyemscripten_2025_0_wasm32.whl",
  sha256: "0601e17056f7c1b9ccfdf33a0fec32874b2be5f8b1b5b06539a122f7f71be682",
};
export const WHEEL_CACHE = path.join(ROOT, ".cache", "wheels");
export const PYMUNK_WHEEL = path.join(WHEEL_CACHE, PYMUNK.wheel);

export class SetupError extends Error {}

function say(text) {
  console.log(`setup: ${text}`);
}

function run(command, args, { what, cwd = ROOT, quiet = false } = {}) {
  const result = spawnSync(command, args, { cwd, stdio: quiet ? ["ignore", "pipe", "pipe"] : "inherit", encoding: "utf8" });
  if (result.error) throw new SetupError(`${what}: cannot run ${command}: ${result.error.message}`);
  if (result.status !== 0) {
    const detail = quiet ? `\n${(result.stdout || "") + (result.stderr || "")}`.trimEnd() : "";
    throw new SetupError(`${what}: ${command} ${args.join(" ")} failed with exit code ${result.status}${detail}`);
  }
  return result.stdout;
}

function sha256(file) {
  return createHash("sha256").update(fs.readFileSync(file)).digest("hex");
}

function stampMatches(stampFile, value) {
  return fs.existsSync(stampFile) && fs.readFileSync(stampFile, "utf8") === value;
}

function npmPackages() {
  const lock = path.join(ROOT, "package-lock.json");
  const stamp = path.join(ROOT, "node_modules", ".mmlab-setup");
  const want = sha256(lock);
  if (stampMatches(stamp, want)) return say("npm packages: up to date");
  say("npm packages: installing (npm ci; the offline Pyodide is about 185 MB)");
  run("npm", ["ci", "--no-audit", "--no-fund"], { what: "npm packages" });
  fs.writeFileSync(stamp, want);
}

function findPython() {
  const candidates = [process.env.PYTHON, "python3", "python"].filter(Boolean);
  for (const candidate of candidates) {
    const probe = spawnSync(candidate, ["-c", "import sys; print('%d.%d' % sys.version_info[:2])"], { encoding: "utf8" });
    if (probe.status === 0) {
      const [major, minor] = probe.stdout.trim().split(".").map(Number);
      if (major === 3 && minor >= 8) return candidate;
      say(`${candidate} is Python ${probe.stdout.trim()}; the lab needs 3.8 or newer`);
    }
  }
  throw new SetupError("no Python 3.8+ found; install python3 (with venv) or set PYTHON=/path/to/python3");
}

function pythonEnvironment() {
  const stamp = path.join(ROOT, ".venv", ".mmlab-setup");
  const want = sha256(path.join(ROOT, "py_core", "pyproject.toml"));
  if (fs.existsSync(VENV_PYTHON) && stampMatches(stamp, want)) return say("Python environment (.venv): up to date");
  if (!fs.existsSync(VENV_PYTHON)) {
    const python = findPython();
    say(`Python environment: creating .venv with ${python}`);
    run(python, ["-m", "venv", path.join(ROOT, ".venv")], { what: "Python environment" });
  }
  say("Python environment: installing py_core (editable) with its test tools");
  run(VENV_PYTHON, ["-m", "pip", "install", "--quiet", "--disable-pip-version-check", "-e", `${path.join(ROOT, "py_core")}[test]`],
    { what: "Python environment" });
  fs.writeFileSync(stamp, want);
}

function meshcatViewer() {
  const out = path.join(ROOT, "vendor", "meshcat");
  const stamp = path.join(out, ".mmlab-setup");
  if (stampMatches(stamp, MESHCAT.sha256) && fs.existsSync(path.join(out, "main.min.js"))) {
    return say(`meshcat viewer ${MESHCAT.version}: up to date`);
  }
  const cache = path.join(ROOT, ".cache", "wheels");
  const wheel = path.join(cache, MESHCAT.wheel);
  if (!fs.existsSync(wheel) || sha256(wheel) !== MESHCAT.sha256) {
    say(`meshcat viewer: downloading meshcat ${MESHCAT.version} from PyPI (the viewer ships inside the wheel)`);
    fs.mkdirSync(cache, { recursive: true });
    run(VENV_PYTHON, ["-m", "pip", "download", "--quiet", "--disable-pip-version-check", "--no-deps",
      "--only-binary", ":all:", "--dest", cache, `meshcat==${MESHCAT.version}`], { what: "meshcat viewer" });
  }
  const actual = sha256(wheel);
  if (actual !== MESHCAT.sha256) {
    throw new SetupError(`meshcat viewer: ${MESHCAT.wheel} has sha256 ${actual}, expected ${MESHCAT.sha256}; delete ${wheel} and retry`);
  }
  fs.mkdirSync(out, { recursive: true });
  const extract = [
    "import json, sys, zipfile",
    "wheel, out, files = sys.argv[1], sys.argv[2], json.loads(sys.argv[3])",
    "z = zipfile.ZipFile(wheel)",
    "[open(out + '/' + name, 'wb').write(z.read(member)) for member, name in files.items()]",
  ].join("\n");
  run(VENV_PYTHON, ["-c", extract, wheel, out, JSON.stringify(MESHCAT.files)], { what: "meshcat viewer", quiet: true });
  fs.writeFileSync(stamp, MESHCAT.sha256);
  say(`meshcat viewer ${MESHCAT.version}: extracted to vendor/meshcat`);
}

/** The pymunk wheel as PyPI serves it, fetched once (pip download, the venv's pip) into .cache/wheels. */
function pymunkWheel() {
  if (fs.existsSync(PYMUNK_WHEEL) && sha256(PYMUNK_WHEEL) === PYMUNK.sha256) return say(`pymunk ${PYMUNK.version} wheel for the cdn runtime: up to date`);
  say(`pymunk wheel: downloading ${PYMUNK.wheel} from PyPI (the cdn runtime's pymunk, about 240 kB)`);
  fs.mkdirSync(WHEEL_CACHE, { recursive: true });
  const hint = `download ${PYMUNK.wheel} from https://pypi.org/project/pymunk/${PYMUNK.version}/#files into ` +
    `${path.relative(ROOT, WHEEL_CACHE)}/ by hand, or build a site for the bundled runtime only (node lab/build/build.mjs --runtime bundled), ` +
    "which needs no pymunk";
  try {
    run(VENV_PYTHON, ["-m", "pip", "download", "--quiet", "--disable-pip-version-check", "--no-deps", "--only-binary", ":all:",
      "--platform", PYMUNK.platform, "--python-version", PYMUNK.python, "--dest", WHEEL_CACHE, `pymunk==${PYMUNK.version}`],
    { what: "pymunk wheel", quiet: true });
  } catch (error) {
    throw new SetupError(`${error.message}\nCheck that PyPI is reachable and retry, or ${hint}`);
  }
  if (!fs.existsSync(PYMUNK_WHEEL)) throw new SetupError(`pymunk wheel: pip download did not write ${PYMUNK.wheel}; ${hint}`);
  const actual = sha256(PYMUNK_WHEEL);
  if (actual !== PYMUNK.sha256) {
    throw new SetupError(`pymunk wheel: ${PYMUNK.wheel} has sha256 ${actual}, expected PyPI's ${PYMUNK.sha256}; delete ${PYMUNK_WHEEL} and retry`);
  }
  say(`pymunk ${PYMUNK.version} wheel: ${path.relative(ROOT, PYMUNK_WHEEL)} (${fs.statSync(PYMUNK_WHEEL).size} bytes, sha256 checked)`);
}

export function chromiumPath() {
  return process.env.CHROMIUM_PATH || "/usr/bin/chromium";
}

let aptUpdated = false;

function aptInstall(packages, what, hint) {
  const isRoot = typeof process.getuid === "function" && process.getuid() === 0;
  const hasApt = spawnSync("apt-get", ["--version"], { stdio: "ignore" }).status === 0;
  if (!isRoot || !hasApt) throw new SetupError(hint);
  say(`${what}: installing the Debian package ${packages.join(" ")} (apt-get)`);
  if (!aptUpdated) {
    run("apt-get", ["update", "-q"], { what, quiet: true });
    aptUpdated = true;
  }
  run("apt-get", ["install", "-y", "-q", ...packages], { what, quiet: true });
}

function browser() {
  const executable = chromiumPath();
  if (fs.existsSync(executable)) return say(`Chromium: ${executable}`);
  aptInstall(["chromium"], "Chromium", `Chromium not found at ${executable}: install it (Debian/Ubuntu: sudo apt-get install chromium) ` +
    "or set CHROMIUM_PATH to a Chromium or Chrome executable");
  if (!fs.existsSync(executable)) throw new SetupError(`Chromium: installed, but ${executable} does not exist`);
  say(`Chromium: installed at ${executable}`);
}

function onPath(command) {
  return spawnSync("sh", ["-c", `command -v ${command}`], { stdio: "ignore" }).status === 0;
}

// The grader runs each submission inside bubblewrap's namespaces; its tests build a native attack with gcc.
function sandbox() {
  if (!onPath("bwrap")) {
    aptInstall(["bubblewrap"], "bubblewrap", "bubblewrap (bwrap) not found: the grader's sandbox needs it " +
      "(Debian/Ubuntu: sudo apt-get install bubblewrap)");
  }
  if (!onPath("gcc")) aptInstall(["gcc"], "gcc", "gcc not found: the sandbox's tests compile a native attack with it");
  say("grader sandbox: bubblewrap and gcc present");
}

export function setup({ withBrowser = false, withSandbox = false } = {}) {
  const [major] = process.versions.node.split(".").map(Number);
  if (major < 20) throw new SetupError(`Node.js ${process.versions.node} is too old; the lab needs Node 20 or newer`);
  npmPackages();
  pythonEnvironment();
  meshcatViewer();
  pymunkWheel();
  if (withSandbox) sandbox();
  if (withBrowser) browser();
}

if (path.resolve(process.argv[1] || "") === fileURLToPath(import.meta.url)) {
  try {
    const { browser: withBrowser, sandbox: withSandbox } = parseOptions(process.argv.slice(2),
      { browser: { type: "boolean", default: false }, sandbox: { type: "boolean", default: false } });
    setup({ withBrowser, withSandbox });
  } catch (error) {
    console.error(`setup failed: ${error.message}`);
    process.exit(error instanceof OptionError ? 2 : 1);
  }
}
