// Page timings in headless Chromium with the bundled runtime, median of N page loads:
//   navigation -> baked view shown, navigation -> Python runtime ready,
//   control change -> redrawn live result (and the worker's share of it), for the first
//   change after the runtime loaded and for later ones (WebAssembly is then fully compiled).
//
//   node bench/page_timing.mjs [--runs 5]      (after npm run build)

import { launchBrowser, newPage, startSite, CHAPTER, WIDGET_STEP, RUNTIME_TIMEOUT } from "../tests/e2e/helpers.mjs";
import { benchOptions, median } from "./stats.mjs";

const { runs: RUNS } = benchOptions("page_timing", { runs: { type: "string", default: "5", value: "N" } });

const site = await startSite();
const browser = await launchBrowser();
const samples = { baked: [], ready: [], change: [], worker: [], warm: [], warmWorker: [] };
try {
  for (let i = 0; i < RUNS; i++) {
    const page = await newPage(browser);
    await page.goto(`${site.url}${CHAPTER}?runtime=bundled#${WIDGET_STEP}`);
    await page.waitForSelector("#runtime-status[data-state='ready']", { timeout: RUNTIME_TIMEOUT });
    const marks = await page.evaluate(() => Object.fromEntries(
      ["mmlab:baked-shown", "mmlab:runtime-ready"].map((name) => [name, performance.getEntriesByName(name)[0]?.startTime])));
    samples.baked.push(marks["mmlab:baked-shown"]);
    samples.ready.push(marks["mmlab:runtime-ready"]);
    const changeOnce = () => page.evaluate(() => new Promise((resolve) => {
      const box = document.querySelector(".control[data-path='controller.gains.K1'] .number");
      const seen = performance.getEntriesByName("mmlab:live-shown").length;
      const started = performance.now();
      box.value = String(1.5 + Math.random());
      box.dispatchEvent(new Event("change"));
      const poll = () => {
        const entries = performance.getEntriesByName("mmlab:live-shown");
        if (entries.length > seen) {
          // one more frame so the redraw is on screen
          requestAnimationFrame(() => resolve({ total: performance.now() - started, status: document.querySelector(".widget-status").textContent }));
        } else setTimeout(poll, 5);
      };
      poll();
    }));
    const change = await changeOnce();
    samples.change.push(change.total);
    const worker = /in (\d+\.\d+) s/.exec(change.status);
    if (worker) samples.worker.push(Number(worker[1]) * 1000);
    for (let k = 0; k < 2; k++) {
      const again = await changeOnce();
      samples.warm.push(again.total);
      const w = /in (\d+\.\d+) s/.exec(again.status);
      if (w) samples.warmWorker.push(Number(w[1]) * 1000);
    }
    await page.context().close();
    process.stdout.write(`run ${i + 1}/${RUNS}: baked ${marks["mmlab:baked-shown"].toFixed(0)} ms, ready ${marks["mmlab:runtime-ready"].toFixed(0)} ms, change ${change.total.toFixed(0)} ms\n`);
  }
} finally {
  await browser.close();
  await site.close();
}
console.log(`\nheadless Chromium, bundled Pyodide 0.17.1, ${CHAPTER}, median of ${RUNS}:`);
console.log(`  navigation -> baked view shown       ${median(samples.baked).toFixed(0)} ms`);
console.log(`  navigation -> Python runtime ready   ${median(samples.ready).toFixed(0)} ms`);
console.log(`  control change -> redrawn result     ${median(samples.change).toFixed(0)} ms` +
  (samples.worker.length ? `  (of which the worker's run: ${median(samples.worker).toFixed(0)} ms)` : "") + "  first change after load");
console.log(`  control change -> redrawn result     ${median(samples.warm).toFixed(0)} ms` +
  (samples.warmWorker.length ? `  (of which the worker's run: ${median(samples.warmWorker).toFixed(0)} ms)` : "") +
  `  later changes (n=${samples.warm.length})`);
