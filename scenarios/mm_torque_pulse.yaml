# yaml-language-server: $schema=scenario.schema.json
# A torque pulse on the tracks and the shoulder of the mobile manipulator at rest: how the coupling shows.
kind: mm_dynamic
title: A torque pulse on the tracks and the shoulder
description: >-
  For 0.5 s the right track pulls harder than the left and the shoulder lifts; afterwards the robot
  coasts while the arm falls back and swings: the base's turn swings the arm, and the arm's swing
  pushes the base. A little friction takes the energy out.
robot:
  preset: thesis
  parameters:
    joint_viscous: {value: 0.3, source: assumed, why: "a lab choice: a little joint friction, so the arm's swing after the pulse dies out"}
    track_viscous: {value: 0.05, source: assumed, why: "a lab choice: a little rolling loss at the sprockets"}
initial:
  q:
    x: {value: 0.0, source: assumed, why: "a lab choice: start at the origin"}
    y: {value: 0.0, source: assumed, why: "a lab choice: start at the origin"}
    theta: {value: 0.0, source: assumed, why: "a lab choice: heading along +x"}
    q1: {value: 0.0, source: assumed, why: "a lab choice: the arm stretched forward, as at q = 0 (sources.html#coordinates)"}
    q2: {value: 0.3, source: assumed, why: "a lab choice: the arm slightly lifted"}
    q3: {value: -0.6, source: assumed, why: "a lab choice: the elbow bent"}
  nu:
    v: {value: 0.0, source: assumed, why: "a lab choice: start at rest"}
    omega: {value: 0.0, source: assumed, why: "a lab choice: start at rest"}
    dq1: {value: 0.0, source: assumed, why: "a lab choice: start at rest"}
    dq2: {value: 0.0, source: assumed, why: "a lab choice: start at rest"}
    dq3: {value: 0.0, source: assumed, why: "a lab choice: start at rest"}
controller:
  type: open_loop
  profile: pulse
  start: {value: 0.2, source: assumed, why: "a lab choice: a moment of rest first"}
  duration: {value: 0.5, source: assumed, why: "a lab choice"}
  amplitude:
    tau_R: {value: 3.0, source: assumed, why: "a lab choice: about 50 N of track force"}
    tau_L: {value: 1.0, source: assumed, why: "a lab choice: less on the left, so the base turns left"}
    tau1: {value: 0.0, source: assumed, why: "a lab choice: the waist left free"}
    tau2: {value: 16.0, source: assumed, why: "a lab choice: a little more than the arm's weight at the shoulder (about 12.5 N m)"}
    tau3: {value: 0.0, source: assumed, why: "a lab choice: the elbow left free"}
simulation:
  duration: {value: 3.0, source: assumed, why: "a lab choice: the pulse and the coasting after it"}
  dt: {value: 0.002, source: assumed, why: "a lab choice: RK4 at 2 ms"}
  model: both
  velocity_bound: {value: 100.0, source: assumed, why: "a lab choice: 100 m/s or rad/s can only mean the run diverged"}
