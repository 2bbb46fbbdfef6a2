// The 2D top-down view of a transport run (two robots and a beam, or a team of up to six robots and a plate): a
// canvas that draws, for the current frame, what the spec (mmlab.viz.topdown.topdown_view) holds: the payload, each
// tracked base with its tracks and heading, each arm (points computed in Python), the grasp forces as arrows to
// scale (solid or dashed, grouped in the legend), trails up to the current time, ghosts and snapshot marks, and the
// communication graph (curved arrows from sender to receiver under the robots and the payload, their delays written
// beside them over everything), and the environment the payload presses on (per axis a spring and a damper from a
// wall beside the rest point to the payload centre's position along the axis, their values written beside them,
// and the environment's force on the payload), over a metre grid.  It computes no physics: every position it draws is in the spec, or a rectangle placed at a pose
// the spec gives, or a curve between two points the spec gives.
//
// It follows the widget's playback clock (setFrame), pans (drag, arrow keys), zooms (wheel, pinch, + and -
// keys and buttons), fits the whole run, and keeps a text readout of the frame for screen readers.
// Per frame it draws only the current frame; trails are Path2D prefixes built once per payload.

import { DrawTimings, ThrottledText } from "../dom.js";

const GRID_STEPS = [0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1, 2, 5, 10, 20, 50, 100];
const SCALE_BARS = [0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1, 2, 5];
const TRAIL_CHUNK = 64; // points per Path2D prefix step: the tail past the last prefix is at most this long
const READOUT_INTERVAL_MS = 1000; // the readout changes at most once a second while playing
const ZOOM_STEP = 1.25;
const PAN_STEP_PX = 40;
const BACKGROUND = "#ffffff";
const GRID_COLOR = "#e4e8ea";
const GRID_AXIS_COLOR = "#c3cbcf";
const LABEL_COLOR = "#5b6b73";
const TRACK_DARKEN = 0.45;
const TIMING_SAMPLES = 8192;
const INK = "#1d2a30"; // the page's text colour (static/lab.css --ink), 14.7:1 on white
// The communication graph: a neutral grey (6.4:1 on white), apart from the robots' colours, for every edge; its
// delay labels in the page's ink on a white halo, so they read over anything drawn under them.
export const GRAPH_COLOR = "#56606b";
export const GRAPH_LABEL_COLOR = INK;
const GRAPH_NODE_RADIUS = 3.5; // px
// The environment (lab issue 14): its springs, dampers, walls and force in a dark neutral grey (10.6:1 on white: no
// robot's hue, so told apart from them with any colour vision); a negative damping (an active environment) in the
// page's warning colour (static/lab.css --warn, 5.3:1 on white: enough for its small text too).
export const ENVIRONMENT_COLOR = "#3b3f45";
export const WARNING_COLOR = "#b5482f";
// Where the environment is drawn, in the payload's half-diagonals: each axis's spring and damper run along a line
// this far to the side of the rest point (the x axis's above it, the y axis's to its left), from a wall this far
// behind the rest point (further when the payload moves back past it).  Each axis's label is written behind its
// wall, away from the other axis (the x axis's to the left of its wall, the y axis's under its wall).  A drawing
// choice.
export const ENVIRONMENT_SIDE = 1.35;
export const ENVIRONMENT_REST = 1.0;
const ENVIRONMENT_MIN_REST = 0.35; // at least this share of ENVIRONMENT_REST between the wall and the payload
const ENVIRONMENT_AXES = [
  { name: "x", direction: [1, 0], side: [0, 1] },
  { name: "y", direction: [0, 1], side: [-1, 0] },
];
const GRAPH_HEAD = 7; // px: the length of an edge's arrowhead

/** The largest index k with times[k] <= t (0 when t is before the first time). */
export function frameAt(times, t) {
  if (!times || times.length === 0) return 0;
  let lo = 0, hi = times.length - 1;
  if (t >= times[hi]) return hi;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (times[mid] <= t + 1e-9) lo = mid; else hi = mid - 1;
  }
  return lo;
}

/** The grid spacing [m]: the smallest of GRID_STEPS drawn at least `minPx` apart at `pxPerMetre`. */
export function gridStep(pxPerMetre, minPx = 60) {
  for (const step of GRID_STEPS) if (step * pxPerMetre >= minPx) return step;
  return GRID_STEPS[GRID_STEPS.length - 1];
}

/** A number of metres as a grid label: as many decimals as the step needs ("0.5", "-1", "0.25"). */
export function metreLabel(value, step) {
  const decimals = Math.max(0, Math.min(3, Math.ceil(-Math.log10(step) - 1e-9)));
  const text = value.toFixed(decimals);
  return /^-0(\.0*)?$/.test(text) ? text.slice(1) : text;
}

/** A number to about three significant figures, for the readout and the legend. */
export function formatValue(value, digits = 3) {
  if (!Number.isFinite(value)) return "–";
  if (value === 0) return "0";
  const magnitude = Math.abs(value);
  if (magnitude >= 1000 || magnitude < 1e-3) return value.toExponential(digits - 1).replace("e+", "e");
  const decimals = Math.max(0, digits - 1 - Math.floor(Math.log10(magnitude)));
  return value.toFixed(decimals);
}

/** A time [s] as a short label: "0", "13", "12.5". */
export function timeLabel(t) {
  return String(Number(t.toPrecision(4)));
}

/** The arrow scale bar: a round length [m] drawn between about 36 and 150 px, and what it stands for. */
export function scaleBar(scale, unit, pxPerMetre) {
  let metres = 0.1;
  if (metres * pxPerMetre < 36) metres = SCALE_BARS.find((m) => m * pxPerMetre >= 36) || SCALE_BARS[SCALE_BARS.length - 1];
  else if (metres * pxPerMetre > 150) metres = [...SCALE_BARS].reverse().find((m) => m * pxPerMetre <= 150) || SCALE_BARS[0];
  return { metres, px: metres * pxPerMetre, text: `${metres} m = ${formatValue(metres / scale)} ${unitName(unit)}` };
}

function unitName(unit) {
  return unit === "N" ? "N" : unit;
}

/** The box [xmin, ymin, xmax, ymax] that holds everything the spec draws over the whole run. */
export function specBounds(spec) {
  const box = [Infinity, Infinity, -Infinity, -Infinity];
  const add = (x, y, pad = 0) => {
    if (x - pad < box[0]) box[0] = x - pad;
    if (y - pad < box[1]) box[1] = y - pad;
    if (x + pad > box[2]) box[2] = x + pad;
    if (y + pad > box[3]) box[3] = y + pad;
  };
  const half = spec.beam ? 0.5 * spec.beam.length : 0;
  for (const p of spec.beam ? spec.beam.pose : []) add(p[0], p[1], half);
  // ghosts (another engine's run of the same world) are drawn but do not set the view: a comparison that diverged
  // would otherwise shrink it to nothing (a blown-up run's 1e10 m took the scale to 1e-8 px/m and crashed the renderer)
  for (const r of spec.robots || []) {
    const pad = 0.5 * Math.hypot(r.base_length, r.track_width + r.track_belt_width);
    for (const p of r.pose) add(p[0], p[1], pad);
    for (const a of r.arm) for (const point of a) add(point[0], point[1]);
  }
  for (const trail of spec.trails || []) for (const p of trail.points) add(p[0], p[1]);
  for (const axis of environmentLayout(spec)) {
    add(axis.wall[0], axis.wall[1]);
    add(axis.rest[0], axis.rest[1]);
    for (const end of axis.extremes) add(end[0], end[1]);
  }
  if (spec.graph) for (const frame of spec.graph.points) for (const p of frame) add(p[0], p[1]);
  if (!Number.isFinite(box[0])) return [-1, -1, 1, 1];
  return box;
}

