// Unit tests of the top-down view's pure helpers (lab/views/topdown_view.js), which need no DOM: the
// frame a playback time selects, the grid step and its labels, fitting the run into the canvas, the arrow
// scale bar, and the text readout.

import assert from "node:assert/strict";
import { test } from "node:test";

import {
  fitTransform, formatValue, frameAt, gridStep, metreLabel, readoutText, scaleBar, specBounds, timeLabel,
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
