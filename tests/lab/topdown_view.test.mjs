// Unit tests of the top-down view's pure helpers (lab/views/topdown_view.js), which need no DOM: the
// frame a playback time selects, the grid step and its labels, fitting the run into the canvas, the arrow
// scale bar, and the text readout; and the team wing's (lab issue 13): the communication graph's curved edges,
// its text, the grouped arrows' legend lines and readout, the graph's colours against the canvas; and the
// teleoperation wing's (lab issue 14): where the environment's springs and dampers go, their labels, its readout.

import assert from "node:assert/strict";
import { test } from "node:test";

import {
  arrowLegend, delayLabel, edgeCurve, ENVIRONMENT_COLOR, ENVIRONMENT_REST, ENVIRONMENT_SIDE, environmentAxisText,
  environmentEnd, environmentLayout, environmentText, fitTransform, formatValue, frameAt, GRAPH_COLOR, GRAPH_LABEL_COLOR,
  graphText, gridStep, metreLabel, numberLabel, readoutText, scaleBar, specBounds, timeLabel, WARNING_COLOR,
} from "../../lab/views/topdown_view.js";

const SPEC = {
  type: "topdown", title: "t", caption: "c", t: [0, 0.5, 1, 1.5],
  beam: { length: 1, width: 0.05, pose: [[0, 0, 0], [0, 0.1, 0], [0, 0.2, 0.1], [0, 0.3, -0.1]] },
  robots: [{
    name: "leader", color: "#1f6fb4", track_width: 0.3, wheel_radius: 0.06, arm_offset: 0.2, base_length: 0.5,
    base_width: 0.24, track_belt_width: 0.06,
    pose: [[-0.3, -0.6, 1.5708], [-0.3, -0.5, 1.5708], [-0.3, -0.4, 1.5708], [-0.3, -0.3, 1.5708]],
    arm: [0, 1, 2, 3].map((k) => [[-0.3, -0.4 + 0.1 * k], [-0.4, -0.2 + 0.1 * k], [-0.4, 0.1 * k]]),
  }],
  arrows: [{ name: "beam on the leader's wrist", color: "#000", unit: "N", scale: 0.25, moment_unit: "N m",
    at: [[-0.4, 0], [-0.4, 0.1], [-0.4, 0.2], [-0.4, 0.3]], vector: [[0, 0], [3, 4], [0, -1], [1, 0]],
    moment: [0, 0.5, -0.25, 0] }],
  trails: [{ name: "beam centre", color: "#777", dash: null, points: [[0, 0], [0, 0.1], [0, 0.2], [5, 0.3]] }],
  ghosts: [], snapshots: [0, 1],
};

test("frameAt picks the last frame at or before a time, clamped to the run", () => {
  const times = [0, 0.02, 0.04, 0.06];
  assert.equal(frameAt(times, -1), 0);
  assert.equal(frameAt(times, 0), 0);
  assert.equal(frameAt(times, 0.039), 1);
  assert.equal(frameAt(times, 0.04), 2);
  assert.equal(frameAt(times, 0.05), 2);
  assert.equal(frameAt(times, 99), 3);
  assert.equal(frameAt([], 1), 0);
  // the same array: the index comes back unchanged (the playback clock's own frames)
  const fine = Array.from({ length: 3001 }, (_, i) => Math.round(i * 1e6 / 60) / 1e6);
  for (const i of [0, 1, 59, 1500, 2999, 3000]) assert.equal(frameAt(fine, fine[i]), i);
});

test("the grid step is a round number of metres drawn at least 60 px apart, labelled with the decimals it needs", () => {
  assert.equal(gridStep(100), 1);
  assert.equal(gridStep(300), 0.2);
  assert.equal(gridStep(50), 2);
  assert.equal(gridStep(1000), 0.1);
  assert.equal(metreLabel(1.5, 0.5), "1.5");
  assert.equal(metreLabel(2, 1), "2");
  assert.equal(metreLabel(0.6000000000000001, 0.2), "0.6");
  assert.equal(metreLabel(-1e-17, 0.1), "0.0");
  assert.equal(metreLabel(0.05, 0.05), "0.05");
});

