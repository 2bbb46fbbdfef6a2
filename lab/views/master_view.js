// The master arm view of a teleoperation run (lab issue 14): the operator's 2-link arm seen side-on, in its
// vertical plane (x to the right, y up, gravity down), drawn on a canvas for the current frame from what the spec
// (mmlab.viz.master.master_arm_view) holds: the fixed mount at the base, the two links (their joints' positions
// computed in Python), the target x_md as a ring, the operator's force F_h and the force the operator feels k_f F_fb
// as arrows at the hand (one scale for both, stated in the legend), the reachable workspace's circle and the hand's
// trail over the last seconds.  It computes no physics.
//
// It follows the widget's playback clock (setFrame, like the top-down view) and keeps a text readout of the frame
// (|e_m| and both forces) that is also the canvas's text alternative for screen readers; it has no pan or zoom
// (the whole workspace is always in view), so keyboard users miss nothing the pointer could reach.

import { DrawTimings, escapeHtml, ThrottledText } from "../dom.js";
import { fitTransform, formatValue, frameAt, numberLabel, scaleBar } from "./topdown_view.js";

const READOUT_INTERVAL_MS = 1000; // the readout changes at most once a second while playing (as the top-down view's)
const TIMING_SAMPLES = 4096;
const BACKGROUND = "#ffffff";
const INK = "#1d2a30"; // the page's text colour (static/lab.css --ink)
const MUTED = "#5b6b73"; // static/lab.css --muted: the workspace circle and the axis labels, 5.5:1 on white
// The operator's force purple, the felt force dark gold, the target in the plots' reference red, the links a dark
// slate: apart from the robots' colours beside it (at least 15.6 CIEDE2000 units with normal colour vision) and from
// one another with any colour vision (at least 11.4 units: the gold and the red under deuteranopia; measured with
// tests/core/test_topdown.py's CIEDE2000 and dichromacy simulation).  On white: 7.6:1, 4.7:1, 4.4:1 and 8.1:1
// (WCAG's 3:1 for graphics); no text is written in them.
export const HUMAN_COLOR = "#6a3d9a";
export const FELT_COLOR = "#9a6b00";
export const TARGET_COLOR = "#d1495b";
export const LINK_COLOR = "#45525a";
const TRAIL_COLOR = "rgba(69, 82, 90, 0.45)";
const TARGET_RADIUS = 8; // px
const HAND_RADIUS = 4.5; // px

/** The box [xmin, ymin, xmax, ymax] the view frames: the workspace circle, the mount, the targets and the arrows' tips. */
export function masterBounds(spec) {
  const r = spec.workspace_radius;
  const box = [-r, -r, r, r];
  const add = (x, y) => {
    box[0] = Math.min(box[0], x); box[1] = Math.min(box[1], y);
    box[2] = Math.max(box[2], x); box[3] = Math.max(box[3], y);
  };
  for (const p of spec.target) add(p[0], p[1]);
  spec.points.forEach((frame, k) => {
    const hand = frame[2];
    for (const f of [spec.human_force[k], spec.feedback_force[k]]) {
      add(hand[0] + spec.force_scale * f[0], hand[1] + spec.force_scale * f[1]);
    }
  });
  return box;
}

/**
 * Where the fixed mount goes (a unit vector, screen axes): opposite the hand's mean position over the run, so that
 * the arm does not sweep over it; straight down when the hand stays about the base.
 */
export function mountDirection(spec) {
  let x = 0, y = 0;
  for (const frame of spec.points) {
    x += frame[2][0];
    y += frame[2][1];
  }
  const n = Math.hypot(x, y);
  return n > 1e-9 * spec.points.length ? [-x / n, y / n] : [0, 1];
}

/** The text readout of frame `k`: the time, the hand and its target, |e_m|, the operator's force and the felt force. */
export function masterReadout(spec, k) {
  const hand = spec.points[k][2], target = spec.target[k], h = spec.human_force[k], f = spec.feedback_force[k];
  const point = (p) => `(${p[0].toFixed(4)}, ${p[1].toFixed(4)}) m`;
  const force = (v) => `${formatValue(Math.hypot(v[0], v[1]))} N (x ${numberLabel(v[0])}, y ${numberLabel(v[1])})`;
  return `t = ${spec.t[k].toFixed(2)} s. Hand x_m ${point(hand)}, target x_md ${point(target)}, ` +
    `tracking error |e_m| = ${formatValue(spec.error[k])} m. Operator's force F_h: ${force(h)}. ` +
    `Felt force k_f F_fb: ${force(f)}.`;
}

