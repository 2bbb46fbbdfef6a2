// The scenario widget: the views a page asks for (3D with playback, line and path plots,
// matrices, values), controls, and live re-runs in the page's Python worker.
//
// It shows the baked payload (computed by the build under CPython) at once, then re-runs
// the scenario in the worker whenever a control changes.  Runs are coalesced: at most one
// in flight, and only the latest pending change runs next.  A diverged, refused or failed
// run never replaces the last good result.  Every number shown comes from Python.

import { escapeHtml } from "../dom.js";
import { MeshcatView } from "../views/meshcat_view.js";
import { fileNamePart, ViewMenu } from "../views/view_menu.js";
import { MasterArmView } from "../views/master_view.js";
import { LinePlot, PathPlot } from "../views/plots.js";
import { Playback } from "../views/playback.js";
import { MatrixView, ValuesView } from "../views/tables.js";
import { frameAt, TopdownView } from "../views/topdown_view.js";
import { ControlPanel } from "./control_panel.js";
import { WidgetTools } from "./widget_exports.js";
import { WidgetState } from "./widget_state.js";

const PROGRESS_AFTER_MS = 500; // a re-run shows its progress bar once it has taken this long

function nearestIndex(values, target) {
  let lo = 0, hi = values.length - 1;
  while (lo < hi) {
    const mid = (lo + hi) >> 1;
    if (values[mid] < target) lo = mid + 1; else hi = mid;
  }
  return lo;
}

export class ScenarioWidget {
  constructor(root, { runtime }) {
    this.root = root;
    this.runtime = runtime;
    this.payloadURL = root.dataset.payload;
    this.current = null; // the payload on show (always a good run)
    this.inFlight = false;
    this.pending = null;
    this.views = {};
  }

  async mount() {
    const reply = await fetch(this.payloadURL);
    if (!reply.ok) throw new Error(`cannot load the baked run ${this.payloadURL}: HTTP ${reply.status}`);
    const baked = await reply.json();
    this.request = baked.request;
    this.build(baked);
    this.show(baked, { origin: "baked", aimCamera: true });
    this.root.dataset.state = "baked";
    performance.mark("mmlab:baked-shown");
    this.state.restore(); // the stored or linked controls (then one live re-run, as a change would)
  }

  build(baked) {
    const order = baked.view_order;
    // the 3D and the top-down views take the main column; plots and tables the side
    const isMain = (type) => type === "meshcat" || type === "topdown";
    const has3d = order.some((name) => isMain(baked.views[name].type));
    this.root.innerHTML = `
      <header class="widget-head">
        <h3>${escapeHtml(baked.scenario.title)}</h3>
        <p class="widget-source">scenario <code>${escapeHtml(baked.request.source)}</code></p>
      </header>
      <p class="widget-status" role="status" aria-live="polite"></p>
      <progress class="run-progress" max="1" value="0" aria-label="How far the re-run is" hidden></progress>
      <p class="widget-notice" role="alert" hidden></p>
      <div class="widget-grid${has3d ? "" : " no-3d"}">
        <div class="widget-main"></div>
        <div class="widget-side"></div>
      </div>
      <div class="widget-actions"><button type="button" class="stop-run" hidden>Stop the run</button></div>`;
    this.status = this.root.querySelector(".widget-status");
    this.progressBar = this.root.querySelector(".run-progress");
    this.notice = this.root.querySelector(".widget-notice");
    const main = this.root.querySelector(".widget-main");
    const side = this.root.querySelector(".widget-side");
    this.viewTypes = {};
    for (const name of order) {
      const spec = baked.views[name];
      const figure = document.createElement("figure");
      figure.className = `view view-${spec.type}`;
      figure.dataset.view = name;
      (isMain(spec.type) ? main : side).appendChild(figure);
      this.views[name] = this.createView(figure, spec, baked);
      this.viewTypes[name] = spec.type;
    }
    const controls = document.createElement("div");
    controls.className = "controls-host";
    // the controls sit in the main column: under the 3D view, or (without one) beside the plots they change
    main.appendChild(controls);
    this.controls = new ControlPanel(controls, baked.controls, { onChange: (overrides) => {
      this.schedule(overrides);
      this.state.changed(overrides);
      this.tools.controlsChanged();
    } });
    // kept across reloads, carried by a link, exported (lab/widgets/widget_state.js, widget_exports.js)
    const toolsHost = document.createElement("div");
    toolsHost.className = "tools-host";
    this.root.appendChild(toolsHost);
    this.state = new WidgetState(this, { onNote: (text) => this.tools.say(text) });
    this.tools = new WidgetTools(this, this.state, toolsHost);
    const resetControls = controls.querySelector(".reset-controls");
    if (resetControls) resetControls.addEventListener("click", () => this.state.cleared());
    this.stopButton = this.root.querySelector(".stop-run");
    this.stopButton.addEventListener("click", () => {
      this.pending = null;
      this.runtime.cancel();
    });
  }

