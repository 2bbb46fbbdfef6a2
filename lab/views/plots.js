// uPlot views: time series with a playback marker, and an x-y path plot with equal axes.
// They draw what the payload holds; nothing here computes physics.
//
// Each plot is a figure: a short title (its accessible name), the canvas, a caption (what it shows, the equation;
// "diverged at t = ... s" for a run drawn up to where it diverged), a text alternative built from the data (each
// series' label, unit, range and final value), and buttons to widen it (at desktop) and to save it as PNG or SVG.
// Colours and dashes: lab/views/palette.js (each series of a plot its own look).

import uPlot from "../../vendor/uplot/uPlot.esm.js";
import { unitText } from "./tables.js";
import { LINE_WIDTH, markerBackground, pathStyles, seriesStyles, styleWords } from "./palette.js";
import { decadeRange, decadeTicks, numberText, powerOfTenLabel } from "./plot_axes.js";
import { download } from "../dom.js";
import { exportName, plotPNG, plotSVG } from "./plot_export.js";

const DIVERGED_COLOR = "#b5482f"; // the page's warning colour (static/lab.css --warn)
const EXPANDED_MAX_HEIGHT = 460; // px: a widened plot keeps its aspect up to this height

let figureCount = 0;

// A plot is as wide as its container (the widget's column: the whole widget on a phone; the widget's width when
// expanded); a container not laid out yet (a hidden step) gets a provisional 240 px until the ResizeObserver sees it.
const HIDDEN_WIDTH = 240;

function sizeOf(container, aspect, expanded) {
  const width = container.clientWidth > 0 ? container.clientWidth : HIDDEN_WIDTH;
  const height = Math.round(width * aspect);
  return { width, height: expanded ? Math.min(height, EXPANDED_MAX_HEIGHT) : height };
}

function seriesLabel(label, unit) {
  return unit ? `${label} [${unitText(unit)}]` : label;
}

function finiteRange(values) {
  let low = Infinity, high = -Infinity;
  for (const v of values || []) {
    if (Number.isFinite(v)) { low = Math.min(low, v); high = Math.max(high, v); }
  }
  return low <= high ? [low, high] : null;
}

function lastFinite(values) {
  for (let i = (values || []).length - 1; i >= 0; i--) if (Number.isFinite(values[i])) return values[i];
  return null;
}

/** Whether a line plot's x is time (a run's divergence is a time). */
function overTime(spec) {
  return spec.x_unit === "s";
}

function logAxis(side) {
  return {
    // powers of ten only, every n-th decade so the labels never crowd (at least 18 px apart)
    splits: (u, axisIndex, min, max) => decadeTicks(min, max, u.bbox.height / devicePixelRatio, 18).map((k) => Number(`1e${k}`)),
    filter: (u, splits) => splits,
    values: (u, splits) => splits.map((v) => (v === null || v === undefined ? "" : powerOfTenLabel(Math.round(Math.log10(v))))),
    size: 58,
    ...(side ? { side } : {}),
  };
}

/** What the two plot kinds share: the figure around the canvas, the title and caption, expand, exports. */
class PlotFigure {
  constructor(figure, spec, aspect) {
    this.figure = figure;
    this.spec = spec;
    this.aspect = aspect;
    this.expanded = false;
    this.divergedAt = null;
    const id = `plot-${++figureCount}`;
    figure.classList.add("plot");
    figure.setAttribute("aria-labelledby", `${id}-title`);
    figure.setAttribute("aria-describedby", `${id}-caption ${id}-description`);
    figure.innerHTML = `
      <div class="plot-head">
        <p class="view-title plot-title" id="${id}-title"></p>
        <div class="plot-tools">
          <button type="button" class="plot-expand" aria-expanded="false" aria-controls="${id}-canvas">Expand</button>
          <button type="button" class="plot-png">PNG</button>
          <button type="button" class="plot-svg">SVG</button>
        </div>
      </div>
      <div class="plot-canvas" id="${id}-canvas"></div>
      <figcaption class="view-caption plot-caption" id="${id}-caption"><span class="caption-text"></span><span class="plot-diverged" hidden></span></figcaption>
      <p class="plot-description" id="${id}-description"></p>`;
    this.titleNode = figure.querySelector(".plot-title");
    this.canvasHost = figure.querySelector(".plot-canvas");
    this.captionText = figure.querySelector(".caption-text");
    this.divergedNote = figure.querySelector(".plot-diverged");
    this.description = figure.querySelector(".plot-description");
    this.expandButton = figure.querySelector(".plot-expand");
    this.expandButton.addEventListener("click", () => this.setExpanded(!this.expanded));
    figure.querySelector(".plot-png").addEventListener("click", () => this.savePNG());
    figure.querySelector(".plot-svg").addEventListener("click", () => this.saveSVG());
    this.setText(spec);
  }

