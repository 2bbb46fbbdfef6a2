// Controls for scenario fields: number box and slider, unit, allowed range and provenance.
// Units, ranges and labels come from the scenario schema; defaults and provenance from the
// scenario file (both packed by mmlab.worker.control_specs).  A value outside the range
// is refused here, with the allowed range shown, and never sent to Python.
//
// A number control's slider spans its teaching range (spec.range, the widget block's `ranges:`, checked by Python
// when the site is built) on spec.step; the number box takes anything the schema allows (spec.minimum ...
// spec.maximum, exclusive ends, whole numbers for an integer field: the same test as Python's
// Quantity.check_number), so a typed value may lie beyond the slider, which then pins at its end.  Values from the
// slider are put on its step's grid and written with the step's decimals; typed ones are kept to 12 significant
// digits, so no float noise (-0.001592653589793) ever shows.  A label with math (spec.label_html, typeset by the
// build with KaTeX) is shown as such; the input's accessible name stays the plain spec.label.

import { escapeHtml } from "../dom.js";
import { unitText } from "../views/tables.js";

const short = (x) => String(Number(x.toPrecision(6)));
const given = (x) => x !== null && x !== undefined;

/** What the schema allows, in words: Python's own (spec.allowed, Quantity.limits_text) with ≥ and ≤, and the unit. */
export function rangeText(spec) {
  let text = spec.allowed;
  if (typeof text === "string") {
    text = text.replace(/>=/g, "≥").replace(/<=/g, "≤");
  } else {
    const parts = [];
    if (given(spec.minimum)) parts.push(`${spec.exclusive_minimum ? ">" : "≥"} ${short(spec.minimum)}`);
    if (given(spec.maximum)) parts.push(`${spec.exclusive_maximum ? "<" : "≤"} ${short(spec.maximum)}`);
    text = `${spec.integer ? "a whole number " : ""}${parts.join(" and ") || "any finite number"}`;
  }
  return `${text} ${unitText(spec.unit)}`.trim();
}

/** null when Python would accept `value` for this field (Quantity.check_number), otherwise why not and what is allowed. */
export function checkValue(spec, value) {
  if (!Number.isFinite(value)) return `not a number; allowed: ${rangeText(spec)}`;
  const low = given(spec.minimum) && (spec.exclusive_minimum ? value <= spec.minimum : value < spec.minimum);
  const high = given(spec.maximum) && (spec.exclusive_maximum ? value >= spec.maximum : value > spec.maximum);
  if (low || high) return `${value} is outside the allowed range: ${rangeText(spec)}`;
  return spec.integer && !Number.isInteger(value) ? `${value} is not a whole number; allowed: ${rangeText(spec)}` : null;
}

/** Decimal places of a number's shortest text: "0.005" 3, "2.5e-7" 8, "250" 0. */
export function decimals(x) {
  const [mantissa, exponent] = String(x).toLowerCase().split("e");
  return Math.max(0, (mantissa.split(".")[1] || "").length - Number(exponent || 0));
}

/** `value` on the slider's grid, low + k step, written with no more decimals than low and step have. */
export function onStep(value, low, step) {
  const k = Math.round((value - low) / step);
  return Number((low + k * step).toFixed(Math.min(15, Math.max(decimals(step), decimals(low)))));
}

/** A typed value kept to 12 significant digits: what a person types, without float noise such as 0.30000000000000004. */
export function tidy(value) {
  return Number.isFinite(value) ? Number(value.toPrecision(12)) : value;
}

/**
 * The slider of a number control: {low, high, step}.  The teaching range and step when the build gave them
 * (spec.range); otherwise the schema's limits (an exclusive end one step in) on the schema's step or a hundredth.
 */
export function sliderSpan(spec) {
  if (Array.isArray(spec.range)) return { low: spec.range[0], high: spec.range[1], step: spec.step };
  const low = given(spec.minimum) ? spec.minimum : Math.min(0, spec.value) - 1;
  const high = given(spec.maximum) ? spec.maximum : Math.max(0, spec.value) + 1;
  const step = spec.step || (high - low) / 100;
  return { low: spec.exclusive_minimum ? low + step : low, high: spec.exclusive_maximum ? high - step : high, step };
}