  createView(figure, spec, baked) {
    if (spec.type === "meshcat") {
      const host = document.createElement("div");
      host.className = "meshcat-host";
      figure.appendChild(host);
      const name = `3D view: ${baked.scenario.title}`;
      const view = new MeshcatView(host, { name });
      // the figure's name, its live frame description and its caption (view_menu.js, meshcat_view.js)
      const stem = `${(this.root.id || "widget").replace(/^widget-/, "")}-${figure.dataset.view}`;
      figure.setAttribute("aria-label", name);
      view.description.id = `view3d-${stem}-description`;
      const menu = new ViewMenu(figure, view, { name: fileNamePart(stem),
        onFrameTime: () => this.current.meshcat.frames.t[view.index], follows: baked.meshcat.describe.payload ? "payload" : "robot" });
      figure.appendChild(menu.root);
      if (baked.meshcat.frames.t.length > 1) {
        this.playback = new Playback(figure, { onFrame: (i, t) => this.onFrame(i, t), label: baked.meshcat.frames.label,
          unit: baked.meshcat.frames.unit });
      }
      figure.appendChild(view.description);
      const caption = document.createElement("figcaption");
      caption.id = `view3d-${stem}-caption`;
      caption.textContent = spec.caption || "";
      figure.appendChild(caption);
      figure.setAttribute("aria-describedby", `${caption.id} ${view.description.id}`);
      this.meshcat = view;
      this.viewMenu = menu;
      return view;
    }
    if (spec.type === "topdown") {
      const view = new TopdownView(figure, null);
      this.topdown = view;
      // without a 3D view the top-down view carries the playback controls
      if (!this.playback && spec.t.length > 1 && !baked.view_order.some((name) => baked.views[name].type === "meshcat")) {
        this.playback = new Playback(view.playbackSlot, { onFrame: (i, t) => this.onFrame(i, t) });
      }
      return view;
    }
    if (spec.type === "master_arm") {
      const view = new MasterArmView(figure, null);
      // a widget with neither a 3D nor a top-down view: the master arm carries the playback controls
      const carried = baked.view_order.some((name) => ["meshcat", "topdown"].includes(baked.views[name].type));
      if (!this.playback && spec.t.length > 1 && !carried) {
        this.playback = new Playback(view.playbackSlot, { onFrame: (i, t) => this.onFrame(i, t) });
        this.playback.root.style.flexWrap = "wrap"; // fits a phone (as the top-down view's row, static/lab.css)
      }
      return view;
    }
    // a plot reads the status of the payload on show: a run that stopped early is drawn up to where it stopped
    if (spec.type === "line") return new LinePlot(figure, spec, { status: () => this.current && this.current.status });
    if (spec.type === "path") return new PathPlot(figure, spec, { status: () => this.current && this.current.status });
    if (spec.type === "matrix") return new MatrixView(figure);
    if (spec.type === "values") return new ValuesView(figure);
    throw new Error(`unknown view type ${spec.type}`);
  }

