// Exports of a plot: an SVG document drawn from the plot's data and scales (every point of every series, no
// decimation), and a PNG of the plot's canvas with its title and legend drawn in.  Nothing here computes
// physics; the numbers are the payload's.

import { decadeTicks, niceTicks, powerOfTenLabel, tickLabel } from "./plot_axes.js";
import { LINE_WIDTH } from "./palette.js";

const FONT = "system-ui, -apple-system, 'Segoe UI', Roboto, sans-serif";

function escapeXml(text) {
  return String(text).replace(/&/g, "&amp;").replace(/</g, "&lt;").replace(/>/g, "&gt;").replace(/"/g, "&quot;");
}

function round(v) {
  return Math.round(v * 100) / 100;
}

/** The ticks of one axis: [{value, label}] (powers of ten on a log axis). */
export function axisTicks(scale, pixels) {
  if (scale.log) {
    return decadeTicks(scale.min, scale.max, pixels, 18).map((k) => ({ value: Number(`1e${k}`), label: powerOfTenLabel(k) }));
  }
  const values = niceTicks(scale.min, scale.max, Math.max(2, Math.round(pixels / 60)));
  const step = values.length > 1 ? values[1] - values[0] : Math.abs(values[0] || 1);
  return values.map((value) => ({ value, label: tickLabel(value, step) }));
}

function projector(scale, from, to) {
  if (scale.log) {
    const a = Math.log10(scale.min), b = Math.log10(scale.max);
    return (v) => from + (Math.log10(v) - a) / (b - a || 1) * (to - from);
  }
  return (v) => from + (v - scale.min) / (scale.max - scale.min || 1) * (to - from);
}

/**
 * A standalone SVG document of a plot.
 * plot: {title, caption?, width, height, x: {min, max, log?, label}, y: {min, max, log?, label},
 * y2?: {...} (a right axis), equal?: true (x and y on equal scales: a square frame), series: [{label, color, dash, xs, ys, axis?: "right"}], markers?: [{x, label}]}.
 * Each series is one <polyline> with one point per sample (samples off a log axis, <= 0, are left out).
 */
export function plotSVG(plot) {
  const width = Math.max(320, Math.round(plot.width)), plotHeight = Math.max(200, Math.round(plot.height));
  const legendRows = plot.series.length;
  const titleHeight = 28, legendHeight = 8 + 18 * legendRows;
  const height = titleHeight + plotHeight + legendHeight;
  const left = 70, right = plot.y2 ? 70 : 16, top0 = titleHeight + 8, bottom0 = titleHeight + plotHeight - 46;
  let x0 = left, x1 = width - right, top = top0, bottom = bottom0;
  if (plot.equal) { // equal scales (a path plot's ranges span the same length): a square frame, centred
    const side = Math.min(x1 - x0, bottom - top);
    x0 = left + (x1 - x0 - side) / 2; x1 = x0 + side;
    top = top0 + (bottom - top - side) / 2; bottom = top + side;
  }
  const px = projector(plot.x, x0, x1);
  const py = projector(plot.y, bottom, top);
  const py2 = plot.y2 ? projector(plot.y2, bottom, top) : null;
  const parts = [];
  parts.push(`<?xml version="1.0" encoding="UTF-8"?>`);
  parts.push(`<svg xmlns="http://www.w3.org/2000/svg" width="${width}" height="${height}" viewBox="0 0 ${width} ${height}" ` +
    `font-family="${escapeXml(FONT)}" font-size="12">`);
  parts.push(`<title>${escapeXml(plot.title)}</title>`);
  if (plot.caption) parts.push(`<desc>${escapeXml(plot.caption)}</desc>`);
  parts.push(`<rect width="${width}" height="${height}" fill="#ffffff"/>`);
  parts.push(`<text x="${width / 2}" y="19" text-anchor="middle" font-size="15" font-weight="600" fill="#1d2a30">${escapeXml(plot.title)}</text>`);
  // the grid and the ticks
  const grid = [], labels = [];
  for (const t of axisTicks(plot.x, x1 - x0)) {
    if (t.value < plot.x.min || t.value > plot.x.max) continue;
    const x = round(px(t.value));
    grid.push(`<line x1="${x}" y1="${top}" x2="${x}" y2="${bottom}"/>`);
    labels.push(`<text x="${x}" y="${bottom + 16}" text-anchor="middle">${escapeXml(t.label)}</text>`);
  }
  for (const t of axisTicks(plot.y, bottom - top)) {
    if (t.value < plot.y.min || t.value > plot.y.max) continue;
    const y = round(py(t.value));
    grid.push(`<line x1="${x0}" y1="${y}" x2="${x1}" y2="${y}"/>`);
    labels.push(`<text x="${x0 - 6}" y="${y + 4}" text-anchor="end">${escapeXml(t.label)}</text>`);
  }
  if (plot.y2) {
    for (const t of axisTicks(plot.y2, bottom - top)) {
      if (t.value < plot.y2.min || t.value > plot.y2.max) continue;
      labels.push(`<text x="${x1 + 6}" y="${round(py2(t.value)) + 4}" text-anchor="start">${escapeXml(t.label)}</text>`);
    }
  }
  parts.push(`<g class="grid" stroke="#e3e7e9" stroke-width="1">${grid.join("")}</g>`);
  parts.push(`<rect class="frame" x="${x0}" y="${top}" width="${x1 - x0}" height="${bottom - top}" fill="none" stroke="#8a979d"/>`);
  parts.push(`<g class="ticks" fill="#1d2a30">${labels.join("")}</g>`);
  parts.push(`<text class="axis-label" x="${(x0 + x1) / 2}" y="${bottom + 36}" text-anchor="middle" fill="#1d2a30">${escapeXml(plot.x.label)}</text>`);
  parts.push(`<text class="axis-label" transform="translate(16 ${(top + bottom) / 2}) rotate(-90)" text-anchor="middle" fill="#1d2a30">${escapeXml(plot.y.label)}</text>`);
  if (plot.y2) {
    parts.push(`<text class="axis-label" transform="translate(${width - 10} ${(top + bottom) / 2}) rotate(90)" text-anchor="middle" fill="#1d2a30">${escapeXml(plot.y2.label)}</text>`);
  }
  // the series, clipped to the plot's frame
  parts.push(`<defs><clipPath id="plot-area"><rect x="${x0}" y="${top}" width="${x1 - x0}" height="${bottom - top}"/></clipPath></defs>`);
  parts.push(`<g class="series" clip-path="url(#plot-area)" fill="none" stroke-width="${LINE_WIDTH}" stroke-linejoin="round">`);
  for (const s of plot.series) {
    const project = s.axis === "right" && py2 ? py2 : py;
    const logY = s.axis === "right" && plot.y2 ? plot.y2.log : plot.y.log;
    const points = [];
    for (let i = 0; i < s.xs.length; i++) {
      const x = s.xs[i], y = s.ys[i];
      if (!Number.isFinite(x) || !Number.isFinite(y) || (logY && y <= 0) || (plot.x.log && x <= 0)) continue;
      points.push(`${round(px(x))},${round(project(y))}`);
    }
    const dash = s.dash && s.dash.length ? ` stroke-dasharray="${s.dash.join(" ")}"` : "";
    parts.push(`<polyline data-label="${escapeXml(s.label)}" stroke="${s.color}"${dash} points="${points.join(" ")}"/>`);
  }
  parts.push(`</g>`);
  for (const m of plot.markers || []) {
    if (!(m.x >= plot.x.min && m.x <= plot.x.max)) continue;
    const x = round(px(m.x));
    parts.push(`<g class="marker"><line x1="${x}" y1="${top}" x2="${x}" y2="${bottom}" stroke="#b5482f" stroke-width="1.5" stroke-dasharray="4 3"/>` +
      `<text x="${x - 4}" y="${top + 14}" text-anchor="end" fill="#b5482f">${escapeXml(m.label)}</text></g>`);
  }
  // the legend: a line sample in each series' look, then its label
  const legend = [];
  plot.series.forEach((s, i) => {
    const y = titleHeight + plotHeight + 12 + 18 * i;
    const dash = s.dash && s.dash.length ? ` stroke-dasharray="${s.dash.join(" ")}"` : "";
    legend.push(`<line x1="${x0}" y1="${y}" x2="${x0 + 28}" y2="${y}" stroke="${s.color}" stroke-width="${LINE_WIDTH}"${dash}/>` +
      `<text x="${x0 + 36}" y="${y + 4}" fill="#1d2a30">${escapeXml(s.label)}</text>`);
  });
  parts.push(`<g class="legend">${legend.join("")}</g>`);
  parts.push(`</svg>`);
  return parts.join("\n");
}

/**
 * A PNG of a plot: its canvas (uPlot's, device pixels) with the title above and a legend under it.
 * legend: [{label, color, dash}]; markers are already on the canvas.  Resolves to a Blob.
 */
export function plotPNG(canvas, { title, legend, ratio = 1 }) {
  const pad = 10 * ratio, titleHeight = 30 * ratio, row = 20 * ratio;
  const out = document.createElement("canvas");
  out.width = Math.max(canvas.width, 200);
  out.height = titleHeight + canvas.height + pad + row * legend.length + pad;
  const ctx = out.getContext("2d");
  ctx.fillStyle = "#ffffff";
  ctx.fillRect(0, 0, out.width, out.height);
  ctx.fillStyle = "#1d2a30";
  ctx.font = `600 ${15 * ratio}px ${FONT}`;
  ctx.textAlign = "center";
  ctx.textBaseline = "middle";
  ctx.fillText(title, out.width / 2, titleHeight / 2, out.width - 2 * pad);
  ctx.drawImage(canvas, 0, titleHeight);
  ctx.textAlign = "left";
  ctx.font = `${12 * ratio}px ${FONT}`;
  legend.forEach((s, i) => {
    const y = titleHeight + canvas.height + pad + row * i + row / 2;
    ctx.save();
    ctx.strokeStyle = s.color;
    ctx.lineWidth = LINE_WIDTH * ratio;
    ctx.setLineDash((s.dash || []).map((v) => v * ratio));
    ctx.beginPath();
    ctx.moveTo(pad * 4, y);
    ctx.lineTo(pad * 4 + 28 * ratio, y);
    ctx.stroke();
    ctx.restore();
    ctx.fillStyle = "#1d2a30";
    ctx.fillText(s.label, pad * 4 + 36 * ratio, y);
  });
  return new Promise((resolve, reject) => out.toBlob((blob) => (blob ? resolve(blob) : reject(new Error("the browser made no PNG"))), "image/png"));
}

/** The file name of an export: `<chapter>-<widget>-<view>.<ext>` from the page's path and the widget's id. */
export function exportName(figure, ext) {
  const page = (location.pathname.split("/").pop() || "index.html").replace(/\.html?$/, "") || "index";
  const widget = figure.closest(".widget");
  const id = widget && widget.id ? widget.id.replace(/^widget-/, "") : "widget";
  const view = figure.dataset.view || "plot";
  return `${page}-${id}-${view}.${ext}`.replace(/[^A-Za-z0-9._-]+/g, "_");
}
