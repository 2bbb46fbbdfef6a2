# yaml-language-server: $schema=scenario.schema.json
# Thesis run S8-4 (section 8.5, Case II, Figs. 8.16-8.19): a path with sharp corners. The thesis starts it
# at (3, 3, 3) m, which Table 8.1's robot cannot reach (z = 3 m; the arm tops out near 1.06 m with the
# assumed 0.6 m platform, sources.html#case-ii-reach). This file scales the height into the workspace, so the corners
# are what is hard; mm_case2_infeasible.yaml keeps the thesis's height.
kind: mm_tracking
title: "S8-4, Case II: a path with sharp corners (height scaled into reach)"
description: >-
  The end effector runs a 1 m square from (3, 3, 1) m, one side every 10 s, climbing and falling
  10 cm on alternate sides. At each corner the velocity turns through 90 degrees at once, which the
  tracked base cannot do; the arm takes up what it can.
robot:
  preset: thesis
plant:
  mass_scale: {value: 1.2, source: assumed, why: "the thesis's uncertainty is qualitative; +20 % mass (sources.html#disturbances)"}
  inertia_scale: {value: 1.2, source: assumed, why: "the same +20 % on the inertias (sources.html#disturbances)"}
  track_viscous: {value: 0.01, source: assumed, why: "not in the thesis; as in the base runs"}
  track_coulomb: {value: 0.2, source: assumed, why: "not in the thesis; as in the base runs"}
  joint_viscous: {value: 0.05, source: assumed, why: "not in the thesis; a lab choice (sources.html#disturbances)"}
  joint_coulomb: {value: 0.1, source: assumed, why: "not in the thesis; a lab choice (sources.html#disturbances)"}
initial:
  q:
    x: {value: 2.6581, source: assumed, why: "puts the end effector at the path's start (3, 3, 1) m"}
    y: {value: 3.0, source: assumed, why: "puts the end effector at the path's start y = 3 m"}
    theta: {value: 0.0, source: assumed, why: "a lab choice: heading along +x, the first side's direction"}
    q1: {value: 0.0, source: assumed, why: "a lab choice: the arm facing forward"}
    q2: {value: 1.5754, source: assumed, why: "with q3 this lifts the end effector to z = 1 m (h = 0.6 m)"}
    q3: {value: -0.8, source: assumed, why: "a lab choice: the elbow bent, a third of the best manipulability"}
reference:
  type: cornered_path
  start:
    x: {value: 3.0, source: thesis, ref: "section 8.5 Case II: the end effector starts at (x=3, y=3, z=3)"}
    y: {value: 3.0, source: thesis, ref: "section 8.5 Case II: the end effector starts at (x=3, y=3, z=3)"}
    z: {value: 1.0, source: assumed, why: "the thesis's z = 3 m is out of reach (sources.html#case-ii-reach); scaled to the Case I height"}
  side: {value: 1.0, source: assumed, why: "the thesis gives no formula; a 'complex path having sharp curves' (sources.html#case-ii-reach)"}
  rise: {value: -0.1, source: assumed, why: "a lab choice: the height zig-zags within the arm's reach"}
  leg_time: {value: 10.0, source: assumed, why: "a lab choice: 0.1 m/s along each side"}
