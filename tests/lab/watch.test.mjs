// npm start's rebuild scheduling (lab/build/watch.mjs), with a stand-in build: a burst of saves makes one build, one
// build runs at a time, and changes during a build queue exactly one more, which sees all of them; the files a build
// writes itself (Python's __pycache__) and editors' scratch files never start one; fs.watch reports a save in a
// sub-folder of a watched folder (recursive watching, Node 20 on Linux).

import assert from "node:assert/strict";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { test } from "node:test";

import { mattersToBuild, Rebuilder, watchFolders } from "../../lab/build/watch.mjs";

const pause = (ms) => new Promise((r) => setTimeout(r, ms));

// a build that ends when the test says so (release), counting how many run at once
function standIn() {
  const builds = [];
  const gates = [];
  let running = 0;
  let most = 0;
  const run = (argv) => {
    running += 1;
    most = Math.max(most, running);
    return new Promise((resolve) => gates.push(() => {
      running -= 1;
      resolve({ ok: true, ms: 0, stats: {}, argv });
    }));
  };
  return { builds, run, most: () => most, release: () => gates.shift()(), waiting: () => gates.length };
}

async function until(condition, what) {
  for (let i = 0; i < 200 && !condition(); i++) await pause(10);
  assert.ok(condition(), what);
}

test("a burst of saves makes one build; saves during a build queue exactly one more, with all their files", async () => {
  const build = standIn();
  const rebuilder = new Rebuilder({ argv: ["--out", "x"], run: build.run, debounceMs: 30, onStart: (files) => build.builds.push(files) });
  for (const name of ["a.yaml", "b.yaml", "a.yaml", "c.md"]) rebuilder.schedule([name]); // one burst
  await until(() => build.builds.length === 1, "the first build started");
  assert.deepEqual(build.builds[0].sort(), ["a.yaml", "b.yaml", "c.md"]);
  for (const name of ["d.yaml", "e.yaml", "d.yaml"]) rebuilder.schedule([name]); // while it runs
  await pause(100);
  assert.equal(build.builds.length, 1, "no second build while the first runs");
  build.release();
  await until(() => build.builds.length === 2, "one more build for the changes made during the first");
  assert.deepEqual(build.builds[1].sort(), ["d.yaml", "e.yaml"]);
  build.release();
  await rebuilder.idle();
  await pause(100);
  assert.equal(build.builds.length, 2, "and no third");
  assert.equal(build.most(), 1, "never two builds at once");
  rebuilder.close();
});

test("what a build writes itself and editors' scratch files start no build", () => {
  const root = path.resolve("/work/x");
  for (const file of ["scenarios/base_circle.yaml", "pages/01-base.md", "py_core/mmlab/sim/run.py", "static/lab.css"]) {
    assert.equal(mattersToBuild(path.join(root, file)), true, file);
  }
  for (const file of ["py_core/mmlab/sim/__pycache__/run.cpython-311.pyc", "exercises/a/__pycache__/checks.cpython-311.pyc",
    "scenarios/.base_circle.yaml.swp", "scenarios/base_circle.yaml~", "scenarios/4913", "pages/#01-base.md#", "pages/.#01-base.md"]) {
    assert.equal(mattersToBuild(path.join(root, file)), false, file);
  }
});

test("a save in a sub-folder of a watched folder is reported", async () => {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), "mmlab-watch-"));
  fs.mkdirSync(path.join(dir, "track_rates"));
  const seen = [];
  const watcher = watchFolders([dir], (files) => seen.push(...files));
  await pause(100);
  fs.writeFileSync(path.join(dir, "track_rates", "statement.md"), "# changed\n");
  for (let i = 0; i < 40 && !seen.length; i++) await pause(50);
  watcher.close();
  fs.rmSync(dir, { recursive: true, force: true });
  assert.ok(seen.includes(path.join(dir, "track_rates", "statement.md")), JSON.stringify(seen));
});