  setText(spec) {
    const title = spec.title || "";
    this.titleNode.textContent = title;
    this.captionText.textContent = spec.caption || "";
    this.expandButton.setAttribute("aria-label", `Expand: ${title}`);
    this.figure.querySelector(".plot-png").setAttribute("aria-label", `PNG: save ${title} as an image`);
    this.figure.querySelector(".plot-svg").setAttribute("aria-label", `SVG: save ${title} as a drawing`);
  }

  setDiverged(divergedAt) {
    this.divergedAt = typeof divergedAt === "number" && Number.isFinite(divergedAt) ? divergedAt : null;
    this.divergedNote.hidden = this.divergedAt === null;
    this.divergedNote.textContent = this.divergedAt === null ? ""
      : `${this.captionText.textContent ? " " : ""}Diverged at t = ${this.divergedAt.toFixed(2)} s: drawn up to there.`;
    this.figure.dataset.diverged = this.divergedAt === null ? "false" : "true";
  }

  /** Widen the plot to the widget's full width (it moves under the widget's columns), or put it back. */
  setExpanded(expanded) {
    if (expanded === this.expanded) return;
    const grid = this.figure.closest(".widget-grid");
    if (expanded) {
      if (!grid) return; // not in a widget: nothing to widen into
      let wide = grid.parentElement.querySelector(":scope > .plots-wide");
      if (!wide) {
        wide = document.createElement("div");
        wide.className = "plots-wide";
        grid.after(wide);
      }
      this.placeholder = document.createElement("span");
      this.placeholder.className = "plot-slot";
      this.placeholder.hidden = true;
      this.figure.before(this.placeholder);
      wide.appendChild(this.figure);
    } else if (this.placeholder) {
      if (this.placeholder.isConnected) this.placeholder.replaceWith(this.figure);
      this.placeholder = null;
    }
    this.expanded = expanded;
    this.figure.classList.toggle("expanded", expanded);
    this.expandButton.setAttribute("aria-expanded", String(expanded));
    this.expandButton.textContent = expanded ? "Collapse" : "Expand";
    this.expandButton.setAttribute("aria-label", `${expanded ? "Collapse" : "Expand"}: ${this.titleNode.textContent}`);
    this.resize();
    this.expandButton.focus();
  }

  resize() {
    if (this.canvasHost.clientWidth > 0) this.plot.setSize(sizeOf(this.canvasHost, this.aspect, this.expanded));
  }

  observe() {
    new ResizeObserver(() => this.resize()).observe(this.canvasHost);
  }

  async savePNG() {
    const blob = await plotPNG(this.plot.ctx.canvas, { title: this.titleNode.textContent, legend: this.legendEntries(),
      ratio: devicePixelRatio });
    download(blob, exportName(this.figure, "png"));
  }

  saveSVG() {
    const text = this.svgText();
    download(new Blob([text], { type: "image/svg+xml" }), exportName(this.figure, "svg"));
  }
}

/**
 * Where the run on show diverged: `opts.divergedAt` when the widget says (a diverged live run drawn), else the
 * status of the payload on show (a baked run that stopped early), else null.
 */
function divergedTime(opts, status) {
  if (opts.divergedAt !== undefined) return opts.divergedAt;
  const shown = status ? status() : null;
  return shown && shown.diverged ? shown.diverged_at : null;
}

/**
 * A line plot over one series: time (with a marker that follows playback) or a swept variable.
 * spec: {title, caption?, x, x_label, x_unit, series: [{key, label, unit, axis: "left"|"right", reference_for?,
 * dash?: [on, off] px}], marker, log}.
 * options.status: () => the payload status on show ({diverged, diverged_at}), for a run drawn up to its divergence.
 */
