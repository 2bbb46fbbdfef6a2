// npm test: set up (with Chromium), then run every test suite.
//
//   npm test [-- --only core|e2e] [-- --jobs N] [-- --serial]
//
// The tests run as jobs on a pool of N workers (default 2, one per core of the CI's two-core machine; a third
// worker, tried on a clean clone, gained nothing (22 min 55 s against about 22 min) and slowed a live run in the page
// past its 20 s time limit: the jobs are CPU-bound):
//   - the site build into build/ (as npm start does), which every browser test needs;
//   - the Python core tests (tests/core) in shards of a few files each, one pytest per shard;
//   - each browser test file (tests/lab: node-only unit tests of the page modules; tests/e2e: end-to-end tests in
//     headless Chromium with the bundled Pyodide), one `node --test` per file.
// A free worker takes the heaviest job that can run (a browser test once the build is done), so the two cores stay
// busy to the end instead of one chain finishing minutes before the other.  The weights are the seconds each file
// took in a measured run (tests/durations.json; a file not listed there weighs the mean); a stale weight costs
// balance, never a test.  Each job's output goes to .cache/test-logs/<job>.log and is printed whole when the job
// ends (never interleaved), with a line every minute while jobs run; the end prints the totals, the slowest jobs,
// and the seconds every file took (.cache/test-logs/durations.json, the file to copy over tests/durations.json).
// --serial runs the core tests, the build and the browser tests one after the other, streaming their output (use
// it to read a failure as it happens).

import { spawn, spawnSync } from "node:child_process";
import fs from "node:fs";
import path from "node:path";

import { integerOption, OptionError, parseOptions } from "../lab/build/options.mjs";
import { chromiumPath, ROOT, setup, VENV_PYTHON } from "./setup.mjs";

const SHARD_SECONDS = 60; // a core shard holds files worth about this many seconds (a pytest start costs about 2 s)

let only, serial, jobs;
try {
  ({ only, serial, jobs } = parseOptions(process.argv.slice(2), {
    only: { type: "string", choices: ["core", "e2e"] },
    jobs: { type: "string", default: "2", value: "N" },
    serial: { type: "boolean" } }));
  jobs = integerOption("jobs", jobs, 1, 16);
} catch (error) {
  if (!(error instanceof OptionError)) throw error;
  console.error(`npm test: ${error.message}`);
  process.exit(2);
}

/** The machine's busy and total CPU seconds since boot (Linux /proc/stat), or null where there is none. */
function cpuSeconds() {
  try {
    const [user, nice, system, idle, iowait, irq, softirq, steal] = fs.readFileSync("/proc/stat", "utf8").split("\n")[0].trim().split(/\s+/).slice(1).map(Number);
    const busy = user + nice + system + irq + softirq + steal;
    return { busy: busy / 100, total: (busy + idle + iowait) / 100 };
  } catch {
    return null;
  }
}

/**
 * The CPU seconds of this process's children that have been waited for (Linux /proc/self/stat cutime + cstime), or
 * null.  A job's process counts its own waited-for children (Chromium's processes, the sandboxes), so the rise from
 * one job's exit to the next is that job's CPU time.
 */
function reapedCpuSeconds() {
  try {
    const stat = fs.readFileSync("/proc/self/stat", "utf8");
    const fields = stat.slice(stat.lastIndexOf(")") + 2).split(" ");
    return (Number(fields[13]) + Number(fields[14])) / 100;
  } catch {
    return null;
  }
}
let reapedBefore = reapedCpuSeconds();

const seconds = (started) => ((Date.now() - started) / 1000).toFixed(1);
const verdict = (name, status, started) => `== ${name}: ${status === 0 ? "passed" : `FAILED (exit ${status})`} in ${seconds(started)} s`;

try {
  setup({ withBrowser: only !== "core", withSandbox: only !== "e2e" });
} catch (error) {
  console.error(`npm test: setup failed: ${error.message}`);
  process.exit(1);
}

const BROWSER_ENV = { MMLAB_SITE: path.join(ROOT, "build"), CHROMIUM_PATH: chromiumPath(), MMLAB_PYTHON: VENV_PYTHON };
const BUILD = { name: "site build", command: process.execPath, args: [path.join("lab", "build", "build.mjs")] };

