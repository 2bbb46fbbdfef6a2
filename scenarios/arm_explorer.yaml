# yaml-language-server: $schema=scenario.schema.json
# The 3-DOF arm at one configuration: Jacobian, manipulability and its ellipsoid.
kind: arm_configuration
title: The arm at one configuration
description: The thesis preset's arm (Table 8.1 lengths), with the elbow bent near its best manipulability.
robot:
  preset: thesis
configuration:
  q1: {value: 0.3, source: assumed, why: "a lab choice: the waist turned a little, so the view shows depth"}
  q2: {value: -0.6, source: assumed, why: "a lab choice: near the best shoulder angle for this elbow (-q3/2)"}
  q3: {value: 1.2, source: assumed, why: "a lab choice: near the best elbow angle, 70.5 deg = 1.23 rad (sources.html#manipulability)"}
