// A scenario widget's changed controls kept across reloads and carried by links.
//
// Stored per widget under `mmlab:widget:<chapter slug>:<widget id>:<chapter data-version>` as
// {controls: {field.path: value}, savedAt}: only the changed controls, written on every change and removed when
// none is changed (the panel's reset).  A rebuilt chapter has a new data-version, so state stored for an older
// build is never read: it is removed when the widget mounts.  What is read back is checked twice: its shape here
// (readStored: not JSON, not an object, too long: the entry is dropped), then each value by the control itself
// (ControlPanel.setValues, as a typed value): a control no longer on the widget, or a value it refuses, is dropped
// with a console warning and the entry rewritten without it.  Never fatal.
//
// A link (lab/chapter/hash.js) that names the widget sets its controls on load, over what was stored (the widget
// then shows exactly the link's run: the controls the link leaves out keep the scenario's values).  A value the
// control refuses is shown in the widget's notice with the control's own refusal.  The link's part of the hash is
// dropped from the address bar (history.replaceState, no new history entry) once the student changes or resets
// the widget, so a reload then shows the student's state, not the link's.

import { isPlainObject, ownField, pageStorage, readStored } from "../dom.js";
import { buildHash, parseHash, withoutWidget } from "../chapter/hash.js";

export const STATE_PREFIX = "mmlab:widget:";
// the longest stored entry [characters]: a margin, then per control room for a 6 x 6 matrix as JSON with
// 17-digit numbers (36 x 24 = 864) twice over
const STORED_BASE_CHARS = 200;
const STORED_PER_CONTROL_CHARS = 2000;

/** Whether `value` has the JSON type a control of `spec`'s type holds (ranges are the control's to judge). */
export function hasControlType(spec, value) {
  const number = (x) => typeof x === "number" && Number.isFinite(x);
  if (spec.type === "choice") return typeof value === "string";
  if (spec.type === "flag") return typeof value === "boolean";
  if (spec.type === "vector") return Array.isArray(value) && value.every(number);
  if (spec.type === "matrix") return Array.isArray(value) && value.every((row) => Array.isArray(row) && row.every(number));
  return number(value);
}

/**
 * A control's value as the text a student would type in its box (and a link carries): a number in its shortest
 * exact form, a vector's entries separated by ", ", a matrix's rows by "; ", a choice's option, a flag's
 * "true"/"false".
 *
 * >>> valueText({type: "matrix"}, [[0, 1], [1, 0]])
 * "0, 1; 1, 0"
 */
export function valueText(spec, value) {
  if (spec.type === "vector") return value.map(String).join(", ");
  if (spec.type === "matrix") return value.map((row) => row.map(String).join(", ")).join("; ");
  return String(value);
}

/**
 * A stored entry built afresh from its parsed JSON: {controls, dropped} with controls the values whose path is a
 * control of `specs` and whose type fits it, dropped a sentence per value left out; null when the entry is not
 * one of ours (not an object, no `controls` object).
 */
export function cleanStoredState(value, specs) {
  if (!isPlainObject(value)) return null;
  const stored = ownField(value, "controls");
  if (!isPlainObject(stored)) return null;
  const byPath = new Map(specs.map((spec) => [spec.path, spec]));
  const controls = {};
  const dropped = [];
  for (const path of Object.keys(stored)) {
    const spec = byPath.get(path);
    const entry = stored[path];
    if (!spec) dropped.push(`${path}: no such control on this widget now`);
    else if (!hasControlType(spec, entry)) dropped.push(`${path}: not a value of a ${spec.type || "number"} control`);
    else controls[path] = entry;
  }
  return { controls, dropped };
}

