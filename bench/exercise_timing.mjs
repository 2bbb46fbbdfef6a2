// Time for Check in the page, per exercise: headless Chromium, bundled runtime, the reference
// solution in the editor (every check runs to the end).  From the click on Check to the results
// drawn on screen:
//   first Check   clicked as soon as the widget is mounted, so it includes loading Python
//                 (Pyodide, NumPy, the lab core) and the first import of the grader;
//   first Check, Python ready   clicked once the runtime is ready (a student who reads first):
//                 the grader's first import and the checks;
//   later Checks  the same code again (median of the repeats);
// and, of a later Check, the part spent in Python (the grader's execution_time).
//
//   node bench/exercise_timing.mjs [--runs 3] [--repeats 3] [--only NAME]     (after npm run build)

import { exerciseFile, exerciseWidgets, launchBrowser, newPage, RUNTIME_TIMEOUT, startSite } from "../tests/e2e/helpers.mjs";
import { benchOptions, median } from "./stats.mjs";

const options = benchOptions("exercise_timing", {
  runs: { type: "string", default: "3", value: "N" },
  repeats: { type: "string", default: "3", value: "N" },
  only: { type: "string", value: "NAME" },
});
const RUNS = options.runs;
const REPEATS = options.repeats;
const ONLY = options.only ?? null;

// Click Check and resolve, one frame after the results are drawn, with the time taken [ms].
function clickCheck(page, id) {
  return page.evaluate((widgetId) => new Promise((resolve, reject) => {
    const root = document.getElementById(`widget-${widgetId}`);
    const seen = Number(root.dataset.checks || 0);
    const started = performance.now();
    root.querySelector("button.check").click();
    const poll = () => {
      if (Number(root.dataset.checks || 0) > seen) {
        requestAnimationFrame(() => {
          const ms = performance.now() - started;
          if (root.dataset.state !== "checked") reject(new Error(`Check ended "${root.dataset.state}": ${root.querySelector(".exercise-error").textContent}`));
          else resolve({ ms, score: Number(root.dataset.score), max: Number(root.dataset.maxScore),
            python: Number(/\((\d+\.\d+) s in Python\)/.exec(root.querySelector(".exercise-score").textContent)[1]) * 1000 });
        });
      } else setTimeout(poll, 5);
    };
    poll();
  }), id);
}

const widgets = exerciseWidgets().filter((w) => !ONLY || w.exercise === ONLY);
if (!widgets.length) throw new Error(ONLY ? `no exercise widget for ${ONLY} in the built pages` : "no exercise widgets in the built pages; run npm run build");
const site = await startSite();
const browser = await launchBrowser();
const rows = [];
try {
  for (const w of widgets) {
    const first = [];
    const ready = [];
    const later = [];
    const python = [];
    const solution = exerciseFile(w.exercise, "solution.py");
    for (let run = 0; run < RUNS; run++) {
      const page = await newPage(browser);
      await page.goto(`${site.url}${w.page}?runtime=bundled#${w.step}`);
      await page.waitForSelector(`#widget-${w.id}[data-state='idle']`, { timeout: 30000 });
      await page.evaluate(([id, code]) => document.getElementById(`widget-${id}`).mmlabWidget.editor.setText(code), [w.id, solution]);
      const cold = await clickCheck(page, w.id);
      if (cold.score !== cold.max) throw new Error(`${w.exercise}: the solution scored ${cold.score}/${cold.max}`);
      first.push(cold.ms);
      for (let k = 0; k < REPEATS; k++) {
        const warm = await clickCheck(page, w.id);
        later.push(warm.ms);
        python.push(warm.python);
      }
      await page.waitForSelector("#runtime-status[data-state='ready']", { timeout: RUNTIME_TIMEOUT });
      await page.context().close();
      const second = await newPage(browser);
      await second.goto(`${site.url}${w.page}?runtime=bundled#${w.step}`);
      await second.waitForSelector("#runtime-status[data-state='ready']", { timeout: RUNTIME_TIMEOUT });
      await second.evaluate(([id, code]) => document.getElementById(`widget-${id}`).mmlabWidget.editor.setText(code), [w.id, solution]);
      ready.push((await clickCheck(second, w.id)).ms);
      await second.context().close();
    }
    rows.push({ w, first: median(first), ready: median(ready), later: median(later), python: median(python), n: later.length });
    process.stdout.write(`${w.exercise}: first Check ${first.map((t) => t.toFixed(0)).join(", ")} ms; with Python ready ` +
      `${ready.map((t) => t.toFixed(0)).join(", ")} ms; later ${later.map((t) => t.toFixed(0)).join(", ")} ms\n`);
  }
} finally {
  await browser.close();
  await site.close();
}
const width = Math.max(...rows.map((r) => r.w.exercise.length), 8);
console.log(`\nTime for Check in the page (headless Chromium, bundled Pyodide 0.17.1, the reference solution), median of ${RUNS} page loads:`);
console.log(`  ${"exercise".padEnd(width)}  first Check (with Python's load)  first Check (Python ready)  later Checks  (of which in Python)`);
for (const r of rows) {
  console.log(`  ${r.w.exercise.padEnd(width)}  ${`${r.first.toFixed(0)} ms`.padStart(32)}  ${`${r.ready.toFixed(0)} ms`.padStart(26)}  ` +
    `${`${r.later.toFixed(0)} ms`.padStart(12)}  ` +
    `${`(${r.python.toFixed(0)} ms)`.padStart(19)}   n=${r.n}`);
}
