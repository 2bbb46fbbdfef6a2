// The plots' palette and axes (lab/views/palette.js, lab/views/plot_axes.js), without a browser:
// - within every plot the site's pages show (the built site's baked payloads), no two series look alike (colour and
//   dash), each plot has a short title and a caption, and a reference is drawn in its signal's colour;
// - the palette's colours stay apart under simulated deuteranopia and protanopia;
// - a log axis is labelled at powers of ten only, never crowded.
// The baked payloads are read from MMLAB_SITE (default build/), the site the e2e tests use.

import assert from "node:assert/strict";
import fs from "node:fs";
import path from "node:path";
import { test } from "node:test";
import { fileURLToPath } from "node:url";

import { COLORS, DASHES, pathStyles, REFERENCE_DASH, ROLE_COLORS, seriesStyles } from "../../lab/views/palette.js";
import { decadeRange, decadeTicks, powerOfTenLabel } from "../../lab/views/plot_axes.js";
import { axisTicks, plotSVG } from "../../lab/views/plot_export.js";

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), "..", "..");
const SITE = process.env.MMLAB_SITE || path.join(ROOT, "build");
const MAX_TITLE = 36; // characters: a few words (the longest measured, "Configuration along the null motion", 35)
// Smallest CIEDE2000 difference between two palette colours as a deuteranope or protanope sees them (Machado,
// Oliveira, Fernandes 2009, severity 1, applied in linear sRGB).  Measured: 12.5 (deuteranopia, vermillion against
// orange) and 12.2 (protanopia, blue against reddish purple); 10 leaves a margin and is still far above the
// 2-3 units two lines side by side need to be told apart.
const MIN_CVD_DISTANCE = 10;

const keyOf = (style) => `${style.color}|${style.dash.join(",")}`;

function bakedPayloads() {
  const dir = path.join(SITE, "data");
  assert.ok(fs.existsSync(dir), `no baked payloads in ${dir}: build the site (node lab/build/build.mjs --out DIR) and set MMLAB_SITE`);
  return fs.readdirSync(dir).filter((f) => f.endsWith(".json")).map((f) => ({ file: f, payload: JSON.parse(fs.readFileSync(path.join(dir, f), "utf8")) }))
    .filter(({ payload }) => payload && payload.views && payload.view_order);
}

function plotsOf(payloads) {
  const out = [];
  for (const { file, payload } of payloads) {
    for (const name of payload.view_order) {
      const spec = payload.views[name];
      if (spec.type === "line" || spec.type === "path") out.push({ where: `${file}: ${name}`, spec, payload });
    }
  }
  return out;
}

test("within every plot the pages show, no two series share colour and dash; references take their signal's colour", () => {
  const plots = plotsOf(bakedPayloads());
  assert.ok(plots.length >= 40, `only ${plots.length} plots in the baked payloads`);
  let references = 0, many = 0;
  for (const { where, spec } of plots) {
    const items = spec.type === "line" ? spec.series : spec.paths;
    const styles = spec.type === "line" ? seriesStyles(items) : pathStyles(items);
    const keys = styles.map(keyOf);
    assert.equal(new Set(keys).size, keys.length, `${where}: two series look alike: ${keys.join("  ")}`);
    styles.forEach((s) => assert.ok(COLORS.includes(s.color), `${where}: ${s.color} is not a palette colour`));
    if (items.length > 4) many++;
    if (spec.type === "line") {
      spec.series.forEach((s, i) => {
        if (!s.reference_for) return;
        references++;
        const signal = styles[spec.series.findIndex((t) => t.key === s.reference_for)];
        assert.equal(styles[i].color, signal.color, `${where}: ${s.key} is drawn in ${s.reference_for}'s colour`);
        assert.deepEqual(styles[i].dash, REFERENCE_DASH, `${where}: ${s.key} dashed`);
      });
    } else {
      spec.paths.forEach((p, i) => { if (p.role) assert.equal(styles[i].color, ROLE_COLORS[p.role], `${where}: ${p.label}`); });
    }
  }
  assert.ok(references >= 6, `references drawn: ${references}`);
  assert.ok(many >= 3, `plots of more than four series: ${many}`);
});

test("every plot has a short title and a caption", () => {
  for (const { where, spec } of plotsOf(bakedPayloads())) {
    assert.ok(spec.title && spec.title.length <= MAX_TITLE, `${where}: title "${spec.title}" (${spec.title.length} > ${MAX_TITLE})`);
    assert.ok(typeof spec.caption === "string" && spec.caption.length > spec.title.length, `${where}: a caption`);
  }
});

