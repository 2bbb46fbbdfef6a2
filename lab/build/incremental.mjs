// The site build's Python steps, each through the build's cache (lab/build/cache.mjs): what is stored and unchanged is
// copied into the staged site; only the rest runs under CPython, in one process per step as before (every missing
// bake in one `mmlab bake-batch`, every missing figure in one lab/build/traced.py).  lab/build/build.mjs calls these.
//
// A failed step throws an Error whose message is the build's, and whose `details` are the lines the Python command
// wrote that say what is wrong (`file: field: value: what is allowed`), without its progress lines and warnings: the
// dev server shows both in the open page (lab/chapter/live_reload.js).

import { spawnSync } from "node:child_process";
import fs from "node:fs";
import path from "node:path";
import { fileURLToPath } from "node:url";

import { copyObject, coreHash, scenarioClosure, sha256 } from "./cache.mjs";

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), "..", "..");
const TRACED = path.join(ROOT, "lab", "build", "traced.py");

const NOT_PROBLEMS = [/^warning: /, /^mmlab bake-batch: \[\d+\/\d+\] .* \(\d+ ms\)$/, /^mmlab figures: \S+ -> /, /^mmlab claims: \[\d+\/\d+\] /];

/** The lines of a command's standard error that say what went wrong (not its progress lines or warnings). */
export function problemLines(text) {
  return String(text || "").split("\n").map((l) => l.trimEnd()).filter((l) => l && !NOT_PROBLEMS.some((re) => re.test(l)));
}

function cannotRun(options, what, error) {
  return new Error(`${what}: cannot run ${options.python} (${error.message}); run npm start or npm run build, which set up .venv`);
}

function failed(message, stderr) {
  const error = new Error(message);
  error.details = problemLines(stderr);
  return error;
}

/**
 * `python lab/build/traced.py --deps FILE -- ARGS` (or `--figures ...` as ARGS): {stdout, deps}; the command's standard
 * error goes to the terminal as it is written, and a copy of it into the error when it fails.
 */
function traced(options, cache, args, what, { input, tail = "" } = {}) {
  const deps = cache.scratch(`deps-${sha256(args).slice(0, 8)}.json`);
  const copy = cache.scratch(`stderr-${sha256(args).slice(0, 8)}.txt`);
  const argv = [TRACED, "--deps", deps, "--stderr-copy", copy, ...(args[0] === "--figures" ? [] : ["--"]), ...args];
  const result = spawnSync(options.python, argv, { cwd: ROOT, encoding: "utf8", input, stdio: ["pipe", "pipe", "inherit"], maxBuffer: 256 * 1024 * 1024 });
  if (result.error) throw cannotRun(options, what, result.error);
  const stderr = fs.existsSync(copy) ? fs.readFileSync(copy, "utf8") : "";
  if (result.status !== 0) {
    throw failed(`${what}: mmlab ${args[0] === "--figures" ? "figures" : args[0]} failed (${result.status === null ? result.signal : `exit ${result.status}`})${tail}`, stderr);
  }
  return { stdout: result.stdout, deps: JSON.parse(fs.readFileSync(deps, "utf8")) };
}

/** `python -m mmlab ARGS` whose standard error is kept for the error (and printed). */
function plain(options, args, what) {
  const result = spawnSync(options.python, ["-m", "mmlab", ...args], { cwd: ROOT, encoding: "utf8", maxBuffer: 256 * 1024 * 1024 });
  if (result.error) throw cannotRun(options, what, result.error);
  if (result.stderr.trim()) process.stderr.write(result.stderr);
  if (result.status !== 0) throw failed(`${what}: mmlab ${args[0]} failed (exit ${result.status})`, result.stderr);
  return result.stdout;
}

/**
 * An output of the core alone (its sources and versions; `parts`, more of its inputs): the object (kind, ext) or the
 * one `make(file)` writes.
 */
function coreOutput(cache, kind, ext, make, ...parts) {
  const key = cache.key(kind, ...parts);
  let file = cache.lookup(kind, key, ext);
  cache.count(kind, Boolean(file));
  if (!file) {
    const scratch = cache.scratch(`${kind}${ext}`);
    make(scratch);
    file = cache.store(kind, key, ext, scratch);
  }
  return file;
}