controller:
  type: sliding_mode
  redundancy: pseudo_inverse
  base_channels: integrated
  ee_gain: {value: 2.0, source: assumed, why: "not in the thesis; a lab choice, against end-effector drift (sources.html#redundancy-resolution)"}
  damping: {value: 0.01, source: assumed, why: "not in the thesis; a lab choice, the damped pseudo-inverse's damping (sources.html#redundancy-resolution)"}
  max_ee_speed: {value: 0.2, source: assumed, why: "not in the thesis; a lab choice, twice the paths' speed: an unreachable target must not ask for more (claim C14)"}
  rate_filter: {value: 0.1, source: assumed, why: "not in the thesis; smooths the derivative of nu_ref at the reference's corners (sources.html#command-rate)"}
  null_gain: {value: 0.0, source: assumed, why: "a lab choice: no null-space motion by default (the page turns it on)"}
  slope:
    distance: {value: 5.0, source: assumed, why: "not in the thesis; Lambda = 5 I, a lab choice (sources.html#controller-defaults)"}
    heading: {value: 5.0, source: assumed, why: "not in the thesis; Lambda = 5 I, a lab choice (sources.html#controller-defaults)"}
    q1: {value: 5.0, source: assumed, why: "not in the thesis; Lambda = 5 I, a lab choice (sources.html#controller-defaults)"}
    q2: {value: 5.0, source: assumed, why: "not in the thesis; Lambda = 5 I, a lab choice (sources.html#controller-defaults)"}
    q3: {value: 5.0, source: assumed, why: "not in the thesis; Lambda = 5 I, a lab choice (sources.html#controller-defaults)"}
  feedback_gain:
    distance: {value: 285.0, source: assumed, why: "not in the thesis; 5 1/s times the nominal mass 57 kg (sources.html#controller-defaults)"}
    heading: {value: 20.0, source: assumed, why: "not in the thesis; 5 1/s times the nominal yaw inertia of about 3.9 kg m^2"}
    q1: {value: 2.0, source: assumed, why: "not in the thesis; about 25 1/s times the waist inertia of about 0.06 kg m^2"}
    q2: {value: 10.0, source: assumed, why: "not in the thesis; about 25 1/s times the shoulder inertia of 0.41 kg m^2: the base channels' 5 1/s cannot hold the arm's 3-8 N m of gravity while the CMAC is wrong (sources.html#controller-defaults)"}
    q3: {value: 3.0, source: assumed, why: "not in the thesis; about 35 1/s times the elbow inertia of 0.087 kg m^2, for the same reason"}
  d_max: {value: 2.0, source: assumed, why: "not in the thesis; a lab choice (sources.html#controller-defaults)"}
  boundary_layer: {value: 2.0, source: assumed, why: "not in the thesis; the base runs' 0.05 makes the robust term's slope d_max/delta = 40 N m s/rad, which the light, coupled elbow cannot take at 100 Hz (its rates chatter); 2.0 keeps dt M^-1 K below 2 along Cases I and II (sources.html#boundary-layer)"}
  feedforward: cmac
  cmac:
    layers: {value: 150, source: thesis, ref: "Table 7.2 (no. of layers)"}
    divisions: {value: 6, source: thesis, ref: "Table 7.2 (no. of divisions)"}
    hash_size: {value: 50000, source: thesis, ref: "Table 7.2 (hash size)"}
    learning_rate: {value: 0.2, source: thesis, ref: "Table 7.2 (learning rate)", note: "read as the rate per control step (sources.html#learning-rate)"}
    decay: {value: 0.001, source: thesis, ref: "Table 7.2 (decay rate)", note: "read as e-modification (sources.html#decay-rate)"}
    field: spline
    normalised: true
    seed: {value: 1, source: assumed, why: "a lab choice: any seed; fixed so runs replay exactly"}
    online: true
    pretraining: nominal_model
    pretraining_epochs: {value: 8, source: assumed, why: "the thesis trains offline first but gives no procedure (sources.html#pretraining)"}
    inputs: reference_rates_and_arm_angles
    input_range:
      speed: {value: 1.4, source: assumed, why: "the thesis's 5 km/h model limit, section 4.2 (sources.html#cmac-inputs)"}
      yaw_rate: {value: 2.0, source: assumed, why: "not in the thesis; a lab choice (sources.html#cmac-inputs)"}
      joint_rate: {value: 2.0, source: assumed, why: "not in the thesis; a lab choice (sources.html#cmac-inputs)"}
      acceleration: {value: 2.0, source: assumed, why: "not in the thesis; a lab choice (sources.html#cmac-inputs)"}
      yaw_acceleration: {value: 2.0, source: assumed, why: "not in the thesis; a lab choice (sources.html#cmac-inputs)"}
      joint_acceleration: {value: 5.0, source: assumed, why: "not in the thesis; a lab choice (sources.html#cmac-inputs)"}
  torque_limit:
    tracks: {value: 20.0, source: assumed, why: "the thesis gives no actuator limits; as in the base runs"}
    joints: {value: 30.0, source: assumed, why: "the thesis gives no actuator limits; about twice the arm's largest gravity torque"}
disturbance:
  angular_frequency: {value: 2.0, source: assumed, why: "not in the thesis (sources.html#disturbances); the base runs' frequency, one for every actuator so the phases fix how the channels relate"}
  amplitude:
    tau_R: {value: 0.5, source: assumed, why: "the thesis says sinusoidal, not how large (sources.html#disturbances); as in the base runs"}
    tau_L: {value: 0.5, source: assumed, why: "the thesis says sinusoidal, not how large (sources.html#disturbances); as in the base runs"}
    tau1: {value: 0.1, source: assumed, why: "the thesis applies disturbances to the joint actuators, values not given (sources.html#disturbances)"}
    tau2: {value: 0.1, source: assumed, why: "the thesis applies disturbances to the joint actuators, values not given (sources.html#disturbances)"}
    tau3: {value: 0.1, source: assumed, why: "the thesis applies disturbances to the joint actuators, values not given (sources.html#disturbances)"}
  phase:
    tau_R: {value: 0.0, source: assumed, why: "the right track's sine is the time reference (sources.html#disturbances)"}
    tau_L: {value: 0.7854, source: assumed, why: "as in the base runs, pi/4 (sources.html#disturbances): the left track's sine an eighth of a period ahead of the right's, so the tracks both push the base and turn it, not only push"}
    tau1: {value: 0.0, source: assumed, why: "a lab choice (sources.html#disturbances): the joints' sines a third of a period apart, so no two joints are pushed in step"}
    tau2: {value: 2.0944, source: assumed, why: "a lab choice, 2 pi/3 (sources.html#disturbances): the joints' sines a third of a period apart, so no two joints are pushed in step"}
    tau3: {value: -2.0944, source: assumed, why: "a lab choice, -2 pi/3 (sources.html#disturbances): the joints' sines a third of a period apart, so no two joints are pushed in step"}
simulation:
  duration: {value: 40.0, source: assumed, why: "not in the thesis; once round the square"}
  dt: {value: 0.01, source: assumed, why: "not in the thesis; a 100 Hz loop, 20 times the fastest designed rate, quick enough to run live in the page"}
  error_bound: {value: 5.0, source: assumed, why: "a lab choice: 5 m from the reference can only mean divergence"}