/** Scale [px/m] and origin [px] that fit `box` into width x height CSS px with `margin` px all round. */
export function fitTransform(box, width, height, margin = 24) {
  const spanX = Math.max(box[2] - box[0], 0.2), spanY = Math.max(box[3] - box[1], 0.2);
  const scale = Math.max(1e-6, Math.min((width - 2 * margin) / spanX, (height - 2 * margin) / spanY));
  const cx = 0.5 * (box[0] + box[2]), cy = 0.5 * (box[1] + box[3]);
  return { scale, ox: 0.5 * width - scale * cx, oy: 0.5 * height + scale * cy };
}

function angleText(rad) {
  return `${formatValue(rad, 3)} rad (${(rad * 180 / Math.PI).toFixed(1)}°)`;
}

/**
 * The arrows' legend lines: one for each group (where the group's first arrow is), one for each arrow without a
 * group.  {label, group, dash, colors (distinct, in order), moment (any arrow with one), arrows}.
 */
export function arrowLegend(arrows) {
  const lines = [], groups = new Map();
  for (const a of arrows || []) {
    let line = a.group ? groups.get(a.group) : null;
    if (!line) {
      line = { label: a.group ? `${a.group} (${a.dash ? "dashed" : "solid"})` : a.name, group: a.group || null,
        dash: a.dash || null, colors: [], moment: false, arrows: [] };
      lines.push(line);
      if (a.group) groups.set(a.group, line);
    }
    if (!line.colors.includes(a.color)) line.colors.push(a.color);
    line.moment = line.moment || Boolean(a.moment);
    line.arrows.push(a);
  }
  return lines;
}

/** An edge's delay label: "0.2 s", "0 s", "0.125 s". */
export function delayLabel(delay) {
  return `${timeLabel(delay)} s`;
}

/** The communication graph in words: each edge from sender to receiver with its delay (and weights unless all 1). */
export function graphText(spec) {
  const graph = spec.graph;
  if (!graph) return "";
  if (!graph.edges.length) return "no communication links";
  const names = spec.robots.map((r) => r.name);
  const weighted = graph.edges.some((e) => e.weight !== 1);
  const edges = graph.edges.map((e) => `${names[e.from]} → ${names[e.to]}: ${delayLabel(e.delay)}` +
    `${weighted ? `, weight ${formatValue(e.weight)}` : ""}`);
  const anchor = graph.anchor ? `; nodes at the ${graph.anchor.replace(/_/g, "-")} points` : "";
  return `communication links (sender → receiver: delay${weighted ? ", weight" : ""}): ${edges.join("; ")}${anchor}`;
}

function forceText(a, k) {
  const v = a.vector[k];
  let text = `force ${formatValue(Math.hypot(v[0], v[1]))} ${a.unit}`;
  if (a.moment) text += `, moment ${formatValue(a.moment[k])} ${a.moment_unit || "N m"}`;
  return text;
}

/**
 * The text readout of frame `k`: time, the payload's pose, each robot's pose, each arrow's magnitude and moment
 * (the arrows of a group in one sentence, each by its name: "Internal part (dashed): robot 1 2.00 N; robot 2 ...").
 */
export function readoutText(spec, k) {
  const parts = [`t = ${spec.t[k].toFixed(2)} s.`];
  const b = spec.beam.pose[k];
  parts.push(`${capitalise(spec.beam.name || "beam")}: centre (${b[0].toFixed(3)}, ${b[1].toFixed(3)}) m, axis ${angleText(b[2])}.`);
  for (const r of spec.robots) {
    const p = r.pose[k];
    parts.push(`${capitalise(r.name)}: axle midpoint (${p[0].toFixed(3)}, ${p[1].toFixed(3)}) m, heading ${angleText(p[2])}.`);
  }
  if (spec.environment) {
    const f = spec.environment.force[k];
    parts.push(`${capitalise(spec.environment.label)}'s force on the ${spec.beam.name || "beam"} (−F_e): ` +
      `${formatValue(Math.hypot(f[0], f[1]))} N (x ${numberLabel(-f[0] || 0)}, y ${numberLabel(-f[1] || 0)} N).`);
  }
  for (const line of arrowLegend(spec.arrows)) {
    if (!line.group) parts.push(`${capitalise(line.label)}: ${forceText(line.arrows[0], k)}.`);
    else {
      const each = line.arrows.map((a) => `${a.name} ${forceText(a, k).replace(/^force /, "")}`);
      parts.push(`${capitalise(line.label)}: ${each.join("; ")}.`);
    }
  }
  return parts.join(" ");
}

/** The point at `t` of the quadratic Bézier curve p0, c, p1; with `u`, the blossom (de Casteljau) b(t, u). */
function bezier(p0, c, p1, t, u = t) {
  const a = (1 - t) * (1 - u), m = (1 - t) * u + t * (1 - u), z = t * u;
  return [a * p0[0] + m * c[0] + z * p1[0], a * p0[1] + m * c[1] + z * p1[1]];
}

/**
 * The curved arrow of a directed edge between two nodes, in screen px: a quadratic Bézier curve from `from` to `to`
 * bent to the left of its direction as seen on the screen, so that the edge back, which travels the other way,
 * bends to the other side and the two never overlap.  Its middle stands `bend` of the distance off the straight
 * line (between `minBend` and `maxBend` px); it is cut `trim` px short at both ends (clear of the nodes' marks).
 * {start, control, end (the cut curve: start, its control point, where the arrowhead's tip is), mid (the middle
 * of the curve), side (the unit normal it bends to), label (where its delay label goes)}, or null when the nodes
 * are too close to draw an edge between them.
 */
export function edgeCurve(from, to, { bend = 0.16, minBend = 8, maxBend = 30, trim = 7, labelGap = 9 } = {}) {
  const dx = to[0] - from[0], dy = to[1] - from[1];
  const distance = Math.hypot(dx, dy);
  if (!(distance > 2 * trim + GRAPH_HEAD)) return null;
  const side = [dy / distance, -dx / distance]; // screen y points down: this is to the left of the direction
  const offset = Math.min(maxBend, Math.max(minBend, bend * distance));
  const c = [0.5 * (from[0] + to[0]) + 2 * offset * side[0], 0.5 * (from[1] + to[1]) + 2 * offset * side[1]];
  // where the curve is `trim` px from each node (bisection: the distance grows along each half of the curve)
  const cut = (node, lo, hi, away) => { // away: the distance grows with t (the sender's half)
    for (let i = 0; i < 16; i++) {
      const t = 0.5 * (lo + hi), p = bezier(from, c, to, t);
      if ((Math.hypot(p[0] - node[0], p[1] - node[1]) < trim) === away) lo = t; else hi = t;
    }
    return 0.5 * (lo + hi);
  };
  const t0 = cut(from, 0, 0.5, true), t1 = cut(to, 0.5, 1, false);
  const mid = bezier(from, c, to, 0.5);
  return { start: bezier(from, c, to, t0), control: bezier(from, c, to, t0, t1), end: bezier(from, c, to, t1), mid,
    side, label: [mid[0] + labelGap * side[0], mid[1] + labelGap * side[1]] };
}

/** A number for a label: up to four significant figures, a real minus sign ("50", "−30", "0.125"). */
export function numberLabel(value) {
  return String(Number(value.toPrecision(4))).replace(/^-/, "−");
}

/** One axis of the environment as a label: "x: K 50 N/m, B 30 N s/m" (", C 2 N" when C is not 0; an active
 * damper, B < 0, says so: "y: K 10 N/m, B −30 N s/m, active (B < 0)"). */