/** The frames of the hand's trail at frame `k`: the first index whose time is within `spec.trail` seconds of t_k. */
export function trailStart(spec, k) {
  const from = spec.t[k] - spec.trail;
  const i = frameAt(spec.t, from);
  return spec.t[i] < from - 1e-9 ? Math.min(i + 1, k) : i;
}

/**
 * The master arm canvas view.  `new MasterArmView(container, spec)`; `update(spec)` for a new payload;
 * `setFrame(index, {playing})` from the playback clock; `stats()` the draw timings.
 */
export class MasterArmView {
  constructor(container, spec, { aspect = 0.85, maxHeight = 400 } = {}) {
    this.container = container;
    this.aspect = aspect;
    this.maxHeight = maxHeight;
    this.index = 0;
    this.playing = false;
    this.width = 0;
    this.height = 0;
    this.dpr = 1;
    this.view = null;
    this.timings = new DrawTimings(TIMING_SAMPLES);
    this.drawn = null;
    this.build();
    if (spec) this.update(spec);
  }

  build() {
    this.titleEl = document.createElement("p");
    this.titleEl.className = "view-title";
    this.host = document.createElement("div");
    this.host.className = "master-host";
    Object.assign(this.host.style, { position: "relative", border: "1px solid var(--line, #d7dde0)", borderRadius: "4px",
      background: BACKGROUND, maxWidth: "100%" });
    this.canvas = document.createElement("canvas");
    this.canvas.className = "master-canvas";
    Object.assign(this.canvas.style, { display: "block", width: "100%", borderRadius: "4px" });
    this.canvas.setAttribute("role", "img");
    this.host.append(this.canvas);
    this.playbackSlot = document.createElement("div");
    this.playbackSlot.className = "master-playback";
    this.legend = document.createElement("div");
    this.legend.className = "master-legend";
    this.readout = document.createElement("p");
    this.readout.className = "master-readout";
    this.readout.setAttribute("aria-live", "polite");
    Object.assign(this.readout.style, { fontSize: "0.8rem", color: "var(--muted, #5b6b73)", margin: "0.35rem 0 0",
      fontVariantNumeric: "tabular-nums", overflowWrap: "anywhere" });
    this.captionEl = document.createElement("figcaption");
    this.captionEl.className = "view-caption";
    this.container.append(this.titleEl, this.host, this.playbackSlot, this.legend, this.readout, this.captionEl);
    this.ctx = this.canvas.getContext("2d");
    if (typeof ResizeObserver !== "undefined") new ResizeObserver(() => this.resize()).observe(this.host);
  }

  /** Show a new spec (a new payload); the current time is kept. */
  update(spec) {
    const previousTime = this.spec ? this.spec.t[this.index] : 0;
    this.spec = spec;
    this.titleEl.textContent = spec.title || "";
    this.titleEl.hidden = !spec.title;
    this.captionEl.textContent = spec.caption || "";
    this.canvas.setAttribute("aria-label", `${spec.title || "The master arm"}: the operator's two-link arm seen ` +
      "side-on (x to the right, y up, gravity down), its target as a ring, the operator's force and the felt force " +
      "as arrows at the hand. The text below the view reads out the current frame.");
    this.bounds = masterBounds(spec);
    this.mount = mountDirection(spec);
    this.index = frameAt(spec.t, previousTime);
    this.resize(true);
    this.fit();
    this.buildLegend();
    this.draw();
    this.updateReadout(true);
  }

  get frameCount() {
    return this.spec ? this.spec.t.length : 0;
  }

  resize(quiet = false) {
    const width = Math.max(this.host.clientWidth, 160);
    const height = Math.round(Math.min(width * this.aspect, this.maxHeight));
    const dpr = window.devicePixelRatio || 1;
    if (width === this.width && height === this.height && dpr === this.dpr) return;
    this.width = width;
    this.height = height;
    this.dpr = dpr;
    this.canvas.style.height = `${height}px`;
    this.canvas.width = Math.round(width * dpr);
    this.canvas.height = Math.round(height * dpr);
    if (this.spec) this.fit();
    if (!quiet) this.draw();
  }

  /** Frame the workspace, the targets and the arrows (the view is fixed: no pan, no zoom). */
  fit() {
    this.view = fitTransform(this.bounds, this.width, this.height, 22);
    this.updateScaleBar();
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
    this.readoutText.show(() => masterReadout(this.spec, this.index), this.index, now);
  }

