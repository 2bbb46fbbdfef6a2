// Entry point of every page: step navigation, the Python runtime, and the widgets.

import { ChapterSteps } from "./chapter/steps.js";
import "./chapter/live_reload.js"; // served by npm start: reload after a good build, a failed build's error shown
import { escapeHtml } from "./dom.js";
import { chooseRuntime, PythonRuntime } from "./runtime/client.js";
import { RuntimeStatus } from "./views/runtime_status.js";
import { ScenarioWidget } from "./widgets/scenario_widget.js";

// each widget type's class; the exercise widget (with the code editor) loads only where a page has one
const WIDGETS = {
  scenario: async () => ScenarioWidget,
  exercise: async () => (await import("./widgets/exercise_widget.js")).ExerciseWidget,
};

const config = JSON.parse(document.getElementById("mmlab-config").textContent);
const article = document.querySelector("article.chapter");
if (article) new ChapterSteps(article);

// from disk (file://) the widgets' data, editor and Python cannot load: file_notice.js says so instead
const hosts = location.protocol === "file:" ? [] : [...document.querySelectorAll("[data-widget]")];
if (hosts.length) {
  const { runtime: chosen, notice } = chooseRuntime(config.runtime, location.search);
  const runtime = new PythonRuntime({
    runtime: chosen,
    cdnURL: config.cdnURL,
    bundledURL: config.bundledURL,
    coreURL: config.coreURL,
    workerURL: config.workerURL,
    versions: config.pyodide,
    runTimeLimitMs: config.runTimeLimitMs,
  });
  new RuntimeStatus(document.getElementById("runtime-status"), runtime, { notice });
  window.mmlabRuntime = runtime; // for the console and end-to-end tests
  const mounted = hosts.map(async (host) => {
    const load = WIDGETS[host.dataset.widget];
    try {
      if (!load) throw new Error(`unknown widget "${host.dataset.widget}"`);
      const Widget = await load();
      const widget = new Widget(host, { runtime });
      await widget.mount();
    } catch (error) {
      host.dataset.state = "broken";
      host.insertAdjacentHTML("beforeend", `<p class="widget-notice" role="alert">This widget could not be shown: ${escapeHtml(error.message)}</p>`);
      console.warn(error);
    }
  });
  runtime.addEventListener("state", (event) => {
    if (event.detail.state === "ready") performance.mark("mmlab:runtime-ready");
  });
  // Python loads once the first baked run is on show: the reader has something to look at, and the other widgets
  // mount while the worker downloads and compiles on its own thread (an exercise's editor need not wait for it,
  // nor it for the editor)
  const baked = mounted.filter((_, i) => hosts[i].dataset.widget === "scenario");
  (baked.length ? Promise.race(baked) : Promise.resolve()).then(() => {
    performance.mark("mmlab:runtime-start");
    return runtime.start();
  }).catch(() => {
    // the status line says that no runtime loaded; the baked runs stay
  });
}
