// Tabular views: a matrix with row and column labels, and a list of labelled values.
// They show numbers computed in Python; nothing here computes them.

import { escapeHtml } from "../dom.js";

export function formatNumber(value) {
  if (value === null || value === undefined) return "never";
  if (typeof value !== "number") return String(value);
  if (value === 0) return "0";
  if (Number.isInteger(value) && Math.abs(value) < 1e6) return String(value);
  const magnitude = Math.abs(value);
  return magnitude >= 0.01 && magnitude < 1e4 ? value.toFixed(magnitude < 1 ? 4 : 2) : value.toExponential(3);
}

// Greek letters that units and captions spell out ("m per unit of nu"), as the page's math writes them
const GREEK = { nu: "ν", omega: "ω", theta: "θ", tau: "τ", mu: "μ", Lambda: "Λ" };

/** A unit (or a caption) as text to show: squares and cubes raised, spelled-out Greek letters as letters ("m per unit of ν"). */
export function unitText(unit) {
  return String(unit || "").replace(/\^2/g, "²").replace(/\^3/g, "³")
    .replace(/\b(nu|omega|theta|tau|mu|Lambda)\b/g, (name) => GREEK[name]);
}

/**
 * spec: {title, rows, row_labels, col_labels, unit, caption}.  The table sits in its own scroll region (a keyboard
 * can focus it, a screen reader names it after the title): a wide matrix scrolls there, not the page.
 */
export class MatrixView {
  constructor(container) {
    this.container = container;
  }

  update(spec) {
    const head = `<tr><td></td>${spec.col_labels.map((c) => `<th scope="col">${escapeHtml(c)}</th>`).join("")}</tr>`;
    const body = spec.rows.map((row, i) => `<tr><th scope="row">${escapeHtml(spec.row_labels[i])}</th>${
      row.map((v) => `<td>${formatNumber(v)}</td>`).join("")}</tr>`).join("");
    this.container.innerHTML = `<figcaption class="view-title">${escapeHtml(spec.title)}${spec.unit ? ` <span class="unit">[${escapeHtml(unitText(spec.unit))}]</span>` : ""}</figcaption>
      <div class="table-scroll" role="region" tabindex="0" aria-label="${escapeHtml(spec.title)}"><table class="matrix">${head}${body}</table></div>${spec.caption ? `<p class="view-caption">${escapeHtml(unitText(spec.caption))}</p>` : ""}`;
  }
}

/** spec: {title, items: [{key, label, value, unit}]}; each value carries data-metric=key. */
export class ValuesView {
  constructor(container) {
    this.container = container;
  }

  update(spec) {
    this.container.innerHTML = `<figcaption class="view-title">${escapeHtml(spec.title)}</figcaption><dl class="metrics">${
      spec.items.map((item) => `<div data-metric="${escapeHtml(item.key)}"><dt>${escapeHtml(item.label)}</dt><dd><span class="value">${
        formatNumber(item.value)}</span> ${item.value === null ? "" : escapeHtml(unitText(item.unit))}</dd></div>`).join("")}</dl>`;
  }
}