test("fit frames the whole run with equal scales, and specBounds holds everything drawn", () => {
  const box = specBounds(SPEC);
  assert.ok(box[0] <= -0.5 && box[2] >= 5, `the trail reaches x = 5 m: ${box}`);
  assert.ok(box[1] <= -0.6 - 0.25, "the base's rectangle below its axle midpoint");
  const v = fitTransform(box, 600, 400, 20);
  // every corner of the box lands inside the canvas, with the margin
  for (const [x, y] of [[box[0], box[1]], [box[2], box[3]]]) {
    const px = v.ox + v.scale * x, py = v.oy - v.scale * y;
    assert.ok(px >= 20 - 1e-9 && px <= 580 + 1e-9 && py >= 20 - 1e-9 && py <= 380 + 1e-9, `${px}, ${py}`);
  }
  // y points up on the canvas: a larger y is higher (a smaller pixel row)
  assert.ok(v.oy - v.scale * 1 < v.oy);
});

test("a ghost (the other engine's run) does not set the view: a diverged comparison far away leaves the bounds alone", () => {
  const far = { ...SPEC, ghosts: [{ name: "pymunk's beam", color: "#555555", pose: SPEC.beam.pose.map(() => [1.2e10, -3e9, 0.1]) }] };
  assert.deepEqual(specBounds(far), specBounds({ ...SPEC, ghosts: [] }));
});

test("the arrow scale bar is 0.1 m when that is readable, and says how many newtons it stands for", () => {
  assert.deepEqual(scaleBar(0.25, "N", 500), { metres: 0.1, px: 50, text: "0.1 m = 0.400 N" });
  const small = scaleBar(0.25, "N", 100);
  assert.equal(small.metres, 0.5);
  assert.equal(small.text, "0.5 m = 2.00 N");
  const big = scaleBar(0.01, "N", 5000);
  assert.ok(big.px <= 150 && big.metres < 0.1, JSON.stringify(big));
  assert.equal(formatValue(1234.5), "1.23e3");
  assert.equal(formatValue(-0.0571), "-0.0571");
  assert.equal(formatValue(0), "0");
  assert.equal(timeLabel(13), "13");
  assert.equal(timeLabel(12.5), "12.5");
});

test("the readout gives the frame's time, poses and grasp forces with units", () => {
  const text = readoutText(SPEC, 1);
  assert.match(text, /^t = 0\.50 s\./);
  assert.match(text, /Beam: centre \(0\.000, 0\.100\) m, axis 0 rad \(0\.0°\)\./);
  assert.match(text, /Leader: axle midpoint \(-0\.300, -0\.500\) m, heading 1\.57 rad \(90\.0°\)\./);
  assert.match(text, /Beam on the leader's wrist: force 5\.00 N, moment 0\.500 N m\./);
  assert.match(readoutText(SPEC, 2), /force 1\.00 N, moment -0\.250 N m/);
});

// --- the team wing (lab issue 13) ---

const cross = (o, a, b) => (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
const distance = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1]);

test("an edge is a curve from the sender to the receiver, and the edge back bends to the other side", () => {
  const a = [100, 200], b = [300, 120];
  const there = edgeCurve(a, b), back = edgeCurve(b, a);
  // cut 7 px short of both nodes, the tip at the receiver's end
  assert.ok(Math.abs(distance(there.start, a) - 7) < 0.5 && Math.abs(distance(there.end, b) - 7) < 0.5,
    JSON.stringify(there));
  assert.ok(distance(back.end, a) < distance(back.end, b), "the edge back ends at its own receiver");
  // the two bend to opposite sides of the line between the nodes, their middles apart by twice the bend
  assert.ok(Math.sign(cross(a, b, there.mid)) === -Math.sign(cross(a, b, back.mid)), "opposite sides");
  const chord = distance(a, b), bend = Math.min(30, Math.max(8, 0.16 * chord));
  assert.ok(Math.abs(distance(there.mid, back.mid) - 2 * bend) < 1e-9, `${distance(there.mid, back.mid)} vs ${2 * bend}`);
  // each label beyond its own curve, on its side
  assert.ok(Math.sign(cross(a, b, there.label)) === Math.sign(cross(a, b, there.mid)));
  assert.ok(Math.abs(cross(a, b, there.label)) / chord > Math.abs(cross(a, b, there.mid)) / chord + 8);
  // the curve's points stay between the nodes (along the line joining them) and within the bend off it
  for (const p of [there.start, there.control, there.end]) {
    const along = ((p[0] - a[0]) * (b[0] - a[0]) + (p[1] - a[1]) * (b[1] - a[1])) / chord;
    assert.ok(along > 0 && along < chord, `${along}`);
  }
  // nodes closer than the two cuts and a head: no edge
  assert.equal(edgeCurve([0, 0], [15, 0]), null);
  assert.equal(edgeCurve([0, 0], [0, 0]), null);
});