export function environmentAxisText(environment, j) {
  const K = environment.stiffness[j], B = environment.damping[j], C = environment.offset[j];
  return `${ENVIRONMENT_AXES[j].name}: K ${numberLabel(K)} N/m, B ${numberLabel(B)} N s/m` +
    `${C !== 0 ? `, C ${numberLabel(C)} N` : ""}${B < 0 ? ", active (B < 0)" : ""}`;
}

/** The environment in words, for the legend and the canvas's text alternative. */
export function environmentText(spec) {
  const env = spec.environment;
  if (!env) return "";
  const o = env.origin;
  return `${env.label}: a spring and a damper per axis, at rest with the ${spec.beam.name || "beam"} centre at ` +
    `(${numberLabel(o[0])}, ${numberLabel(o[1])}) m; ${[0, 1].map((j) => environmentAxisText(env, j)).join("; ")}`;
}

/**
 * Where each axis of the environment is drawn (world metres, the same over the run): {name, direction, side (unit
 * vectors), rest (the rest point moved to the side), wall (the fixed wall's middle), restLength (wall to rest
 * point), extremes (where the moving end goes furthest either way)}.  The moving end of frame k is
 * `environmentEnd(axis, spec, k)`.  [] without an environment.
 */
export function environmentLayout(spec) {
  const env = spec.environment;
  if (!env || !spec.beam) return [];
  const half = 0.5 * Math.hypot(spec.beam.length, spec.beam.width);
  return ENVIRONMENT_AXES.map((axis, j) => {
    const o = env.origin, d = axis.direction, n = axis.side, side = ENVIRONMENT_SIDE * half;
    let back = -Infinity, ahead = -Infinity;
    for (const p of spec.beam.pose) {
      back = Math.max(back, o[j] - p[j]);
      ahead = Math.max(ahead, p[j] - o[j]);
    }
    const restLength = Math.max(ENVIRONMENT_REST * half, back + ENVIRONMENT_MIN_REST * ENVIRONMENT_REST * half);
    const rest = [o[0] + side * n[0], o[1] + side * n[1]];
    const at = (s) => [rest[0] + s * d[0], rest[1] + s * d[1]];
    return { name: axis.name, index: j, direction: d, side: n, rest, wall: at(-restLength), restLength,
      extremes: [at(-back), at(ahead)] };
  });
}

/** The moving end of `axis` (environmentLayout) at frame k: the payload centre's position along the axis, beside it. */
export function environmentEnd(axis, spec, k) {
  const s = spec.beam.pose[k][axis.index] - spec.environment.origin[axis.index];
  return [axis.rest[0] + s * axis.direction[0], axis.rest[1] + s * axis.direction[1]];
}

function capitalise(text) {
  return text ? text[0].toUpperCase() + text.slice(1) : text;
}

function darken(hex, factor) {
  const n = parseInt(hex.slice(1), 16);
  const c = (shift) => Math.round(((n >> shift) & 255) * factor);
  return `rgb(${c(16)}, ${c(8)}, ${c(0)})`;
}

