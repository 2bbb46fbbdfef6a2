// The 3D view: meshcat's three.js viewer (main.min.js, global MeshCat) fed with
// the commands and frames that mmlab.viz.meshcat exports.  It shows a frame by
// turning each node's [x, y, z, qw, qx, qy, qz] row into the 4x4 matrix of a
// set_transform command; the poses themselves come from Python.

/* global MeshCat */

/** Column-major 4x4 matrix of a translation and unit quaternion [w, x, y, z]. */
export function poseMatrix(row) {
  const [x, y, z, w, qx, qy, qz] = row;
  return [
    1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy + w * qz), 2 * (qx * qz - w * qy), 0,
    2 * (qx * qy - w * qz), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz + w * qx), 0,
    2 * (qx * qz + w * qy), 2 * (qy * qz - w * qx), 1 - 2 * (qx * qx + qy * qy), 0,
    x, y, z, 1,
  ];
}

export class MeshcatView {
  constructor(container, { aspect = 0.62 } = {}) {
    if (typeof MeshCat === "undefined") throw new Error("the meshcat viewer script (main.min.js) did not load");
    this.container = container;
    this.aspect = aspect;
    this.pane = document.createElement("div");
    this.pane.className = "meshcat-pane";
    container.appendChild(this.pane);
    this.viewer = new MeshCat.Viewer(this.pane);
    // meshcat sizes itself to the window height by default; size it to its pane instead.
    const setSize = this.viewer.set_3d_pane_size.bind(this.viewer);
    this.viewer.set_3d_pane_size = (w, h) => {
      const width = w === undefined ? this.pane.clientWidth : w;
      setSize(width, h === undefined ? Math.round(width * this.aspect) : h);
    };
    this.viewer.gui.close();
    this.frames = null;
    new ResizeObserver(() => {
      if (this.pane.clientWidth > 0) this.viewer.set_3d_pane_size();
    }).observe(this.pane);
  }

  /** Show a payload's scene; `aimCamera` also applies its camera (first load, or "reset view"). */
  show(meshcat, { aimCamera = false } = {}) {
    for (const command of meshcat.setup) this.viewer.handle_command(command);
    if (aimCamera) this.aimCamera(meshcat);
    this.frames = meshcat.frames;
    this.lastCamera = meshcat.camera;
  }

  aimCamera(meshcat = { camera: this.lastCamera }) {
    for (const command of meshcat.camera || []) this.viewer.handle_command(command);
  }

  get frameCount() {
    return this.frames ? this.frames.t.length : 0;
  }

  setFrame(index) {
    if (!this.frames) return;
    const k = Math.max(0, Math.min(index, this.frameCount - 1));
    for (const [path, rows] of Object.entries(this.frames.paths)) {
      this.viewer.handle_command({ type: "set_transform", path, matrix: new Float32Array(poseMatrix(rows[k])) });
    }
  }
}