export class WidgetState {
  /**
   * widget: the scenario widget (its root, controls, notice); onNote(text): where a sentence for the reader goes
   * (the toolbar's status line).
   */
  constructor(widget, { storage = pageStorage(), onNote = () => {} } = {}) {
    this.widget = widget;
    this.storage = storage;
    this.onNote = onNote;
    const article = widget.root.closest("article.chapter") || document.querySelector("article.chapter");
    this.chapter = (article && article.dataset.chapter) || location.pathname.split("/").pop().replace(/\.html$/, "") || "index";
    this.version = (article && article.dataset.version) || "";
    this.id = widget.root.id ? widget.root.id.replace(/^widget-/, "") : widget.payloadURL;
    this.prefix = `${STATE_PREFIX}${this.chapter}:${this.id}:`;
    this.key = `${this.prefix}${this.version}`;
    this.restoring = false;
    this.linked = null; // the overrides a link set, as JSON, while the address bar still carries them
    this.lastLink = null; // that link's [path, text] pairs, as JSON
  }

  get specs() {
    return this.widget.controls.specs;
  }

  /** On mount: the link's values when the hash names this widget, else the stored ones; then one re-run if any changed. */
  restore() {
    window.addEventListener("hashchange", () => this.onHashChange());
    this.dropOlderBuilds();
    const link = parseHash(location.hash).widgets.get(this.id);
    if (link) {
      this.applyLink(link, { fromDefaults: false });
      return;
    }
    const stored = this.readStored();
    if (!stored || !Object.keys(stored.controls).length) {
      if (stored && stored.dropped.length) this.save(this.widget.controls.overrides());
      return;
    }
    this.restoring = true;
    let result;
    try {
      result = this.widget.controls.setValues(stored.controls);
    } finally {
      this.restoring = false;
    }
    const dropped = stored.dropped.concat(result.refused.map((r) => `${r.path}: ${r.complaint}`));
    if (result.refused.length) {
      // a stale value is the browser's, not the student's mistake of today: the control shows its value, not a refusal
      const current = this.widget.controls.values;
      this.restoring = true;
      try {
        this.widget.controls.setValues(Object.fromEntries(result.refused.filter((r) => Object.prototype.hasOwnProperty.call(current, r.path)).map((r) => [r.path, current[r.path]])));
      } finally {
        this.restoring = false;
      }
    }
    if (dropped.length) {
      console.warn(`mmlab: stored controls of widget "${this.id}" dropped: ${dropped.join("; ")}`);
      this.save(this.widget.controls.overrides());
    }
    const back = result.applied.map((path) => this.label(path));
    if (back.length) {
      this.onNote(`Your changes from an earlier visit are back (${back.join(", ")}); "Reset to the scenario's values" clears them.`);
    }
  }

  /** A hash change that names this widget (a link pasted into the open page): its values, over the scenario's. */
  onHashChange() {
    const link = parseHash(location.hash).widgets.get(this.id);
    if (!link) return;
    const overrides = JSON.stringify(this.widget.controls.overrides());
    const wanted = JSON.stringify(Object.fromEntries(link));
    if (this.linked === overrides && this.lastLink === wanted) return; // the link on show already
    this.applyLink(link, { fromDefaults: true });
  }

  /** Set the controls to a link's [path, text] pairs (and, fromDefaults, the others to the scenario's values). */
  applyLink(pairs, { fromDefaults }) {
    const values = fromDefaults ? Object.fromEntries(this.specs.map((spec) => [spec.path, spec.value])) : {};
    for (const [path, text] of pairs) values[path] = text;
    this.restoring = true;
    let result;
    try {
      result = this.widget.controls.setValues(values);
    } finally {
      this.restoring = false;
    }
    const overrides = this.widget.controls.overrides();
    this.save(overrides);
    this.linked = JSON.stringify(overrides);
    this.lastLink = JSON.stringify(Object.fromEntries(pairs));
    const set = pairs.filter(([path]) => result.applied.includes(path)).map(([path, text]) => `${this.label(path)} = ${text}`);
    if (result.refused.length) {
      const refusals = result.refused.map((r) => `the link's value for ${r.label} (${r.path}) was refused: ${r.complaint}`);
      // on mount the controls hold the scenario's values; a link pasted later finds them as they were
      const one = refusals.length === 1;
      const kept = fromDefaults ? (one ? "That control keeps the value it had" : "These controls keep the values they had")
        : (one ? "That control keeps the scenario's value" : "These controls keep the scenario's values");
      const text = `${refusals.join("; ")}. ${kept}.`;
      const notice = this.widget.notice;
      const before = notice.hidden ? "" : notice.textContent;
      this.widget.setNotice(`${before ? `${before} ` : ""}${text[0].toUpperCase()}${text.slice(1)}`);
      this.widget.root.dataset.linkRefused = String(result.refused.length);
    } else {
      delete this.widget.root.dataset.linkRefused;
    }
    this.onNote(set.length ? `Set by the link: ${set.join(", ")}.` : "The link shows the scenario's own values.");
  }