function escapeText(text) {
  return String(text).replace(/&/g, "&amp;").replace(/</g, "&lt;").replace(/>/g, "&gt;").replace(/"/g, "&quot;");
}

/**
 * The top-down canvas view.  `new TopdownView(container, spec)`; `update(spec)` for a new payload;
 * `setFrame(index, {playing})` from the playback clock; `fit()`; `stats()` the draw timings.
 */
export class TopdownView {
  constructor(container, spec, { aspect = 0.8, maxHeight = 620 } = {}) {
    this.container = container;
    this.aspect = aspect;
    this.maxHeight = maxHeight;
    this.index = 0;
    this.playing = false;
    this.view = null; // {scale, ox, oy} in CSS px
    this.userMoved = false;
    this.follow = false;
    this.width = 0;
    this.height = 0;
    this.dpr = 1;
    this.drawScheduled = false;
    this.timings = new DrawTimings(TIMING_SAMPLES);
    this.pointers = new Map();
    this.build();
    if (spec) this.update(spec);
  }

  build() {
    const c = this.container;
    this.titleEl = document.createElement("p");
    this.titleEl.className = "view-title";
    this.host = document.createElement("div");
    this.host.className = "topdown-host";
    this.canvas = document.createElement("canvas");
    this.canvas.className = "topdown-canvas";
    this.canvas.tabIndex = 0;
    this.canvas.setAttribute("role", "img");
    this.tools = document.createElement("div");
    this.tools.className = "topdown-tools";
    this.tools.innerHTML = `
      <button type="button" class="zoom-out" aria-label="Zoom out" title="Zoom out (−)">−</button>
      <button type="button" class="zoom-in" aria-label="Zoom in" title="Zoom in (+)">+</button>
      <button type="button" class="fit" title="Frame the whole run (0)">Fit</button>
      <button type="button" class="follow" aria-pressed="false" title="Keep the beam in the middle">Follow</button>
      <span class="topdown-hint">drag to pan, wheel or +/− to zoom</span>`;
    this.host.append(this.canvas);
    this.legend = document.createElement("div");
    this.legend.className = "topdown-legend";
    this.readout = document.createElement("p");
    this.readout.className = "topdown-readout";
    this.readout.setAttribute("aria-live", "polite");
    this.captionEl = document.createElement("figcaption");
    this.captionEl.className = "view-caption";
    // where a widget without a 3D view puts its playback controls: right under the canvas
    this.playbackSlot = document.createElement("div");
    this.playbackSlot.className = "topdown-playback";
    c.append(this.titleEl, this.host, this.tools, this.playbackSlot, this.legend, this.readout, this.captionEl);
    this.ctx = this.canvas.getContext("2d");

    this.tools.querySelector(".zoom-in").addEventListener("click", () => this.zoomBy(ZOOM_STEP));
    this.tools.querySelector(".zoom-out").addEventListener("click", () => this.zoomBy(1 / ZOOM_STEP));
    this.tools.querySelector(".fit").addEventListener("click", () => this.fit());
    this.followButton = this.tools.querySelector(".follow");
    this.followButton.addEventListener("click", () => this.setFollow(!this.follow));
    this.canvas.addEventListener("keydown", (event) => this.onKey(event));
    this.canvas.addEventListener("wheel", (event) => this.onWheel(event), { passive: false });
    this.canvas.addEventListener("pointerdown", (event) => this.onPointerDown(event));
    this.canvas.addEventListener("pointermove", (event) => this.onPointerMove(event));
    const release = (event) => {
      this.pointers.delete(event.pointerId);
      if (this.pointers.size === 0) this.canvas.classList.remove("dragging");
    };
    this.canvas.addEventListener("pointerup", release);
    this.canvas.addEventListener("pointercancel", release);
    if (typeof ResizeObserver !== "undefined") new ResizeObserver(() => this.resize()).observe(this.host);
  }

  /** Show a new spec (a new payload); the current time and the user's pan/zoom are kept. */
  update(spec) {
    const previousTime = this.spec ? this.spec.t[this.index] : 0;
    this.spec = spec;
    this.titleEl.textContent = spec.title || "";
    this.titleEl.hidden = !spec.title;
    this.captionEl.textContent = spec.caption || "";
    this.canvas.setAttribute("aria-label", `${spec.title || "Top-down view"}: the ${spec.beam.name || "beam"} and the robots seen from above. ` +
      "The text below the view reads out the current frame" +
      `${spec.graph ? "; the legend lists the communication links and their delays" : ""}` +
      `${spec.environment ? `; the ${spec.environment.label} is drawn as springs and dampers (${environmentText(spec)}), ` +
        `its force on the ${spec.beam.name || "beam"} as an arrow at its centre` : ""}. ` +
      "Arrow keys pan, + and − zoom, 0 fits the whole run.");
    this.prepare();
    this.index = frameAt(spec.t, previousTime);
    this.resize(true);
    if (!this.userMoved || !this.view) this.fit({ byUser: false });
    this.buildLegend();
    this.draw();
    this.updateReadout(true);
  }

  get frameCount() {
    return this.spec ? this.spec.t.length : 0;
  }

  /** Precompute what does not change with the frame: trail prefixes, snapshot outlines, colours, bounds. */
  prepare() {
    const spec = this.spec;
    this.bounds = specBounds(spec);
    this.graphDrawn = null;
    this.environmentDrawn = null;
    this.environmentAxes = environmentLayout(spec);
    // the environment's force on the payload, -F_e, drawn at the payload's centre like any arrow
    this.environmentArrow = spec.environment ? { name: `${spec.environment.label}'s force`, color: ENVIRONMENT_COLOR,
      unit: "N", scale: spec.environment.scale, at: spec.beam.pose, vector: spec.environment.force.map((f) => [-f[0], -f[1]]),
      moment: null, dash: null } : null;
    this.trails = (spec.trails || []).map((trail) => {
      const pts = trail.points;
      const prefixes = [];
      const cumulative = new Float64Array(pts.length);
      let path = new Path2D();
      for (let i = 0; i < pts.length; i++) {
        if (i === 0) path.moveTo(pts[0][0], pts[0][1]);
        else {
          path.lineTo(pts[i][0], pts[i][1]);
          cumulative[i] = cumulative[i - 1] + Math.hypot(pts[i][0] - pts[i - 1][0], pts[i][1] - pts[i - 1][1]);
        }
        if (i % TRAIL_CHUNK === 0) {
          prefixes.push(path);
          path = new Path2D(path);
        }
      }
      return { spec: trail, prefixes, cumulative };
    });
    this.robotStyles = spec.robots.map((r) => ({ fill: r.color, track: darken(r.color, TRACK_DARKEN), arm: darken(r.color, 0.75) }));
    this.momentMax = (spec.arrows || []).map((a) => {
      let m = 0;
      if (a.moment) for (const v of a.moment) m = Math.max(m, Math.abs(v));
      return m;
    });
    this.snapshotFrames = (spec.snapshots || []).filter((t) => t >= spec.t[0] - 1e-9 && t <= spec.t[spec.t.length - 1] + 1e-9)
      .map((t) => ({ t, k: frameAt(spec.t, t) }));
    const outlines = new Path2D();
    for (const { k } of this.snapshotFrames) {
      const b = spec.beam.pose[k];
      rectPath(outlines, b[0], b[1], b[2], spec.beam.length, spec.beam.width);
      for (const r of spec.robots) {
        const p = r.pose[k];
        rectPath(outlines, p[0], p[1], p[2], r.base_length, r.track_width + r.track_belt_width);
      }
    }
    this.snapshotPath = outlines;
  }

  resize(quiet = false) {
    const width = Math.max(this.host.clientWidth, 200);
    // squarer on a phone, where the page has height to spare and little width
    const aspect = width < 480 ? Math.max(this.aspect, 1.05) : this.aspect;
    const height = Math.round(Math.min(width * aspect, this.maxHeight));
    const dpr = window.devicePixelRatio || 1;
    if (width === this.width && height === this.height && dpr === this.dpr) return;
    if (this.view && this.width) {
      // keep the world point at the middle of the view in the middle
      this.view.ox += 0.5 * (width - this.width);
      this.view.oy += 0.5 * (height - this.height);
    }
    this.width = width;
    this.height = height;
    this.dpr = dpr;
    this.canvas.style.height = `${height}px`;
    this.canvas.width = Math.round(width * dpr);
    this.canvas.height = Math.round(height * dpr);
    if (this.spec && !this.userMoved) this.fit({ byUser: false, redraw: false });
    if (!quiet) this.draw();
  }

  /** Frame the whole run. */
  fit({ byUser = true, redraw = true } = {}) {
    if (!this.spec) return;
    this.view = fitTransform(this.bounds, this.width || 400, this.height || 300);
    if (byUser) {
      this.userMoved = false;
      this.setFollow(false, false);
    }
    this.viewChanged(redraw);
  }

  setFollow(on, redraw = true) {
    this.follow = on;
    this.followButton.setAttribute("aria-pressed", on ? "true" : "false");
    if (on) this.userMoved = true;
    if (redraw) this.viewChanged(true);
  }

  zoomBy(factor, cx = 0.5 * this.width, cy = 0.5 * this.height) {
    if (!this.view) return;
    const v = this.view;
    const scale = Math.min(Math.max(v.scale * factor, 2), 20000);
    const f = scale / v.scale;
    v.ox = cx - f * (cx - v.ox);
    v.oy = cy - f * (cy - v.oy);
    v.scale = scale;
    this.userMoved = true;
    this.viewChanged(true);
  }

  panBy(dx, dy) {
    if (!this.view) return;
    this.view.ox += dx;
    this.view.oy += dy;
    this.userMoved = true;
    if (this.follow) this.setFollow(false, false);
    this.viewChanged(true);
  }

  viewChanged(redraw) {
    this.updateScaleBars();
    if (redraw) this.requestDraw();
  }

  requestDraw() {
    if (this.drawScheduled) return;
    this.drawScheduled = true;
    requestAnimationFrame(() => {
      this.drawScheduled = false;
      this.draw();
    });
  }

  onKey(event) {
    const keys = { ArrowLeft: [PAN_STEP_PX, 0], ArrowRight: [-PAN_STEP_PX, 0], ArrowUp: [0, PAN_STEP_PX], ArrowDown: [0, -PAN_STEP_PX] };
    if (event.key in keys) this.panBy(...keys[event.key]);
    else if (event.key === "+" || event.key === "=") this.zoomBy(ZOOM_STEP);
    else if (event.key === "-" || event.key === "_") this.zoomBy(1 / ZOOM_STEP);
    else if (event.key === "0") this.fit();
    else return;
    event.preventDefault();
  }

  onWheel(event) {
    event.preventDefault();
    const rect = this.canvas.getBoundingClientRect();
    const delta = event.deltaMode === 1 ? event.deltaY * 16 : event.deltaY;
    this.zoomBy(Math.exp(-delta * 0.0015), event.clientX - rect.left, event.clientY - rect.top);
  }

  onPointerDown(event) {
    this.canvas.focus({ preventScroll: true });
    this.canvas.setPointerCapture(event.pointerId);
    this.pointers.set(event.pointerId, { x: event.clientX, y: event.clientY });
    this.canvas.classList.add("dragging");
  }

  onPointerMove(event) {
    const previous = this.pointers.get(event.pointerId);
    if (!previous) return;
    if (this.pointers.size === 2) {
      // pinch: zoom by the change of the two pointers' distance, about their midpoint
      const [a, b] = [...this.pointers.values()];
      const before = Math.hypot(a.x - b.x, a.y - b.y);
      this.pointers.set(event.pointerId, { x: event.clientX, y: event.clientY });
      const [c, d] = [...this.pointers.values()];
      const after = Math.hypot(c.x - d.x, c.y - d.y);
      const rect = this.canvas.getBoundingClientRect();
      if (before > 0) this.zoomBy(after / before, 0.5 * (c.x + d.x) - rect.left, 0.5 * (c.y + d.y) - rect.top);
      return;
    }
    this.pointers.set(event.pointerId, { x: event.clientX, y: event.clientY });
    this.panBy(event.clientX - previous.x, event.clientY - previous.y);
  }

  /** Show frame `index` (the playback clock's); `playing` throttles the readout. */
  setFrame(index, { playing = false } = {}) {
    if (!this.spec) return;
    this.index = Math.max(0, Math.min(index, this.frameCount - 1));
    this.playing = playing;
    this.draw();
    this.updateReadout(!playing);
  }

  updateReadout(now) {
    if (!this.spec) return;
    if (!this.readoutText) this.readoutText = new ThrottledText(this.readout, READOUT_INTERVAL_MS);
    this.readoutText.show(() => readoutText(this.spec, this.index), this.index, now);
  }

  buildLegend() {
    const spec = this.spec;
    const items = [];
    for (const r of spec.robots) {
      items.push(`<li><span class="swatch swatch-fill" style="background:${r.color}"></span>${escapeText(r.name)}</li>`);
    }
    items.push(`<li><span class="swatch swatch-fill" style="background:${spec.beam.color || "#7a6a55"}"></span>${escapeText(spec.beam.name || "beam")}</li>`);
    for (const g of spec.ghosts || []) {
      items.push(`<li><span class="swatch swatch-outline" style="border-color:${g.color}"></span>${escapeText(g.name)}</li>`);
    }
    for (const trail of spec.trails || []) {
      const dash = trail.dash ? ` stroke-dasharray="${trail.dash.join(" ")}"` : "";
      items.push(`<li><svg class="swatch-line" width="28" height="8" aria-hidden="true"><line x1="1" y1="4" x2="27" y2="4" ` +
        `stroke="${trail.color}" stroke-width="2"${dash}/></svg>${escapeText(trail.name)}</li>`);
    }
    if (this.snapshotFrames.length) {
      items.push(`<li><span class="swatch swatch-outline swatch-snapshot"></span>snapshots at ` +
        `${this.snapshotFrames.map((s) => `${timeLabel(s.t)} s`).join(", ")}</li>`);
    }
    for (const line of arrowLegend(spec.arrows)) {
      // a group's arrows in several colours: the swatch in ink, the arrows' names in its tooltip
      const color = line.colors.length === 1 ? line.colors[0] : INK;
      const dash = line.dash ? ` stroke-dasharray="${line.dash.map((d) => Math.min(d, 6)).join(" ")}"` : "";
      const title = line.group ? ` title="${escapeText(line.arrows.map((a) => a.name).join(", "))}"` : "";
      items.push(`<li${title}><svg class="swatch-line" width="28" height="10" aria-hidden="true"><line x1="1" y1="5" x2="21" y2="5" ` +
        `stroke="${color}" stroke-width="2"${dash}/><path d="M27 5 L19 1.5 L19 8.5 Z" fill="${color}"/></svg>${escapeText(line.label)}` +
        `${line.moment ? " (arc: moment, counter-clockwise positive)" : ""}</li>`);
    }
    if (spec.graph) {
      items.push(`<li class="graph-key"><svg class="swatch-line" width="28" height="12" aria-hidden="true"><path d="M2 10 Q14 0 23 8" ` +
        `fill="none" stroke="${GRAPH_COLOR}" stroke-width="1.5"/><path d="M27 10.5 L20.5 9.5 L24 4.5 Z" fill="${GRAPH_COLOR}"/></svg>` +
        `communication (delay)</li>`);
      items.push(`<li class="graph-edges" style="flex-basis: 100%">${escapeText(graphText(spec))}</li>`);
    }
    if (spec.environment) {
      const env = spec.environment;
      items.push(`<li class="environment-key"><svg class="swatch-line" width="28" height="12" aria-hidden="true">` +
        `<path d="M2 1 V11 M2 6 H7 L9 2 L12 10 L15 2 L18 10 L21 2 L23 6 H27" fill="none" stroke="${ENVIRONMENT_COLOR}" ` +
        `stroke-width="1.5"/></svg>${escapeText(env.label)} (spring and damper per axis)</li>`);
      items.push(`<li class="environment-force"><svg class="swatch-line" width="28" height="10" aria-hidden="true"><line x1="1" y1="5" ` +
        `x2="21" y2="5" stroke="${ENVIRONMENT_COLOR}" stroke-width="2"/><path d="M27 5 L19 1.5 L19 8.5 Z" fill="${ENVIRONMENT_COLOR}"/>` +
        `</svg>${escapeText(env.label)}'s force on the ${escapeText(spec.beam.name || "beam")} (−F_e)</li>`);
      const axes = [0, 1].map((j) => {
        const text = escapeText(environmentAxisText(env, j));
        return env.damping[j] < 0 ? `<span class="environment-active" style="color:${WARNING_COLOR}; font-weight:600">${text}</span>` : text;
      });
      items.push(`<li class="environment-axes" style="flex-basis: 100%"><span>${escapeText(env.label)}, at rest at ` +
        `(${numberLabel(env.origin[0])}, ${numberLabel(env.origin[1])}) m: ${axes.join("; ")}</span></li>`);
    }
    // one scale bar per distinct arrow scale
    const scales = [];
    for (const a of [...(spec.arrows || []), ...(this.environmentArrow ? [this.environmentArrow] : [])]) {
      if (!scales.some((s) => s.scale === a.scale && s.unit === a.unit)) scales.push({ scale: a.scale, unit: a.unit });
    }
    this.scales = scales;
    const bars = scales.map((s, i) => `<li class="scale-bar-item"><span class="scale-bar" data-scale="${i}"></span>` +
      `<span class="scale-text" data-scale="${i}"></span></li>`).join("");
    this.legend.innerHTML = `<ul>${items.join("")}${bars}</ul>`;
    this.updateScaleBars();
  }

  updateScaleBars() {
    if (!this.scales || !this.view) return;
    this.scales.forEach((s, i) => {
      const bar = scaleBar(s.scale, s.unit, this.view.scale);
      const el = this.legend.querySelector(`.scale-bar[data-scale="${i}"]`);
      const text = this.legend.querySelector(`.scale-text[data-scale="${i}"]`);
      if (el) el.style.width = `${bar.px.toFixed(1)}px`;
      if (text) text.textContent = `arrow scale: ${bar.text}`;
    });
  }

  /** Draw the current frame. */
  draw() {
    if (!this.spec || !this.view || !this.width) return;
    const start = performance.now();
    if ((window.devicePixelRatio || 1) !== this.dpr) this.resize(true);
    const ctx = this.ctx, spec = this.spec, k = this.index, dpr = this.dpr;
    const v = this.view;
    if (this.follow) {
      const b = spec.beam.pose[k];
      v.ox = 0.5 * this.width - v.scale * b[0];
      v.oy = 0.5 * this.height + v.scale * b[1];
    }
    const s = v.scale, px = 1 / s;
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.fillStyle = BACKGROUND;
    ctx.fillRect(0, 0, this.width, this.height);
    this.drawGrid(ctx);
    // world space: metres, y up
    ctx.setTransform(dpr * s, 0, 0, -dpr * s, dpr * v.ox, dpr * v.oy);
    ctx.lineJoin = "round";
    ctx.lineCap = "round";

    // snapshots: faint outlines of the beam and the bases at the marked times
    if (this.snapshotFrames.length) {
      ctx.strokeStyle = "rgba(60, 70, 80, 0.45)";
      ctx.lineWidth = 1 * px;
      ctx.setLineDash([3 * px, 3 * px]);
      ctx.stroke(this.snapshotPath);
      ctx.setLineDash([]);
    }
    // trails up to the current frame: the prefix path, then the few points after it
    for (const trail of this.trails) {
      const pts = trail.spec.points;
      const chunk = Math.min(Math.floor(k / TRAIL_CHUNK), trail.prefixes.length - 1);
      ctx.strokeStyle = trail.spec.color;
      ctx.lineWidth = 1.5 * px;
      if (trail.spec.dash) {
        if (trail.dashScale !== s) {
          trail.dash = trail.spec.dash.map((d) => d * px); // dash lengths in px, kept until the zoom changes
          trail.dashScale = s;
        }
        ctx.setLineDash(trail.dash);
      }
      ctx.globalAlpha = 0.8;
      if (chunk > 0) ctx.stroke(trail.prefixes[chunk]);
      const from = chunk * TRAIL_CHUNK;
      if (k > from) {
        ctx.lineDashOffset = trail.cumulative[from];
        ctx.beginPath();
        ctx.moveTo(pts[from][0], pts[from][1]);
        for (let i = from + 1; i <= k; i++) ctx.lineTo(pts[i][0], pts[i][1]);
        ctx.stroke();
        ctx.lineDashOffset = 0;
      }
      ctx.globalAlpha = 1;
      if (trail.spec.dash) ctx.setLineDash([]);
    }
    // ghosts: outlined beams
    const reach = 10 * Math.max(this.bounds ? this.bounds[2] - this.bounds[0] : 0, this.bounds ? this.bounds[3] - this.bounds[1] : 0, 1);
    for (const g of spec.ghosts || []) {
      const p = g.pose[k];
      if (this.bounds && !(Math.abs(p[0] - this.bounds[0]) < reach && Math.abs(p[1] - this.bounds[1]) < reach)) continue;  // far off the view: not drawn
      ctx.strokeStyle = g.color;
      ctx.lineWidth = 1.5 * px;
      ctx.setLineDash([4 * px, 3 * px]);
      ctx.beginPath();
      rectPath(ctx, p[0], p[1], p[2], spec.beam.length, spec.beam.width);
      ctx.stroke();
      ctx.setLineDash([]);
    }
    // the communication graph's edges, under the robots and the payload (in screen px: thin lines, fixed-size
    // heads); its nodes and delay labels come over everything, after the arms
    if (spec.graph) {
      ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
      this.drawGraphEdges(ctx, k);
      ctx.setTransform(dpr * s, 0, 0, -dpr * s, dpr * v.ox, dpr * v.oy);
    }
    // the bases: tracks, body, heading tick
    spec.robots.forEach((r, i) => this.drawBase(ctx, r, this.robotStyles[i], r.pose[k], px));
    // the beam: a rectangle and its axis
    const b = spec.beam.pose[k];
    ctx.fillStyle = spec.beam.color || "#7a6a55";
    ctx.globalAlpha = 0.85;
    ctx.beginPath();
    rectPath(ctx, b[0], b[1], b[2], spec.beam.length, spec.beam.width);
    ctx.fill();
    ctx.globalAlpha = 1;
    ctx.strokeStyle = "#3b3126";
    ctx.lineWidth = 1 * px;
    ctx.stroke();
    const c = Math.cos(b[2]) * 0.5 * spec.beam.length, sn = Math.sin(b[2]) * 0.5 * spec.beam.length;
    ctx.strokeStyle = "rgba(255, 255, 255, 0.85)";
    ctx.setLineDash([6 * px, 4 * px]);
    ctx.beginPath();
    ctx.moveTo(b[0] - c, b[1] - sn);
    ctx.lineTo(b[0] + c, b[1] + sn);
    ctx.stroke();
    ctx.setLineDash([]);
    // the arms: two segments
    spec.robots.forEach((r, i) => {
      const a = r.arm[k];
      ctx.strokeStyle = this.robotStyles[i].arm;
      ctx.lineWidth = Math.max(3 * px, 0.025);
      ctx.beginPath();
      ctx.moveTo(a[0][0], a[0][1]);
      ctx.lineTo(a[1][0], a[1][1]);
      ctx.lineTo(a[2][0], a[2][1]);
      ctx.stroke();
    });
    // screen space from here: fixed-size marks
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    for (const r of spec.robots) {
      const a = r.arm[k];
      ctx.fillStyle = "#2f2f2f";
      for (let j = 0; j < 2; j++) {
        ctx.beginPath();
        ctx.arc(v.ox + s * a[j][0], v.oy - s * a[j][1], 3.2, 0, 2 * Math.PI);
        ctx.fill();
      }
      // the end effector: a ring in the robot's colour
      ctx.strokeStyle = r.color;
      ctx.lineWidth = 2;
      ctx.fillStyle = "#ffffff";
      ctx.beginPath();
      ctx.arc(v.ox + s * a[2][0], v.oy - s * a[2][1], 4.5, 0, 2 * Math.PI);
      ctx.fill();
      ctx.stroke();
    }
    if (spec.graph) this.drawGraphMarks(ctx);
    if (spec.environment) this.drawEnvironment(ctx, k);
    (spec.arrows || []).forEach((a, i) => this.drawArrow(ctx, a, this.momentMax[i], k));
    if (this.environmentArrow) this.drawArrow(ctx, this.environmentArrow, 0, k);
    if (spec.environment) this.drawEnvironmentLabels(ctx);
    this.drawLabels(ctx);
    const elapsed = performance.now() - start;
    this.timings.add(elapsed);
  }

  drawBase(ctx, r, style, p, px) {
    const [x, y, theta] = p;
    const cos = Math.cos(theta), sin = Math.sin(theta);
    ctx.save();
    ctx.transform(cos, sin, -sin, cos, x, y); // the base frame: x the heading, y to its left
    const half = 0.5 * r.base_length, belt = r.track_belt_width, w = r.track_width;
    ctx.fillStyle = style.track;
    ctx.fillRect(-half, 0.5 * w - 0.5 * belt, r.base_length, belt);
    ctx.fillRect(-half, -0.5 * w - 0.5 * belt, r.base_length, belt);
    ctx.fillStyle = style.fill;
    ctx.globalAlpha = 0.9;
    ctx.fillRect(-half, -0.5 * r.base_width, r.base_length, r.base_width);
    ctx.globalAlpha = 1;
    ctx.strokeStyle = style.track;
    ctx.lineWidth = 1 * px;
    ctx.strokeRect(-half, -0.5 * r.base_width, r.base_length, r.base_width);
    // heading tick from the axle midpoint to the front, and the axle midpoint
    ctx.strokeStyle = "#ffffff";
    ctx.lineWidth = 2 * px;
    ctx.beginPath();
    ctx.moveTo(0, 0);
    ctx.lineTo(half, 0);
    ctx.moveTo(half - 0.08 * r.base_length, 0.05 * r.base_width);
    ctx.lineTo(half, 0);
    ctx.lineTo(half - 0.08 * r.base_length, -0.05 * r.base_width);
    ctx.stroke();
    ctx.fillStyle = "#ffffff";
    ctx.beginPath();
    ctx.arc(0, 0, 3 * px, 0, 2 * Math.PI);
    ctx.fill();
    ctx.restore();
  }

  drawArrow(ctx, a, momentMax, k) {
    const v = this.view, s = v.scale;
    const at = a.at[k], f = a.vector[k];
    const x0 = v.ox + s * at[0], y0 = v.oy - s * at[1];
    const dx = s * a.scale * f[0], dy = -s * a.scale * f[1];
    const length = Math.hypot(dx, dy);
    ctx.strokeStyle = a.color;
    ctx.fillStyle = a.color;
    ctx.lineWidth = 2.5;
    if (length >= 1) {
      const ux = dx / length, uy = dy / length, head = Math.min(10, 0.6 * length + 3);
      if (a.dash) {
        ctx.setLineDash(a.dash);
        ctx.lineCap = "butt"; // dashes as long as the pattern says (round caps would close the gaps)
      }
      ctx.beginPath();
      ctx.moveTo(x0, y0);
      ctx.lineTo(x0 + dx - ux * head * 0.7, y0 + dy - uy * head * 0.7);
      ctx.stroke();
      if (a.dash) {
        ctx.setLineDash([]);
        ctx.lineCap = "round";
      }
      ctx.beginPath();
      ctx.moveTo(x0 + dx, y0 + dy);
      ctx.lineTo(x0 + dx - ux * head - uy * head * 0.45, y0 + dy - uy * head + ux * head * 0.45);
      ctx.lineTo(x0 + dx - ux * head + uy * head * 0.45, y0 + dy - uy * head - ux * head * 0.45);
      ctx.closePath();
      ctx.fill();
    }
    if (a.moment && momentMax > 0) {
      const m = a.moment[k];
      const share = Math.abs(m) / momentMax;
      if (share > 0.02) {
        // an arc about the grasp point, its sweep the moment's share of the run's largest; counter-clockwise
        // (seen from above, as on the screen) for a positive moment, an arrowhead at its end
        const radius = 11, sweep = (0.3 + 1.2 * share) * Math.PI, sign = m > 0 ? 1 : -1;
        const a0 = 0.5 * Math.PI - 0.5 * sign * sweep, a1 = a0 + sign * sweep; // world angles, centred on "up"
        ctx.lineWidth = 2;
        ctx.beginPath();
        ctx.arc(x0, y0, radius, -a0, -a1, sign > 0);
        ctx.stroke();
        const ex = x0 + radius * Math.cos(a1), ey = y0 - radius * Math.sin(a1);
        const tx = -Math.sin(a1) * sign, ty = -Math.cos(a1) * sign; // the direction of travel, screen axes
        const nx = -ty, ny = tx;
        ctx.beginPath();
        ctx.moveTo(ex + 6 * tx, ey + 6 * ty);
        ctx.lineTo(ex - 2 * tx + 4 * nx, ey - 2 * ty + 4 * ny);
        ctx.lineTo(ex - 2 * tx - 4 * nx, ey - 2 * ty - 4 * ny);
        ctx.closePath();
        ctx.fill();
      }
    }
  }

  /**
   * The environment at frame `k` (screen px, over the payload and the arms): per axis a wall (hatched) fixed behind
   * the rest point, a spring (zig-zag) and a damper (dashpot) side by side from it to a bar at the payload centre's
   * position along the axis, a dotted line from that bar to the payload's centre, and a tick at the rest point.  An
   * axis with K = 0 has no spring, with B = 0 no damper; a negative B's damper is drawn in the warning colour.  What
   * was drawn is kept in `environmentDrawn` (for the tests and the labels).
   */
  drawEnvironment(ctx, k) {
    const v = this.view, s = v.scale, spec = this.spec, env = spec.environment;
    const screen = (p) => [v.ox + s * p[0], v.oy - s * p[1]];
    const b = spec.beam.pose[k], centre = screen(b);
    const axes = [];
    ctx.lineCap = "butt";
    for (const axis of this.environmentAxes) {
      const j = axis.index, K = env.stiffness[j], B = env.damping[j];
      const wall = screen(axis.wall), rest = screen(axis.rest), end = screen(environmentEnd(axis, spec, k));
      const d = [axis.direction[0], -axis.direction[1]], o = [axis.side[0], -axis.side[1]]; // screen: along, outward
      const at = (p, along, out) => [p[0] + along * d[0] + out * o[0], p[1] + along * d[1] + out * o[1]];
      const length = (end[0] - wall[0]) * d[0] + (end[1] - wall[1]) * d[1];
      const restPx = s * axis.restLength;
      const line = (a, z) => { ctx.moveTo(a[0], a[1]); ctx.lineTo(z[0], z[1]); };
      // the rest point: a dashed tick across the line
      ctx.strokeStyle = LABEL_COLOR;
      ctx.lineWidth = 1;
      ctx.setLineDash([2, 2]);
      ctx.beginPath();
      line(at(rest, 0, -12), at(rest, 0, 12));
      ctx.stroke();
      ctx.setLineDash([]);
      // the wall, hatched on its far side
      ctx.strokeStyle = ENVIRONMENT_COLOR;
      ctx.lineWidth = 2;
      ctx.beginPath();
      line(at(wall, 0, -11), at(wall, 0, 11));
      ctx.stroke();
      ctx.lineWidth = 1;
      ctx.beginPath();
      for (let h = -10; h <= 10; h += 5) line(at(wall, 0, h), at(wall, -5, h + 4));
      ctx.stroke();
      // the moving bar and the dotted line to the payload's centre
      ctx.lineWidth = 2;
      ctx.beginPath();
      line(at(end, 0, -9), at(end, 0, 9));
      ctx.stroke();
      ctx.lineWidth = 1;
      ctx.setLineDash([1.5, 2.5]);
      ctx.beginPath();
      line(end, centre);
      ctx.stroke();
      ctx.setLineDash([]);
      ctx.lineWidth = 1.5;
      const spring = K !== 0, damper = B !== 0;
      // the spring on the payload's side of the line, the damper outside (each on the line when alone)
      const springOut = damper ? -5 : 0, damperOut = spring ? 5 : 0;
      if (spring) {
        ctx.beginPath();
        const lead = Math.min(8, 0.15 * Math.max(length, 0)), coils = 6, amplitude = 4;
        ctx.moveTo(...at(wall, 0, springOut));
        ctx.lineTo(...at(wall, lead, springOut));
        const span = length - 2 * lead;
        for (let c = 0; c < 2 * coils; c++) {
          ctx.lineTo(...at(wall, lead + span * (c + 0.5) / (2 * coils), springOut + (c % 2 ? -amplitude : amplitude)));
        }
        ctx.lineTo(...at(wall, length - lead, springOut));
        ctx.lineTo(...at(end, 0, springOut));
        ctx.stroke();
      }
      if (damper) {
        // a cylinder fixed to the wall (open towards the payload), a piston on a rod from the moving bar
        const c0 = 0.2 * restPx, c1 = 0.65 * restPx, half = 3.5;
        const piston = Math.min(Math.max(length - 0.5 * restPx, c0 + 1.5), c1 - 0.5);
        ctx.strokeStyle = B < 0 ? WARNING_COLOR : ENVIRONMENT_COLOR;
        ctx.beginPath();
        line(at(wall, 0, damperOut), at(wall, c0, damperOut));
        ctx.moveTo(...at(wall, c1, damperOut - half));
        ctx.lineTo(...at(wall, c0, damperOut - half));
        ctx.lineTo(...at(wall, c0, damperOut + half));
        ctx.lineTo(...at(wall, c1, damperOut + half));
        line(at(wall, piston, damperOut - half + 1), at(wall, piston, damperOut + half - 1));
        line(at(wall, piston, damperOut), at(end, 0, damperOut));
        ctx.stroke();
      }
      // the label behind the wall (it stays put): a horizontal axis's ends 10 px left of it, a vertical axis's
      // hangs 10 px under it
      const vertical = Math.abs(d[1]) > 0.5;
      axes.push({ name: axis.name, wall, rest, end, centre, length, restLength: restPx, negative: B < 0, spring, damper,
        text: environmentAxisText(env, j), label: at(wall, -10, 0), vertical });
    }
    ctx.lineCap = "round";
    this.environmentDrawn = { axes };
  }

  /** Each axis's values behind its wall, over everything; `labelBox` [x0, y0, x1, y1] (px) says where. */
  drawEnvironmentLabels(ctx) {
    const drawn = this.environmentDrawn;
    if (!drawn) return;
    const size = 10.5;
    ctx.font = `600 ${size}px system-ui, sans-serif`;
    ctx.lineJoin = "round";
    ctx.lineWidth = 3;
    ctx.strokeStyle = "#ffffff";
    for (const axis of drawn.axes) {
      const [x, y] = axis.label, width = ctx.measureText(axis.text).width;
      ctx.textAlign = axis.vertical ? "center" : "right";
      ctx.textBaseline = axis.vertical ? "top" : "middle";
      ctx.fillStyle = axis.negative ? WARNING_COLOR : INK;
      ctx.strokeText(axis.text, x, y);
      ctx.fillText(axis.text, x, y);
      axis.labelBox = axis.vertical ? [x - 0.5 * width, y, x + 0.5 * width, y + size + 2]
        : [x - width, y - 0.5 * size - 1, x, y + 0.5 * size + 1];
    }
  }

  /** The graph's edges at frame `k` (screen px); what was drawn is kept in `graphDrawn` (for the tests). */
  drawGraphEdges(ctx, k) {
    const v = this.view, s = v.scale, graph = this.spec.graph;
    const nodes = graph.points[k].map((p) => [v.ox + s * p[0], v.oy - s * p[1]]);
    const drawn = [];
    ctx.strokeStyle = GRAPH_COLOR;
    ctx.fillStyle = GRAPH_COLOR;
    ctx.lineWidth = 1.5;
    for (const edge of graph.edges) {
      const curve = edgeCurve(nodes[edge.from], nodes[edge.to]);
      if (!curve) continue;
      const { start, control, end } = curve;
      const tx = end[0] - control[0], ty = end[1] - control[1], tn = Math.hypot(tx, ty) || 1;
      const ux = tx / tn, uy = ty / tn;
      ctx.beginPath();
      ctx.moveTo(start[0], start[1]);
      // the shaft stops inside the head, whose tip is the curve's end
      ctx.quadraticCurveTo(control[0], control[1], end[0] - 0.6 * GRAPH_HEAD * ux, end[1] - 0.6 * GRAPH_HEAD * uy);
      ctx.stroke();
      ctx.beginPath();
      ctx.moveTo(end[0], end[1]);
      ctx.lineTo(end[0] - GRAPH_HEAD * ux - 0.45 * GRAPH_HEAD * uy, end[1] - GRAPH_HEAD * uy + 0.45 * GRAPH_HEAD * ux);
      ctx.lineTo(end[0] - GRAPH_HEAD * ux + 0.45 * GRAPH_HEAD * uy, end[1] - GRAPH_HEAD * uy - 0.45 * GRAPH_HEAD * ux);
      ctx.closePath();
      ctx.fill();
      drawn.push({ from: edge.from, to: edge.to, ...curve, text: delayLabel(edge.delay) });
    }
    this.graphDrawn = { nodes, edges: drawn };
  }

  /** The graph's nodes (a dot in each robot's colour) and the delay labels, over the robots (`labelShown` says which). */
  drawGraphMarks(ctx) {
    const drawn = this.graphDrawn;
    if (!drawn) return;
    drawn.nodes.forEach((p, i) => {
      ctx.fillStyle = this.spec.robots[i].color;
      ctx.strokeStyle = "#ffffff";
      ctx.lineWidth = 1.5;
      ctx.beginPath();
      ctx.arc(p[0], p[1], GRAPH_NODE_RADIUS, 0, 2 * Math.PI);
      ctx.fill();
      ctx.stroke();
    });
    ctx.font = "10px system-ui, sans-serif";
    ctx.textAlign = "center";
    ctx.textBaseline = "middle";
    ctx.lineJoin = "round";
    ctx.lineWidth = 3;
    ctx.strokeStyle = "#ffffff";
    ctx.fillStyle = GRAPH_LABEL_COLOR;
    // a label that would overlap one already written is left out (a dense graph): the legend lists every delay
    const boxes = [];
    for (const edge of drawn.edges) {
      const w = ctx.measureText(edge.text).width + 4, h = 12;
      const box = [edge.label[0] - 0.5 * w, edge.label[1] - 0.5 * h, edge.label[0] + 0.5 * w, edge.label[1] + 0.5 * h];
      edge.labelShown = !boxes.some((o) => box[0] < o[2] && o[0] < box[2] && box[1] < o[3] && o[1] < box[3]);
      if (!edge.labelShown) continue;
      boxes.push(box);
      ctx.strokeText(edge.text, edge.label[0], edge.label[1]);
      ctx.fillText(edge.text, edge.label[0], edge.label[1]);
    }
  }

  drawGrid(ctx) {
    const v = this.view, s = v.scale, w = this.width, h = this.height;
    const step = gridStep(s);
    const xmin = -v.ox / s, xmax = (w - v.ox) / s, ymax = v.oy / s, ymin = (v.oy - h) / s;
    ctx.lineWidth = 1;
    ctx.font = "11px system-ui, sans-serif";
    ctx.fillStyle = LABEL_COLOR;
    ctx.textBaseline = "bottom";
    ctx.textAlign = "center";
    const i0 = Math.ceil(xmin / step), i1 = Math.floor(xmax / step);
    for (let i = i0; i <= i1; i++) {
      const x = Math.round(v.ox + s * i * step) + 0.5;
      ctx.strokeStyle = i === 0 ? GRID_AXIS_COLOR : GRID_COLOR;
      ctx.beginPath();
      ctx.moveTo(x, 0);
      ctx.lineTo(x, h);
      ctx.stroke();
      if (x > 30 && x < w - 30) ctx.fillText(metreLabel(i * step, step), x, h - 3);
    }
    ctx.textAlign = "left";
    ctx.textBaseline = "middle";
    const j0 = Math.ceil(ymin / step), j1 = Math.floor(ymax / step);
    for (let j = j0; j <= j1; j++) {
      const y = Math.round(v.oy - s * j * step) + 0.5;
      ctx.strokeStyle = j === 0 ? GRID_AXIS_COLOR : GRID_COLOR;
      ctx.beginPath();
      ctx.moveTo(0, y);
      ctx.lineTo(w, y);
      ctx.stroke();
      if (y > 24 && y < h - 20) ctx.fillText(metreLabel(j * step, step), 4, y);
    }
  }

  drawLabels(ctx) {
    const spec = this.spec, v = this.view, s = v.scale;
    ctx.font = "11px system-ui, sans-serif";
    ctx.textAlign = "left";
    ctx.textBaseline = "top";
    ctx.fillStyle = LABEL_COLOR;
    // snapshot times beside their beams
    for (const snap of this.snapshotFrames) {
      const b = spec.beam.pose[snap.k];
      ctx.fillText(`${timeLabel(snap.t)} s`, v.ox + s * b[0] + 6, v.oy - s * b[1] + 8);
    }
    ctx.textAlign = "right";
    ctx.fillText("x, y [m]", this.width - 6, 6);
    ctx.textAlign = "left";
    ctx.font = "600 12px system-ui, sans-serif";
    ctx.fillStyle = "#1d2a30";
    ctx.fillText(`t = ${spec.t[this.index].toFixed(2)} s`, 36, 6);
  }

  /** Draw timings [ms] of the last draws (at most TIMING_SAMPLES), oldest first, and the count of draws. */
  stats() {
    return this.timings.stats();
  }
}

/** Add a rectangle of length x width centred at (x, y), its length along angle `phi`, to a path or context. */
function rectPath(target, x, y, phi, length, width) {
  const c = Math.cos(phi), s = Math.sin(phi);
  const hx = 0.5 * length, hy = 0.5 * width;
  target.moveTo(x + c * hx - s * hy, y + s * hx + c * hy);
  target.lineTo(x - c * hx - s * hy, y - s * hx + c * hy);
  target.lineTo(x - c * hx + s * hy, y - s * hx - c * hy);
  target.lineTo(x + c * hx + s * hy, y + s * hx - c * hy);
  target.closePath();
}