test("a plot of more series than colours dashes the rest, all still distinct", () => {
  const series = Array.from({ length: 2 * COLORS.length + 1 }, (_, i) => ({ key: `s${i}` }));
  const styles = seriesStyles(series);
  assert.equal(new Set(styles.map(keyOf)).size, series.length);
  assert.deepEqual(styles.slice(0, COLORS.length).map((s) => s.color), [...COLORS]);
  assert.ok(styles.slice(0, COLORS.length).every((s) => s.dash.length === 0), "the first round is solid");
  assert.ok(styles.slice(COLORS.length).every((s) => s.dash.length > 0), "then dashed");
  // two references of one signal: the second takes another look
  const twice = seriesStyles([{ key: "x" }, { key: "a", reference_for: "x" }, { key: "b", reference_for: "x" }]);
  assert.equal(new Set(twice.map(keyOf)).size, 3);
  assert.ok(DASHES.length >= 3);
});

// --- colour-blind simulation ------------------------------------------------------------------------------------

const MACHADO = {
  protanopia: [[0.152286, 1.052583, -0.204868], [0.114503, 0.786281, 0.099216], [-0.003882, -0.048116, 1.051998]],
  deuteranopia: [[0.367322, 0.860646, -0.227968], [0.280085, 0.672501, 0.047413], [-0.011820, 0.042940, 0.968881]],
};

function linear(hex) {
  return [1, 3, 5].map((i) => {
    const c = parseInt(hex.slice(i, i + 2), 16) / 255;
    return c <= 0.04045 ? c / 12.92 : ((c + 0.055) / 1.055) ** 2.4;
  });
}

function simulate(rgb, matrix) {
  return matrix.map((row) => Math.min(1, Math.max(0, row[0] * rgb[0] + row[1] * rgb[1] + row[2] * rgb[2])));
}

function lab([r, g, b]) { // linear sRGB -> CIELAB (D65)
  const X = 0.4124564 * r + 0.3575761 * g + 0.1804375 * b, Y = 0.2126729 * r + 0.7151522 * g + 0.0721750 * b;
  const Z = 0.0193339 * r + 0.1191920 * g + 0.9503041 * b;
  const f = (t) => (t > 216 / 24389 ? Math.cbrt(t) : (24389 / 27 * t + 16) / 116);
  const fx = f(X / 0.95047), fy = f(Y), fz = f(Z / 1.08883);
  return [116 * fy - 16, 500 * (fx - fy), 200 * (fy - fz)];
}

/** CIEDE2000 (Sharma, Wu, Dalal 2005). */
function deltaE2000([L1, a1, b1], [L2, a2, b2]) {
  const rad = Math.PI / 180;
  const C1 = Math.hypot(a1, b1), C2 = Math.hypot(a2, b2), Cm = (C1 + C2) / 2;
  const G = 0.5 * (1 - Math.sqrt(Cm ** 7 / (Cm ** 7 + 25 ** 7)));
  const a1p = (1 + G) * a1, a2p = (1 + G) * a2, C1p = Math.hypot(a1p, b1), C2p = Math.hypot(a2p, b2);
  const hue = (a, b) => { const h = Math.atan2(b, a) / rad; return h < 0 ? h + 360 : h; };
  const h1 = hue(a1p, b1), h2 = hue(a2p, b2);
  let dh = 0;
  if (C1p * C2p !== 0) { dh = h2 - h1; if (dh > 180) dh -= 360; else if (dh < -180) dh += 360; }
  const dL = L2 - L1, dC = C2p - C1p, dH = 2 * Math.sqrt(C1p * C2p) * Math.sin(dh / 2 * rad);
  const Lm = (L1 + L2) / 2, Cmp = (C1p + C2p) / 2;
  let hm = h1 + h2;
  if (C1p * C2p !== 0) { hm = Math.abs(h1 - h2) > 180 ? (h1 + h2 + 360) / 2 : (h1 + h2) / 2; if (hm >= 360) hm -= 360; }
  const T = 1 - 0.17 * Math.cos((hm - 30) * rad) + 0.24 * Math.cos(2 * hm * rad) + 0.32 * Math.cos((3 * hm + 6) * rad)
    - 0.2 * Math.cos((4 * hm - 63) * rad);
  const dTheta = 30 * Math.exp(-(((hm - 275) / 25) ** 2)), Rc = 2 * Math.sqrt(Cmp ** 7 / (Cmp ** 7 + 25 ** 7));
  const Sl = 1 + 0.015 * (Lm - 50) ** 2 / Math.sqrt(20 + (Lm - 50) ** 2), Sc = 1 + 0.045 * Cmp, Sh = 1 + 0.015 * Cmp * T;
  const Rt = -Math.sin(2 * dTheta * rad) * Rc;
  return Math.sqrt((dL / Sl) ** 2 + (dC / Sc) ** 2 + (dH / Sh) ** 2 + Rt * (dC / Sc) * (dH / Sh));
}

