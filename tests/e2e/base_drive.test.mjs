// Chapter 1's open-loop drive (scenarios/base_drive.yaml, controller.type: track_rates): the baked run shows
// before Python loads (with a non-blank 3D view), then changing a sprocket rate re-runs it live in the bundled
// runtime and the result panel changes as the closed form R = (W/2)(phi-dot_R + phi-dot_L)/(phi-dot_R - phi-dot_L)
// predicts: equal rates drive a straight line, one track stopped pivots about it (R = W/2 = 0.15 m).

import assert from "node:assert/strict";
import { test } from "node:test";

import { bakedThenLive, metricText, siteAndBrowser } from "./helpers.mjs";

const shared = siteAndBrowser();
const STEP = "try-it-drive-the-base-open-loop";

test("the drive widget: equal rates, and the circle becomes a straight line", () => bakedThenLive(shared, {
  page: "base-kinematics.html", step: STEP, widget: "drive",
  change: ["controller.rate_left", 6], metric: "turning_radius_measured",
  check: async (baked, live, widget) => {
    assert.equal(baked, "0.7500", "the baked run: a 0.75 m circle");
    assert.equal(await metricText(widget, "turning_radius_predicted"), "none: a straight line");
    assert.equal(live, "none: a straight line");
    assert.equal(await metricText(widget, "path_shape"), "a straight line");
    assert.equal(await metricText(widget, "omega"), "0");
  },
}));

test("the drive widget: one track stopped, the base pivots about it", () => bakedThenLive(shared, {
  page: "base-kinematics.html", step: STEP, widget: "drive",
  change: ["controller.rate_left", 0], metric: "turning_radius_measured",
  check: async (baked, live, widget) => {
    assert.equal(baked, "0.7500");
    assert.equal(live, "0.1500", "R = W/2 with the left sprocket stopped");
    assert.equal(await metricText(widget, "turning_radius_predicted"), "0.1500");
    assert.equal(await metricText(widget, "centre_y_measured"), "0.1500");
  },
}));
