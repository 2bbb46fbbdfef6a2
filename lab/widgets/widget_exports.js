// A scenario widget's share-and-export toolbar: "Copy link" (the page's address with this widget's changed
// controls, lab/chapter/hash.js), "Run as CSV" (the run on show, baked or live) and "Scenario variant (YAML)"
// (the changed controls as a scenario file that extends the widget's own, for an instructor to keep).
//
// The CSV has one column per series of the run's payload that holds one number per time step, time first, each
// header naming its unit ("e1 [m]"); a first comment line names the scenario, the run (baked or live) and its
// changes; series of another length (a CMAC's cells) are named in a second comment line, not in the columns.
//
// The variant is read by mmlab.scenarios.load.read_yaml: `extends:` the widget's scenario file (the variant is
// meant to sit beside it), a `title:`, and `changes:` with each changed control: a quantity as a whole field
// {value, source: assumed, why}, a choice or a flag as its bare value (they carry no provenance).  The reason
// comes from a text box the student or instructor fills.  The YAML is written by js-yaml (loaded when first
// needed), whose quoting keeps text such as "yes" or "1e-7" what it is for PyYAML.
//
// Figures may add their own export buttons to the same toolbar: `tools.add(button)` puts one in its
// `.figure-exports` slot.

import { download, escapeHtml } from "../dom.js";
import { valueText } from "./widget_state.js";

const CLIPBOARD_WAIT_MS = 3000; // a clipboard that has not answered by then is treated as refused
const MAX_WHY_CHARS = 500; // a reason is one line; scenario texts may hold 4000 (mmlab/scenarios/limits.py)

