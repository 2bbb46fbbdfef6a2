// The core imported and run inside the bundled Pyodide (Python 3.8, NumPy 1.17), so the
// Python floor is real, with the same metrics as CPython.

import assert from "node:assert/strict";
import fs from "node:fs";
import path from "node:path";
import { before, test } from "node:test";

import { cpythonMetrics, openReadyChapter, SITE, siteAndBrowser } from "./helpers.mjs";

const shared = siteAndBrowser();
let page;
const baked = JSON.parse(fs.readFileSync(path.join(SITE, "data", "base-kinematics--circle.json"), "utf8"));

before(async () => {
  page = await openReadyChapter(shared);
});

function runInPage(overrides) {
  return page.evaluate(async ({ request, overrides }) => {
    const { response } = await window.mmlabRuntime.run({ scenario: request.scenario, source: request.source, controls: [], overrides });
    return response;
  }, { request: baked.request, overrides });
}

test("the bundled runtime is Python 3.8 with NumPy 1.17", async () => {
  const info = await page.evaluate(() => window.mmlabRuntime.info);
  assert.equal(info.runtime, "bundled");
  assert.match(info.python, /^3\.8\./);
  assert.match(info.numpy, /^1\.17\./);
  assert.equal(info.implementation, "pyodide");
});

for (const overrides of [{}, { "controller.gains.K1": 0.7, "reference.radius": 1.5, "initial_offset.heading": -1.0 }]) {
  test(`Pyodide and CPython agree on the metrics (${JSON.stringify(overrides)})`, async () => {
    const response = await runInPage(overrides);
    assert.ok(response.ok, JSON.stringify(response.error));
    const inPage = response.payload.metrics;
    const reference = cpythonMetrics("base_circle.yaml", overrides);
    // 1e-9 relative, or 1e-12 m (rad) absolute for errors that have converged to rounding noise:
    // the two interpreters' libm sin/cos differ in the last bit.
    for (const key of ["tracking_error_rms", "tracking_error_max", "tracking_error_final", "heading_error_final"]) {
      const tolerance = 1e-9 * Math.abs(reference[key]) + 1e-12;
      assert.ok(Math.abs(inPage[key] - reference[key]) <= tolerance, `${key}: Pyodide ${inPage[key]} vs CPython ${reference[key]}`);
    }
    assert.equal(inPage.diverged, reference.diverged);
  });
}

test("a refused scenario comes back from the worker as data, naming the field", async () => {
  const response = await runInPage({ "controller.gains.K2": -3 });
  assert.equal(response.ok, false);
  assert.equal(response.error.kind, "invalid");
  assert.equal(response.error.problems[0].path, "controller.gains.K2");
  assert.match(response.error.problems[0].message, /must be > 0 and <= 100 1\/m\^2/);
});