/** A control's visible label: the build's typeset one (math), or the plain label. */
function labelHtml(spec) {
  return typeof spec.label_html === "string" ? spec.label_html : escapeHtml(spec.label);
}

function provenanceText(p) {
  if (!p) return "";
  const detail = p.source === "assumed" ? p.why : p.ref;
  return `${p.source}${detail ? ": " + detail : ""}${p.note ? " (" + p.note + ")" : ""}`;
}

/** A list field's value as the text its box shows: "1, 1, 3", or "0, 0, 1; 1, 0, 0; 0, 1, 0" for a matrix. */
export function listText(value) {
  if (!Array.isArray(value)) return String(value);
  return value.map((entry) => (Array.isArray(entry) ? entry.map(short).join(", ") : short(entry))).join(Array.isArray(value[0]) ? "; " : ", ");
}

/** Parse a list field's text: {value} or {complaint} saying what is wrong and what is allowed. */
export function parseList(spec, text) {
  const numbers = (part) => part.split(/[\s,]+/).filter((x) => x !== "").map(Number);
  const check = (entries, where) => {
    for (const [k, x] of entries.entries()) {
      const complaint = checkValue(spec, x);
      if (complaint) return `${where}entry ${k + 1}: ${complaint}`;
    }
    return null;
  };
  if (spec.type === "vector") {
    const value = numbers(text);
    if (value.length < spec.min_length || value.length > spec.max_length) {
      const want = spec.min_length === spec.max_length ? `${spec.min_length}` : `${spec.min_length} to ${spec.max_length}`;
      return { complaint: `${value.length} numbers; ${want} are needed, separated by commas` };
    }
    const complaint = check(value, "");
    return complaint ? { complaint } : { value };
  }
  const rows = text.split(/[;\n]+/).map((r) => r.trim()).filter((r) => r !== "").map(numbers);
  if (rows.length < spec.min_size || rows.length > spec.max_size) {
    return { complaint: `${rows.length} rows; ${spec.min_size} to ${spec.max_size} are needed, separated by ";"` };
  }
  for (const [i, row] of rows.entries()) {
    if (row.length !== rows.length) return { complaint: `row ${i + 1} has ${row.length} entries; the matrix is square, so ${rows.length}` };
    const complaint = check(row, `row ${i + 1}, `);
    if (complaint) return { complaint };
  }
  return { value: rows };
}

export class ControlPanel {
  /** specs: control specs from the payload; onChange(overrides) gets {path: value} of every changed control. */
  constructor(container, specs, { onChange }) {
    this.specs = specs;
    this.onChange = onChange;
    this.values = Object.fromEntries(specs.map((s) => [s.path, s.value]));
    this.root = document.createElement("div");
    this.root.className = "controls";
    container.appendChild(this.root);
    this.rows = specs.map((spec) => this.addRow(spec));
    const reset = document.createElement("button");
    reset.type = "button";
    reset.className = "reset-controls";
    reset.textContent = "Reset to the scenario's values";
    reset.addEventListener("click", () => this.reset());
    this.root.appendChild(reset);
  }