function csvCell(text) {
  return /[",\n\r]/.test(text) ? `"${text.replace(/"/g, '""')}"` : text;
}

/** The unit of series `key` of a payload: its `units` entry, else a plot's series or axis that names it ("" when none). */
export function seriesUnit(payload, key) {
  const units = payload.units || {};
  if (typeof units[key] === "string") return units[key];
  for (const name of payload.view_order || Object.keys(payload.views || {})) {
    const view = (payload.views || {})[name];
    if (!view || view.type !== "line") continue;
    if (view.x === key && typeof view.x_unit === "string") return view.x_unit;
    const series = (view.series || []).find((s) => s.key === key);
    if (series && typeof series.unit === "string") return series.unit;
  }
  return "";
}

/** The payload's time column: `t` when it has one, else the x axis of its first line plot (a sweep), else its first series. */
export function timeKey(payload) {
  const series = payload.series || {};
  if (Array.isArray(series.t)) return "t";
  for (const name of payload.view_order || []) {
    const view = (payload.views || {})[name];
    if (view && view.type === "line" && Array.isArray(series[view.x])) return view.x;
  }
  return Object.keys(series).find((key) => Array.isArray(series[key])) || null;
}

/** "path = value, ..." for a run's overrides, list values in their text form. */
export function changesText(overrides, specs = []) {
  const byPath = new Map(specs.map((spec) => [spec.path, spec]));
  return Object.entries(overrides || {}).map(([path, value]) => {
    const spec = byPath.get(path) || { type: Array.isArray(value) ? (Array.isArray(value[0]) ? "matrix" : "vector") : "number" };
    return `${path} = ${valueText(spec, value)}`;
  }).join(", ");
}

/**
 * A run's payload as CSV text: {text, rows, columns, left}.  `origin` "baked" or "live"; `specs` the widget's
 * control specs (for the changes' text).
 *
 * >>> runCsv({scenario: {title: "T", source: "s.yaml", overrides: {}}, series: {t: [0, 0.5], x: [1, 2]},
 * ...         units: {t: "s", x: "m"}}, {origin: "baked"}).text
 * "# T (s.yaml), baked run, the scenario's own values\nt [s],x [m]\n0,1\n0.5,2\n"
 */
export function runCsv(payload, { origin = "baked", specs = [], where = "" } = {}) {
  const series = payload.series || {};
  const time = timeKey(payload);
  if (!time) throw new Error("this run has no series to export");
  const rows = series[time].length;
  const numeric = (values) => values.every((x) => x === null || (typeof x === "number" && Number.isFinite(x)));
  const columns = [time];
  const left = [];
  for (const key of Object.keys(series)) {
    if (key === time || !Array.isArray(series[key])) continue;
    if (series[key].length === rows && numeric(series[key])) columns.push(key);
    else left.push(`${key} (${series[key].length} values)`);
  }
  const scenario = payload.scenario || {};
  const changes = changesText(scenario.overrides, specs);
  const lines = [`# ${scenario.title || "run"} (${scenario.source || "?"}), ${origin} run${where ? ` of ${where}` : ""}, ` +
    `${changes ? `changes: ${changes}` : "the scenario's own values"}`];
  if (left.length) lines.push(`# not in the columns (not one value per time step): ${left.join(", ")}`);
  lines.push(columns.map((key) => {
    const unit = seriesUnit(payload, key);
    return csvCell(unit ? `${key} [${unit}]` : key);
  }).join(","));
  const data = columns.map((key) => series[key]);
  for (let i = 0; i < rows; i++) {
    let line = "";
    for (let c = 0; c < data.length; c++) {
      const x = data[c][i];
      line += (c ? "," : "") + (x === null || x === undefined ? "" : String(x));
    }
    lines.push(line);
  }
  return { text: `${lines.join("\n")}\n`, rows, columns: columns.length, left };
}

/** The file name of a scenario's variant: "base_circle.yaml" and widget "kinematic" give "base_circle_kinematic.yaml". */
export function variantFileName(source, widgetId) {
  const stem = String(source).split("/").pop().replace(/\.ya?ml$/, "");
  return `${stem}_${String(widgetId).replace(/[^\w-]+/g, "_")}.yaml`;
}

/**
 * The scenario variant (a plain object, as read_yaml reads it) of the changed controls `overrides` of a widget
 * whose scenario file is `source` and title `title`: each quantity with provenance `assumed` and the reason `why`.
 */
export function variantOf({ source, title, specs, overrides, why }) {
  const reason = String(why || "").replace(/\s+/g, " ").trim().slice(0, MAX_WHY_CHARS);
  if (!reason) throw new Error("a variant's changes need a reason (why)");
  const changes = {};
  const labels = [];
  for (const spec of specs) {
    if (!Object.prototype.hasOwnProperty.call(overrides, spec.path)) continue;
    const value = overrides[spec.path];
    changes[spec.path] = spec.type === "choice" || spec.type === "flag" ? value : { value, source: "assumed", why: reason };
    labels.push(`${spec.label} = ${valueText(spec, value)}`);
  }
  return {
    extends: String(source).split("/").pop(),
    title: labels.length ? `${title} (changed in the page: ${labels.join(", ")})` : title,
    changes,
  };
}

/** A variant object as YAML text, with a comment saying where it came from and how to check it. */
export async function variantYaml(variant, { where = "", fileName = "variant.yaml" } = {}) {
  const { dump } = await import("js-yaml");
  const head = [
    `# A variant of ${variant.extends}${where ? `: the controls changed in ${where}` : ""}.`,
    `# Put it beside ${variant.extends} (in scenarios/) and check it: python -m mmlab validate scenarios/${fileName}`,
  ];
  return `${head.join("\n")}\n${dump(variant, { flowLevel: 2, lineWidth: -1 })}`;
}

/** Offer `text` as a download named `name` of MIME type `type`. */
function downloadText(text, name, type) {
  download(new Blob([text], { type }), name);
}

export class WidgetTools {
  /** widget: the scenario widget; state: its WidgetState (the link); host: the element the toolbar goes in. */
  constructor(widget, state, host) {
    this.widget = widget;
    this.state = state;
    const id = `${widget.root.id || "widget"}-tools`;
    const article = widget.root.closest("article.chapter");
    const heading = article && article.querySelector("h1");
    this.chapterTitle = heading ? heading.textContent.trim() : document.title;
    this.where = `the widget "${state.id}" of the chapter "${this.chapterTitle}" (${state.chapter}.html#${widget.root.id || ""})`;
    this.fileName = variantFileName(widget.request.source, state.id);
    host.innerHTML = `
      <div class="widget-tools" role="group" aria-label="Share and export this widget's run">
        <button type="button" class="copy-link">Copy link</button>
        <button type="button" class="export-csv">Run as CSV</button>
        <button type="button" class="export-variant" aria-expanded="false" aria-controls="${id}-variant">Scenario variant (YAML)</button>
        <span class="figure-exports"></span>
      </div>
      <p class="tools-status" role="status" aria-live="polite"></p>
      <p class="link-box" hidden>
        <label for="${id}-link">Link to this run</label>
        <input id="${id}-link" class="link-text" type="text" readonly spellcheck="false">
      </p>
      <div class="variant-panel" id="${id}-variant" hidden>
        <label for="${id}-why">Why these values (written as each changed value's reason)</label>
        <input id="${id}-why" class="variant-why" type="text" maxlength="${MAX_WHY_CHARS}" spellcheck="true"
          value="${escapeHtml(`chosen in ${this.where}`)}">
        <button type="button" class="download-variant">Download ${escapeHtml(this.fileName)}</button>
        <pre class="variant-preview"><code></code></pre>
      </div>`;
    const $ = (selector) => host.querySelector(selector);
    this.el = {
      status: $(".tools-status"), linkBox: $(".link-box"), linkText: $(".link-text"), variantButton: $(".export-variant"),
      panel: $(".variant-panel"), why: $(".variant-why"), preview: $(".variant-preview code"), slot: $(".figure-exports"),
    };
    $(".copy-link").addEventListener("click", () => this.copyLink());
    $(".export-csv").addEventListener("click", () => this.exportCsv());
    this.el.variantButton.addEventListener("click", () => this.toggleVariant());
    $(".download-variant").addEventListener("click", () => this.exportVariant());
    this.el.why.addEventListener("input", () => this.refreshPreview());
  }

  /** Put a figure's export button in the toolbar. */
  add(button) {
    this.el.slot.appendChild(button);
  }

  say(text) {
    this.el.status.textContent = text;
  }

  /** The controls changed: an open variant preview follows them. */
  controlsChanged() {
    if (!this.el.panel.hidden) this.refreshPreview();
  }

  async copyLink() {
    const url = this.state.linkURL();
    const count = Object.keys(this.widget.controls.overrides()).length;
    const what = count ? `its ${count} changed control${count > 1 ? "s" : ""}` : "the scenario's own values";
    this.el.linkText.value = url;
    try {
      if (!navigator.clipboard || typeof navigator.clipboard.writeText !== "function") {
        throw new Error("this page has no access to the clipboard");
      }
      let timer;
      const late = new Promise((_, reject) => { timer = setTimeout(() => reject(new Error("the clipboard did not answer")), CLIPBOARD_WAIT_MS); });
      try {
        await Promise.race([navigator.clipboard.writeText(url), late]);
      } finally {
        clearTimeout(timer);
      }
      this.el.linkBox.hidden = true;
      this.widget.root.dataset.linkCopied = "clipboard";
      this.say(`Link copied to the clipboard: it opens this step with this widget's run (${what}).`);
    } catch (error) {
      this.el.linkBox.hidden = false;
      this.el.linkText.focus();
      this.el.linkText.select();
      this.widget.root.dataset.linkCopied = "selected";
      this.say(`The browser did not let this page copy (${error.message}); the link below is selected: press Ctrl-C (or ⌘-C) to copy it.`);
    }
  }

  exportCsv() {
    const payload = this.widget.current;
    const origin = this.widget.root.dataset.origin === "live" ? "live" : "baked";
    try {
      const csv = runCsv(payload, { origin, specs: this.widget.controls.specs, where: this.where });
      const name = `${this.state.chapter}--${this.state.id}-${origin}.csv`;
      downloadText(csv.text, name, "text/csv");
      this.say(`Saved the ${origin} run on show as ${name}: ${csv.rows} rows of ${csv.columns} columns` +
        `${csv.left.length ? ` (${csv.left.length} series of another length named in its header)` : ""}.`);
    } catch (error) {
      this.say(`The run could not be saved as CSV: ${error.message}.`);
    }
  }

  variant() {
    const why = this.el.why.value.trim() || `chosen in ${this.where}`;
    return variantOf({ source: this.widget.request.source, title: this.widget.current.scenario.title,
      specs: this.widget.controls.specs, overrides: this.widget.controls.overrides(), why });
  }

  async refreshPreview() {
    // the YAML writer loads on first use: a preview asked for later may be ready sooner, and the latest one wins
    const asked = (this.previews = (this.previews || 0) + 1);
    let text;
    try {
      text = await variantYaml(this.variant(), { where: this.where, fileName: this.fileName });
    } catch (error) {
      text = `The variant could not be written: ${error.message}`;
    }
    if (asked === this.previews) this.el.preview.textContent = text;
  }

  toggleVariant() {
    const open = this.el.panel.hidden;
    this.el.panel.hidden = !open;
    this.el.variantButton.setAttribute("aria-expanded", String(open));
    if (open) this.refreshPreview();
  }

  async exportVariant() {
    try {
      const variant = this.variant();
      const text = await variantYaml(variant, { where: this.where, fileName: this.fileName });
      downloadText(text, this.fileName, "application/yaml");
      const count = Object.keys(variant.changes).length;
      this.say(count
        ? `Saved ${this.fileName}: ${variant.extends} with ${count} change${count > 1 ? "s" : ""}; put it beside ${variant.extends} in scenarios/.`
        : `Saved ${this.fileName}; no control is changed, so it is ${variant.extends} as it stands.`);
    } catch (error) {
      this.say(`The variant could not be written: ${error.message}.`);
    }
  }
}
