// The 3D view: meshcat's three.js viewer (main.min.js, global MeshCat) fed with
// the commands and frames that mmlab.viz.meshcat exports.  It shows a frame by
// turning each node's [x, y, z, qw, qx, qy, qz] row into the 4x4 matrix of a
// set_transform command; the poses themselves come from Python.
//
// The page aims the camera (view3d_math.js): on load and on "Fit view" it fits the scene's bounds over the whole
// run, seen along the scene's own camera direction; "Follow the robot" moves the orbit target with the robot.
// meshcat's developer panel (dat.gui) stays out of the page: hidden, inert, out of the accessibility tree.
// A short text (the frame's time and poses) says what the view shows, for screen readers and in print.

/* global MeshCat */

import { ThrottledText } from "../dom.js";
import { applyPose, describeFrame, fitCamera, labToThree, sceneBounds, SIDE_DIRECTION, threeToLab, TOP_DIRECTION } from "./view3d_math.js";

const DESCRIPTION_INTERVAL_MS = 1000; // the text alternative changes at most once a second while playing
const PRINT_WIDTH = 900; // px: the still image of a view that is not on screen when the page prints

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

const IDENTITY = [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1];

export class MeshcatView {
  /** `name`: the view's accessible name ("3D view: ..."); `aspect`: height / width of the canvas. */
  constructor(container, { aspect = 0.62, name = "3D view" } = {}) {
    if (typeof MeshCat === "undefined") throw new Error("the meshcat viewer script (main.min.js) did not load");
    this.container = container;
    this.aspect = aspect;
    this.pane = document.createElement("div");
    this.pane.className = "meshcat-pane";
    container.appendChild(this.pane);
    this.viewer = new MeshCat.Viewer(this.pane);
    // meshcat sizes itself to the window height by default; size it to its pane instead (in full screen, to the
    // screen's height less room for the menu and the playback row)
    const setSize = this.viewer.set_3d_pane_size.bind(this.viewer);
    this.setRendererSize = setSize;
    this.viewer.set_3d_pane_size = (w, h) => {
      const width = w === undefined ? this.pane.clientWidth : w;
      const full = document.fullscreenElement && document.fullscreenElement.contains(this.pane);
      const height = full ? Math.max(200, Math.round(window.innerHeight * 0.72)) : Math.round(width * this.aspect);
      setSize(width, h === undefined ? height : h);
      this.refitIfReshaped();
    };
    this.hideDeveloperPanel();
    this.canvas = this.viewer.renderer.domElement;
    this.canvas.setAttribute("role", "img");
    this.canvas.setAttribute("aria-label", `${name}. Drag to orbit, wheel to zoom; the text under the view reads out the current frame.`);
    this.description = document.createElement("p");
    this.description.className = "view-description";
    this.description.setAttribute("aria-live", "polite");
    this.describer = new ThrottledText(this.description, DESCRIPTION_INTERVAL_MS);
    this.frames = null;
    this.index = 0;
    this.following = false;
    this.direction = null; // the direction the camera was last fitted from (lab frame, target towards camera)
    this.fitAspect = null; // the canvas's width / height that fit was for
    this.userMoved = false; // whether the student orbited, zoomed or panned since the last fit
    this.viewer.controls.addEventListener("start", () => { this.userMoved = true; });
    container.mmlabView = this; // for the console and the end-to-end tests
    new ResizeObserver(() => {
      if (this.pane.clientWidth > 0) this.viewer.set_3d_pane_size();
    }).observe(this.pane);
    document.addEventListener("fullscreenchange", () => this.viewer.set_3d_pane_size());
    // a printed page gets a still image of the frame on show (the canvas does not print)
    window.addEventListener("beforeprint", () => this.printStill());
  }

  /** meshcat's dat.gui panel (background, lights, grid, save/load): out of the Tab order and the accessibility tree. */
  hideDeveloperPanel() {
    const panel = this.viewer.gui.domElement;
    this.viewer.gui.close();
    panel.hidden = true;
    panel.setAttribute("inert", "");
    panel.setAttribute("aria-hidden", "true");
    panel.classList.add("meshcat-developer-panel");
  }

  /**
   * Show a payload's scene; `aimCamera` fits the camera to it from the scene's own angle (first load).  A new run
   * is fitted again from the angle on show (the scene's, top or side) unless the student moved the camera.
   */
  show(meshcat, { aimCamera = false } = {}) {
    for (const command of meshcat.setup) this.viewer.handle_command(command);
    this.meshcat = meshcat;
    this.frames = meshcat.frames;
    this.bounds = sceneBounds(meshcat);
    if (aimCamera || !this.direction) this.fit();
    else if (!this.userMoved && !this.following) this.fit(this.direction);
  }

  get frameCount() {
    return this.frames ? this.frames.t.length : 0;
  }

  /** Show frame `index`; `playing` throttles the text alternative. */
  setFrame(index, { playing = false } = {}) {
    if (!this.frames) return;
    const k = Math.max(0, Math.min(index, this.frameCount - 1));
    this.index = k;
    for (const [path, rows] of Object.entries(this.frames.paths)) {
      this.viewer.handle_command({ type: "set_transform", path, matrix: new Float32Array(poseMatrix(rows[k])) });
    }
    if (this.following) this.followTarget();
    this.describer.show(() => this.describe(), k, !playing);
  }

