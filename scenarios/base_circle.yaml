# yaml-language-server: $schema=scenario.schema.json
# The tracked base following a circle under Kanayama backstepping (thesis eq. 7.7),
# started off the path so that convergence is visible (sources.html#offset-starts).
# Every number carries its provenance: thesis (with ref) or assumed (with why).
kind: base_kinematic
title: Tracked base on a circle, kinematic backstepping
description: >-
  The base starts 0.2 m behind and 0.2 m to the right of the reference, turned
  0.3 rad to the left, and converges onto a 1 m circle traced at 0.25 rad/s.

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

reference:
  type: circle
  radius: {value: 1.0, source: assumed, why: "the thesis tries several radii but gives none (sources.html#circle-reference)"}
  angular_rate: {value: 0.25, source: assumed, why: "not in the thesis; 0.25 m/s at 1 m, well under its 5 km/h limit (sources.html#circle-reference)"}

initial_offset:
  along: {value: -0.2, source: assumed, why: "the thesis starts on the path; an offset start shows convergence (sources.html#offset-starts)"}
  lateral: {value: -0.2, source: assumed, why: "the thesis starts on the path; an offset start shows convergence (sources.html#offset-starts)"}
  heading: {value: 0.3, source: assumed, why: "the thesis starts on the path; an offset start shows convergence (sources.html#offset-starts)"}

controller:
  type: kanayama
  gains:
    K1: {value: 2.0, source: assumed, why: "the thesis says only K1 > 0 (eq. 7.7); a lab choice (sources.html#kanayama-law)"}
    K2: {value: 4.0, source: assumed, why: "the thesis says only K2 > 0; K2 = K3^2/4 damps the lateral error critically (sources.html#kanayama-law)"}
    K3: {value: 4.0, source: assumed, why: "the thesis says only K3 > 0 (eq. 7.7); a lab choice (sources.html#kanayama-law)"}

simulation:
  duration: {value: 26.0, source: assumed, why: "the thesis ends the circle at theta = 6.5 rad (section 8.3.1): 26 s at 0.25 rad/s"}
  dt: {value: 0.01, source: assumed, why: "not in the thesis; a 100 Hz control loop, K1 dt = 0.02 is far inside the stable range"}
  error_bound: {value: 50.0, source: assumed, why: "a lab choice: 50 m from a path of 1 m radius can only mean the loop diverged"}