  addRow(spec) {
    if (spec.type === "choice" || spec.type === "flag") return this.addChoiceRow(spec);
    if (spec.type === "vector" || spec.type === "matrix") return this.addListRow(spec);
    const id = `ctl-${spec.path.replace(/\W/g, "-")}-${Math.random().toString(36).slice(2, 7)}`;
    const { low, high, step } = sliderSpan(spec);
    const row = document.createElement("div");
    row.className = "control";
    row.dataset.path = spec.path;
    row.innerHTML = `
      <label for="${id}" title="${escapeHtml(spec.doc)}">${labelHtml(spec)}</label>
      <input id="${id}" class="number" type="number" step="${step}" value="${tidy(spec.value)}" aria-label="${escapeHtml(spec.label)}" aria-describedby="${id}-range">
      <span class="unit">${escapeHtml(unitText(spec.unit))}</span>
      <input class="slider" type="range" min="${low}" max="${high}" step="${step}" value="${spec.value}" aria-label="${escapeHtml(spec.label)} slider" tabindex="-1">
      <span class="range" id="${id}-range">allowed ${escapeHtml(rangeText(spec))}</span>
      <span class="provenance source-${escapeHtml(spec.provenance.source)}" title="${escapeHtml(provenanceText(spec.provenance))}">${escapeHtml(provenanceText(spec.provenance))}</span>
      <span class="problem" role="alert" hidden></span>`;
    this.root.appendChild(row);
    const number = row.querySelector(".number");
    const slider = row.querySelector(".slider");
    const problem = row.querySelector(".problem");
    const accept = (raw, from) => {
      // the slider's value on its grid; a typed (or stored) one as typed, to 12 significant digits
      const value = from === slider ? onStep(Number(raw), low, step) : tidy(Number(raw));
      const complaint = raw === "" ? `empty; allowed: ${rangeText(spec)}` : checkValue(spec, value);
      row.classList.toggle("refused", Boolean(complaint));
      problem.hidden = !complaint;
      problem.textContent = complaint ? `Refused: ${complaint}` : "";
      if (complaint) return;
      if (from !== number || String(value) !== number.value) number.value = String(value);
      if (from !== slider) slider.value = String(value); // beyond the teaching range the slider pins at its end
      row.classList.toggle("changed", value !== spec.value);
      if (this.values[spec.path] === value) return;
      this.values[spec.path] = value;
      this.onChange(this.overrides());
    };
    number.addEventListener("change", () => accept(number.value, number));
    slider.addEventListener("input", () => accept(slider.value, slider));
    return { spec, number, slider, accept };
  }

  /** A list field edited as text: a vector ("1, 1, 3") or a square matrix (rows separated by ";"). Checked here
   * for its shape and each entry's range, as a number is; the scenario's own cross-checks (one weight per robot, a
   * graph everyone can hear) are Python's, and their refusal is shown by the widget. */
  addListRow(spec) {
    const id = `ctl-${spec.path.replace(/\W/g, "-")}-${Math.random().toString(36).slice(2, 7)}`;
    const row = document.createElement("div");
    row.className = `control list ${spec.type}`;
    row.dataset.path = spec.path;
    const shape = spec.type === "vector"
      ? (spec.min_length === spec.max_length ? `${spec.min_length} numbers` : `${spec.min_length} to ${spec.max_length} numbers`)
      : `a square matrix of ${spec.min_size} to ${spec.max_size} rows, rows separated by ";"`;
    row.innerHTML = `
      <label for="${id}" title="${escapeHtml(spec.doc)}">${labelHtml(spec)}</label>
      <input id="${id}" class="list-text" type="text" spellcheck="false" value="${escapeHtml(listText(spec.value))}" aria-label="${escapeHtml(spec.label)}" aria-describedby="${id}-range">
      <span class="unit">${escapeHtml(unitText(spec.unit))}</span>
      <span class="range" id="${id}-range">${escapeHtml(shape)}, each ${escapeHtml(rangeText(spec))}</span>
      <span class="provenance source-${escapeHtml(spec.provenance.source)}" title="${escapeHtml(provenanceText(spec.provenance))}">${escapeHtml(provenanceText(spec.provenance))}</span>
      <span class="problem" role="alert" hidden></span>`;
    this.root.appendChild(row);
    const input = row.querySelector(".list-text");
    const problem = row.querySelector(".problem");
    const accept = (raw) => {
      const text = typeof raw === "string" ? raw : listText(raw);
      const { value, complaint } = parseList(spec, text);
      row.classList.toggle("refused", Boolean(complaint));
      problem.hidden = !complaint;
      problem.textContent = complaint ? `Refused: ${complaint}` : "";
      if (complaint) return;
      input.value = listText(value);
      const same = listText(value) === listText(spec.value);
      row.classList.toggle("changed", !same);
      if (listText(this.values[spec.path]) === listText(value)) return;
      this.values[spec.path] = same ? spec.value : value;
      this.onChange(this.overrides());
    };
    input.addEventListener("change", () => accept(input.value));
    return { spec, number: input, slider: input, accept };
  }

