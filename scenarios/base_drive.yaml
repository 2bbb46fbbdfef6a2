# yaml-language-server: $schema=scenario.schema.json
# The tracked base driven open loop: both sprockets held at constant rates (thesis eqs. 4.4-4.8),
# no reference and no feedback. It starts at the world origin heading along +x.
# Every number carries its provenance: thesis (with ref) or assumed (with why).
kind: base_kinematic
title: Tracked base driven by constant sprocket rates
description: >-
  The right sprocket turns at 6 rad/s and the left at 4 rad/s: the base drives an arc of
  a circle of radius (W/2)(6 + 4)/(6 - 4) = 0.75 m, centred on the axle's line to its left.

robot:
  wheel_radius: {value: 0.06, source: thesis, ref: "Table 8.1 (wheel radius)"}
  track_width:
    value: 0.3
    source: thesis
    ref: "Table 8.1 (distance between the two wheels)"
    note: "read as the full centre-to-centre width (sources.html#track-width)"
  appearance:
    body_length: {value: 0.5, source: assumed, why: "not in the thesis; long enough to carry the arm base 0.2 m ahead of the axle"}
    body_height: {value: 0.12, source: assumed, why: "not in the thesis; drawing only"}
    track_belt_width: {value: 0.06, source: assumed, why: "not in the thesis; drawing only"}
    track_length: {value: 0.5, source: assumed, why: "not in the thesis; drawing only"}

controller:
  type: track_rates
  rate_right: {value: 6.0, source: assumed, why: "a lab choice: with 4 rad/s on the left, v = 0.3 m/s (well under the thesis's 5 km/h) and a 0.75 m circle that fits the view"}
  rate_left: {value: 4.0, source: assumed, why: "a lab choice: slower than the right track, so the base turns left (omega = 0.4 rad/s)"}

simulation:
  duration: {value: 12.0, source: assumed, why: "a lab choice: at 0.4 rad/s the base turns 4.8 rad, three quarters of a lap, so the circle and its centre show without the path closing on itself"}
  dt: {value: 0.01, source: assumed, why: "a lab choice: 100 samples per second; the rates are constant, so the step only sets the sampling (RK4 follows the arc to about 1e-12 m)"}
