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
