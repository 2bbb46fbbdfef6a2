// The 3D view as a student meets it (issue 15, items 2 and 3): the camera frames the robot and its reference
// over the whole run on load and on "Fit view", can follow the robot and look from above; the view's own menu
// has named buttons and meshcat's developer panel is out of reach of the keyboard and the accessibility tree;
// "Save PNG" downloads the frame; a live text says what the frame shows; print gets a still image.
//
// The framing is measured with three.js itself: the bounding box of everything under /meshcat over the run's
// frames (Box3.expandByObject, not the view's own bounds code), projected through the camera on show.
// Python is never needed here: the pages show their baked runs, and the runtime's download is held back.

import assert from "node:assert/strict";
import fs from "node:fs";
import path from "node:path";
import { test } from "node:test";

import { PNG } from "pngjs";

import { newPage, SITE, siteAndBrowser } from "./helpers.mjs";

const shared = siteAndBrowser();

const CASE2 = { page: "mm-control.html", step: "case-ii-sharp-corners-and-a-path-out-of-reach", widget: "case2", data: "mm-control--case2.json" };
const CASE1 = { page: "mm-control.html", step: "try-it-case-i", widget: "case1", data: "mm-control--case1.json" };
const FREE = { page: "dynamics.html", step: "try-it-free-motion", widget: "free", data: "dynamics--free.json" };

// Thresholds, measured with this file's frameState on the site built from this tree (1300 x 1000 viewport, the
// 3D canvas 477 x 296 px): after a fit the projected box of the whole run covers 0.53 (Case II), 0.53 (Case I)
// and 0.57 (free motion) of the canvas area, 0.51 from the top and 0.67 from the side (Case II), 0.74 in full
// screen, and spans 0.85-0.86 of its half-width or half-height (view3d_math.js FIT_FILL = 0.86).  The camera as the
// scene's camera commands placed it before (meshcat's orbit controls then look at the origin, not the target)
// gave Case II a box from x = 0.65 to 16.4 (the robot in a corner, the rest off the canvas) and Case I and free
// motion 0.09 of the canvas (span 0.35).
const MIN_SHARE = 0.35;
const MIN_SPAN = 0.8;

async function openWidget(c) {
  await shared.start();
  const page = await newPage(shared.browser);
  // hold Python's download back: these tests need the baked run only (and no runtime competing for the CPU)
  await page.context().route("**/pyodide/0.17.1/pyodide.asm.wasm", () => {});
  await page.goto(`${shared.site.url}${c.page}?runtime=bundled#${c.step}`);
  const widget = page.locator(`#widget-${c.widget}`);
  await widget.locator(".view-meshcat .view-description[data-frame]").waitFor();
  await page.waitForTimeout(200); // meshcat sizes its canvas on the next animation frame
  return { page, widget };
}

/** The camera and the whole run's projected bounding box (normalised device coordinates, -1..1) on show now. */
function frameState(widget) {
  return widget.locator(".meshcat-host").evaluate((host) => {
    const view = host.mmlabView;
    const THREE = MeshCat.THREE;
    const camera = view.camera;
    const root = view.viewer.scene_tree.find(["meshcat"]).object;
    const box = new THREE.Box3();
    const keep = view.index, following = view.following;
    view.following = false; // sampling the frames must not move the camera
    const n = view.frameCount;
    for (let k = 0; k < n; k += Math.max(1, Math.floor(n / 80))) {
      view.setFrame(k);
      root.updateMatrixWorld(true);
      box.expandByObject(root);
    }
    view.setFrame(n - 1);
    root.updateMatrixWorld(true);
    box.expandByObject(root);
    view.following = following;
    view.setFrame(keep);
    camera.updateMatrixWorld(true);
    const xs = [], ys = [], zs = [];
    for (const x of [box.min.x, box.max.x]) for (const y of [box.min.y, box.max.y]) for (const z of [box.min.z, box.max.z]) {
      const p = new THREE.Vector3(x, y, z).project(camera);
      xs.push(p.x); ys.push(p.y); zs.push(p.z);
    }
    const clip = (v) => Math.max(-1, Math.min(1, v));
    const [x0, x1, y0, y1] = [Math.min(...xs), Math.max(...xs), Math.min(...ys), Math.max(...ys)];
    const follow = view.viewer.scene_tree.find(view.meshcat.describe.follow.split("/").filter(Boolean)).object;
    const base = follow.getWorldPosition(new THREE.Vector3()).project(camera);
    return {
      box: [x0, x1, y0, y1], depth: [Math.min(...zs), Math.max(...zs)],
      share: ((clip(x1) - clip(x0)) * (clip(y1) - clip(y0))) / 4, span: Math.max(x1 - x0, y1 - y0) / 2,
      camera: view.cameraPose(), forward: camera.getWorldDirection(new THREE.Vector3()).toArray(),
      base: [base.x, base.y], index: view.index, canvas: [view.canvas.width, view.canvas.height],
    };
  });
}

