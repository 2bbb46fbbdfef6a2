// Unit tests of the 3D view's pure geometry (lab/views/view3d_math.js): the scene's bounds over a whole run,
// the camera that fits them, and the frame's text alternative.  Each is checked against an independent
// computation written here (the corners of known boxes, a pinhole projection of its own).

import assert from "node:assert/strict";
import { test } from "node:test";

import { poseMatrix } from "../../lab/views/meshcat_view.js";
import { fileNamePart } from "../../lab/views/view_menu.js";
import {
  applyPose, boxCorners, describeFrame, FIT_FILL, fitCamera, labToThree, sceneBounds, SIDE_DIRECTION, threeToLab,
  TOP_DIRECTION, yawOf,
} from "../../lab/views/view3d_math.js";

const yaw = (x, y, z, theta) => [x, y, z, Math.cos(theta / 2), 0, 0, Math.sin(theta / 2)];

function box(path, [w, h, d], origin) {
  const matrix = [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, ...origin, 1];
  return { type: "set_object", path, object: { geometries: [{ type: "BoxGeometry", width: w, height: h, depth: d }],
    object: { type: "Mesh", matrix } } };
}

function line(path, points) {
  return { type: "set_object", path, object: { geometries: [{ type: "BufferGeometry",
    data: { attributes: { position: { array: points.flat() } } } }], object: { type: "Line" } } };
}

// a 2 x 1 x 0.5 m body on a moving base, seen at the origin and then at (3, 4) turned by 90 degrees, and a static
// reference line out to x = -2; a stretched sphere (an ellipsoid: semi-axes 0.5, 0.2, 0.1 m) at (0, 0, 2)
const scene = {
  setup: [
    box("/meshcat/base/body", [2, 1, 0.5], [0, 0, 0.25]),
    line("/meshcat/reference/path", [[-2, 0, 0.003], [0, 1, 0.003]]),
    { type: "set_object", path: "/meshcat/ellipsoid", object: { geometries: [{ type: "SphereGeometry", radius: 1 }],
      object: { type: "Mesh", matrix: [0.5, 0, 0, 0, 0, 0.2, 0, 0, 0, 0, 0.1, 0, 0, 0, 2, 1] } } },
  ],
  frames: { t: [0, 0.5], label: "t", unit: "s", paths: { "/meshcat/base": [yaw(0, 0, 0, 0), yaw(3, 4, 0, Math.PI / 2)] } },
  view: { target: [0, 0, 0], position: [-0.45, -0.75, 0.75] },
  describe: { robots: [{ name: "", base: "/meshcat/base", hand: { node: "/meshcat/base", offset: [1, 0, 0.5] } }],
    reference: null, payload: null, follow: "/meshcat/base" },
};

function close(actual, expected, tolerance, what) {
  actual.forEach((v, i) => assert.ok(Math.abs(v - expected[i]) <= tolerance, `${what}: ${JSON.stringify(actual)} vs ${JSON.stringify(expected)}`));
}

test("sceneBounds holds a moving body at every frame's pose, static lines and an ellipsoid's matrix", () => {
  const { min, max } = sceneBounds(scene);
  // frame 0: x in [-1, 1], y in [-0.5, 0.5]; frame 1 (turned 90 deg at (3, 4)): x in [2.5, 3.5], y in [3, 5];
  // the line reaches x = -2, the ellipsoid z = 2.1 (and x +-0.5, y +-0.2 around the origin)
  close(min, [-2, -0.5, 0], 1e-9, "min");
  close(max, [3.5, 5, 2.1], 1e-9, "max");
});

test("applyPose is the pose's rigid transform (poseMatrix), and yawOf its heading", () => {
  const row = [0.3, -1.2, 0.4, ...[0.9, 0.1, -0.3, 0.2].map((v, _, q) => v / Math.hypot(...q))];
  const m = poseMatrix(row);
  const p = [0.7, -0.2, 1.5];
  const expected = [0, 1, 2].map((r) => m[r] * p[0] + m[4 + r] * p[1] + m[8 + r] * p[2] + m[12 + r]);
  close(applyPose(row, p), expected, 1e-12, "applyPose");
  assert.ok(Math.abs(yawOf(yaw(0, 0, 0, 2.5)) - 2.5) < 1e-12);
  assert.ok(Math.abs(yawOf(yaw(0, 0, 0, -3)) + 3) < 1e-12);
  close(threeToLab(labToThree([1, 2, 3])), [1, 2, 3], 0, "lab -> three -> lab");
  assert.deepEqual(labToThree([1, 2, 3]), [1, 3, -2]); // meshcat's scene root: z up becomes three.js's y up
});