  /** The text alternative of the frame on show. */
  describe() {
    return this.meshcat ? describeFrame(this.meshcat, this.index) : "";
  }

  // --- the camera -------------------------------------------------------------------------------------------

  get camera() {
    return this.viewer.camera;
  }

  /** The camera's {target, position} [m] in the lab's frame (z up). */
  cameraPose() {
    return { target: threeToLab(this.viewer.controls.target.toArray()), position: threeToLab(this.camera.position.toArray()) };
  }

  /**
   * Put the camera at `position` looking at `target` (lab frame, m).  meshcat's camera node sits under
   * /Cameras/default/rotated, which undoes the scene root's turn to three.js's y-up world; with /Cameras/default at
   * the identity the camera's own frame is that world, the frame in which the orbit controls look at their target.
   */
  placeCamera({ target, position }) {
    this.viewer.handle_command({ type: "set_transform", path: "/Cameras/default", matrix: new Float32Array(IDENTITY) });
    const distance = Math.hypot(position[0] - target[0], position[1] - target[1], position[2] - target[2]);
    this.camera.near = Math.max(0.005, distance / 500);
    this.camera.far = Math.max(100, distance * 20);
    this.camera.position.set(...labToThree(position));
    this.viewer.controls.target.set(...labToThree(target));
    this.camera.updateProjectionMatrix();
    this.viewer.controls.update();
    this.viewer.set_dirty();
  }

  /**
   * Fit the camera to the scene's bounds over the whole run, seen from `direction` (lab frame, from the target
   * towards the camera; default the scene's own camera direction), for the canvas's aspect ratio.
   */
  fit(direction) {
    if (!this.bounds) return;
    const view = this.meshcat.view;
    this.direction = direction || [0, 1, 2].map((i) => view.position[i] - view.target[i]);
    this.fitting = true; // sizing the canvas now must not start another fit
    if (this.pane.clientWidth > 0) this.viewer.set_3d_pane_size();
    this.fitting = false;
    const aspect = this.canvasAspect();
    this.placeCamera(fitCamera({ bounds: this.bounds, direction: this.direction, fovDeg: this.camera.fov, aspect }));
    this.fitAspect = aspect;
    this.userMoved = false;
    if (this.following) this.followTarget();
  }

  /** The canvas's width / height; a pane with no size yet (in a step not on show) will have the view's own. */
  canvasAspect() {
    if (!(this.pane.clientWidth > 0)) return 1 / this.aspect;
    const size = this.viewer.renderer.getSize(new MeshCat.THREE.Vector2());
    return size.x > 0 && size.y > 0 ? size.x / size.y : 1 / this.aspect;
  }

  /** A canvas of a new shape (full screen, a step shown at last) is fitted again, unless the student moved the camera. */
  refitIfReshaped() {
    if (!this.fitAspect || this.userMoved || this.following || this.fitting) return;
    const aspect = this.canvasAspect();
    if (Math.abs(aspect / this.fitAspect - 1) > 0.005) this.fit(this.direction);
  }

  topView() {
    this.fit(TOP_DIRECTION);
  }

  sideView() {
    this.fit(SIDE_DIRECTION);
  }

  /** Follow the robot (the payload of a team): the orbit target moves with it, the camera keeps its offset. */
  setFollow(on) {
    this.following = Boolean(on) && Boolean(this.meshcat && this.meshcat.describe.follow);
    if (this.following) this.followTarget();
    return this.following;
  }

  followTarget() {
    const rows = this.frames.paths[this.meshcat.describe.follow];
    const node = applyPose(rows[Math.min(this.index, rows.length - 1)], [0, 0, 0]);
    const { target, position } = this.cameraPose();
    const offset = [0, 1, 2].map((i) => position[i] - target[i]);
    this.placeCamera({ target: node, position: node.map((v, i) => v + offset[i]) });
  }

  // --- images -----------------------------------------------------------------------------------------------

  /** The frame on show as a PNG data URL (rendered now, then read from the canvas). */
  capturePNG() {
    return this.viewer.capture_image();
  }

  /**
   * An <img class="print-still"> of the frame on show, beside the canvas, for print (static/lab.css shows it
   * there).  A view in a step not on show has no size on screen: it is drawn PRINT_WIDTH px wide for the image.
   */
  printStill() {
    if (!this.frames || !this.pane.isConnected) return;
    if (!this.still) {
      this.still = document.createElement("img");
      this.still.className = "print-still";
      this.container.appendChild(this.still);
    }
    if (this.pane.clientWidth > 0) this.still.src = this.capturePNG();
    else {
      const shown = this.viewer.renderer.getSize(new MeshCat.THREE.Vector2());
      this.setRendererSize(PRINT_WIDTH, Math.round(PRINT_WIDTH * this.aspect));
      this.still.src = this.capturePNG();
      this.setRendererSize(shown.x, shown.y);
    }
    this.still.alt = `The 3D view at this frame. ${this.describe()}`;
  }
}
