// A failed build never takes the course down: `lab/build/build.mjs` stages the site beside --out and swaps it in
// only when the whole build succeeds (lab issue 15, the instructor loop). A build made to fail (its Python cannot
// run, so it stops at packing the core, after the assets are copied) must leave the previous site byte for byte and
// no staging folder behind. Without the staging (the old build deleted --out first) the old index is gone.
import assert from "node:assert/strict";
import { spawnSync } from "node:child_process";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import test from "node:test";
import { fileURLToPath } from "node:url";

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), "..", "..");

test("a failed build leaves the last good site in place and nothing staged", () => {
  const parent = fs.mkdtempSync(path.join(os.tmpdir(), "mmlab-swap-"));
  const site = path.join(parent, "site");
  fs.mkdirSync(path.join(site, "data"), { recursive: true });
  fs.writeFileSync(path.join(site, "index.html"), "<p>the last good course</p>");
  fs.writeFileSync(path.join(site, "data", "run.json"), "{}");
  const done = spawnSync(process.execPath, [path.join(ROOT, "lab", "build", "build.mjs"), "--out", site,
    "--python", path.join(parent, "no-such-python")], { cwd: ROOT, encoding: "utf8" });
  assert.notEqual(done.status, 0, "the build was meant to fail");
  assert.match(done.stderr, /cannot run/);
  assert.equal(fs.readFileSync(path.join(site, "index.html"), "utf8"), "<p>the last good course</p>");
  assert.equal(fs.readFileSync(path.join(site, "data", "run.json"), "utf8"), "{}");
  assert.deepEqual(fs.readdirSync(parent).sort(), ["site"], "a staging or old folder was left behind");
  fs.rmSync(parent, { recursive: true, force: true });
});

test("a quote in a page is a scenario file's name and a dotted path; LaTeX braces and numbers are not", async () => {
  const { QUOTE } = await import("../../lab/build/build.mjs");
  const text = String.raw`$\hat{{\theta}}$ and {{ 0.5 }} and {{x}} and {{ a.b }} and {{base_drive.robot.wheel_radius}}`;
  assert.deepEqual([...text.matchAll(QUOTE)].map((m) => m[1]), ["a.b", "base_drive.robot.wheel_radius"]);
});