export class LinePlot extends PlotFigure {
  constructor(figure, spec, { aspect = 0.6, status = null } = {}) {
    super(figure, spec, aspect);
    this.series = spec.series;
    this.status = status;
    this.styles = seriesStyles(this.series);
    this.markerValue = typeof spec.marker === "number" ? spec.marker : null;
    this.data = null;
    const units = { left: [], right: [] };
    for (const s of this.series) {
      const side = s.axis === "right" ? "right" : "left";
      if (!units[side].includes(s.unit)) units[side].push(s.unit);
    }
    this.units = {
      left: units.left.filter(Boolean).length ? units.left.filter(Boolean).join("; ") : null,
      right: units.right.length ? units.right.filter(Boolean).join("; ") : null,
    };
    this.hasRight = units.right.length > 0;
    const logScale = spec.log ? { distr: 3, log: 10, range: (u, min, max) => decadeRange(min, max) } : {};
    const xLabel = seriesLabel(spec.x_label, spec.x_unit);
    const options = {
      ...sizeOf(this.canvasHost, aspect, false),
      scales: { x: { time: false, range: (u, min, max) => this.xRange(min, max) }, left: { ...logScale },
        right: { ...logScale } },
      legend: { live: true, markers: { width: 0, fill: (u, i) => markerBackground(this.styles[i - 1]) } },
      plugins: [this.markerPlugin()],
      series: [
        { label: xLabel, value: (u, v) => (v === null || v === undefined ? "-" : v.toFixed(2)) },
        ...this.series.map((s, i) => ({
          label: seriesLabel(s.label, s.unit),
          stroke: this.styles[i].color,
          width: LINE_WIDTH,
          dash: this.styles[i].dash,
          scale: s.axis === "right" ? "right" : "left",
          points: { show: false },
          value: (u, v) => (v === null || v === undefined ? "-" : v.toPrecision(4)),
        })),
      ],
      axes: [
        { label: xLabel },
        { scale: "left", label: this.units.left ? `[${unitText(this.units.left)}]` : "", size: 56, ...(spec.log ? logAxis() : {}) },
        ...(this.hasRight ? [{ scale: "right", side: 1, label: this.units.right ? `[${unitText(this.units.right)}]` : "",
          grid: { show: false }, size: 56, ...(spec.log ? logAxis(1) : {}) }] : []),
      ],
    };
    this.plot = new uPlot(options, [[0, 1], ...this.series.map(() => [1, 1])], this.canvasHost);
    this.observe();
  }

  xRange(min, max) {
    if (this.divergedAt !== null && overTime(this.spec)) max = Math.max(max, this.divergedAt);
    if (!(max > min)) return [min - 1, max + 1];
    return [min, max];
  }

  markerPlugin() {
    const line = (u, x, color, dash) => {
      const { ctx } = u;
      ctx.save();
      ctx.strokeStyle = color;
      ctx.lineWidth = 1.5 * devicePixelRatio;
      ctx.setLineDash(dash.map((v) => v * devicePixelRatio));
      ctx.beginPath();
      ctx.moveTo(x, u.bbox.top);
      ctx.lineTo(x, u.bbox.top + u.bbox.height);
      ctx.stroke();
      ctx.restore();
    };
    return {
      hooks: {
        draw: [(u) => {
          if (this.divergedAt !== null && overTime(this.spec)) {
            const x = u.valToPos(this.divergedAt, "x", true);
            line(u, x, DIVERGED_COLOR, [5, 3]);
            const { ctx } = u;
            ctx.save();
            ctx.fillStyle = DIVERGED_COLOR;
            ctx.font = `${11 * devicePixelRatio}px system-ui, sans-serif`;
            ctx.textAlign = "right";
            ctx.fillText("diverged", x - 4 * devicePixelRatio, u.bbox.top + 12 * devicePixelRatio);
            ctx.restore();
          }
          const t = this.markerValue;
          if (t === null || t === undefined) return;
          line(u, u.valToPos(t, "x", true), "rgba(60,60,60,0.55)", []);
        }],
      },
    };
  }

  /**
   * Draw a payload's series.  opts.divergedAt (s) marks a run that diverged there (its series end at it); without
   * it, the status of the payload on show says.
   */
  update(payloadSeries, spec = this.spec, opts = {}) {
    if (typeof spec.marker === "number") this.markerValue = spec.marker;
    if (spec.title !== this.spec.title || spec.caption !== this.spec.caption) this.setText(spec);
    this.spec = { ...spec, series: this.series };
    this.setDiverged(divergedTime(opts, this.status));
    this.data = { x: payloadSeries[spec.x], ys: this.series.map((s) => payloadSeries[s.key]) };
    this.plot.setData([this.data.x, ...this.data.ys]);
    this.describe();
  }

  /** Follow playback (only for plots over the playback variable). */
  setMarker(value) {
    if (this.spec.marker !== "playback") return;
    this.markerValue = value;
    this.plot.redraw(false, false);
  }

  legendEntries() {
    return this.series.map((s, i) => ({ label: seriesLabel(s.label, s.unit), ...this.styles[i] }));
  }