const TEAM = {
  ...SPEC,
  beam: { ...SPEC.beam, name: "plate" },
  robots: ["robot 1", "robot 2", "robot 3"].map((name, i) => ({ ...SPEC.robots[0], name, color: ["#1f6fb4", "#c8641a", "#009e73"][i] })),
  arrows: [0, 1, 2].flatMap((i) => [
    { ...SPEC.arrows[0], name: `robot ${i + 1}`, color: ["#1f6fb4", "#c8641a", "#009e73"][i], moment: null, dash: null,
      group: "moving part", vector: SPEC.arrows[0].vector.map(([x, y]) => [x * (i + 1), y * (i + 1)]) },
    { ...SPEC.arrows[0], name: `robot ${i + 1}`, color: ["#1f6fb4", "#c8641a", "#009e73"][i], moment: null, dash: [6, 4],
      group: "internal part", vector: [[0, 2], [0, 2], [0, 2], [0, 2]] },
  ]).concat([{ ...SPEC.arrows[0], name: "payload's net force", color: "#000", dash: null, group: null }]),
  graph: {
    edges: [[0, 1], [1, 2], [2, 0], [1, 0]].map(([from, to]) => ({ from, to, weight: 1, delay: 0.2 })),
    anchor: "look_ahead",
    points: [0, 1, 2, 3].map((k) => [[-2, 0.1 * k], [0, 7], [1, 0]]),
  },
};

test("the legend has one line per group of arrows (2 for 6 split arrows) and one for each arrow of its own", () => {
  const lines = arrowLegend(TEAM.arrows);
  assert.deepEqual(lines.map((l) => l.label), ["moving part (solid)", "internal part (dashed)", "payload's net force"]);
  assert.deepEqual(lines.map((l) => l.arrows.length), [3, 3, 1]);
  assert.deepEqual(lines[1].dash, [6, 4]);
  assert.deepEqual(lines[0].colors, ["#1f6fb4", "#c8641a", "#009e73"]);
  assert.equal(lines[2].moment, true);
  // the pair's arrows, without groups: one line each, by name (as before)
  assert.deepEqual(arrowLegend(SPEC.arrows).map((l) => l.label), ["beam on the leader's wrist"]);
});