/** One step, its output streamed: true when it passed. */
function streamed({ name, command, args, env = {} }) {
  console.log(`\n== ${name}: ${command} ${args.join(" ")}`);
  const started = Date.now();
  const result = spawnSync(command, args, { cwd: ROOT, stdio: "inherit", env: { ...process.env, ...env } });
  console.log(verdict(name, result.status ?? result.error?.message, started));
  return result.status === 0;
}

if (serial) {
  const results = [];
  const started = Date.now();
  if (only !== "e2e") results.push(streamed({ name: "core tests", command: VENV_PYTHON, args: ["-m", "pytest", "-q", "tests/core"] }));
  if (only !== "core") {
    const built = streamed(BUILD);
    results.push(built);
    if (built) {
      results.push(streamed({ name: "browser tests", command: process.execPath, env: BROWSER_ENV,
        args: ["--test", "--test-concurrency=1", "--test-reporter=spec", "tests/lab/", "tests/e2e/"] }));
    }
  }
  const failed = results.filter((ok) => !ok).length;
  console.log(`\nnpm test: ${results.length - failed} of ${results.length} suites passed in ${seconds(started)} s`);
  process.exit(failed ? 1 : 0);
}

// ---- the jobs and their weights ----

const files = (dir, pattern) => fs.readdirSync(path.join(ROOT, dir)).filter((f) => pattern.test(f)).sort().map((f) => `${dir}/${f}`);
const DURATIONS = path.join(ROOT, "tests", "durations.json");
const measured = fs.existsSync(DURATIONS) ? JSON.parse(fs.readFileSync(DURATIONS, "utf8")).seconds : {};
const known = Object.values(measured);
const meanWeight = known.length ? known.reduce((a, b) => a + b, 0) / known.length : 10;
const weightOf = (file) => (file in measured ? measured[file] : meanWeight);

/** Core test files in shards of about SHARD_SECONDS each (longest processing time first onto the lightest shard). */
function coreShards() {
  const testFiles = files("tests/core", /^test_.*\.py$/).sort((a, b) => weightOf(b) - weightOf(a));
  const total = testFiles.reduce((sum, f) => sum + weightOf(f), 0);
  const shards = Array.from({ length: Math.max(1, Math.round(total / SHARD_SECONDS)) }, () => ({ files: [], weight: 0 }));
  for (const file of testFiles) {
    const lightest = shards.reduce((a, b) => (b.weight < a.weight ? b : a));
    lightest.files.push(file);
    lightest.weight += weightOf(file);
  }
  return shards.filter((s) => s.files.length).map((s, i) => {
    const name = `core tests ${i + 1}-of-${shards.length}`;
    return { name, kind: "core", files: s.files, weight: s.weight, junit: path.join(logs, `${name}.xml`), command: VENV_PYTHON,
      args: ["-m", "pytest", "-q", "-p", "no:cacheprovider", "--junitxml", path.join(logs, `${name}.xml`), ...s.files.sort()] };
  });
}

function browserJobs() {
  return [...files("tests/lab", /\.test\.mjs$/), ...files("tests/e2e", /\.test\.mjs$/)].map((file) => ({
    name: file, kind: "browser", files: [file], weight: weightOf(file), env: BROWSER_ENV,
    // a browser test needs the site when it is an end-to-end test, or a unit test that reads the built site
    needsSite: file.startsWith("tests/e2e/") || fs.readFileSync(path.join(ROOT, file), "utf8").includes("MMLAB_SITE"),
    command: process.execPath, args: ["--test", "--test-reporter=spec", file] }));
}

const logs = path.join(ROOT, ".cache", "test-logs");
const queue = [];
if (only !== "e2e") queue.push(...coreShards());
if (only !== "core") queue.push({ ...BUILD, kind: "build", files: [], weight: Infinity }, ...browserJobs());

// ---- the pool ----

fs.rmSync(logs, { recursive: true, force: true });
fs.mkdirSync(logs, { recursive: true });
const logName = (job) => path.join(logs, `${job.name.replace(/[^A-Za-z0-9._-]+/g, "_")}.log`);

