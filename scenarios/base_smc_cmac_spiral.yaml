# yaml-language-server: $schema=scenario.schema.json
# Thesis run S8-2 (section 8.3.2, Figs. 8.5-8.7): the tracked base on a spiral under backstepping
# into the sliding-mode loop with the CMAC feed-forward, disturbances on the sprockets, and a real
# robot heavier than the controller's nominal one. The thesis gives none of these numbers: every
# value below not from Table 8.1 or Table 7.1 is a lab choice (sources.html#missing-values).
kind: base_dynamic
title: "S8-2: the base on a spiral, sliding mode with the CMAC"
description: >-
  Starting at rest at the origin, the base follows an outward Archimedean spiral to the thesis's
  stated end point (-0.5, -2) m, speeding up as the spiral widens, with the disturbances and the
  heavier real robot of S8-1.
robot:
  preset: thesis-ugv
plant:
  mass_scale: {value: 1.2, source: assumed, why: "the thesis's uncertainty is qualitative; +20 % mass (sources.html#disturbances)"}
  inertia_scale: {value: 1.2, source: assumed, why: "the same +20 % on the inertias (sources.html#disturbances)"}
  track_viscous: {value: 0.01, source: assumed, why: "not in the thesis; about 5.6 N per m/s at the tracks, which the nominal model lacks"}
  track_coulomb: {value: 0.2, source: assumed, why: "not in the thesis; about 6.7 N of track-ground drag, which the nominal model lacks"}
reference:
  type: spiral
  pitch: {value: 0.462, source: assumed, why: "the thesis gives no formula; with 4.467 rad of spiral this ends at its stated (-0.5, -2) m (sources.html#spiral-reference)"}
  angle_rate: {value: 0.1718, source: assumed, why: "not in the thesis; 4.467 rad in 26 s, so the run ends at the stated point (sources.html#spiral-reference)"}
initial_offset:
  along: {value: 0.0, source: thesis, ref: "section 8.3.2: starts at (x, y, theta) = (0, 0, 0)"}
  lateral: {value: 0.0, source: thesis, ref: "section 8.3.2: starts at (x, y, theta) = (0, 0, 0)"}
  heading: {value: 0.0, source: thesis, ref: "section 8.3.2: starts at (x, y, theta) = (0, 0, 0)"}
controller:
  type: sliding_mode
  gains:
    K1: {value: 2.0, source: assumed, why: "the thesis says only K1 > 0 (eq. 7.7); a lab choice (sources.html#kanayama-law)"}
    K2: {value: 4.0, source: assumed, why: "the thesis says only K2 > 0; K2 = K3^2/4 damps the lateral error critically (sources.html#kanayama-law)"}
    K3: {value: 4.0, source: assumed, why: "the thesis says only K3 > 0 (eq. 7.7); a lab choice (sources.html#kanayama-law)"}
  surface: integral
  slope:
    v: {value: 5.0, source: assumed, why: "not in the thesis; Lambda = 5 I, a lab choice (sources.html#controller-defaults)"}
    omega: {value: 5.0, source: assumed, why: "not in the thesis; Lambda = 5 I, a lab choice (sources.html#controller-defaults)"}
  feedback_gain:
    v: {value: 250.0, source: assumed, why: "not in the thesis; 5 1/s times the nominal mass of 50 kg (sources.html#controller-defaults)"}
    omega: {value: 17.0, source: assumed, why: "not in the thesis; 5 1/s times the nominal yaw inertia of 3.4 kg m^2"}
  d_max: {value: 2.0, source: assumed, why: "not in the thesis; a lab choice (sources.html#controller-defaults)"}
  boundary_layer: {value: 0.05, source: assumed, why: "not in the thesis; a lab choice against chattering (sources.html#boundary-layer)"}
  feedforward: cmac
  cmac:
    layers: {value: 150, source: thesis, ref: "Table 7.1 (no. of layers)"}
    divisions: {value: 6, source: thesis, ref: "Table 7.1 (no. of divisions)"}
    hash_size: {value: 5000, source: thesis, ref: "Table 7.1 (hash size)"}
    learning_rate: {value: 0.2, source: thesis, ref: "Table 7.1 (learning rate)", note: "read as the rate per control step (sources.html#learning-rate)"}
    decay: {value: 0.001, source: thesis, ref: "Table 7.1 (decay rate)", note: "read as e-modification (sources.html#decay-rate)"}
    field: spline
    normalised: false
    seed: {value: 1, source: assumed, why: "a lab choice: any seed; fixed so runs replay exactly"}
    online: true
    pretraining: nominal_model
    pretraining_epochs: {value: 8, source: assumed, why: "the thesis trains offline first but gives no procedure (sources.html#pretraining); 8 passes over 1000 recorded pairs"}
    input_range:
      speed: {value: 1.4, source: assumed, why: "the thesis's 5 km/h model limit, section 4.2 (sources.html#cmac-inputs)"}
      yaw_rate: {value: 2.0, source: assumed, why: "not in the thesis; a lab choice (sources.html#cmac-inputs)"}
      acceleration: {value: 2.0, source: assumed, why: "not in the thesis; a lab choice (sources.html#cmac-inputs)"}
      yaw_acceleration: {value: 2.0, source: assumed, why: "not in the thesis; a lab choice (sources.html#cmac-inputs)"}
  torque_limit: {value: 20.0, source: assumed, why: "the thesis gives no actuator limits; about 330 N of track force"}
disturbance:
  angular_frequency: {value: 2.0, source: assumed, why: "the thesis gives no frequency (sources.html#disturbances); one for both tracks, so their phases fix the mix of push and turn for the whole run"}
  amplitude:
    tau_R: {value: 0.5, source: assumed, why: "the thesis says sinusoidal, not how large (sources.html#disturbances); the same on both tracks"}
    tau_L: {value: 0.5, source: assumed, why: "the thesis says sinusoidal, not how large (sources.html#disturbances); the same on both tracks"}
  phase:
    tau_R: {value: 0.0, source: assumed, why: "the right track's sine is the time reference (sources.html#disturbances)"}
    tau_L: {value: 0.7854, source: assumed, why: "a lab choice, pi/4 (sources.html#disturbances): in phase the tracks only push the base along its heading, in opposite phase they only turn it; an eighth of a period apart they do both, a push of 0.92 and a yaw moment of 0.38 of those extremes, so the heading loop is disturbed too. A quarter period (push and turn equal) takes the heading error past claim C6's 0.01 rad band at R = 0.5 m"}
simulation:
  duration: {value: 26.0, source: assumed, why: "not in the thesis; 26 s to the stated end point at 0.08 to 0.37 m/s (sources.html#spiral-reference)"}
  dt: {value: 0.01, source: assumed, why: "not in the thesis; a 100 Hz loop, 20 times the fastest designed rate (5 1/s), and quick enough to re-run live in the page"}
  error_bound: {value: 50.0, source: assumed, why: "a lab choice: 50 m off a 2 m spiral can only mean divergence"}
