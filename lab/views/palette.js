// The plots' colours and dash patterns: one palette for every line and path plot (and any other view that draws
// series), safe for colour-blind readers, and the rule that gives each series of a plot its own look.
//
// The colours are Okabe and Ito's "colour universal design" set ("Color Universal Design", J-Fly 2008) without
// its yellow (1.1:1 against the white plot background), ordered so that a plot of two to four series gets the
// four most distinct.  Under simulated deuteranopia and protanopia (Machado, Oliveira and Fernandes 2009,
// severity 1) every pair stays at least 12 CIEDE2000 units apart (tests/lab/plot_palette.test.mjs measures it).
// Nothing here knows any physics: the view specs (from Python) say which series is the reference of which.

/** Okabe-Ito, in the order plots use them. */
export const COLORS = Object.freeze([
  "#0072B2", // blue
  "#D55E00", // vermillion
  "#009E73", // bluish green
  "#CC79A7", // reddish purple
  "#56B4E9", // sky blue
  "#E69F00", // orange
  "#000000", // black
]);

/** Colour names, for text alternatives and legends drawn as text. */
export const COLOR_NAMES = Object.freeze({
  "#0072B2": "blue", "#D55E00": "vermillion", "#009E73": "green", "#CC79A7": "purple",
  "#56B4E9": "sky blue", "#E69F00": "orange", "#000000": "black",
});

/**
 * Dash patterns [on, off, ...] in CSS pixels, in the order they are used: solid, dashed (a reference or true
 * value beside its signal), dotted, dash-dot.
 */
export const DASHES = Object.freeze([[], [7, 4], [2, 3], [9, 3, 2, 3]]);
export const REFERENCE_DASH = DASHES[1];

/**
 * The colours of the things the 3D view names in its caption, so a path plot reads like it: the reference
 * "red" (vermillion), the base "teal" (bluish green), the end effector "purple" (reddish purple).
 */
export const ROLE_COLORS = Object.freeze({ reference: COLORS[1], robot: COLORS[2], end_effector: COLORS[3] });

export const LINE_WIDTH = 2; // CSS px: a 2 px line keeps its dash pattern readable on a phone

function styleKey(style) {
  return `${style.color}|${style.dash.join(",")}`;
}

function dashOf(value) {
  return Array.isArray(value) ? value.map(Number) : [];
}

/**
 * Every (colour, dash) pair in the order they are handed out: the colours solid, then the colours dashed, and so on.
 */
function candidates() {
  const out = [];
  for (const dash of DASHES) for (const color of COLORS) out.push({ color, dash: [...dash] });
  return out;
}

/**
 * The look of each series of one line plot: [{color, dash}] in the order of `series` (the view spec's
 * [{key, reference_for?, dash?}]).  Signals take the colours in order, solid; a series with `reference_for` (the
 * key of its signal) takes its signal's colour, dashed; a series with its own `dash` keeps that pattern with the
 * next colour; when the colours run out the next series are dashed.  No two series of a plot share a look.
 *
 *     seriesStyles([{key: "x"}, {key: "x_d", reference_for: "x"}, {key: "y"}])
 *     -> [{color: "#0072B2", dash: []}, {color: "#0072B2", dash: [7, 4]}, {color: "#D55E00", dash: []}]
 */
export function seriesStyles(series) {
  const taken = new Set();
  const styles = new Array(series.length).fill(null);
  const pool = candidates();
  const next = (wanted) => {
    if (wanted && !taken.has(styleKey(wanted))) return wanted;
    return pool.find((style) => !taken.has(styleKey(style)) && (!wanted || style.dash.length === wanted.dash.length
      && style.dash.every((v, i) => v === wanted.dash[i]))) || pool.find((style) => !taken.has(styleKey(style)));
  };
  const keys = series.map((s) => s.key);
  const isReference = (s) => typeof s.reference_for === "string" && keys.includes(s.reference_for) && s.reference_for !== s.key;
  // first the signals (and stand-alone dashed series), colour after colour
  let colorIndex = 0;
  series.forEach((s, i) => {
    if (isReference(s)) return;
    const dash = dashOf(s.dash);
    let wanted = null;
    if (colorIndex < COLORS.length) wanted = { color: COLORS[colorIndex], dash };
    colorIndex++;
    const style = next(wanted) || { color: COLORS[i % COLORS.length], dash: [...REFERENCE_DASH] };
    styles[i] = style;
    taken.add(styleKey(style));
  });
  // then each reference in its signal's colour, dashed (or the next free look if that one is taken)
  series.forEach((s, i) => {
    if (!isReference(s)) return;
    const signal = styles[keys.indexOf(s.reference_for)];
    const style = next({ color: signal.color, dash: s.dash ? dashOf(s.dash) : [...REFERENCE_DASH] });
    styles[i] = style;
    taken.add(styleKey(style));
  });
  return styles;
}

/**
 * The look of each path of a path plot ([{role?, dash?}]): a path with a `role` (reference, robot, end_effector)
 * takes that role's colour (the reference dashed); the others the palette's colours in order.  No two alike.
 */
export function pathStyles(paths) {
  const taken = new Set();
  const pool = candidates();
  return paths.map((p) => {
    let style = null;
    if (p.role && ROLE_COLORS[p.role]) {
      style = { color: ROLE_COLORS[p.role], dash: p.dash ? dashOf(p.dash) : p.role === "reference" ? [...REFERENCE_DASH] : [] };
    } else if (p.dash) {
      style = pool.find((c) => !taken.has(styleKey({ color: c.color, dash: dashOf(p.dash) })));
      style = style && { color: style.color, dash: dashOf(p.dash) };
    }
    if (!style || taken.has(styleKey(style))) {
      style = pool.find((c) => !taken.has(styleKey(c)) && !Object.values(ROLE_COLORS).includes(c.color))
        || pool.find((c) => !taken.has(styleKey(c)));
    }
    taken.add(styleKey(style));
    return style;
  });
}

/** A CSS background showing a short line in `style` (a legend's marker). */
export function markerBackground(style, width = 28, height = 10) {
  const dash = style.dash.length ? ` stroke-dasharray="${style.dash.join(" ")}"` : "";
  const svg = `<svg xmlns="http://www.w3.org/2000/svg" width="${width}" height="${height}">` +
    `<line x1="1" y1="${height / 2}" x2="${width - 1}" y2="${height / 2}" stroke="${style.color}" stroke-width="${LINE_WIDTH}"${dash}/></svg>`;
  return `url("data:image/svg+xml,${encodeURIComponent(svg)}") center / contain no-repeat`;
}

/** In words, for a text alternative: "blue, solid" or "vermillion, dashed". */
export function styleWords(style) {
  const pattern = style.dash.length === 0 ? "solid" : style.dash.length > 2 ? "dash-dot"
    : style.dash[0] <= 2 ? "dotted" : "dashed";
  return `${COLOR_NAMES[style.color] || style.color}, ${pattern}`;
}