test("the readout says each group's forces in one sentence, and names the payload", () => {
  const text = readoutText(TEAM, 1);
  assert.match(text, /Plate: centre \(0\.000, 0\.100\) m/);
  assert.match(text, /Moving part \(solid\): robot 1 5\.00 N; robot 2 10\.0 N; robot 3 15\.0 N\./);
  assert.match(text, /Internal part \(dashed\): robot 1 2\.00 N; robot 2 2\.00 N; robot 3 2\.00 N\./);
  assert.match(text, /Payload's net force: force 5\.00 N, moment 0\.500 N m\.$/);
  assert.equal((text.match(/robot \d \d/g) || []).length, 6, "each split arrow once");
});

test("the graph in words: each edge from sender to receiver with its delay", () => {
  assert.equal(delayLabel(0.2), "0.2 s");
  assert.equal(delayLabel(0), "0 s");
  assert.equal(delayLabel(0.125), "0.125 s");
  assert.equal(graphText(TEAM), "communication links (sender → receiver: delay): robot 1 → robot 2: 0.2 s; " +
    "robot 2 → robot 3: 0.2 s; robot 3 → robot 1: 0.2 s; robot 2 → robot 1: 0.2 s; nodes at the look-ahead points");
  const weighted = { ...TEAM, graph: { ...TEAM.graph, anchor: null, edges: [{ from: 2, to: 1, weight: 0.5, delay: 0.05 }] } };
  assert.equal(graphText(weighted), "communication links (sender → receiver: delay, weight): robot 3 → robot 2: 0.05 s, weight 0.500");
  assert.equal(graphText({ ...TEAM, graph: { ...TEAM.graph, edges: [] } }), "no communication links");
  assert.equal(graphText(SPEC), "");
  // the nodes are inside the fitted box
  const box = specBounds(TEAM);
  assert.ok(box[3] >= 7 && box[0] <= -2, `${box}`);
});

function luminance(hex) {
  const c = [1, 3, 5].map((i) => parseInt(hex.slice(i, i + 2), 16) / 255)
    .map((v) => (v <= 0.04045 ? v / 12.92 : ((v + 0.055) / 1.055) ** 2.4));
  return 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
}

test("the graph's lines and labels stand out on the white canvas (WCAG 2.1: 3:1 for graphics, 4.5:1 for text)", () => {
  const contrast = (hex) => 1.05 / (luminance(hex) + 0.05);
  // measured: the edges 6.4:1, the labels (the page's ink) 14.7:1
  assert.ok(contrast(GRAPH_COLOR) >= 3, `${contrast(GRAPH_COLOR)}`);
  assert.ok(contrast(GRAPH_LABEL_COLOR) >= 4.5, `${contrast(GRAPH_LABEL_COLOR)}`);
});

// a payload that moves back 0.4 m along x (past the drawn rest length) and 0.1 m up; the y axis's damping negative
const PRESSED = {
  ...SPEC, beam: { length: 0.6, width: 0.8, pose: [[1, 2, 0], [0.8, 2.05, 0], [0.6, 2.1, 0], [1.2, 2, 0]] },
  environment: { origin: [1, 2], stiffness: [50, 10], damping: [50, -30], offset: [0, 2.5], label: "environment",
    force: [[0, 2.5], [-20, 4], [-30, 6], [10, 2.5]], scale: 0.01 },
};

test("each axis of the environment runs from a wall behind the rest point, beside the payload, to its centre's position", () => {
  const half = 0.5; // the 0.6 x 0.8 m payload's half-diagonal
  const [x, y] = environmentLayout(PRESSED);
  // the x axis above the rest point, the y axis to its left, ENVIRONMENT_SIDE half-diagonals away
  assert.deepEqual(x.rest, [1, 2 + ENVIRONMENT_SIDE * half]);
  assert.deepEqual(y.rest, [1 - ENVIRONMENT_SIDE * half, 2]);
  // the wall: ENVIRONMENT_REST half-diagonals behind, or further when the payload moves back past that (x: 0.4 m)
  assert.ok(Math.abs(x.restLength - (0.4 + 0.35 * ENVIRONMENT_REST * half)) < 1e-12, `${x.restLength}`);
  assert.equal(y.restLength, ENVIRONMENT_REST * half);
  assert.deepEqual(x.wall, [1 - x.restLength, x.rest[1]]);
  assert.deepEqual(y.wall, [y.rest[0], 2 - y.restLength]);
  // the moving end: the payload centre's position along the axis, on the axis's line
  assert.deepEqual(environmentEnd(x, PRESSED, 0), x.rest, "at rest the end is at the rest point");
  assert.ok(Math.abs(environmentEnd(x, PRESSED, 2)[0] - 0.6) < 1e-12 && environmentEnd(x, PRESSED, 2)[1] === x.rest[1]);
  assert.ok(Math.abs(environmentEnd(y, PRESSED, 2)[1] - 2.1) < 1e-12 && environmentEnd(y, PRESSED, 2)[0] === y.rest[0]);
  // the view frames the walls and the ends' travel
  const box = specBounds(PRESSED);
  assert.ok(box[0] <= x.wall[0] && box[1] <= y.wall[1] && box[3] >= x.rest[1], `${box}`);
  assert.deepEqual(environmentLayout(SPEC), [], "no environment, nothing drawn");
});

test("the environment's labels give K and B per axis, an active damper says so, and the readout gives its force", () => {
  assert.equal(numberLabel(-30), "−30");
  assert.equal(numberLabel(0.125), "0.125");
  assert.equal(numberLabel(49.99999), "50");
  assert.equal(environmentAxisText(PRESSED.environment, 0), "x: K 50 N/m, B 50 N s/m");
  assert.equal(environmentAxisText(PRESSED.environment, 1), "y: K 10 N/m, B −30 N s/m, C 2.5 N, active (B < 0)");
  assert.equal(environmentText(PRESSED), "environment: a spring and a damper per axis, at rest with the beam centre at " +
    "(1, 2) m; x: K 50 N/m, B 50 N s/m; y: K 10 N/m, B −30 N s/m, C 2.5 N, active (B < 0)");
  assert.equal(environmentText(SPEC), "");
  // the force on the payload is -F_e
  assert.match(readoutText(PRESSED, 1), /Environment's force on the beam \(−F_e\): 20\.4 N \(x 20, y −4 N\)\./);
  assert.doesNotMatch(readoutText(SPEC, 1), /Environment/);
});

test("the environment's lines and the warning colour stand out on the white canvas", () => {
  const contrast = (hex) => 1.05 / (luminance(hex) + 0.05);
  // measured: the environment 10.6:1, the warning colour 5.3:1 (it writes the active damper's label: text, 4.5:1)
  assert.ok(contrast(ENVIRONMENT_COLOR) >= 3, `${contrast(ENVIRONMENT_COLOR)}`);
  assert.ok(contrast(WARNING_COLOR) >= 4.5, `${contrast(WARNING_COLOR)}`);
});