test("CIEDE2000 matches Sharma, Wu and Dalal's published test pairs", () => {
  // pairs 1, 7 and 17 of their Table 1
  assert.ok(Math.abs(deltaE2000([50, 2.6772, -79.7751], [50, 0, -82.7485]) - 2.0425) < 1e-4);
  assert.ok(Math.abs(deltaE2000([50, 0, 0], [50, -1, 2]) - 2.3669) < 1e-4);
  assert.ok(Math.abs(deltaE2000([50, 2.5, 0], [73, 25, -18]) - 27.1492) < 1e-4);
});

for (const [name, matrix] of Object.entries(MACHADO)) {
  test(`the palette's colours stay at least ${MIN_CVD_DISTANCE} CIEDE2000 apart under simulated ${name}`, () => {
    let smallest = Infinity, pair = null;
    for (let i = 0; i < COLORS.length; i++) {
      for (let j = i + 1; j < COLORS.length; j++) {
        const d = deltaE2000(lab(simulate(linear(COLORS[i]), matrix)), lab(simulate(linear(COLORS[j]), matrix)));
        if (d < smallest) { smallest = d; pair = [COLORS[i], COLORS[j]]; }
      }
    }
    assert.ok(smallest >= MIN_CVD_DISTANCE, `${pair.join(" and ")} are ${smallest.toFixed(1)} apart under ${name}`);
  });
}

// --- log axes ---------------------------------------------------------------------------------------------------

test("log-axis ticks are powers of ten only, at least 18 px apart, labelled 10ⁿ", () => {
  for (const [min, max, pixels] of [[1e-12, 1, 120], [1e-16, 1e-2, 300], [1e-3, 1, 150], [2e-4, 3e-1, 60], [1e-9, 1e3, 90]]) {
    const [low, high] = decadeRange(min, max);
    const ticks = decadeTicks(low, high, pixels, 18);
    assert.ok(ticks.length >= 2, `${min}..${max} on ${pixels} px: ${ticks}`);
    ticks.forEach((k) => assert.ok(Number.isInteger(k), `exponent ${k}`));
    const perDecade = pixels / Math.log10(high / low);
    for (let i = 1; i < ticks.length; i++) assert.ok((ticks[i] - ticks[i - 1]) * perDecade >= 18, `${ticks} crowd on ${pixels} px`);
    // the SVG export labels the same ticks
    const labels = axisTicks({ min: low, max: high, log: true }, pixels).map((t) => t.label);
    assert.deepEqual(labels, ticks.map(powerOfTenLabel));
    labels.forEach((text) => assert.match(text, /^(1|10|10⁻?[⁰¹²³⁴⁵⁶⁷⁸⁹]+)$/, text));
  }
  assert.equal(powerOfTenLabel(-3), "10⁻³");
  assert.equal(powerOfTenLabel(12), "10¹²");
  assert.deepEqual(decadeRange(0.002, 0.3), [0.001, 1]);
  assert.deepEqual(decadeRange(0.01, 0.01), [0.001, 0.1]);
});

test("the SVG export draws one polyline per series with every point, and a legend", () => {
  const xs = Array.from({ length: 101 }, (_, i) => i / 10);
  const svg = plotSVG({ title: "A <test> & plot", width: 400, height: 240, x: { min: 0, max: 10, label: "time [s]" },
    y: { min: 1e-4, max: 1, log: true, label: "[m]" },
    series: [{ label: "a", color: COLORS[0], dash: [], xs, ys: xs.map((x) => 10 ** (-x / 3)) },
      { label: "b", color: COLORS[1], dash: [7, 4], xs, ys: xs.map((x) => 10 ** (-x / 4)) }],
    markers: [{ x: 5, label: "diverged" }] });
  const polylines = [...svg.matchAll(/<polyline [^>]*points="([^"]*)"/g)];
  assert.equal(polylines.length, 2);
  polylines.forEach((m) => assert.equal(m[1].trim().split(" ").length, 101));
  assert.match(svg, /<title>A &lt;test&gt; &amp; plot<\/title>/);
  assert.match(svg, /stroke-dasharray="7 4"/);
  assert.match(svg, />10⁻²</);
  assert.match(svg, /class="marker"/);
});