/** The normalised screen coordinates (-1..1) of `p` for a pinhole camera at `eye` looking at `target`. */
function project(p, { target, position }, fovDeg, aspect, upHint) {
  const sub = (a, b) => a.map((v, i) => v - b[i]);
  const norm = (a) => a.map((v) => v / Math.hypot(...a));
  const crossP = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
  const dotP = (a, b) => a.reduce((s, v, i) => s + v * b[i], 0);
  const f = norm(sub(target, position));
  const r = norm(crossP(f, upHint));
  const u = crossP(r, f);
  const q = sub(p, position);
  const depth = dotP(q, f);
  const tv = Math.tan((fovDeg * Math.PI) / 360);
  return [dotP(q, r) / (depth * tv * aspect), dotP(q, u) / (depth * tv), depth];
}

for (const [label, direction, upHint] of [["the scene's own angle", [-0.45, -0.75, 0.75], [0, 0, 1]],
  ["the side", SIDE_DIRECTION, [0, 0, 1]], ["above", TOP_DIRECTION, [0, 0, 1]]]) {
  test(`fitCamera from ${label}: every corner inside the view, the widest at the fill line, the projection centred`, () => {
    const bounds = sceneBounds(scene);
    const fovDeg = 75, aspect = 1 / 0.62;
    const camera = fitCamera({ bounds, direction, fovDeg, aspect });
    const offset = camera.position.map((v, i) => v - camera.target[i]);
    const n = Math.hypot(...offset), m = Math.hypot(...direction);
    close(offset.map((v) => v / n), direction.map((v) => v / m), 1e-9, "seen along the direction asked for");
    const screen = boxCorners(bounds).map((c) => project(c, camera, fovDeg, aspect, upHint));
    assert.ok(screen.every(([, , depth]) => depth > 0), "every corner in front of the camera");
    const us = screen.map((s) => s[0]), vs = screen.map((s) => s[1]);
    const reach = Math.max(...us.map(Math.abs), ...vs.map(Math.abs));
    // inside the fill line, and touching it (a fit, not just "visible"): the widest corner at FIT_FILL within 1 %
    assert.ok(reach <= FIT_FILL + 1e-6, `corners reach ${reach}`);
    assert.ok(reach >= 0.99 * FIT_FILL, `corners reach only ${reach} of the view (fill ${FIT_FILL})`);
    // centred: the projected box's middle within 2 % of the view's half-size of the centre
    assert.ok(Math.abs(Math.max(...us) + Math.min(...us)) / 2 < 0.02, `u from ${Math.min(...us)} to ${Math.max(...us)}`);
    assert.ok(Math.abs(Math.max(...vs) + Math.min(...vs)) / 2 < 0.02, `v from ${Math.min(...vs)} to ${Math.max(...vs)}`);
  });
}

test("the top view looks straight down with north up", () => {
  const camera = fitCamera({ bounds: sceneBounds(scene), direction: TOP_DIRECTION, fovDeg: 75, aspect: 1.6 });
  const down = camera.target.map((v, i) => v - camera.position[i]);
  assert.ok(down[2] / Math.hypot(...down) < -0.9999, `looks along ${down}`);
  // a point north (+y) of the target is in the upper half of the view
  const north = project([camera.target[0], camera.target[1] + 1, camera.target[2]], camera, 75, 1.6, [0, 1, 0]);
  assert.ok(north[1] > 0.01, `north at v = ${north[1]}`);
});

test("describeFrame names the time, the base's x, y and heading and the hand's position at that frame", () => {
  assert.equal(describeFrame(scene, 0), "t = 0.00 s. Base: (0.00, 0.00) m, heading 0°; hand at (1.00, 0.00, 0.50) m.");
  // frame 1: the base at (3, 4) turned 90 deg, so the hand 1 m ahead of it is at (3, 5)
  assert.equal(describeFrame(scene, 1), "t = 0.50 s. Base: (3.00, 4.00) m, heading 90°; hand at (3.00, 5.00, 0.50) m.");
  const team = { ...scene, describe: { robots: [{ name: "robot 0", base: "/meshcat/base", hand: null }],
    reference: "/meshcat/base", payload: "/meshcat/base", follow: "/meshcat/base" } };
  assert.equal(describeFrame(team, 1), "t = 0.50 s. Payload: centre (3.00, 4.00) m, heading 90°. " +
    "Robot 0's base: (3.00, 4.00) m, heading 90°. Reference robot: (3.00, 4.00) m, heading 90°.");
});

test("a saved PNG's file name is made of letters, digits and dashes", () => {
  assert.equal(fileNamePart("mm-control-case2-3d"), "mm-control-case2-3d");
  assert.equal(fileNamePart("Case II: tracking (S8-4)"), "case-ii-tracking-s8-4");
});