let built = only === "core" ? null : false; // false: not yet; true: done; "failed"
const running = new Map();
const finished = [];
const started = Date.now();
const cpuAtStart = cpuSeconds();

function nextJob() {
  let best = -1;
  for (const [i, job] of queue.entries()) {
    if (job.needsSite && built !== true) continue;
    if (best < 0 || job.weight > queue[best].weight) best = i;
  }
  return best < 0 ? null : queue.splice(best, 1)[0];
}

function runJob(job) {
  return new Promise((resolve) => {
    const log = logName(job);
    const jobStarted = Date.now();
    fs.writeFileSync(log, `== ${job.name}: ${job.command} ${job.args.join(" ")}\n`);
    const out = fs.openSync(log, "a");
    const child = spawn(job.command, job.args, { cwd: ROOT, stdio: ["ignore", out, out], env: { ...process.env, ...job.env } });
    running.set(job.name, child);
    let cpu = null;
    child.on("exit", () => {
      const reaped = reapedCpuSeconds();
      if (reaped !== null && reapedBefore !== null) cpu = reaped - reapedBefore;
      reapedBefore = reaped;
    });
    const end = (status) => {
      fs.closeSync(out);
      running.delete(job.name);
      fs.appendFileSync(log, `${verdict(job.name, status, jobStarted)}\n`);
      const result = { job, ok: status === 0, seconds: (Date.now() - jobStarted) / 1000, cpu, output: fs.readFileSync(log, "utf8") };
      process.stdout.write(`\n${result.output}`);
      resolve(result);
    };
    child.on("error", (error) => end(error.message));
    child.on("close", (status, signal) => end(status ?? signal));
  });
}

async function worker() {
  for (;;) {
    const job = nextJob();
    if (!job) {
      // nothing can run now: wait for the build if browser tests wait on it, else this worker is done
      if (built === false && queue.some((j) => j.needsSite)) {
        await new Promise((resolve) => setTimeout(resolve, 200));
        continue;
      }
      return;
    }
    const result = await runJob(job);
    if (job.kind === "build") {
      built = result.ok ? true : "failed";
      if (!result.ok) {
        // without a site no browser test that needs it can run: each is reported as not run
        for (const skipped of queue.filter((j) => j.needsSite)) {
          finished.push({ job: skipped, ok: false, seconds: 0, output: "", skipped: true });
        }
        queue.splice(0, queue.length, ...queue.filter((j) => !j.needsSite));
      }
    }
    finished.push(result);
  }
}

const stop = (signal) => {
  for (const child of running.values()) child.kill(signal);
  process.exit(130);
};
process.on("SIGINT", () => stop("SIGINT"));
process.on("SIGTERM", () => stop("SIGTERM"));

console.log(`npm test: ${queue.length} jobs on ${jobs} workers (core shards, the site build, each browser test file); ` +
  `each job's output is in ${path.relative(ROOT, logs)}/ and printed whole as it ends.`);
const ticker = setInterval(() => console.log(`npm test: ${seconds(started)} s, running: ${[...running.keys()].join(", ")}; ` +
  `${queue.length} waiting`), 60000);
await Promise.all(Array.from({ length: jobs }, () => worker()));
clearInterval(ticker);

// ---- the totals ----

const count = (pattern, kind) => finished.filter((r) => r.job.kind === kind)
  .reduce((sum, r) => sum + [...r.output.matchAll(pattern)].reduce((s, m) => s + Number(m[1]), 0), 0);
