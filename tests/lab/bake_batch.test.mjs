// The builder bakes all widgets in one Python process (`mmlab bake-batch`): each payload must be the
// one `mmlab bake` writes for the same request, and a failing request must be named.

import assert from "node:assert/strict";
import { spawnSync } from "node:child_process";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { test } from "node:test";
import { fileURLToPath } from "node:url";

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), "..", "..");
const PYTHON = process.env.MMLAB_PYTHON || path.join(ROOT, ".venv", "bin", "python");

function mmlab(args, input) {
  return spawnSync(PYTHON, ["-m", "mmlab", ...args], { cwd: ROOT, encoding: "utf8", input, timeout: 120000 });
}

// the payload without its one wall-clock field (the bake's own compute time)
const withoutTiming = (file) => fs.readFileSync(file, "utf8").replace(/"timing":\{"compute_s":[-0-9.eE+]+\}/, '"timing":{}');

test("bake-batch writes, for each request, what bake writes", () => {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), "mmlab-bake-batch-"));
  try {
    const requests = [
      { scenario: "scenarios/base_circle.yaml", out: path.join(dir, "batch-circle.json"), controls: ["controller.gains.K1", "reference.radius"],
        views: ["metrics", "path"], label: "pages/x.md:1: widget \"circle\"" },
      { scenario: "scenarios/arm_explorer.yaml", out: path.join(dir, "batch-arm.json") },
    ];
    const batch = mmlab(["bake-batch", "-"], JSON.stringify(requests));
    assert.equal(batch.status, 0, batch.stderr);
    assert.match(batch.stderr, /^mmlab bake-batch: \[1\/2\] pages\/x\.md:1: widget "circle" \(\d+ ms\)$/m);
    assert.match(batch.stderr, /^mmlab bake-batch: \[2\/2\] scenarios\/arm_explorer\.yaml -> .*batch-arm\.json \(\d+ ms\)$/m);
    const one = mmlab(["bake", "scenarios/base_circle.yaml", "--control", "controller.gains.K1", "--control", "reference.radius",
      "--view", "metrics", "--view", "path", "--out", path.join(dir, "circle.json")]);
    assert.equal(one.status, 0, one.stderr);
    assert.equal(mmlab(["bake", "scenarios/arm_explorer.yaml", "--out", path.join(dir, "arm.json")]).status, 0);
    assert.equal(withoutTiming(path.join(dir, "batch-circle.json")), withoutTiming(path.join(dir, "circle.json")));
    assert.equal(withoutTiming(path.join(dir, "batch-arm.json")), withoutTiming(path.join(dir, "arm.json")));
  } finally {
    fs.rmSync(dir, { recursive: true, force: true });
  }
});

test("bake-batch names the request that fails and exits as bake does", () => {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), "mmlab-bake-batch-"));
  try {
    const bad = { scenario: "scenarios/arm_explorer.yaml", out: path.join(dir, "x.json"), views: ["no-such-view"], label: "the arm widget" };
    const batch = mmlab(["bake-batch", "-"], JSON.stringify([bad]));
    const one = mmlab(["bake", bad.scenario, "--view", "no-such-view", "--out", bad.out]);
    assert.notEqual(one.status, 0);
    assert.equal(batch.status, one.status, batch.stderr);
    assert.match(batch.stderr, /\[1\/1\] the arm widget: failed/);
    assert.match(batch.stderr, /no-such-view/);
    const missing = mmlab(["bake-batch", "-"], JSON.stringify([{ scenario: "scenarios/no_such_file.yaml", out: bad.out }]));
    assert.equal(missing.status, 2, missing.stderr);
    assert.match(missing.stderr, /no_such_file\.yaml/);
    const malformed = mmlab(["bake-batch", "-"], JSON.stringify([{ scenario: "scenarios/arm_explorer.yaml", out: bad.out, control: ["x"] }]));
    assert.equal(malformed.status, 2);
    assert.match(malformed.stderr, /request 1: unknown field "control"; allowed: scenario, out, controls, views, ranges, labels_html, label/);
  } finally {
    fs.rmSync(dir, { recursive: true, force: true });
  }
});
