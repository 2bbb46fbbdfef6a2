# yaml-language-server: $schema=scenario.schema.json
# Free motion of the mobile manipulator: no torques, no friction, the arm swinging under gravity.
# Both models are integrated side by side: the reduced one (5.53) and the constrained one with its multiplier (5.45).
kind: mm_dynamic
title: Free motion, reduced and constrained models side by side
description: >-
  The arm, lifted and bent, is released while the base rolls and turns: energy moves between the
  arm's height and the motion of base and arm, and the total stays constant.
robot:
  preset: thesis
initial:
  q:
    x: {value: 0.0, source: assumed, why: "a lab choice: start at the origin"}
    y: {value: 0.0, source: assumed, why: "a lab choice: start at the origin"}
    theta: {value: 0.0, source: assumed, why: "a lab choice: heading along +x"}
    q1: {value: 0.0, source: assumed, why: "a lab choice: the arm stretched forward, as at q = 0 (sources.html#coordinates)"}
    q2: {value: 0.6, source: assumed, why: "a lab choice: the arm lifted, so gravity swings it"}
    q3: {value: -1.2, source: assumed, why: "a lab choice: the elbow bent"}
  nu:
    v: {value: 0.3, source: assumed, why: "a lab choice: the base rolling"}
    omega: {value: 0.5, source: assumed, why: "a lab choice: and turning"}
    dq1: {value: 0.8, source: assumed, why: "a lab choice: the waist turning"}
    dq2: {value: 0.0, source: assumed, why: "a lab choice: start at rest"}
    dq3: {value: 0.0, source: assumed, why: "a lab choice: start at rest"}
controller:
  type: open_loop
  profile: constant
  amplitude:
    tau_R: {value: 0.0, source: assumed, why: "free motion: no torque"}
    tau_L: {value: 0.0, source: assumed, why: "free motion: no torque"}
    tau1: {value: 0.0, source: assumed, why: "free motion: no torque"}
    tau2: {value: 0.0, source: assumed, why: "free motion: no torque"}
    tau3: {value: 0.0, source: assumed, why: "free motion: no torque"}
simulation:
  duration: {value: 4.0, source: assumed, why: "a lab choice: several swings of the arm"}
  dt: {value: 0.004, source: assumed, why: "a lab choice: RK4 at 4 ms keeps the energy to 1e-5 and a page run short"}
  model: both
  velocity_bound: {value: 100.0, source: assumed, why: "a lab choice: 100 m/s or rad/s can only mean the run diverged"}
