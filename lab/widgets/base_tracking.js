// The base-tracking widget: 3D view with playback, error and path plots, controls, metrics.
//
// It shows the baked payload (computed by the build under CPython) at once, then re-runs
// the scenario in the page's Python worker whenever a control changes.  Runs are
// coalesced: at most one in flight, and only the latest pending change runs next.
// A diverged, refused or failed run never replaces the last good result.

import { MeshcatView } from "../views/meshcat_view.js";
import { PathPlot, TimePlot } from "../views/plots.js";
import { Playback } from "../views/playback.js";
import { ControlPanel } from "./control_panel.js";

const METRICS = [
  ["tracking_error_final", "final position error", "m"],
  ["heading_error_final", "final heading error", "rad"],
  ["tracking_error_rms", "RMS position error", "m"],
  ["settle_time", "settles into 1 cm / 0.01 rad at", "s"],
];

function formatNumber(value) {
  if (value === null || value === undefined) return "never";
  if (value === 0) return "0";
  const magnitude = Math.abs(value);
  return magnitude >= 0.01 && magnitude < 1e4 ? value.toFixed(magnitude < 1 ? 4 : 2) : value.toExponential(3);
}

function nearestIndex(times, t) {
  let lo = 0, hi = times.length - 1;
  while (lo < hi) {
    const mid = (lo + hi) >> 1;
    if (times[mid] < t) lo = mid + 1; else hi = mid;
  }
  return lo;
}

export class BaseTrackingWidget {
  constructor(root, { runtime }) {
    this.root = root;
    this.runtime = runtime;
    this.payloadURL = root.dataset.payload;
    this.current = null; // the payload on show (always a good run)
    this.inFlight = false;
    this.pending = null;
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
  }

  build(baked) {
    this.root.innerHTML = `
      <header class="widget-head">
        <h3>${baked.scenario.title}</h3>
        <p class="widget-source">scenario <code>${baked.request.source}</code></p>
      </header>
      <p class="widget-status" role="status" aria-live="polite"></p>
      <p class="widget-notice" role="alert" hidden></p>
      <div class="widget-grid">
        <div class="widget-main">
          <figure class="view-3d"><div class="meshcat-host"></div>
            <figcaption>3D view: the base (grey body, dark tracks, orange nose) and the reference robot (red outline) on the reference path (red); the base's path in teal.
            <button type="button" class="reset-view">Reset view</button></figcaption></figure>
          <div class="controls-host"></div>
        </div>
        <div class="widget-side">
          <dl class="metrics"></dl>
          <figure class="plot-errors"></figure>
          <figure class="plot-path"></figure>
        </div>
      </div>
      <div class="widget-actions"><button type="button" class="stop-run" hidden>Stop the run</button></div>`;
    this.status = this.root.querySelector(".widget-status");
    this.notice = this.root.querySelector(".widget-notice");
    this.view = new MeshcatView(this.root.querySelector(".meshcat-host"));
    this.playback = new Playback(this.root.querySelector(".view-3d"), { onFrame: (i, t) => this.onFrame(i, t) });
    this.root.querySelector(".reset-view").addEventListener("click", () => this.view.aimCamera());
    this.errors = new TimePlot(this.root.querySelector(".plot-errors"), {
      title: "Tracking errors (robot frame, eq. 7.6)",
      series: [
        { key: "e1", label: "e1 along", unit: "m" },
        { key: "e2", label: "e2 lateral", unit: "m" },
        { key: "e3", label: "e3 heading", unit: "rad", axis: "right" },
      ],
    });
    this.path = new PathPlot(this.root.querySelector(".plot-path"), {
      title: "Path, top view",
      paths: [
        { x: "x_r", y: "y_r", label: "reference", color: "#d1495b", dash: [6, 4] },
        { x: "x", y: "y", label: "base", color: "#00798c" },
      ],
    });
    this.controls = new ControlPanel(this.root.querySelector(".controls-host"), baked.controls, {
      onChange: (overrides) => this.schedule(overrides),
    });
    this.stopButton = this.root.querySelector(".stop-run");
    this.stopButton.addEventListener("click", () => {
      this.pending = null;
      this.runtime.cancel();
    });
    this.metrics = this.root.querySelector(".metrics");
  }

  show(payload, { origin, aimCamera = false }) {
    this.current = payload;
    this.view.show(payload.meshcat, { aimCamera });
    this.errors.update(payload.series);
    this.path.update(payload.series);
    this.playback.load(payload.meshcat.frames.t);
    this.metrics.innerHTML = METRICS.map(([key, label, unit]) =>
      `<div data-metric="${key}"><dt>${label}</dt><dd><span class="value">${formatNumber(payload.metrics[key])}</span> ${payload.metrics[key] === null ? "" : unit}</dd></div>`,
    ).join("");
    const rt = payload.runtime;
    const where = origin === "baked"
      ? `Baked run, computed when the site was built (CPython ${rt.python}, NumPy ${rt.numpy}).`
      : `Live run in the page (${rt.implementation === "pyodide" ? "Pyodide" : rt.implementation}, Python ${rt.python}, NumPy ${rt.numpy})${payload.elapsedMs ? ` in ${(payload.elapsedMs / 1000).toFixed(2)} s` : ""}.`;
    const warnings = (payload.scenario.warnings || []).map((w) => ` Warning: ${w.path}: ${w.message}.`).join("");
    this.shownStatus = where + warnings;
    this.setStatus(this.shownStatus);
    this.root.dataset.origin = origin;
  }

  onFrame(index, t) {
    this.view.setFrame(index);
    this.errors.setMarker(t);
    if (this.current) this.path.setMarkerIndex(nearestIndex(this.current.series.t, t));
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
    try {
      const { response, elapsedMs } = await this.runtime.run({
        scenario: this.request.scenario, source: this.request.source, controls: this.request.controls, overrides,
      });
      this.receive(response, elapsedMs);
    } catch (error) {
      const text = error.kind === "cancelled" ? "The run was stopped."
        : error.kind === "timeout" ? `The run ${error.message} and was stopped.`
        : `The run failed: ${error.message}.`;
      this.setNotice(`${text} Showing the last good result.`);
      this.setStatus(this.shownStatus);
    } finally {
      this.inFlight = false;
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
      this.setNotice(`This run diverged at t = ${payload.status.diverged_at.toFixed(2)} s: ${payload.status.reason}. ` +
        "Showing the last good result.");
      this.root.dataset.diverged = "true";
      this.setStatus(this.shownStatus);
      return;
    }
    this.root.dataset.diverged = "false";
    this.setNotice("");
    payload.elapsedMs = elapsedMs;
    this.show(payload, { origin: "live" });
    performance.mark("mmlab:live-shown");
  }
}