function assertFramed(state, what) {
  const [x0, x1, y0, y1] = state.box;
  assert.ok(x0 >= -1 && x1 <= 1 && y0 >= -1 && y1 <= 1, `${what}: the run's box reaches outside the canvas: ${state.box}`);
  assert.ok(state.depth[0] > -1 && state.depth[1] < 1, `${what}: the run's box is cut by the near or far plane: ${state.depth}`);
  assert.ok(state.share >= MIN_SHARE, `${what}: the run's box covers only ${state.share.toFixed(3)} of the canvas`);
  assert.ok(state.span >= MIN_SPAN, `${what}: the run's box spans only ${state.span.toFixed(3)} of the canvas`);
}

const near = (a, b, tol) => a.every((v, i) => Math.abs(v - b[i]) <= tol);

test("Case II: framed on load, orbit then Fit view frames it again, follow keeps the robot in the middle, top view looks down", async () => {
  const { page, widget } = await openWidget(CASE2);
  const loaded = await frameState(widget);
  assertFramed(loaded, "Case II on load");
  const menu = widget.getByRole("toolbar", { name: "3D view" });

  // orbit with the mouse: the camera moves; "Fit view" puts it back to the fitted pose
  const canvas = widget.locator(".meshcat-host canvas");
  const rect = await canvas.boundingBox();
  await page.mouse.move(rect.x + rect.width / 2, rect.y + rect.height / 2);
  await page.mouse.down();
  await page.mouse.move(rect.x + rect.width / 2 + 160, rect.y + rect.height / 2 + 60, { steps: 6 });
  await page.mouse.up();
  const orbited = await frameState(widget);
  assert.ok(!near(orbited.camera.position, loaded.camera.position, 0.05), "the drag orbited the camera");
  await menu.getByRole("button", { name: "Fit view" }).click();
  const reset = await frameState(widget);
  assert.ok(near(reset.camera.position, loaded.camera.position, 1e-6) && near(reset.camera.target, loaded.camera.target, 1e-6),
    `Fit view restores the fitted camera: ${JSON.stringify(reset.camera)} vs ${JSON.stringify(loaded.camera)}`);
  assertFramed(reset, "Case II after Fit view");

  // follow: during playback the base stays at the canvas centre; without follow, the same frames wander off it
  const offCentre = [];
  for (const k of [0, 200, 400, 600, 800]) {
    await widget.locator(".playback .scrubber").fill(String(k));
    offCentre.push(Math.hypot(...(await frameState(widget)).base));
  }
  assert.ok(Math.max(...offCentre) > 0.2, `without follow the base moves about the view: ${offCentre}`);
  await widget.locator(".playback .scrubber").fill("0");
  const follow = menu.getByRole("button", { name: "Follow the robot" });
  await follow.click();
  assert.equal(await follow.getAttribute("aria-pressed"), "true");
  await widget.locator(".playback .play").click();
  const seen = [];
  for (let i = 0; i < 5; i++) {
    await page.waitForTimeout(350);
    const s = await frameState(widget);
    seen.push(s.index);
    assert.ok(Math.hypot(...s.base) < 0.02, `following, the base is at ${s.base} (frame ${s.index})`);
  }
  assert.ok(new Set(seen).size >= 3, `playback moved on: frames ${seen}`);
  await widget.locator(".playback .play").click(); // pause
  await menu.getByRole("button", { name: "Fit view" }).click();
  assert.equal(await follow.getAttribute("aria-pressed"), "false", "Fit view ends following");

  // top view: the camera looks straight down (the lab's -z, three.js's -y), and the run is framed
  await menu.getByRole("button", { name: "Top view" }).click();
  const top = await frameState(widget);
  assert.ok(top.forward[1] < -0.9999, `top view looks along ${top.forward}`);
  assertFramed(top, "Case II from the top");
  await menu.getByRole("button", { name: "Side view" }).click();
  const side = await frameState(widget);
  assert.ok(Math.abs(side.forward[1]) < 1e-3, `side view looks level: ${side.forward}`);
  assertFramed(side, "Case II from the side");
  assert.deepEqual(page.problems, []);
  await page.context().close();
});

