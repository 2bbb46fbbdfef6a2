// DOM helpers shared by the page modules and the site builder (which writes the same HTML in Node).

const ENTITIES = { "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;" };

/**
 * `text` (any value, as String gives it) safe as HTML text and inside a double-quoted attribute
 * value, the only kind of attribute the lab writes.
 */
export function escapeHtml(text) {
  return String(text).replace(/[&<>"]/g, (c) => ENTITIES[c]);
}

/**
 * A view's live text (its readout) that changes at most once per `intervalMs` while playback runs, and always
 * ends on the last frame asked for (a trailing update). `show(textOf, frame, now)`: `textOf()` gives the text
 * (computed only when shown), `frame` goes to the element's `data-frame`, `now` shows it at once.
 */
export class ThrottledText {
  constructor(element, intervalMs) {
    this.element = element;
    this.interval = intervalMs;
    this.last = -Infinity;
    this.timer = null;
    this.pending = null;
  }

  show(textOf, frame, now) {
    this.pending = [textOf, frame];
    const elapsed = performance.now() - this.last;
    if (now || elapsed >= this.interval) {
      if (this.timer) clearTimeout(this.timer);
      this.timer = null;
      this.last = performance.now();
      this.element.textContent = textOf();
      this.element.dataset.frame = String(frame);
    } else if (!this.timer) {
      this.timer = setTimeout(() => {
        this.timer = null;
        const [latest, latestFrame] = this.pending;
        this.show(latest, latestFrame, true);
      }, this.interval - elapsed);
    }
  }
}

/** The last `capacity` draw times [ms] of a view, in a ring: `add(ms)`; `stats()` {draws, times oldest first}. */
export class DrawTimings {
  constructor(capacity) {
    this.capacity = capacity;
    this.times = new Float64Array(capacity);
    this.draws = 0;
  }

  add(ms) {
    this.times[this.draws % this.capacity] = ms;
    this.draws++;
  }

  stats() {
    const n = Math.min(this.draws, this.capacity);
    const out = new Array(n);
    for (let i = 0; i < n; i++) out[i] = this.times[(this.draws - n + i) % this.capacity];
    return { draws: this.draws, times: out };
  }
}

/**
 * The page's localStorage, or a stand-in whose every call throws the browser's error (a browser may refuse
 * storage to a page: private modes, disabled site data, a sandboxed frame).
 */
export function pageStorage() {
  try {
    const storage = window.localStorage;
    if (!storage) throw new Error("this browser has no localStorage");
    return storage;
  } catch (error) {
    const refuse = () => { throw error; };
    return { getItem: refuse, setItem: refuse, removeItem: refuse };
  }
}

/**
 * A value the lab stored as JSON under `key`, read back defensively: `clean(value)` returns the value the caller
 * may use (a fresh object built from the fields it knows, never the parsed one) or null to refuse it.  A stored
 * text longer than `maxChars` characters, not JSON, or refused by `clean` is removed from the storage (a bad value
 * would fail every later visit too).  Returns {value, problem, dropped}: value null when there was nothing usable;
 * problem a sentence for the reader when something stored was dropped or storage could not be read (else ""),
 * dropped why a stored value was dropped (else "").
 */
export function readStored(storage, key, clean, { maxChars }) {
  let text;
  try {
    text = storage.getItem(key);
  } catch (error) {
    return { value: null, problem: `your browser does not let this page read what it saved (${error.message})`, dropped: "" };
  }
  if (text === null || text === undefined) return { value: null, problem: "", dropped: "" };
  let value = null;
  let why = "";
  if (typeof text !== "string" || text.length > maxChars) {
    why = `it is longer than ${maxChars} characters`;
  } else {
    try {
      value = clean(JSON.parse(text));
      if (value === null) why = "it is not in the form this page saves";
    } catch (error) {
      why = error instanceof SyntaxError ? "it is not valid JSON" : `it could not be read (${error.message})`;
      value = null;
    }
  }
  if (value !== null) return { value, problem: "", dropped: "" };
  try {
    storage.removeItem(key);
  } catch (error) {
    // removing is a courtesy; the bad value is ignored either way
  }
  return { value: null, problem: `what this browser had saved under ${key} was dropped: ${why}`, dropped: why };
}

/** Whether `value` is a plain JSON object (not null, not an array). */
export function isPlainObject(value) {
  return typeof value === "object" && value !== null && !Array.isArray(value);
}

/** `object`'s own property `name` (never one inherited through its prototype), or undefined. */
export function ownField(object, name) {
  return Object.prototype.hasOwnProperty.call(object, name) ? object[name] : undefined;
}

/**
 * Offer a file to the student as a download named `name`: a Blob, or a URL the page made (a canvas's data: URL).
 * The link is clicked at once and removed; a Blob's object URL is revoked a second later (after the browser took it).
 */
export function download(what, name) {
  const url = typeof what === "string" ? what : URL.createObjectURL(what);
  const link = document.createElement("a");
  link.href = url;
  link.download = name;
  link.hidden = true;
  document.body.appendChild(link);
  link.click();
  link.remove();
  if (typeof what !== "string") setTimeout(() => URL.revokeObjectURL(url), 1000);
}