const coreSeconds = finished.filter((r) => r.job.kind === "core").reduce((s, r) => s + r.seconds, 0);
const browserSeconds = finished.filter((r) => r.job.kind === "browser").reduce((s, r) => s + r.seconds, 0);
const buildResult = finished.find((r) => r.job.kind === "build");
console.log("\n======== npm test: summary ========");
if (only !== "e2e") {
  console.log(`core tests: ${count(/(\d+) passed/g, "core")} passed, ${count(/(\d+) failed/g, "core") + count(/(\d+) errors?\b/g, "core")} failed, ` +
    `in ${finished.filter((r) => r.job.kind === "core").length} shards (${coreSeconds.toFixed(0)} s of work)`);
}
if (buildResult) console.log(`site build: ${buildResult.ok ? "passed" : "FAILED"} in ${buildResult.seconds.toFixed(0)} s`);
if (only !== "core") {
  console.log(`browser tests: ${count(/^ℹ pass (\d+)$/gm, "browser")} passed, ${count(/^ℹ fail (\d+)$/gm, "browser")} failed, ` +
    `in ${finished.filter((r) => r.job.kind === "browser").length} files (${browserSeconds.toFixed(0)} s of work)`);
}
const cpuAtEnd = cpuSeconds();
if (cpuAtStart && cpuAtEnd) {
  // how busy the machine's cores were: below 100 % the pool left a core idle (jobs waiting on a timer, or the build)
  const busy = cpuAtEnd.busy - cpuAtStart.busy, total = cpuAtEnd.total - cpuAtStart.total;
  console.log(`cpu: ${busy.toFixed(0)} s busy of ${total.toFixed(0)} s on the machine's cores (${(100 * busy / total).toFixed(0)} %)`);
}
const slowest = finished.filter((r) => !r.skipped).sort((a, b) => b.seconds - a.seconds).slice(0, 8);
const cpuText = (r) => (r.cpu === null || r.cpu === undefined ? "" : ` (cpu ${r.cpu.toFixed(0)} s)`);
console.log(`slowest jobs: ${slowest.map((r) => `${r.job.name} ${r.seconds.toFixed(0)} s${cpuText(r)}`).join("; ")}`);
const hungriest = finished.filter((r) => !r.skipped && typeof r.cpu === "number").sort((a, b) => b.cpu - a.cpu).slice(0, 8);
if (hungriest.length) console.log(`most cpu: ${hungriest.map((r) => `${r.job.name} ${r.cpu.toFixed(0)} s`).join("; ")}`);
// the seconds each file took: a browser test file's job time; a core file's, the sum of its tests' times in the
// shard's JUnit report (setup, call and teardown)
const took = {};
for (const r of finished) {
  if (r.skipped || !r.ok) continue;
  if (r.job.kind === "browser") took[r.job.files[0]] = Number(r.seconds.toFixed(1));
  if (r.job.kind !== "core" || !fs.existsSync(r.job.junit)) continue;
  const perFile = {};
  for (const m of fs.readFileSync(r.job.junit, "utf8").matchAll(/<testcase classname="[^"]*?(test_\w+)[^"]*"[^>]*? time="([\d.]+)"/g)) {
    const file = `tests/core/${m[1]}.py`;
    perFile[file] = (perFile[file] || 0) + Number(m[2]);
  }
  for (const [file, s] of Object.entries(perFile)) took[file] = Number(s.toFixed(1));
}
const run = { date: new Date().toISOString(), workers: jobs, wall_seconds: Number(seconds(started)), only: only || "all" };
// each job's CPU seconds beside (a browser job is one file; a core shard names its files)
const cpu = Object.fromEntries(finished.filter((r) => !r.skipped && typeof r.cpu === "number")
  .map((r) => [r.job.kind === "browser" ? r.job.files[0] : r.job.name, Number(r.cpu.toFixed(1))]));
fs.writeFileSync(path.join(logs, "durations.json"), `${JSON.stringify({ measured: run, seconds: { ...measured, ...took }, cpu_seconds: cpu }, null, 1)}\n`);
const failedJobs = finished.filter((r) => !r.ok);
for (const r of failedJobs.filter((f) => !f.skipped)) {
  // why it failed, repeated here at the end where a CI page's tail shows it: node's list of failing tests with
  // their errors, or pytest's short summary; else the log's last lines
  const lines = r.output.split("\n");
  const from = lines.findLastIndex((line) => /^✖ failing tests:|=+ short test summary info =+/.test(line));
  const reason = (from >= 0 ? lines.slice(from) : lines.slice(-40)).slice(0, 60);
  console.log(`\n---- why ${r.job.name} failed ----\n${reason.join("\n")}`);
}
for (const r of failedJobs) console.log(`${r.skipped ? "NOT RUN (the site build failed)" : "FAILED"}: ${r.job.name} (${logName(r.job)})`);
console.log(`npm test: ${finished.length - failedJobs.length} of ${finished.length} jobs passed in ${seconds(started)} s`);
process.exit(failedJobs.length ? 1 : 0);