  show(payload, { origin, aimCamera = false }) {
    this.current = payload;
    for (const name of payload.view_order) {
      const spec = payload.views[name];
      if (spec.type !== this.viewTypes[name] && spec.type !== "meshcat" && this.viewTypes[name] !== "meshcat") {
        // a control changed what the view can show (a line plot of the CMAC, or why there is none): rebuild it
        const old = this.root.querySelector(`figure[data-view="${name}"]`);
        const figure = document.createElement("figure");
        figure.className = `view view-${spec.type}`;
        figure.dataset.view = name;
        old.replaceWith(figure);
        this.views[name] = this.createView(figure, spec, payload);
        this.viewTypes[name] = spec.type;
      }
      const view = this.views[name];
      if (spec.type === "meshcat") view.show(payload.meshcat, { aimCamera });
      else if (spec.type === "line" || spec.type === "path") view.update(payload.series, spec);
      else view.update(spec);
    }
    if (this.playback) this.playback.load(this.clockTimes(payload));
    else if (this.meshcat) this.meshcat.setFrame(0);
    const rt = payload.runtime;
    const where = origin === "baked"
      ? `Baked run, computed when the site was built (CPython ${rt.python}, NumPy ${rt.numpy}).`
      : `Live run in the page (${rt.implementation === "pyodide" ? "Pyodide" : rt.implementation}, Python ${rt.python}, NumPy ${rt.numpy})${payload.elapsedMs ? ` in ${(payload.elapsedMs / 1000).toFixed(2)} s` : ""}.`;
    const warnings = (payload.scenario.warnings || []).map((w) => ` Warning: ${w.path}: ${w.message}.`).join("");
    this.shownStatus = where + warnings;
    this.setStatus(this.shownStatus);
    const notes = (payload.notes || []).map((note) => `${note[0].toUpperCase()}${note.slice(1)}.`);
    if (payload.status.reason && !payload.status.diverged) notes.unshift(payload.status.reason);
    // a baked run that stops early is the lesson (the team chapter's naive split, its pure consensus): say so
    if (payload.status.diverged && origin === "baked") {
      notes.unshift(`This run stopped at t = ${payload.status.diverged_at.toFixed(2)} s: ${payload.status.reason}; its plots end there.`);
    }
    this.setNotice(notes.join(" "));
    this.root.dataset.origin = origin;
  }

  /**
   * The playback clock's frame times: the top-down view's when there is one (its frames are the finest), else the
   * 3D view's, else those of the first other view with frames of its own (the master arm's).
   */
  clockTimes(payload) {
    const topdown = payload.view_order.find((name) => payload.views[name].type === "topdown");
    if (topdown) return payload.views[topdown].t;
    if (payload.view_order.some((name) => payload.views[name].type === "meshcat")) return payload.meshcat.frames.t;
    const animated = payload.view_order.find((name) => this.isAnimated(payload.views[name]));
    return animated ? payload.views[animated].t : payload.meshcat.frames.t;
  }

  /** Whether a view spec has frames of its own that the playback clock drives (the top-down and master arm views). */
  isAnimated(spec) {
    return spec.type !== "meshcat" && Array.isArray(spec.t) && spec.t.length > 0;
  }

  onFrame(index, t) {
    // one clock for every view: each shows its own frame at (or just before) time t
    const playing = Boolean(this.playback && this.playback.playing);
    if (this.meshcat) {
      const times = this.current.meshcat.frames.t;
      this.meshcat.setFrame(times === this.playback?.times ? index : frameAt(times, t), { playing });
    }
    for (const name of this.current.view_order) {
      const view = this.views[name], spec = this.current.views[name];
      // every view with frames of its own (the top-down view, the master arm) shows its frame at t
      if (this.isAnimated(spec) && typeof view.setFrame === "function") {
        const times = spec.t;
        view.setFrame(times === this.playback?.times ? index : frameAt(times, t), { playing });
      } else if (view instanceof LinePlot) view.setMarker(t);
      else if (view instanceof PathPlot) view.setMarkerIndex(nearestIndex(this.current.series.t || [], t));
    }
  }

