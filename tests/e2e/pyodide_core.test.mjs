// The core imported and run inside the bundled Pyodide (Python 3.8, NumPy 1.17), so the
// Python floor is real, with the same metrics as CPython.

import assert from "node:assert/strict";
import fs from "node:fs";
import path from "node:path";
import { before, test } from "node:test";

import { BAKED, cpythonMetrics, openReadyChapter, rawScenario, SITE, siteAndBrowser } from "./helpers.mjs";

const shared = siteAndBrowser();
let page;
// the kinematic base on its circle (chapter 5's "kinematic" widget, base_circle.yaml), as the build baked it
const baked = JSON.parse(fs.readFileSync(path.join(SITE, "data", BAKED), "utf8"));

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

/** Every number of two metric dicts equal to `relative` (plus 1e-12 absolute for rounding-noise zeros). */
function assertMetricsClose(inPage, reference, relative, where = "metrics") {
  if (typeof reference === "number") {
    assert.equal(typeof inPage, "number", `${where}: ${inPage} vs ${reference}`);
    const tolerance = relative * Math.abs(reference) + 1e-12;
    assert.ok(Math.abs(inPage - reference) <= tolerance, `${where}: Pyodide ${inPage} vs CPython ${reference}`);
  } else if (Array.isArray(reference)) {
    assert.equal(inPage.length, reference.length, `${where}: lengths`);
    reference.forEach((value, i) => assertMetricsClose(inPage[i], value, relative, `${where}[${i}]`));
  } else if (reference && typeof reference === "object") {
    assert.deepEqual(Object.keys(inPage).sort(), Object.keys(reference).sort(), `${where}: keys`);
    for (const key of Object.keys(reference)) assertMetricsClose(inPage[key], reference[key], relative, `${where}.${key}`);
  } else {
    assert.equal(inPage, reference, where);
  }
}

// The base's closed loop is well damped: the two interpreters (whose libm and summation orders differ
// in the last bit) agree to 1e-6. The MM's is not: a 1e-15 relative change of the CMAC's output moves
// its final end-effector error by 7e-7 relative within 4 s (measured in CPython), so 1e-4 there.
for (const [file, overrides, relative] of [
  ["base_smc_cmac_circle.yaml", { "simulation.duration": 8, "initial_offset.along": -0.2 }, 1e-6],
  ["mm_case1_smooth.yaml", { "simulation.duration": 4, "controller.cmac.pretraining": "none" }, 1e-4],
]) {
  cmacCase(file, overrides, relative);
}

// The two robots and the beam in the lab's planar engine (its float twin, Python 3.8 and NumPy 1.17 here): the
// step and horizon given, so the page's live settings leave them alone; the loop is well damped, as the base's.
test("the pair's closed chain in the bundled Pyodide gives CPython's metrics to 1e-6 (pair_transport.yaml)", async () => {
  const file = "pair_transport.yaml";
  const overrides = { "simulation.engine": "lab", "simulation.compare_engine": "none", "simulation.dt": 0.005,
    "simulation.duration": 3 };
  const response = await page.evaluate(async ({ scenario, source, overrides }) => {
    window.mmlabRuntime.runTimeLimitMs = 60000;
    return (await window.mmlabRuntime.run({ scenario, source, controls: [], overrides })).response;
  }, { scenario: rawScenario(file), source: file, overrides });
  assert.ok(response.ok, JSON.stringify(response.error));
  const reference = cpythonMetrics(file, overrides);
  assert.ok(reference.dF_rms > 0.1, "the follower felt the leader");
  assertMetricsClose(response.payload.metrics, reference, 1e-6);
});

// The team of three and its payload (the lab engine, pin grasps, the object-level law, the distribution, the bases'
// tracking in the null space): a well-damped loop, so 1e-6 as the pair's; the step and horizon given, so the page's
// live settings leave them alone.
test("the team's run in the bundled Pyodide gives CPython's metrics to 1e-6 (team_transport.yaml)", async () => {
  const file = "team_transport.yaml";
  const overrides = { "simulation.compare_engine": "none", "simulation.dt": 0.005, "simulation.duration": 3 };
  const response = await page.evaluate(async ({ scenario, source, overrides }) => {
    window.mmlabRuntime.runTimeLimitMs = 120000;
    return (await window.mmlabRuntime.run({ scenario, source, controls: [], overrides })).response;
  }, { scenario: rawScenario(file), source: file, overrides });
  assert.ok(response.ok, JSON.stringify(response.error));
  const reference = cpythonMetrics(file, overrides);
  assert.ok(reference.payload_travel > 0.1, "the payload moved");
  assertMetricsClose(response.payload.metrics, reference, 1e-6);
});

function cmacCase(file, overrides, relative) {
  test(`a CMAC run in the bundled Pyodide gives CPython's metrics to ${relative} (${file})`, async () => {
    const scenario = rawScenario(file);
    const response = await page.evaluate(async ({ scenario, source, overrides }) => {
      window.mmlabRuntime.runTimeLimitMs = 60000;
      return (await window.mmlabRuntime.run({ scenario, source, controls: [], overrides })).response;
    }, { scenario, source: file, overrides });
    assert.ok(response.ok, JSON.stringify(response.error));
    const reference = cpythonMetrics(file, overrides);
    assert.ok(reference.cmac_weight_norm_final > 0, "the CMAC learned something");
    assertMetricsClose(response.payload.metrics, reference, relative);
  });
}
