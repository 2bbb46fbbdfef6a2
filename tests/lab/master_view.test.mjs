// Unit tests of the master arm view's pure helpers (lab/views/master_view.js), which need no DOM: the readout of a
// frame, which frames the hand's trail holds, what the view frames, and its colours against the canvas.

import assert from "node:assert/strict";
import { test } from "node:test";

import {
  FELT_COLOR, HUMAN_COLOR, LINK_COLOR, masterBounds, masterReadout, mountDirection, TARGET_COLOR, trailStart,
} from "../../lab/views/master_view.js";

const SPEC = {
  type: "master_arm", title: "m", caption: "c", t: [0, 0.5, 1, 1.5, 2], lengths: [0.1, 0.1], workspace_radius: 0.2,
  q: [[0, 0], [0, 1.5708], [0.5, 1], [1, 0.5], [1.5, 0]],
  points: [0, 1, 2, 3, 4].map((k) => [[0, 0], [0.1, 0], [0.2 - 0.02 * k, 0.03 * k]]),
  target: [[0.2, 0], [0.19, 0.03], [0.16, 0.06], [0.14, 0.09], [0.12, 0.12]],
  error: [0, 0.01, 1.2e-5, 0.02, 0.0001],
  human_force: [[0, 0], [0.5, 1], [0, -1], [3, 4], [0, 0]], feedback_force: [[0, 0], [-0.1, 0], [0, 0.2], [0, 0], [0, 0]],
  force_scale: 0.08, trail: 1,
};

test("the readout gives the time, the hand and its target, |e_m| and both forces with units", () => {
  assert.equal(masterReadout(SPEC, 2), "t = 1.00 s. Hand x_m (0.1600, 0.0600) m, target x_md (0.1600, 0.0600) m, " +
    "tracking error |e_m| = 1.20e-5 m. Operator's force F_h: 1.00 N (x 0, y −1). Felt force k_f F_fb: 0.200 N (x 0, y 0.2).");
  assert.match(masterReadout(SPEC, 3), /F_h: 5\.00 N \(x 3, y 4\)/);
});

test("the hand's trail holds the frames of the last `trail` seconds", () => {
  assert.deepEqual([0, 1, 2, 3, 4].map((k) => trailStart(SPEC, k)), [0, 0, 0, 1, 2]);
  assert.deepEqual([0, 1, 2, 3, 4].map((k) => trailStart({ ...SPEC, trail: 0.4 }, k)), [0, 1, 2, 3, 4]);
});

test("the view frames the workspace circle and every arrow's tip", () => {
  assert.deepEqual(masterBounds({ ...SPEC, human_force: SPEC.human_force.map(() => [0, 0]) }), [-0.2, -0.2, 0.2, 0.2]);
  const box = masterBounds(SPEC); // frame 3: F_h (3, 4) N at the hand (0.14, 0.09) reaches (0.38, 0.41)
  assert.ok(Math.abs(box[2] - 0.38) < 1e-12 && Math.abs(box[3] - 0.41) < 1e-12, `${box}`);
});

test("the mount sits opposite the hand's mean position (screen axes), straight down when there is none", () => {
  const [x, y] = mountDirection(SPEC); // the hand is right of and above the base on average
  assert.ok(x < 0 && y > 0 && Math.abs(Math.hypot(x, y) - 1) < 1e-12, `${[x, y]}`);
  const hanging = { ...SPEC, points: SPEC.points.map((f) => [f[0], f[1], [0, -0.15]]) };
  const [hx, hy] = mountDirection(hanging);
  assert.ok(Math.abs(hx) < 1e-12 && hy === -1, `an arm hanging below its base: the mount above it (screen y up): ${[hx, hy]}`);
  const still = { ...SPEC, points: SPEC.points.map((f) => [f[0], f[1], [0, 0]]) };
  assert.deepEqual(mountDirection(still), [0, 1]);
});

function luminance(hex) {
  const c = [1, 3, 5].map((i) => parseInt(hex.slice(i, i + 2), 16) / 255)
    .map((v) => (v <= 0.04045 ? v / 12.92 : ((v + 0.055) / 1.055) ** 2.4));
  return 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
}

test("the arm, the target and the forces stand out on the white canvas (WCAG 2.1: 3:1 for graphics)", () => {
  // measured: the links 8.1:1, the operator's force 7.6:1, the felt force 4.7:1, the target 4.4:1
  for (const color of [LINK_COLOR, HUMAN_COLOR, FELT_COLOR, TARGET_COLOR]) {
    const contrast = 1.05 / (luminance(color) + 0.05);
    assert.ok(contrast >= 3, `${color}: ${contrast}`);
  }
});