  buildLegend() {
    const spec = this.spec;
    const line = (color, dash = "") => `<svg width="28" height="10" aria-hidden="true" style="flex:none"><line x1="1" y1="5" x2="27" y2="5" ` +
      `stroke="${color}" stroke-width="2"${dash}/></svg>`;
    const arrow = (color) => `<svg width="28" height="10" aria-hidden="true" style="flex:none"><line x1="1" y1="5" x2="21" y2="5" ` +
      `stroke="${color}" stroke-width="2"/><path d="M27 5 L19 1.5 L19 8.5 Z" fill="${color}"/></svg>`;
    const ring = `<svg width="14" height="14" aria-hidden="true" style="flex:none"><circle cx="7" cy="7" r="5" fill="none" ` +
      `stroke="${TARGET_COLOR}" stroke-width="2"/></svg>`;
    const items = [
      [line(LINK_COLOR), `the master arm (L1 ${numberLabel(spec.lengths[0])} m, L2 ${numberLabel(spec.lengths[1])} m)`],
      [ring, "target x_md"],
      [arrow(HUMAN_COLOR), "operator's force F_h"],
      [arrow(FELT_COLOR), "felt force k_f F_fb"],
      [line(MUTED, ' stroke-dasharray="4 3"'), `workspace (radius ${numberLabel(spec.workspace_radius)} m)`],
      [line(TRAIL_COLOR), `the hand's last ${numberLabel(spec.trail)} s`],
    ];
    const li = items.map(([swatch, text]) => `<li style="display:flex; align-items:center; gap:0.35rem; min-width:0">${swatch}` +
      `<span>${escapeHtml(text)}</span></li>`);
    li.push(`<li class="master-scale" style="display:flex; align-items:center; gap:0.35rem; flex-basis:100%">` +
      `<span class="master-scale-bar" style="display:inline-block; height:0.45rem; border:2px solid ${INK}; border-top:none; flex:none"></span>` +
      `<span class="master-scale-text"></span></li>`);
    this.legend.innerHTML = `<ul style="list-style:none; display:flex; flex-wrap:wrap; gap:0.2rem 0.9rem; padding:0; ` +
      `margin:0.4rem 0 0; font-size:0.8rem; color:${INK}">${li.join("")}</ul>`;
    this.updateScaleBar();
  }

  updateScaleBar() {
    if (!this.view || !this.legend.querySelector(".master-scale-bar")) return;
    const bar = scaleBar(this.spec.force_scale, "N", this.view.scale);
    this.legend.querySelector(".master-scale-bar").style.width = `${bar.px.toFixed(1)}px`;
    this.legend.querySelector(".master-scale-text").textContent = `arrow scale (both forces): ${bar.text}`;
  }