  /** The text alternative: the plot's variable and span, then per series its label, unit, look, range, final value. */
  describe() {
    if (!this.data) return;
    const xs = finiteRange(this.data.x);
    const parts = [`Line plot${this.spec.log ? " on a log scale" : ""} of ${this.series.length} series over ` +
      `${seriesLabel(this.spec.x_label, this.spec.x_unit)}` +
      (xs ? `, from ${numberText(xs[0])} to ${numberText(xs[1])}.` : ".")];
    this.series.forEach((s, i) => {
      const values = this.data.ys[i];
      const range = finiteRange(values);
      parts.push(`${s.label}${s.unit ? ` [${unitText(s.unit)}]` : ""} (${styleWords(this.styles[i])}): ` +
        (range ? `from ${numberText(range[0])} to ${numberText(range[1])}, final ${numberText(lastFinite(values))}.` : "no data."));
    });
    if (this.divergedAt !== null) parts.push(`The run diverged at t = ${this.divergedAt.toFixed(2)} s; it is drawn up to there.`);
    this.description.textContent = parts.join(" ");
  }

  svgText() {
    const u = this.plot;
    const scale = (key) => ({ min: u.scales[key].min, max: u.scales[key].max, log: u.scales[key].distr === 3 });
    const xs = this.data ? this.data.x : [];
    return plotSVG({
      title: this.titleNode.textContent, caption: this.captionText.textContent + this.divergedNote.textContent,
      width: u.width, height: u.height,
      x: { ...scale("x"), label: seriesLabel(this.spec.x_label, this.spec.x_unit) },
      y: { ...(u.scales.left && u.scales.left.min !== undefined && u.scales.left.min !== null ? scale("left") : { min: 0, max: 1 }),
        label: this.units.left ? `[${unitText(this.units.left)}]` : "" },
      ...(this.hasRight ? { y2: { ...scale("right"), label: this.units.right ? `[${unitText(this.units.right)}]` : "" } } : {}),
      series: this.series.map((s, i) => ({ label: seriesLabel(s.label, s.unit), ...this.styles[i], xs,
        ys: this.data ? this.data.ys[i] : [], axis: s.axis === "right" ? "right" : "left" })),
      markers: this.divergedAt !== null && overTime(this.spec) ? [{ x: this.divergedAt, label: "diverged" }] : [],
    });
  }
}

// A plain polyline through every point.  uPlot's own line builders assume x is sorted
// (they decimate by x pixel), which a path in the plane is not.
function polyline(u, seriesIndex) {
  const [xs, ys] = u.data[seriesIndex];
  const stroke = new Path2D();
  for (let i = 0; i < xs.length; i++) {
    const px = u.valToPos(xs[i], "x", true);
    const py = u.valToPos(ys[i], "y", true);
    if (i === 0) stroke.moveTo(px, py); else stroke.lineTo(px, py);
  }
  return { stroke, fill: null, clip: null, band: null, gaps: null, flags: 0 };
}

/**
 * An x-y plot of paths with equal scales on both axes.
 * spec: {title, caption?, paths: [{x, y, label, role?: "reference"|"robot"|"end_effector", dash?}], unit?}; the
 * keys index payload.series; the marker follows the playback index.
 */