test("Case I (mounted in a step not on show, then shown) and free motion (dynamics): the robot fills the view", async () => {
  // Case I's widget mounts while Case II's step is on show (its canvas has no size yet), then its step is opened
  const { page } = await openWidget(CASE2);
  await page.evaluate((step) => { location.hash = step; }, CASE1.step);
  const case1 = page.locator(`#widget-${CASE1.widget}`);
  await page.waitForFunction((el) => el.mmlabView.canvas.clientWidth > 100, await case1.locator(".meshcat-host").elementHandle());
  await page.waitForTimeout(200);
  assertFramed(await frameState(case1), "Case I, shown after it mounted");
  assert.deepEqual(page.problems, []);
  await page.context().close();
  const free = await openWidget(FREE);
  assertFramed(await frameState(free.widget), "free motion");
  assert.deepEqual(free.page.problems, []);
  await free.page.context().close();
});

test("the 3D view's menu: named buttons, one Tab stop; meshcat's panel unreachable and out of the accessibility tree", async () => {
  const { page, widget } = await openWidget(CASE2);
  const figure = widget.locator("figure.view-meshcat");
  assert.match(await figure.getAttribute("aria-label"), /^3D view: \S/);
  const names = await widget.getByRole("toolbar", { name: "3D view" }).getByRole("button").allInnerTexts();
  assert.deepEqual(names, ["Fit view", "Follow the robot", "Top view", "Side view", "Full screen", "Save PNG"]);
  // every element of the figure that could take focus: try to focus it; none of meshcat's panel may take it
  const focus = await figure.evaluate((fig) => {
    const candidates = [...fig.querySelectorAll("a[href], button, input, select, textarea, [tabindex], [contenteditable]")];
    const tabIndex = candidates.map((el) => el.tabIndex); // before focusing: focus moves the toolbar's Tab stop
    const took = [];
    candidates.forEach((el, i) => {
      el.focus();
      if (document.activeElement === el) {
        took.push({ inPanel: Boolean(el.closest(".dg")), name: el.tagName === "SELECT" ? "(speed)" : el.getAttribute("aria-label") || el.textContent.trim().slice(0, 30),
          tabIndex: tabIndex[i] });
      }
    });
    return { panelInputs: fig.querySelectorAll(".dg input, .dg select, .dg button").length, took };
  });
  assert.ok(focus.panelInputs > 40, `meshcat's panel is there (${focus.panelInputs} inputs), only unreachable`);
  assert.deepEqual(focus.took.filter((t) => t.inPanel), [], "nothing in meshcat's panel takes focus");
  // the figure's Tab stops: the menu's one (its first button) and the playback row's play, time and speed
  assert.deepEqual(focus.took.filter((t) => t.tabIndex >= 0).map((t) => t.name), ["Fit view", "Play", "Time", "(speed)"]);
  const snapshot = await figure.ariaSnapshot();
  assert.doesNotMatch(snapshot, /Open Controls|Close Controls|save_scene|Background|Lights|Grid/, snapshot);
  // arrow keys move along the toolbar
  await widget.getByRole("button", { name: "Fit view" }).focus();
  await page.keyboard.press("ArrowRight");
  assert.equal(await page.evaluate(() => document.activeElement.textContent), "Follow the robot");
  await page.keyboard.press("End");
  assert.equal(await page.evaluate(() => document.activeElement.textContent), "Save PNG");
  // full screen: the figure fills the screen, or the menu says why not
  await widget.getByRole("button", { name: "Full screen" }).click();
  await page.waitForTimeout(300);
  const full = await page.evaluate(() => document.fullscreenElement && document.fullscreenElement.className);
  const said = await widget.locator(".view-menu-message").textContent();
  assert.ok(/view-meshcat/.test(full || "") || /full screen/.test(said), `full screen: ${full}, message "${said}"`);
  if (full) {
    assertFramed(await frameState(widget), "full screen"); // a canvas of a new shape is fitted again
    await page.evaluate(() => document.exitFullscreen());
  }
  assert.deepEqual(page.problems, []);
  await page.context().close();
});

