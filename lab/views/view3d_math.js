// The 3D view's pure geometry (no DOM, no three.js): where the scene is over the whole run, where the camera
// goes to show all of it, and the text alternative of a frame.  All of it reads the payload mmlab.viz.meshcat
// exports (its set_object commands and per-frame node poses); none of it is physics: the poses come from Python.
//
// Coordinates are the lab's world frame (z up, metres) unless a name says "three": meshcat's scene root turns
// the lab's frame into three.js's y-up world, (x, y, z) -> (x, z, -y).

export const FIT_FILL = 0.86; // the fitted scene spans this share of the half-width and half-height of the view

/** A lab-frame point [x, y, z] in three.js's y-up world. */
export function labToThree([x, y, z]) {
  return [x, z, -y];
}

/** A three.js world point in the lab's frame (z up). */
export function threeToLab([x, y, z]) {
  return [x, -z, y];
}

const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const add = (a, b, s = 1) => [a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]];
const unit = (a) => {
  const n = Math.hypot(a[0], a[1], a[2]);
  if (!(n > 0)) throw new Error(`a direction of zero length: [${a}]`);
  return [a[0] / n, a[1] / n, a[2] / n];
};

/** A point `p` of a node's frame in its parent's frame, the node at pose `row` = [x, y, z, qw, qx, qy, qz]. */
export function applyPose(row, p) {
  const [x, y, z, w, qx, qy, qz] = row;
  // v + 2 w (q x v) + 2 q x (q x v), q = (qx, qy, qz)
  const q = [qx, qy, qz];
  const c = cross(q, p);
  const cc = cross(q, c);
  return [x + p[0] + 2 * (w * c[0] + cc[0]), y + p[1] + 2 * (w * c[1] + cc[1]), z + p[2] + 2 * (w * c[2] + cc[2])];
}

/** The heading [rad] of a node at pose `row` (its x axis turned about z), in (-pi, pi]. */
export function yawOf(row) {
  const [, , , w, qx, qy, qz] = row;
  return Math.atan2(2 * (w * qz + qx * qy), 1 - 2 * (qy * qy + qz * qz));
}

/** A column-major 4x4 `matrix` applied to the point p. */
function transformPoint(matrix, p) {
  return [0, 1, 2].map((r) => matrix[r] * p[0] + matrix[4 + r] * p[1] + matrix[8 + r] * p[2] + matrix[12 + r]);
}

/**
 * The points that bound one set_object command's object in its parent node's frame: a box's 8 corners, the 8
 * corners of the cube around a sphere (an ellipsoid's too, through its matrix), a line's points.
 */
export function objectPoints(command) {
  const json = command.object;
  const geometry = json.geometries[0];
  const object = json.object;
  const matrix = object.matrix || [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1];
  let half;
  if (geometry.type === "BoxGeometry") half = [geometry.width / 2, geometry.height / 2, geometry.depth / 2];
  else if (geometry.type === "SphereGeometry") half = [geometry.radius, geometry.radius, geometry.radius];
  else if (geometry.type === "BufferGeometry") {
    const flat = geometry.data.attributes.position.array;
    const points = [];
    for (let i = 0; i + 2 < flat.length; i += 3) points.push(transformPoint(matrix, [flat[i], flat[i + 1], flat[i + 2]]));
    return points;
  } else throw new Error(`${command.path}: cannot bound a ${geometry.type}`);
  const corners = [];
  for (const sx of [-1, 1]) for (const sy of [-1, 1]) for (const sz of [-1, 1]) {
    corners.push(transformPoint(matrix, [sx * half[0], sy * half[1], sz * half[2]]));
  }
  return corners;
}

function boxOf(points) {
  const min = [Infinity, Infinity, Infinity], max = [-Infinity, -Infinity, -Infinity];
  for (const p of points) {
    for (let i = 0; i < 3; i++) {
      if (p[i] < min[i]) min[i] = p[i];
      if (p[i] > max[i]) max[i] = p[i];
    }
  }
  return { min, max };
}

/** The 8 corners of an axis-aligned box {min, max}. */
export function boxCorners({ min, max }) {
  const corners = [];
  for (const x of [min[0], max[0]]) for (const y of [min[1], max[1]]) for (const z of [min[2], max[2]]) corners.push([x, y, z]);
  return corners;
}

/**
 * The axis-aligned box {min, max} [m] that holds the whole scene over the whole run: every object of a moving
 * node (its box in the node's frame, carried through every frame's pose) and every static object (the reference
 * path, markers).  `meshcat` is the payload's meshcat entry ({setup, frames: {paths}}).
 */
export function sceneBounds(meshcat) {
  const local = new Map(); // moving node -> the points of its objects in its frame
  const points = [];
  for (const command of meshcat.setup) {
    if (command.type !== "set_object") continue;
    const parent = command.path.slice(0, command.path.lastIndexOf("/"));
    const own = objectPoints(command);
    if (meshcat.frames.paths[parent]) local.set(parent, (local.get(parent) || []).concat(own));
    else points.push(...own);
  }
  for (const [node, own] of local) {
    // each object's own corners through every pose (a node with many points: the corners of their box)
    const corners = own.length > 64 ? boxCorners(boxOf(own)) : own;
    for (const row of meshcat.frames.paths[node]) for (const c of corners) points.push(applyPose(row, c));
  }
  // nodes with frames but no objects of their own still mark where something is
  for (const [node, rows] of Object.entries(meshcat.frames.paths)) {
    if (!local.has(node)) for (const row of rows) points.push(row.slice(0, 3));
  }
  if (!points.length) throw new Error("the 3D scene has no objects and no moving nodes to frame");
  return boxOf(points);
}