export class PathPlot extends PlotFigure {
  constructor(figure, spec, { status = null } = {}) {
    super(figure, spec, 1);
    const { paths, unit = "m" } = spec;
    this.unit = unit;
    this.paths = paths;
    this.status = status;
    this.styles = pathStyles(paths);
    this.markerIndex = null;
    this.data = null;
    const equalRange = (axis) => () => {
      const box = this.bounds || { x: [-1, 1], y: [-1, 1] };
      const span = Math.max(box.x[1] - box.x[0], box.y[1] - box.y[0]) * 1.08 || 1;
      const mid = (box[axis][0] + box[axis][1]) / 2;
      return [mid - span / 2, mid + span / 2];
    };
    const options = {
      mode: 2,
      ...sizeOf(this.canvasHost, 1, false),
      legend: { live: false, markers: { width: 0, fill: (u, i) => markerBackground(this.styles[i - 1]) } },
      cursor: { show: false },
      scales: { x: { time: false, range: equalRange("x") }, y: { range: equalRange("y") } },
      axes: [{ label: `x [${unit}]` }, { label: `y [${unit}]`, size: 56 }],
      series: [
        {},
        ...paths.map((p, i) => ({
          label: p.label,
          stroke: this.styles[i].color,
          width: LINE_WIDTH,
          dash: this.styles[i].dash,
          facets: [{ scale: "x", auto: true }, { scale: "y", auto: true }],
          paths: polyline,
          points: { show: false },
        })),
      ],
      plugins: [{
        hooks: {
          draw: [(u) => {
            if (!this.data) return;
            const ctx = u.ctx;
            this.paths.forEach((p, i) => {
              const xs = this.data[p.x], ys = this.data[p.y];
              if (!xs || xs.length === 0) return;
              const at = (k) => [u.valToPos(xs[k], "x", true), u.valToPos(ys[k], "y", true)];
              if (this.divergedAt !== null) { // a cross where the diverged run ends
                const [cx, cy] = at(xs.length - 1), r = 5 * devicePixelRatio;
                ctx.save();
                ctx.strokeStyle = DIVERGED_COLOR;
                ctx.lineWidth = 2 * devicePixelRatio;
                ctx.beginPath();
                ctx.moveTo(cx - r, cy - r); ctx.lineTo(cx + r, cy + r);
                ctx.moveTo(cx - r, cy + r); ctx.lineTo(cx + r, cy - r);
                ctx.stroke();
                ctx.restore();
              }
              if (this.markerIndex === null) return;
              const [mx, my] = at(Math.min(this.markerIndex, xs.length - 1));
              ctx.save();
              ctx.fillStyle = this.styles[i].color;
              ctx.beginPath();
              ctx.arc(mx, my, 4 * devicePixelRatio, 0, 2 * Math.PI);
              ctx.fill();
              ctx.restore();
            });
          }],
        },
      }],
    };
    this.plot = new uPlot(options, [null, ...paths.map(() => [[0], [0]])], this.canvasHost);
    this.observe();
  }

  update(payloadSeries, spec = this.spec, opts = {}) {
    if (spec.title !== this.spec.title || spec.caption !== this.spec.caption) this.setText(spec);
    this.spec = { ...spec, paths: this.paths };
    this.setDiverged(divergedTime(opts, this.status));
    this.data = payloadSeries;
    const box = { x: [Infinity, -Infinity], y: [Infinity, -Infinity] };
    for (const p of this.paths) {
      for (const v of payloadSeries[p.x]) { box.x[0] = Math.min(box.x[0], v); box.x[1] = Math.max(box.x[1], v); }
      for (const v of payloadSeries[p.y]) { box.y[0] = Math.min(box.y[0], v); box.y[1] = Math.max(box.y[1], v); }
    }
    this.bounds = box;
    this.plot.setData([null, ...this.paths.map((p) => [payloadSeries[p.x], payloadSeries[p.y]])]);
    this.describe();
  }

  setMarkerIndex(index) {
    this.markerIndex = index;
    this.plot.redraw(false, false);
  }

  legendEntries() {
    return this.paths.map((p, i) => ({ label: p.label, ...this.styles[i] }));
  }

  describe() {
    if (!this.data) return;
    const parts = [`Path plot of ${this.paths.length} ${this.paths.length === 1 ? "path" : "paths"} in the plane, ` +
      `x and y in ${unitText(this.unit)} on equal scales.`];
    this.paths.forEach((p, i) => {
      const xs = this.data[p.x], ys = this.data[p.y];
      const rx = finiteRange(xs), ry = finiteRange(ys);
      parts.push(`${p.label} (${styleWords(this.styles[i])}): ` + (rx && ry
        ? `x from ${numberText(rx[0])} to ${numberText(rx[1])}, y from ${numberText(ry[0])} to ${numberText(ry[1])}, ` +
          `final (${numberText(lastFinite(xs))}, ${numberText(lastFinite(ys))}).`
        : "no data."));
    });
    if (this.divergedAt !== null) parts.push(`The run diverged at t = ${this.divergedAt.toFixed(2)} s; the paths end there (a cross).`);
    this.description.textContent = parts.join(" ");
  }

  svgText() {
    const u = this.plot;
    const scale = (key) => ({ min: u.scales[key].min, max: u.scales[key].max, log: false });
    return plotSVG({
      title: this.titleNode.textContent, caption: this.captionText.textContent + this.divergedNote.textContent,
      width: u.width, height: u.height,
      x: { ...scale("x"), label: `x [${this.unit}]` }, y: { ...scale("y"), label: `y [${this.unit}]` }, equal: true,
      series: this.paths.map((p, i) => ({ label: p.label, ...this.styles[i], xs: this.data ? this.data[p.x] : [],
        ys: this.data ? this.data[p.y] : [] })),
    });
  }
}
