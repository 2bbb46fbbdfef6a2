// Unit tests of the browser modules that need no DOM: the frame-to-matrix conversion of the
// 3D view, the control range check, and the runtime choice from the URL.

import assert from "node:assert/strict";
import { test } from "node:test";

import { checkValue, listText, parseList } from "../../lab/widgets/control_panel.js";
import { formatNumber, unitText } from "../../lab/views/tables.js";
import { chooseRuntime } from "../../lab/runtime/client.js";
import { poseMatrix } from "../../lab/views/meshcat_view.js";

function apply(matrix, [x, y, z]) {
  // column-major 4x4 times [x, y, z, 1]
  return [0, 1, 2].map((r) => matrix[r] * x + matrix[4 + r] * y + matrix[8 + r] * z + matrix[12 + r]);
}

test("poseMatrix turns [x, y, z, qw, qx, qy, qz] into a column-major rigid transform", () => {
  const half = Math.PI / 4; // a yaw of 90 degrees
  const m = poseMatrix([1, 2, 0.5, Math.cos(half), 0, 0, Math.sin(half)]);
  const p = apply(m, [1, 0, 0]); // the body x axis points along world +y after a 90 degree yaw
  [1, 3, 0.5].forEach((v, i) => assert.ok(Math.abs(p[i] - v) < 1e-12, `${p} vs [1, 3, 0.5]`));
  assert.deepEqual(m.slice(12), [1, 2, 0.5, 1]);
  // the rotation block is orthonormal
  const r = (i, j) => m[4 * j + i];
  for (let a = 0; a < 3; a++) {
    for (let b = 0; b < 3; b++) {
      const dot = r(0, a) * r(0, b) + r(1, a) * r(1, b) + r(2, a) * r(2, b);
      assert.ok(Math.abs(dot - (a === b ? 1 : 0)) < 1e-12);
    }
  }
});

test("checkValue refuses values outside the schema range, honouring exclusive bounds", () => {
  const spec = { minimum: 0, maximum: 20, exclusive_minimum: true, exclusive_maximum: false, unit: "1/s" };
  assert.equal(checkValue(spec, 2), null);
  assert.equal(checkValue(spec, 20), null);
  assert.match(checkValue(spec, 0), /outside the allowed range: > 0 and ≤ 20 1\/s/);
  assert.match(checkValue(spec, 20.5), /outside the allowed range/);
  assert.match(checkValue(spec, Number.NaN), /not a number/);
  assert.equal(unitText("1/m^2"), "1/m²");
  assert.equal(formatNumber(0.0123168), "0.0123");
  assert.equal(formatNumber(5.2314e-8), "5.231e-8");
  assert.equal(formatNumber(3), "3");
  assert.equal(formatNumber(null), "never");
});

test("the runtime comes from the URL when valid, else from the build", () => {
  assert.deepEqual(chooseRuntime("auto", "?runtime=bundled"), { runtime: "bundled", notice: null });
  assert.deepEqual(chooseRuntime("bundled", ""), { runtime: "bundled", notice: null });
  const bad = chooseRuntime("auto", "?runtime=cnd");
  assert.equal(bad.runtime, "auto");
  assert.match(bad.notice, /Unknown runtime "cnd"/);
});

test("a list control reads a vector or a square matrix from its text and refuses a wrong shape or entry", () => {
  const weights = { type: "vector", min_length: 1, max_length: 6, minimum: 0, maximum: 1000, exclusive_minimum: true, unit: "" };
  assert.deepEqual(parseList(weights, "1, 1, 3").value, [1, 1, 3]);
  assert.deepEqual(parseList(weights, " 2 0.5\t4 ").value, [2, 0.5, 4]);
  assert.match(parseList(weights, "").complaint, /0 numbers; 1 to 6 are needed/);
  assert.match(parseList(weights, "1, 0, 2").complaint, /entry 2: 0 is outside the allowed range: > 0/);
  assert.match(parseList(weights, "1, x").complaint, /entry 2: not a number/);
  const graph = { type: "matrix", min_size: 2, max_size: 6, minimum: 0, maximum: 100, unit: "" };
  assert.deepEqual(parseList(graph, "0 0 1; 1 0 0; 0 1 0").value, [[0, 0, 1], [1, 0, 0], [0, 1, 0]]);
  assert.match(parseList(graph, "0 1; 1").complaint, /row 2 has 1 entries; the matrix is square, so 2/);
  assert.match(parseList(graph, "0 -1; 1 0").complaint, /row 1, entry 2: -1 is outside/);
  assert.match(parseList(graph, "0").complaint, /1 rows; 2 to 6 are needed/);
  assert.equal(listText([[0, 1], [1, 0]]), "0, 1; 1, 0");
  assert.equal(listText([1, 1, 3]), "1, 1, 3");
  // what the box shows reads back as the same value
  assert.deepEqual(parseList(graph, listText([[0, 0.5], [2, 0]])).value, [[0, 0.5], [2, 0]]);
});
