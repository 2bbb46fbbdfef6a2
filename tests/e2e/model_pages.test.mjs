// The three model chapters (arm, whole robot, dynamics) as the first one is tested: the baked
// view before Python loads, a non-blank 3D view, then a live re-run in the bundled runtime whose
// result differs as the physics says it must; no console errors.

import assert from "node:assert/strict";
import { test } from "node:test";

import { bakedThenLive, siteAndBrowser } from "./helpers.mjs";

const shared = siteAndBrowser();

const CASES = [
  {
    name: "the arm page: the elbow stretched is singular",
    page: "arm.html", step: "try-it-move-the-joints", widget: "arm",
    change: ["configuration.q3", 0], metric: "manipulability",
    check: (baked, live) => {
      assert.ok(Number(baked) > 0.01, baked);
      assert.equal(live, "0", "w = |det J| vanishes with sin q3 = 0");
    },
  },
  {
    name: "the whole-robot page: a longer null motion, the end effector stays still",
    page: "whole-robot.html", step: "try-it-move-while-the-hand-stays-still", widget: "redundancy",
    change: ["null_motion.amount", -0.3], metric: "ee_drift_max",
    check: (baked, live) => {
      assert.notEqual(live, baked);
      assert.ok(Number(live) < 1e-6, `the end effector drifted ${live} m`);
    },
  },
  {
    name: "the whole-robot page: the elbow stretched, the task Jacobian keeps rank 3",
    page: "whole-robot.html", step: "try-it-move-while-the-hand-stays-still", widget: "redundancy",
    change: ["configuration.q3", 0], metric: "rank",
    check: (baked, live) => {
      assert.equal(baked, "3");
      assert.equal(live, "3", "the base's columns span the plane: an arm singularity does not lower the rank");
    },
  },
  {
    name: "the dynamics page, free motion: a coarse step breaks energy conservation",
    page: "dynamics.html", step: "try-it-free-motion", widget: "free",
    change: ["simulation.dt", 0.04], metric: "total_energy_change",
    check: (baked, live) => assert.ok(Math.abs(Number(live)) > 100 * Math.abs(Number(baked)), `${baked} -> ${live}`),
  },
  {
    name: "the dynamics page, torque pulse: no shoulder torque, less work done",
    page: "dynamics.html", step: "try-it-a-torque-pulse", widget: "pulse",
    change: ["controller.amplitude.tau2", 0], metric: "max_constraint_force",
    check: (baked, live) => assert.notEqual(live, baked),
  },
  {
    name: "the dynamics page, torque pulse: equal track torques need no sideways force",
    page: "dynamics.html", step: "try-it-a-torque-pulse", widget: "pulse",
    change: ["controller.amplitude.tau_L", 3], metric: "max_constraint_force",
    check: (baked, live) => {
      assert.ok(Number(baked) > 1, baked);
      assert.equal(Number(live), 0, `lambda with tau_R = tau_L: ${live}`);
    },
  },
];

for (const c of CASES) test(c.name, () => bakedThenLive(shared, c));
