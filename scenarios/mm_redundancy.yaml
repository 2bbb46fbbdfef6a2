# yaml-language-server: $schema=scenario.schema.json
# The whole robot at one configuration: its 3x5 task Jacobian and the two redundant directions.
kind: mm_configuration
title: The whole robot and its two redundant directions
description: >-
  Driving the base while the arm pulls back, or turning it while the arm turns back, leaves the
  end effector where it is.
robot:
  preset: thesis
configuration:
  x: {value: 0.0, source: assumed, why: "a lab choice: at the origin"}
  y: {value: 0.0, source: assumed, why: "a lab choice: at the origin"}
  theta: {value: 0.0, source: assumed, why: "a lab choice: heading along +x"}
  q1: {value: 0.4, source: assumed, why: "a lab choice: the arm turned to the left"}
  q2: {value: -0.5, source: assumed, why: "a lab choice"}
  q3: {value: 1.3, source: assumed, why: "a lab choice: the elbow bent, far from its singularities"}
null_motion:
  direction: drive
  amount: {value: 0.1, source: assumed, why: "a lab choice: 10 cm of driving, which the arm can take back"}