/** The browser's copy of the core (lab/build/pack_core.py) into `zip`. */
export function packCoreCached(options, cache, zip) {
  cache.probe();
  const dir = path.join(ROOT, "py_core", "mmlab");
  const file = coreOutput(cache, "core", ".zip", (scratch) => {
    const result = spawnSync(options.python, [path.join(ROOT, "lab", "build", "pack_core.py"), dir, scratch], { encoding: "utf8" });
    if (result.error) throw cannotRun(options, "packing py_core for the browser", result.error);
    if (result.status !== 0) throw new Error(`packing py_core for the browser failed: ${result.stderr}`);
  }, coreHash(dir)); // the lab's py_core, which the interpreter's mmlab need not be (PYTHONPATH, an installed copy)
  copyObject(file, zip);
}

/** The scenario files' JSON Schema into `out`. */
export function schemaCached(options, cache, out) {
  copyObject(coreOutput(cache, "schema", ".json", (scratch) => plain(options, ["schema", "--out", scratch], "scenario schema")), out);
}

/** The names of the figures the core draws. */
export function figureNamesCached(options, cache) {
  const file = coreOutput(cache, "figureList", ".txt", (scratch) => fs.writeFileSync(scratch, plain(options, ["figures", "--list"], "figures")));
  return fs.readFileSync(file, "utf8").split("\n").filter(Boolean);
}

/** A recorded step (kind, name): the stored output when its recorded inputs hold, else `run(scratch)` -> deps. */
function recordedOutput(cache, kind, name, inputs, ext, run) {
  let file = cache.lookupRecorded(kind, name, inputs, ext);
  cache.count(kind, Boolean(file));
  if (!file) {
    const started = Date.now();
    const scratch = cache.scratch(`${kind}-${sha256(name).slice(0, 8)}${ext}`);
    const deps = run(scratch);
    file = cache.storeRecorded(kind, name, inputs, ext, scratch, deps, started);
  }
  return file;
}

/** The exercises of `dir` as the pages need them (`mmlab exercises --json`). */
export function exercisesCached(options, cache, dir) {
  const file = recordedOutput(cache, "exercises", dir, { dir }, ".json",
    (scratch) => traced(options, cache, ["exercises", "--exercises", dir, "--json", scratch], `exercises (${path.relative(ROOT, dir) || dir}/*)`).deps);
  return JSON.parse(fs.readFileSync(file, "utf8"));
}

/** The claims table (`mmlab claims --scenarios DIR`) into `out`. */
export function claimsCached(options, cache, scenarios, out, where) {
  copyObject(recordedOutput(cache, "claims", scenarios, { scenarios }, ".json",
    (scratch) => traced(options, cache, ["claims", "--scenarios", scenarios, "--out", scratch], where).deps), out);
}

/** Each figure of `names` as NAME.svg in `dir`; returns how many were drawn (the rest came from the cache). */
export function figuresCached(options, cache, names, dir) {
  const found = new Map(names.map((name) => [name, cache.lookupRecorded("figure", name, { name }, ".svg")]));
  const missing = names.filter((name) => !found.get(name));
  for (const name of names) cache.count("figure", Boolean(found.get(name)));
  if (missing.length) {
    const started = Date.now();
    const scratch = cache.scratch("figures");
    const { deps } = traced(options, cache, ["--figures", ...missing, "--out", scratch], "figures");
    for (const name of missing) {
      found.set(name, cache.storeRecorded("figure", name, { name }, ".svg", path.join(scratch, `${name}.svg`), deps[name], started));
    }
  }
  for (const name of names) copyObject(found.get(name), path.join(dir, `${name}.svg`));
  return missing.length;
}

/** A content-addressed output whose inputs are scenario files: {file} reused or {missing: key, closure}. */
function scenarioOutput(cache, kind, request, scenarioFiles, ext) {
  const closure = scenarioFiles.flatMap((file) => scenarioClosure(file));
  const key = cache.key(kind, request, closure);
  const file = cache.lookup(kind, key, ext);
  cache.count(kind, Boolean(file));
  return { file, key, closure };
}

/** Keep a computed output (`scratch`) when its inputs did not move while it ran; the path to copy from. */
function keep(cache, kind, entry, ext, scratch) {
  return cache.unchanged(entry.closure) ? cache.store(kind, entry.key, ext, scratch) : scratch;
}

function realpathOr(file) {
  try {
    return fs.realpathSync(file);
  } catch (error) {
    return path.resolve(file);
  }
}