  /** A choice among the schema's options (a select), or a flag (a checkbox). */
  addChoiceRow(spec) {
    const id = `ctl-${spec.path.replace(/\W/g, "-")}-${Math.random().toString(36).slice(2, 7)}`;
    const row = document.createElement("div");
    row.className = "control choice";
    row.dataset.path = spec.path;
    const input = spec.type === "flag"
      ? `<input id="${id}" class="flag" type="checkbox"${spec.value ? " checked" : ""}>`
      : `<select id="${id}" class="choice">${spec.options.map((option) =>
        `<option value="${escapeHtml(option)}"${option === spec.value ? " selected" : ""}>${escapeHtml(String(option).replace(/_/g, " "))}</option>`).join("")}</select>`;
    row.innerHTML = `
      <label for="${id}" title="${escapeHtml(spec.doc)}">${escapeHtml(spec.label)}</label>
      ${input}
      <span class="provenance">${escapeHtml(spec.doc)}</span>`;
    this.root.appendChild(row);
    const element = row.querySelector(spec.type === "flag" ? ".flag" : ".choice");
    const accept = (raw) => {
      const value = spec.type === "flag" ? raw === true || raw === "true" : String(raw);
      if (spec.type === "flag") element.checked = value;
      else element.value = value;
      row.classList.toggle("changed", value !== spec.value);
      if (this.values[spec.path] === value) return;
      this.values[spec.path] = value;
      this.onChange(this.overrides());
    };
    element.addEventListener("change", () => accept(spec.type === "flag" ? element.checked : element.value));
    return { spec, number: element, slider: element, accept };
  }

  /** The controls whose values differ from the scenario file's. */
  overrides() {
    const changed = {};
    for (const spec of this.specs) {
      const value = this.values[spec.path];
      const same = Array.isArray(spec.value) ? listText(value) === listText(spec.value) : value === spec.value;
      if (!same) changed[spec.path] = value;
    }
    return changed;
  }

  reset() {
    for (const row of this.rows) {
      const type = row.spec.type;
      row.accept(type === "number" || !type ? String(row.spec.value) : type === "vector" || type === "matrix" ? listText(row.spec.value) : row.spec.value, null);
    }
  }

  /**
   * Set controls as if typed (a stored state, a link; lab/widgets/widget_state.js): `values` maps a field path to
   * a value or its text (a number or "2.5", a list or "1, 1, 3" / "0, 1; 1, 0", a choice's option, a flag's
   * true/false or "true"/"false").  Each value goes through its row's own check, as a typed one does; a choice
   * outside the options or a flag that is neither is refused here.  onChange is called once at the end, when the
   * changed controls differ from before.  Returns {applied: [paths accepted], refused: [{path, label, complaint}]},
   * complaint the row's own refusal text (without "Refused: ").
   */
  setValues(values) {
    const before = JSON.stringify(this.overrides());
    const notify = this.onChange;
    this.onChange = () => {};
    const applied = [];
    const refused = [];
    const exactText = (raw) => (Array.isArray(raw)
      ? raw.map((entry) => (Array.isArray(entry) ? entry.map(String).join(", ") : String(entry))).join(Array.isArray(raw[0]) ? "; " : ", ")
      : String(raw));
    try {
      for (const [path, raw] of Object.entries(values)) {
        const row = this.rows.find((r) => r.spec.path === path);
        if (!row) {
          refused.push({ path, label: path, complaint: "no such control on this widget" });
          continue;
        }
        const { spec } = row;
        let complaint = null;
        if (spec.type === "choice" && !spec.options.map(String).includes(String(raw))) {
          complaint = `"${raw}" is not one of the options: ${spec.options.join(", ")}`;
        } else if (spec.type === "flag" && ![true, false, "true", "false"].includes(raw)) {
          complaint = `"${raw}" is neither true nor false`;
        } else {
          row.accept(spec.type === "choice" || spec.type === "flag" ? raw : exactText(raw), null);
          const element = row.number.closest(".control");
          if (element && element.classList.contains("refused")) {
            complaint = element.querySelector(".problem").textContent.replace(/^Refused: /, "");
          }
        }
        if (complaint) refused.push({ path, label: spec.label, complaint });
        else applied.push(path);
      }
    } finally {
      this.onChange = notify;
    }
    const overrides = this.overrides();
    if (JSON.stringify(overrides) !== before) notify(overrides);
    return { applied, refused };
  }
}
