// uPlot views: time series with a playback marker, and an x-y path plot with equal axes.
// They draw what the payload holds; nothing here computes physics.

import uPlot from "../../vendor/uplot/uPlot.esm.js";
import { unitText } from "./tables.js";

const COLORS = ["#00798c", "#d1495b", "#edae49", "#30638e", "#66a182"];

function markerPlugin(getTime) {
  return {
    hooks: {
      draw: [(u) => {
        const t = getTime();
        if (t === null || t === undefined) return;
        const x = u.valToPos(t, "x", true);
        const { ctx } = u;
        ctx.save();
        ctx.strokeStyle = "rgba(60,60,60,0.55)";
        ctx.lineWidth = 1 * devicePixelRatio;
        ctx.beginPath();
        ctx.moveTo(x, u.bbox.top);
        ctx.lineTo(x, u.bbox.top + u.bbox.height);
        ctx.stroke();
        ctx.restore();
      }],
    },
  };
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

// A plot is as wide as its container (the widget's column: the whole widget on a phone); a container not laid
// out yet (a hidden step) gets a provisional 240 px until the ResizeObserver sees its width.
const HIDDEN_WIDTH = 240;

function sizeOf(container, aspect) {
  const width = container.clientWidth > 0 ? container.clientWidth : HIDDEN_WIDTH;
  return { width, height: Math.round(width * aspect) };
}

/**
 * A line plot over one series: time (with a marker that follows playback) or a swept variable.
 * spec: {title, x, x_label, x_unit, series: [{key, label, unit, axis: "left"|"right", dash?: [on, off] px}], marker,
 * log}.
 */
export class LinePlot {
  constructor(container, spec, { aspect = 0.55 } = {}) {
    this.container = container;
    this.spec = spec;
    this.series = spec.series;
    this.aspect = aspect;
    this.markerValue = typeof spec.marker === "number" ? spec.marker : null;
    const units = { left: [], right: [] };
    for (const s of this.series) {
      const side = s.axis === "right" ? "right" : "left";
      if (!units[side].includes(s.unit)) units[side].push(s.unit);
    }
    units.left = units.left.length ? units.left.join("; ") : null;
    units.right = units.right.length ? units.right.join("; ") : null;
    const distr = spec.log ? 3 : 1;
    const tickValues = spec.log ? { values: (u, ticks) => ticks.map((v) => (v === null || v === undefined ? "" : v.toExponential(0))) } : {};
    const options = {
      title: spec.title,
      ...sizeOf(container, aspect),
      scales: { x: { time: false }, left: { distr, log: 10 }, right: { distr, log: 10 } },
      legend: { live: true },
      plugins: [markerPlugin(() => this.markerValue)],
      series: [
        { label: `${spec.x_label} [${spec.x_unit}]`, value: (u, v) => (v === null || v === undefined ? "-" : v.toFixed(2)) },
        ...this.series.map((s, i) => ({
          label: `${s.label} [${unitText(s.unit)}]`,
          stroke: COLORS[i % COLORS.length],
          width: 1.5,
          ...(Array.isArray(s.dash) ? { dash: s.dash } : {}),
          scale: s.axis === "right" ? "right" : "left",
          value: (u, v) => (v === null || v === undefined ? "-" : v.toPrecision(4)),
        })),
      ],
      axes: [
        { label: `${spec.x_label} [${spec.x_unit}]` },
        { scale: "left", label: units.left ? `[${unitText(units.left)}]` : "", size: spec.log ? 60 : 50, ...tickValues },
        ...(units.right ? [{ scale: "right", side: 1, label: `[${unitText(units.right)}]`, grid: { show: false }, ...tickValues }] : []),
      ],
    };
    this.plot = new uPlot(options, [[0, 1], ...this.series.map(() => [1, 1])], container);
    new ResizeObserver(() => this.resize()).observe(container);
  }

  resize() {
    if (this.container.clientWidth > 0) this.plot.setSize(sizeOf(this.container, this.aspect));
  }

  update(payloadSeries, spec = this.spec) {
    if (typeof spec.marker === "number") this.markerValue = spec.marker;
    this.plot.setData([payloadSeries[this.spec.x], ...this.series.map((s) => payloadSeries[s.key])]);
  }

  /** Follow playback (only for plots over the playback variable). */
  setMarker(value) {
    if (this.spec.marker !== "playback") return;
    this.markerValue = value;
    this.plot.redraw(false, false);
  }
}

/**
 * An x-y plot of paths with equal scales on both axes.
 * paths: [{x, y, label}] keys into payload.series; marker follows the playback index.
 */
export class PathPlot {
  constructor(container, { title, paths, unit = "m" }) {
    this.spec = { title, paths };
    this.container = container;
    this.paths = paths;
    this.markerIndex = null;
    this.data = null;
    const equalRange = (axis) => (u) => {
      const box = this.bounds || { x: [-1, 1], y: [-1, 1] };
      const span = Math.max(box.x[1] - box.x[0], box.y[1] - box.y[0]) * 1.08 || 1;
      const mid = (box[axis][0] + box[axis][1]) / 2;
      return [mid - span / 2, mid + span / 2];
    };
    const options = {
      mode: 2,
      title,
      ...sizeOf(container, 1),
      legend: { live: false },
      cursor: { show: false },
      scales: { x: { time: false, range: equalRange("x") }, y: { range: equalRange("y") } },
      axes: [{ label: `x [${unit}]` }, { label: `y [${unit}]` }],
      series: [
        {},
        ...paths.map((p, i) => ({
          label: p.label,
          stroke: p.color || COLORS[i % COLORS.length],
          width: p.width || 1.5,
          dash: p.dash,
          facets: [{ scale: "x", auto: true }, { scale: "y", auto: true }],
          paths: polyline,
          points: { show: false },
        })),
      ],
      plugins: [{
        hooks: {
          draw: [(u) => {
            if (this.markerIndex === null || !this.data) return;
            const ctx = u.ctx;
            this.paths.forEach((p, i) => {
              const xs = this.data[p.x], ys = this.data[p.y];
              const k = Math.min(this.markerIndex, xs.length - 1);
              ctx.save();
              ctx.fillStyle = p.color || COLORS[i % COLORS.length];
              ctx.beginPath();
              ctx.arc(u.valToPos(xs[k], "x", true), u.valToPos(ys[k], "y", true), 4 * devicePixelRatio, 0, 2 * Math.PI);
              ctx.fill();
              ctx.restore();
            });
          }],
        },
      }],
    };
    this.plot = new uPlot(options, [null, ...paths.map(() => [[0], [0]])], container);
    new ResizeObserver(() => this.resize()).observe(container);
  }

  resize() {
    if (this.container.clientWidth > 0) this.plot.setSize(sizeOf(this.container, 1));
  }

  update(payloadSeries) {
    this.data = payloadSeries;
    let box = { x: [Infinity, -Infinity], y: [Infinity, -Infinity] };
    for (const p of this.paths) {
      for (const v of payloadSeries[p.x]) { box.x[0] = Math.min(box.x[0], v); box.x[1] = Math.max(box.x[1], v); }
      for (const v of payloadSeries[p.y]) { box.y[0] = Math.min(box.y[0], v); box.y[1] = Math.max(box.y[1], v); }
    }
    this.bounds = box;
    this.plot.setData([null, ...this.paths.map((p) => [payloadSeries[p.x], payloadSeries[p.y]])]);
  }

  setMarkerIndex(index) {
    this.markerIndex = index;
    this.plot.redraw(false, false);
  }
}