/**
 * The camera {target, position} [m] that shows every corner of `bounds` from `direction` (a vector from the
 * target towards the camera), for a perspective camera of vertical field of view `fovDeg` and view `aspect`
 * (width / height), the corners spanning at most `fill` of the view's half-width and half-height.  The target
 * is moved so the scene's projection is centred.  Screen up is the lab's z, or +y when looking straight down.
 */
export function fitCamera({ bounds, direction, fovDeg, aspect, fill = FIT_FILL }) {
  const forward = unit(direction).map((v) => -v);
  const upHint = Math.abs(forward[2]) > 0.999 ? [0, 1, 0] : [0, 0, 1];
  const right = unit(cross(forward, upHint));
  const up = cross(right, forward);
  const tanV = Math.tan((fovDeg * Math.PI) / 360) * fill;
  const tanH = tanV * aspect;
  const corners = boxCorners(bounds);
  // In the camera's axes (a along right, b along up, c along forward) a corner is in view when
  // |a - a_eye| <= tanH (c - c_eye) and |b - b_eye| <= tanV (c - c_eye): for each screen axis, an interval of eye
  // positions that shrinks as the eye comes nearer.  The nearest eye is where the tighter axis's interval closes
  // (the scene then touches the fill line on that axis); along each axis the eye is then placed to centre the
  // scene's projection.
  const coords = corners.map((p) => [dot(p, right), dot(p, up), dot(p, forward)]);
  const span = (axis, tan) => {
    const low = Math.max(...coords.map((q) => q[axis] - tan * q[2])); // the eye's coordinate, at c_eye = 0
    const high = Math.min(...coords.map((q) => q[axis] + tan * q[2]));
    return { low, high, nearest: (high - low) / (2 * tan) };
  };
  const across = span(0, tanH), upward = span(1, tanV);
  const size = Math.hypot(bounds.max[0] - bounds.min[0], bounds.max[1] - bounds.min[1], bounds.max[2] - bounds.min[2]);
  const nearestC = Math.min(...coords.map((q) => q[2])) - 0.02 * Math.max(size, 0.1); // never inside the scene
  const eyeC = Math.min(across.nearest, upward.nearest, nearestC);
  // centre each axis: the eye where the highest and the lowest projected corner are as far from the middle
  // (a bisection: their sum falls as the eye moves along the axis)
  const centred = (axis, tan, { low, high }) => {
    let from = low + tan * eyeC, to = high - tan * eyeC;
    const sum = (e) => {
      const u = coords.map((q) => (q[axis] - e) / (q[2] - eyeC));
      return Math.max(...u) + Math.min(...u);
    };
    for (let k = 0; k < 60 && to - from > 1e-12 * (1 + Math.abs(to)); k++) {
      const mid = 0.5 * (from + to);
      if (sum(mid) > 0) from = mid; else to = mid;
    }
    return 0.5 * (from + to);
  };
  const eyeA = centred(0, tanH, across), eyeB = centred(1, tanV, upward);
  const position = [0, 1, 2].map((i) => eyeA * right[i] + eyeB * up[i] + eyeC * forward[i]);
  // the orbit target: on the line of sight, at the depth of the scene's centre
  const centre = bounds.min.map((v, i) => 0.5 * (v + bounds.max[i]));
  const distance = Math.max(dot(centre, forward) - eyeC, 0.01);
  return { target: add(position, forward, distance), position, distance };
}

/** The fixed directions of the view menu: the scene's own camera, straight down (north up), from the -y side. */
export const TOP_DIRECTION = [0, -1e-4, 1];
export const SIDE_DIRECTION = [0, -1, 0];

/** A number with `decimals` decimals, never "-0.00". */
function fixed(value, decimals) {
  const text = value.toFixed(decimals);
  return /^-0\.?0*$/.test(text) ? text.slice(1) : text;
}

function capitalise(text) {
  return text ? text[0].toUpperCase() + text.slice(1) : text;
}

function headingText(rad) {
  return `heading ${fixed((rad * 180) / Math.PI, 0)}°`;
}

/**
 * The text alternative of frame `k` of the payload's meshcat entry: the time (or the motion's parameter), each
 * robot's base x, y [m] and heading, its hand (end effector) x, y, z [m] where it has an arm, the reference
 * robot's position where there is one, a carried payload's centre and heading.  Nodes come from `describe`
 * (mmlab.viz.meshcat.describe_nodes).
 */
export function describeFrame(meshcat, k) {
  const { frames, describe } = meshcat;
  const at = (path) => frames.paths[path][Math.max(0, Math.min(k, frames.paths[path].length - 1))];
  const parts = [`${frames.label || "t"} = ${fixed(frames.t[Math.max(0, Math.min(k, frames.t.length - 1))], 2)} ${frames.unit || "s"}.`];
  if (describe.payload) {
    const p = at(describe.payload);
    parts.push(`Payload: centre (${fixed(p[0], 2)}, ${fixed(p[1], 2)}) m, ${headingText(yawOf(p))}.`);
  }
  for (const robot of describe.robots) {
    const b = at(robot.base);
    let text = `${robot.name ? `${capitalise(robot.name)}'s base` : "Base"}: (${fixed(b[0], 2)}, ${fixed(b[1], 2)}) m, ${headingText(yawOf(b))}`;
    if (robot.hand) {
      const h = applyPose(at(robot.hand.node), robot.hand.offset);
      text += `; hand at (${fixed(h[0], 2)}, ${fixed(h[1], 2)}, ${fixed(h[2], 2)}) m`;
    }
    parts.push(`${text}.`);
  }
  if (describe.reference) {
    const r = at(describe.reference);
    parts.push(`Reference robot: (${fixed(r[0], 2)}, ${fixed(r[1], 2)}) m, ${headingText(yawOf(r))}.`);
  }
  return parts.join(" ");
}