  setStatus(text) {
    this.status.textContent = text;
  }

  setNotice(text) {
    this.notice.hidden = !text;
    this.notice.textContent = text || "";
  }

  schedule(overrides) {
    this.pending = overrides;
    if (!this.inFlight) this.runPending();
  }

  async runPending() {
    const overrides = this.pending;
    this.pending = null;
    this.inFlight = true;
    this.root.dataset.state = "running";
    this.stopButton.hidden = false;
    this.setStatus(this.runtime.state === "ready" ? "Re-running in Python…" : "Waiting for the Python runtime to load…");
    // a run that reports how far it is shows it once it has taken half a second (a short run just finishes)
    const started = performance.now();
    const onProgress = (fraction) => {
      if (performance.now() - started < PROGRESS_AFTER_MS) return;
      this.progressBar.hidden = false;
      this.progressBar.value = fraction;
      this.setStatus(`Re-running in Python… ${Math.round(100 * fraction)} %`);
    };
    try {
      const { response, elapsedMs } = await this.runtime.run({
        scenario: this.request.scenario, source: this.request.source, controls: this.request.controls,
        views: this.request.views, overrides,
      }, { onProgress });
      this.receive(response, elapsedMs);
    } catch (error) {
      const text = error.kind === "cancelled" ? "The run was stopped."
        : error.kind === "timeout" ? `The run ${error.message} and was stopped.`
        : `The run failed: ${error.message}.`;
      this.setNotice(`${text} Showing the last good result.`);
      this.setStatus(this.shownStatus);
    } finally {
      this.inFlight = false;
      this.progressBar.hidden = true;
      this.stopButton.hidden = true;
      this.root.dataset.state = "idle";
      if (this.pending) this.runPending();
    }
  }

  receive(response, elapsedMs) {
    if (!response.ok) {
      const problems = response.error.problems
        ? response.error.problems.map((p) => `${p.path}: ${p.message}`).join("; ")
        : response.error.message;
      this.setNotice(`Python refused the run (${problems}). Showing the last good result.`);
      this.setStatus(this.shownStatus);
      return;
    }
    const payload = response.payload;
    if (payload.status.diverged) {
      // the plots draw the diverged run up to where it diverged (its series end there); the 3D view and the
      // tables keep the last good result.  A plot whose view the diverged run does not have as such stays.
      const at = payload.status.diverged_at;
      let drawn = 0;
      for (const name of this.current.view_order) {
        const view = this.views[name], spec = payload.views[name];
        if (!spec || spec.type !== this.viewTypes[name] || !(view instanceof LinePlot || view instanceof PathPlot)) continue;
        const keys = spec.type === "line" ? [spec.x, ...view.series.map((s) => s.key)] : view.paths.flatMap((p) => [p.x, p.y]);
        if (!keys.every((key) => Array.isArray(payload.series[key]))) continue;
        view.update(payload.series, spec, { divergedAt: at });
        drawn++;
      }
      this.setNotice(`This run diverged at t = ${at.toFixed(2)} s: ${payload.status.reason}. ` +
        "Showing the last good result." +
        (drawn ? ` The plots draw the diverged run up to t = ${at.toFixed(2)} s, where a line marks it.` : ""));
      this.root.dataset.diverged = "true";
      this.setStatus(this.shownStatus);
      return;
    }
    this.root.dataset.diverged = "false";
    payload.elapsedMs = elapsedMs;
    this.show(payload, { origin: "live" });
    performance.mark("mmlab:live-shown");
  }
}