  /** Draw the current frame; what was drawn (screen px) is kept in `drawn` (for the tests). */
  draw() {
    if (!this.spec || !this.view || !this.width) return;
    const start = performance.now();
    if ((window.devicePixelRatio || 1) !== this.dpr) this.resize(true);
    const ctx = this.ctx, spec = this.spec, k = this.index, v = this.view, s = v.scale;
    const screen = (p) => [v.ox + s * p[0], v.oy - s * p[1]];
    ctx.setTransform(this.dpr, 0, 0, this.dpr, 0, 0);
    ctx.fillStyle = BACKGROUND;
    ctx.fillRect(0, 0, this.width, this.height);
    ctx.lineJoin = "round";
    ctx.lineCap = "round";
    const [base, elbow, hand] = spec.points[k].map(screen);
    // the workspace: a dashed circle about the base
    const radius = s * spec.workspace_radius;
    ctx.strokeStyle = MUTED;
    ctx.lineWidth = 1;
    ctx.setLineDash([4, 3]);
    ctx.beginPath();
    ctx.arc(base[0], base[1], radius, 0, 2 * Math.PI);
    ctx.stroke();
    ctx.setLineDash([]);
    // the mount: a block at the base joint on the side away from the arm, hatched behind (fixed to the ground)
    const [mx, my] = this.mount, [nx, ny] = [-my, mx];
    const at = (along, across) => [base[0] + along * mx + across * nx, base[1] + along * my + across * ny];
    ctx.fillStyle = "#c9d0d4";
    ctx.strokeStyle = LINK_COLOR;
    ctx.lineWidth = 1.5;
    ctx.beginPath();
    ctx.moveTo(...at(2, -7));
    ctx.lineTo(...at(2, 7));
    ctx.lineTo(...at(14, 12));
    ctx.lineTo(...at(14, -12));
    ctx.closePath();
    ctx.fill();
    ctx.stroke();
    ctx.beginPath();
    ctx.moveTo(...at(14, -18));
    ctx.lineTo(...at(14, 18));
    for (let c = -16; c <= 16; c += 6) {
      ctx.moveTo(...at(14, c));
      ctx.lineTo(...at(20, c - 5));
    }
    ctx.stroke();
    // the hand's trail over the last spec.trail seconds
    const from = trailStart(spec, k);
    if (k > from) {
      ctx.strokeStyle = TRAIL_COLOR;
      ctx.lineWidth = 2;
      ctx.beginPath();
      const p0 = screen(spec.points[from][2]);
      ctx.moveTo(p0[0], p0[1]);
      for (let i = from + 1; i <= k; i++) {
        const p = screen(spec.points[i][2]);
        ctx.lineTo(p[0], p[1]);
      }
      ctx.stroke();
    }
    // the links and the joints
    ctx.strokeStyle = LINK_COLOR;
    ctx.lineWidth = 6;
    ctx.beginPath();
    ctx.moveTo(base[0], base[1]);
    ctx.lineTo(elbow[0], elbow[1]);
    ctx.lineTo(hand[0], hand[1]);
    ctx.stroke();
    ctx.fillStyle = "#ffffff";
    ctx.strokeStyle = INK;
    ctx.lineWidth = 1.5;
    for (const p of [base, elbow]) {
      ctx.beginPath();
      ctx.arc(p[0], p[1], 3.5, 0, 2 * Math.PI);
      ctx.fill();
      ctx.stroke();
    }
    // the forces at the hand, to one scale (under the hand's dot, which marks where they act)
    const human = this.drawArrow(ctx, hand, spec.human_force[k], HUMAN_COLOR);
    const felt = this.drawArrow(ctx, hand, spec.feedback_force[k], FELT_COLOR);
    ctx.fillStyle = LINK_COLOR;
    ctx.beginPath();
    ctx.arc(hand[0], hand[1], HAND_RADIUS, 0, 2 * Math.PI);
    ctx.fill();
    // the target: a ring
    const target = screen(spec.target[k]);
    ctx.strokeStyle = TARGET_COLOR;
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.arc(target[0], target[1], TARGET_RADIUS, 0, 2 * Math.PI);
    ctx.stroke();
    // labels: the time, the axes and gravity
    ctx.font = "600 12px system-ui, sans-serif";
    ctx.textAlign = "left";
    ctx.textBaseline = "top";
    ctx.fillStyle = INK;
    ctx.fillText(`t = ${spec.t[k].toFixed(2)} s`, 8, 6);
    ctx.font = "11px system-ui, sans-serif";
    ctx.fillStyle = MUTED;
    ctx.textAlign = "right";
    ctx.fillText("x →, y ↑ [m]; g ↓", this.width - 6, 6);
    this.drawn = { base, elbow, hand, target, human, felt, workspace: { centre: base, radius } };
    const elapsed = performance.now() - start;
    this.timings.add(elapsed);
  }

  /** An arrow from `at` (px) for the force `f` [N] to the spec's scale; {from, to} in px. */
  drawArrow(ctx, at, f, color) {
    const s = this.view.scale * this.spec.force_scale;
    const dx = s * f[0], dy = -s * f[1], length = Math.hypot(dx, dy);
    const tip = [at[0] + dx, at[1] + dy];
    if (length >= 1) {
      const ux = dx / length, uy = dy / length, head = Math.min(10, 0.6 * length + 3);
      ctx.strokeStyle = color;
      ctx.fillStyle = color;
      ctx.lineWidth = 2.5;
      ctx.beginPath();
      ctx.moveTo(at[0], at[1]);
      ctx.lineTo(tip[0] - ux * head * 0.7, tip[1] - uy * head * 0.7);
      ctx.stroke();
      ctx.beginPath();
      ctx.moveTo(tip[0], tip[1]);
      ctx.lineTo(tip[0] - ux * head - uy * head * 0.45, tip[1] - uy * head + ux * head * 0.45);
      ctx.lineTo(tip[0] - ux * head + uy * head * 0.45, tip[1] - uy * head - ux * head * 0.45);
      ctx.closePath();
      ctx.fill();
    }
    return { from: at, to: tip, length };
  }

  /** Draw timings [ms] of the last draws (at most TIMING_SAMPLES), oldest first, and the count of draws. */
  stats() {
    return this.timings.stats();
  }
}
