// Wall time of the lab's runs inside the bundled Pyodide 0.17.1 (headless Chromium), the
// same cases as bench/cpython_runs.py, each sent to the page's worker as a control change is.
//
//   node bench/pyodide_runs.mjs [--repeat 3] [--only TEXT]      (after npm run build)
//
// Prints, per case, the worker's round trip (request in, JSON payload out) and the Python
// computation inside it (payload.timing.compute_s): for the first run, and the median of the
// repeats (which reuse the worker's cached offline CMAC training, as a page's re-runs do when
// only the disturbance or the real robot changes).

import { launchBrowser, newPage, rawScenario, startSite, CHAPTER, RUNTIME_TIMEOUT } from "../tests/e2e/helpers.mjs";
import { benchOptions, median } from "./stats.mjs";

const options = benchOptions("pyodide_runs", {
  repeat: { type: "string", default: "3", value: "N" },
  only: { type: "string", default: "", value: "TEXT" },
});
const REPEAT = options.repeat;
const ONLY = options.only;
const CASES = [
  ["base circle, chapter 1 default", "base_circle.yaml", {}],
  ["MM joint PD, 20 s at 1 ms", "mm_pd_thesis.yaml", { "simulation.duration": 20, "simulation.dt": 0.001 }],
  ["MM torque pulse, page default (both models)", "mm_torque_pulse.yaml", {}],
  ["base circle S8-1, 20 s, SMC + CMAC (pretrained)", "base_smc_cmac_circle.yaml", { "simulation.duration": 20 }],
  ["base circle S8-1, 20 s, SMC + CMAC (cold start)", "base_smc_cmac_circle.yaml",
    { "simulation.duration": 20, "controller.cmac.pretraining": "none" }],
  ["base circle S8-1, 20 s, SMC alone", "base_smc_cmac_circle.yaml",
    { "simulation.duration": 20, "controller.feedforward": "none" }],
  ["MM Case I, 20 s, SMC + CMAC (pretrained)", "mm_case1_smooth.yaml", { "simulation.duration": 20 }],
  ["MM Case I, 20 s, SMC + CMAC (cold start)", "mm_case1_smooth.yaml",
    { "simulation.duration": 20, "controller.cmac.pretraining": "none" }],
];

const site = await startSite();
const browser = await launchBrowser();
try {
  const page = await newPage(browser);
  await page.goto(`${site.url}${CHAPTER}?runtime=bundled`);
  await page.waitForSelector("#runtime-status[data-state='ready']", { timeout: RUNTIME_TIMEOUT });
  const info = await page.evaluate(() => { window.mmlabRuntime.runTimeLimitMs = 300000; return window.mmlabRuntime.info; });
  console.log(`headless Chromium, bundled Pyodide (Python ${info.python}, NumPy ${info.numpy})`);
  for (const [name, file, overrides] of CASES) {
    if (ONLY && !name.includes(ONLY)) continue;
    const scenario = rawScenario(file);
    const trips = [];
    const computes = [];
    for (let i = 0; i < REPEAT; i++) {
      const result = await page.evaluate(async ({ scenario, source, overrides }) => {
        const started = performance.now();
        const { response } = await window.mmlabRuntime.run({ scenario, source, controls: [], overrides });
        return { ms: performance.now() - started, ok: response.ok, error: response.error,
          compute: response.ok ? response.payload.timing.compute_s : null };
      }, { scenario, source: file, overrides });
      if (!result.ok) throw new Error(`${name}: ${JSON.stringify(result.error)}`);
      trips.push(result.ms);
      computes.push(result.compute * 1000);
    }
    console.log(`${name} (${file}${Object.keys(overrides).length ? ", " + JSON.stringify(overrides) : ""})`);
    const s = (ms) => `${(ms / 1000).toFixed(3)} s`;
    console.log(`  first run      round trip ${s(trips[0])}, Python ${s(computes[0])}`);
    if (REPEAT > 1) {
      console.log(`  repeats        round trip median ${s(median(trips.slice(1)))}, Python median ${s(median(computes.slice(1)))}` +
        ` (n=${REPEAT - 1})`);
    }
  }
  if (page.problems?.length) console.log("page problems:", page.problems);
} finally {
  await browser.close();
  await site.close();
}