// one page for the three (a page load is most of each one's time)
test("Save PNG downloads the frame; the text alternative follows the frame; print shows a still in place of the canvas", async () => {
  const { page, widget } = await openWidget(CASE2);

  // Save PNG: the frame on show, a non-blank PNG the canvas's size
  const downloading = page.waitForEvent("download");
  await widget.getByRole("button", { name: "Save PNG" }).click();
  const download = await downloading;
  assert.equal(download.suggestedFilename(), "case2-3d-t0.00s.png");
  const png = PNG.sync.read(fs.readFileSync(await download.path()));
  const state = await frameState(widget);
  assert.deepEqual([png.width, png.height], state.canvas);
  // measured: 1500+ distinct colours in a frame of the robot on meshcat's gradient background; a blank canvas has 1
  assert.ok(colourCount(png) > 50, `the saved frame has ${colourCount(png)} colours`);

  // the text alternative: the time, the base's position and heading, the hand; it changes with the frame
  const baked = JSON.parse(fs.readFileSync(path.join(SITE, "data", CASE2.data), "utf8")).meshcat.frames;
  const description = widget.locator(".view-description");
  const expect = (k) => {
    const [x, y] = baked.paths["/meshcat/base"][k];
    return new RegExp(`^t = ${baked.t[k].toFixed(2)} s\\. Base: \\(${x.toFixed(2)}, ${y.toFixed(2)}\\) m, heading -?\\d+°; hand at \\(`);
  };
  assert.match(await description.textContent(), expect(0));
  const figure = widget.locator("figure.view-meshcat");
  const describedBy = (await figure.getAttribute("aria-describedby")).split(" ");
  assert.ok(describedBy.includes(await description.getAttribute("id")), "the figure is described by the frame's text");
  assert.equal(await description.getAttribute("aria-live"), "polite");
  await widget.locator(".playback .scrubber").fill("500");
  await page.waitForFunction((el) => el.dataset.frame === "500", await description.elementHandle());
  assert.match(await description.textContent(), expect(500));

  // print: before printing each 3D view puts a still image of its frame beside the canvas; print shows only it
  await page.evaluate(() => window.dispatchEvent(new Event("beforeprint")));
  const still = widget.locator(".meshcat-host img.print-still");
  const src = await still.getAttribute("src");
  assert.match(src, /^data:image\/png;base64,/);
  const image = PNG.sync.read(Buffer.from(src.split(",")[1], "base64"));
  assert.ok(colourCount(image) > 50, `the still has ${colourCount(image)} colours`);
  assert.match(await still.getAttribute("alt"), /^The 3D view at this frame\. t = 25\.00 s\. Base: /);
  assert.equal(await still.isVisible(), false, "on screen the canvas shows, not the still");
  await page.emulateMedia({ media: "print" });
  assert.equal(await still.isVisible(), true, "in print the still shows");
  assert.equal(await widget.locator(".meshcat-host canvas").isVisible(), false, "in print the canvas is hidden");
  assert.deepEqual(page.problems, []);
  await page.context().close();
});

function colourCount(png) {
  const colours = new Set();
  for (let i = 0; i < png.data.length; i += 4 * 11) colours.add((png.data[i] << 16) | (png.data[i + 1] << 8) | png.data[i + 2]);
  return colours.size;
}
