# yaml-language-server: $schema=scenario.schema.json
# The base alone (preset thesis-ugv: the same model with a massless arm), under a torque pulse on its tracks.
kind: mm_dynamic
title: The base alone under a track torque pulse
description: >-
  The thesis-ugv preset is the mobile manipulator with a massless arm. Unequal track torques
  accelerate and turn it; since the mass centre is ahead of the axle, turning also pulls it forward.
robot:
  preset: thesis-ugv
initial:
  q:
    x: {value: 0.0, source: assumed, why: "a lab choice: start at the origin"}
    y: {value: 0.0, source: assumed, why: "a lab choice: start at the origin"}
    theta: {value: 0.0, source: assumed, why: "a lab choice: heading along +x"}
    q1: {value: 0.0, source: assumed, why: "a lab choice: the arm stretched forward, as at q = 0 (sources.html#coordinates)"}
    q2: {value: 0.0, source: assumed, why: "a lab choice: the arm stretched forward"}
    q3: {value: 0.0, source: assumed, why: "a lab choice: the arm stretched forward"}
  nu:
    v: {value: 0.0, source: assumed, why: "a lab choice: start at rest"}
    omega: {value: 0.0, source: assumed, why: "a lab choice: start at rest"}
    dq1: {value: 0.0, source: assumed, why: "a lab choice: start at rest"}
    dq2: {value: 0.0, source: assumed, why: "a lab choice: start at rest"}
    dq3: {value: 0.0, source: assumed, why: "a lab choice: start at rest"}
controller:
  type: open_loop
  profile: pulse
  start: {value: 0.0, source: assumed, why: "a lab choice"}
  duration: {value: 1.0, source: assumed, why: "a lab choice"}
  amplitude:
    tau_R: {value: 2.0, source: assumed, why: "a lab choice: about 33 N at the right track"}
    tau_L: {value: -1.0, source: assumed, why: "a lab choice: the left track pushes back, so the base turns on the spot"}
    tau1: {value: 0.0, source: assumed, why: "the base-only preset has no arm dynamics"}
    tau2: {value: 0.0, source: assumed, why: "the base-only preset has no arm dynamics"}
    tau3: {value: 0.0, source: assumed, why: "the base-only preset has no arm dynamics"}
simulation:
  duration: {value: 4.0, source: assumed, why: "a lab choice"}
  dt: {value: 0.002, source: assumed, why: "a lab choice: RK4 at 2 ms"}
  model: both
  velocity_bound: {value: 100.0, source: assumed, why: "a lab choice: 100 m/s or rad/s can only mean the run diverged"}