/**
 * The files a run read (traced.py's record) that are not among its keys' scenario files: none, or a key would miss an
 * input, and its outputs are then used once and not stored (with a warning naming them).
 */
function unkeyedReads(deps, entries, what) {
  const keyed = new Set(entries.flatMap((e) => e.closure.map(([file]) => realpathOr(file))));
  const extra = deps.files.filter((file) => !keyed.has(file));
  if (extra.length) console.warn(`build: warning: ${what} read ${extra.join(", ")} beyond the scenario files of their keys; not cached`);
  return extra.length > 0;
}

/** A results table (`mmlab results`, spec {runs, metrics}) into `out`. */
export function resultsCached(options, cache, scenarios, spec, out, where) {
  const entry = scenarioOutput(cache, "results", spec, spec.runs.map((run) => path.join(scenarios, run.scenario)), ".json");
  if (!entry.file) {
    const request = cache.scratch(`results-${entry.key.slice(0, 8)}.spec.json`);
    const scratch = cache.scratch(`results-${entry.key.slice(0, 8)}.json`);
    fs.writeFileSync(request, JSON.stringify(spec));
    const { deps } = traced(options, cache, ["results", request, "--scenarios", scenarios, "--out", scratch], where);
    entry.file = unkeyedReads({ files: deps.files.filter((f) => f !== realpathOr(request)) }, [entry], where) ? scratch
      : keep(cache, "results", entry, ".json", scratch);
  }
  copyObject(entry.file, out);
}

/**
 * Bake every request ({label, scenario (relative to the lab's folder), out, controls, views}): the stored payloads
 * copied into place, the others baked in one `mmlab bake-batch`.  Returns how many were baked.
 */
export function bakeCached(options, cache, requests) {
  // the key: the whole request but its label and its place in the site
  const entries = requests.map(({ label, out, ...request }) => scenarioOutput(cache, "bake", request,
    [path.resolve(ROOT, request.scenario)], ".json"));
  const missing = requests.map((r, i) => [r, entries[i]]).filter(([, e]) => !e.file);
  if (missing.length) {
    const batch = missing.map(([r, e]) => ({ ...r, out: cache.scratch(`bake-${e.key.slice(0, 16)}.json`) }));
    const { deps } = traced(options, cache, ["bake-batch", "-"], "baking the widgets",
      { input: JSON.stringify(batch), tail: " at the widget named above" });
    const unkeyed = unkeyedReads(deps, missing.map(([, e]) => e), "the bakes");
    missing.forEach(([, e], k) => { e.file = unkeyed ? batch[k].out : keep(cache, "bake", e, ".json", batch[k].out); });
  }
  requests.forEach((r, i) => copyObject(entries[i].file, r.out));
  return missing.length;
}

/**
 * The text of each quote ({ref, ...}) of the pages (`mmlab quote`, only for those not stored): [{text} or {error}].
 */
export function quotesCached(options, cache, scenarios, found) {
  const entries = found.map((q) => scenarioOutput(cache, "quote", { ref: q.ref, scenarios },
    [path.join(scenarios, `${q.ref.split(".")[0]}.yaml`)], ".json"));
  const texts = entries.map((e) => (e.file ? JSON.parse(fs.readFileSync(e.file, "utf8")) : null));
  const missing = found.map((q, k) => k).filter((k) => !texts[k]);
  if (missing.length) {
    const request = cache.scratch("quotes.json");
    fs.writeFileSync(request, JSON.stringify(missing.map((k) => found[k].ref)));
    const result = spawnSync(options.python, ["-m", "mmlab", "quote", request, "--scenarios", scenarios], { cwd: ROOT, encoding: "utf8" });
    if (result.error) throw cannotRun(options, "quotes", result.error);
    let answers;
    try {
      answers = JSON.parse(result.stdout);
    } catch {
      throw failed(`quotes: mmlab quote failed (exit ${result.status}): ${result.stderr.trim()}`, result.stderr);
    }
    missing.forEach((k, j) => {
      texts[k] = answers[j];
      if (answers[j].error) return; // never stored: the build stops at it
      const scratch = cache.scratch(`quote-${j}.json`);
      fs.writeFileSync(scratch, JSON.stringify({ text: answers[j].text }));
      keep(cache, "quote", entries[k], ".json", scratch);
    });
  }
  return texts;
}
