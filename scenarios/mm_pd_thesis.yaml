# yaml-language-server: $schema=scenario.schema.json
# The mobile manipulator (thesis preset) driven to a setpoint by joint-space PD with gravity compensation.
kind: mm_dynamic
title: Mobile manipulator to a setpoint, joint-space PD with gravity compensation
description: >-
  From rest with the arm stretched forward, the base drives 0.5 m and turns 0.4 rad while the
  arm swings to (0.6, 0.5, 0.8) rad; gravity compensation holds the arm up against its weight.
robot:
  preset: thesis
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
  type: joint_pd
  setpoint:
    distance: {value: 0.5, source: assumed, why: "a lab choice: a short drive"}
    heading: {value: 0.4, source: assumed, why: "a lab choice: a visible turn"}
    q1: {value: 0.6, source: assumed, why: "a lab choice"}
    q2: {value: 0.5, source: assumed, why: "a lab choice: the arm lifted"}
    q3: {value: 0.8, source: assumed, why: "a lab choice: the elbow bent, away from its singularity"}
  kp:
    distance: {value: 200.0, source: assumed, why: "not from the thesis; about 2 rad/s natural frequency for the 57 kg base"}
    heading: {value: 15.0, source: assumed, why: "not from the thesis; about 2 rad/s for its yaw inertia of about 4 kg m^2"}
    q1: {value: 5.0, source: assumed, why: "not from the thesis; about 3 rad/s for the arm's yaw inertia"}
    q2: {value: 8.0, source: assumed, why: "not from the thesis; about 4 rad/s for the shoulder"}
    q3: {value: 3.0, source: assumed, why: "not from the thesis; about 5 rad/s for the elbow"}
  kd:
    distance: {value: 200.0, source: assumed, why: "not from the thesis; near critical damping"}
    heading: {value: 15.0, source: assumed, why: "not from the thesis; near critical damping"}
    q1: {value: 2.0, source: assumed, why: "not from the thesis; near critical damping"}
    q2: {value: 2.5, source: assumed, why: "not from the thesis; near critical damping"}
    q3: {value: 0.8, source: assumed, why: "not from the thesis; near critical damping"}
  gravity_compensation: true
simulation:
  duration: {value: 8.0, source: assumed, why: "a lab choice: long enough to settle"}
  dt: {value: 0.002, source: assumed, why: "not in the thesis; RK4 at 2 ms resolves the fastest mode (about 5 rad/s) easily"}
  model: reduced
  velocity_bound: {value: 100.0, source: assumed, why: "a lab choice: 100 m/s or rad/s can only mean the run diverged"}