  /** A control changed (or was reset): keep the changed controls, and let go of a link the student moved away from. */
  changed(overrides) {
    this.save(overrides);
    if (this.restoring) return;
    if (this.linked !== null && JSON.stringify(overrides) !== this.linked) this.forgetLink();
  }

  /** The panel's reset: nothing of this widget is kept, and the address bar no longer sets it. */
  cleared() {
    this.save({});
    this.forgetLink();
    this.onNote("Back to the scenario's values; nothing of this widget is kept in this browser.");
  }

  forgetLink() {
    this.linked = null;
    const { widgets } = parseHash(location.hash);
    if (!widgets.has(this.id)) return;
    const hash = withoutWidget(location.hash, this.id);
    try {
      history.replaceState(history.state, "", `${location.pathname}${location.search}${hash ? `#${hash}` : ""}`);
    } catch (error) {
      // a sandboxed page may refuse; the hash then stays
    }
  }

  /** The hash of a link to this widget's current run: its step, then its changed controls. */
  linkHash() {
    const step = this.widget.root.closest("section.step");
    const overrides = this.widget.controls.overrides();
    const byPath = new Map(this.specs.map((spec) => [spec.path, spec]));
    const pairs = Object.entries(overrides).map(([path, value]) => [path, valueText(byPath.get(path), value)]);
    return buildHash(step ? step.id : "", [[this.id, pairs]]);
  }

  /** The page's address with `linkHash()` (the page's query, such as ?runtime=, kept). */
  linkURL() {
    return `${location.origin}${location.pathname}${location.search}#${this.linkHash()}`;
  }

  label(path) {
    const spec = this.specs.find((s) => s.path === path);
    return spec ? spec.label : path;
  }

  // --- storage --------------------------------------------------------------------------------

  readStored() {
    const maxChars = STORED_BASE_CHARS + STORED_PER_CONTROL_CHARS * this.specs.length;
    const { value, problem } = readStored(this.storage, this.key, (v) => cleanStoredState(v, this.specs), { maxChars });
    if (problem) console.warn(`mmlab: ${problem}`);
    return value;
  }

  save(overrides) {
    try {
      if (Object.keys(overrides).length) {
        this.storage.setItem(this.key, JSON.stringify({ controls: overrides, savedAt: new Date().toISOString() }));
      } else {
        this.storage.removeItem(this.key);
      }
    } catch (error) {
      // storage may be full or disabled: the controls hold for this visit, and Copy link still carries them
    }
  }

  /** Remove what older builds of this chapter stored for this widget (their controls may have changed). */
  dropOlderBuilds() {
    try {
      const old = [];
      for (let i = 0; i < this.storage.length; i++) {
        const key = this.storage.key(i);
        if (key && key.startsWith(this.prefix) && key !== this.key) old.push(key);
      }
      for (const key of old) this.storage.removeItem(key);
      if (old.length) console.info(`mmlab: dropped the controls stored by an older build of this chapter for widget "${this.id}"`);
    } catch (error) {
      // storage refused: nothing to clean
    }
  }
}
