# yaml-language-server: $schema=scenario.schema.json
# Paper 2 (Ahmad, Pan and Shen 2020), its slave side: three mobile manipulators rigidly holding one payload carry
# it along a given path; an object-level adaptive robust law, the weighted distribution of its wrench, the bases
# steered in the null space of the end effectors.  The master (teleoperation) is another scenario kind; here the
# desired path is this file's.  Paper 2 gives the robots (Table 1), the gains and the graph; every geometry,
# start and path number is the lab's choice (sources.html#team-transport).
kind: team_transport
title: "Three robots carry a payload (paper 2's slave side): object-level control, weighted distribution, bases in the null space"
description: >-
  Three of paper 2's mobile manipulators hold a 5 kg plate at three points and carry it 1.3 m along a swaying
  path; the object-level law sets the wrench, the weighted pseudo-inverse shares it, each base follows its place
  in the formation in the null space of its end effector.
robot:
  preset: planar-paper2
team:
  count: {value: 3, source: paper, ref: "Sec. 5: three slave mobile manipulators"}
  grasp_radius: {value: 0.5, source: assumed, why: "paper 2 gives no grasp geometry; three grasps 120 degrees apart, 0.5 m from the centre of a 1.2 m plate"}
  first_angle: {value: 1.5707963267948966, source: assumed, why: "a lab choice: robot 0 holds the side to the left of the direction of travel"}
  arm_base_distance: {value: 2.0, source: assumed, why: "a lab choice: 2 m from each grasp to its arm base bends the 1.5 m + 1.5 m arms near a right angle (q2 about 96 degrees, far from the singular postures)"}
  elbow: left
payload:
  mass: {value: 5.0, source: paper, ref: "Sec. 5, M_o = diag{5, 1} read as a 5 kg body (the printed 1 kg on axis 2 is a misprint, sources.html#team-transport)"}
  side: {value: 1.2, source: assumed, why: "paper 2 gives no object size; a 1.2 m square plate, large enough for three robots to reach it"}
  start:
    x: {value: 0.0, source: assumed, why: "a lab choice: the payload starts at the origin"}
    y: {value: 0.0, source: assumed, why: "a lab choice: the payload starts at the origin"}
    phi: {value: 0.0, source: assumed, why: "a lab choice: the plate's edges along the world axes"}
reference:
  start_time: {value: 0.5, source: paper, ref: "Sec. 5: T = 0.5 s, the master-slave delay before which the object does not move"}
  ramp: {value: 2.0, source: assumed, why: "a lab choice: the path reaches its speed and sway over 2 s (paper 2's path is the delayed master's)"}
  speed: {value: 0.1, source: assumed, why: "paper 2's Fig. 7 shows x_od(1) from about -0.5 to 1.5 m over 15 s; 0.1 m/s, 1.35 m in 14.5 s"}
  direction: {value: 0.0, source: assumed, why: "a lab choice: along world x"}
  amplitude: {value: 0.1, source: assumed, why: "paper 2's Fig. 7 shows x_od(2) within about +-0.1 m; a 0.1 m sway"}
  heading_amplitude: {value: 0.0, source: paper, ref: "Sec. 5: the object translates (x_o in R^2); team_transport_turning.yaml sways its heading"}
  frequency: {value: 0.1, source: assumed, why: "a lab choice: one sway per 10 s, one and a half over the run"}
  filter_time_constant: {value: 0.005, source: paper, ref: "Sec. 5, tau_r of H_r(s) = 1/(tau_r s + 1)^2"}
object_control:
  k_s1: {value: [50.0, 150.0], source: paper, ref: "Sec. 5, k_s1 = diag{50, 150}"}
  k_s1_heading: {value: 50.0, source: assumed, why: "paper 2's object does not turn; k_s1 as on its first axis"}
  K_d: {value: [250.0, 375.0], source: paper, ref: "Sec. 5, K_d = diag{250, 375}"}
  K_d_heading: {value: 60.0, source: assumed, why: "paper 2's object does not turn; at the start M_S = diag(13.1 kg, 13.1 kg, 3.33 kg m^2) (measured), so 60 N m s/rad gives the heading K_d / M_S = 18 1/s, as the first axis's 250 / 13.1 = 19 1/s"}
  robust_sigma: {value: 100.0, source: assumed, why: "paper 2 gives no sigma_s; measured: with 10 N m/s the robust gain h^2 / (4 sigma), about 1700 N s/m, drives the sampled heading loop unstable within 0.3 s at the 5 ms step; 100 gives about 170 and keeps the object error near 1e-5 m"}
  adaptation:
    mass:
      initial: {value: 2.5, source: assumed, why: "paper 2 gives no initial estimate; half the true 5 kg, so the adaptation has something to do"}
      min: {value: 0.5, source: assumed, why: "paper 2 gives no bounds; a tenth of the true mass"}
      max: {value: 20.0, source: assumed, why: "paper 2 gives no bounds; four times the true mass"}
      gain: {value: 200.0, source: assumed, why: "paper 2 gives no Gamma_o; measured: the mass estimate moves by kilograms over the run"}
    inertia:
      initial: {value: 0.6, source: assumed, why: "half the true plate's 5 x 1.2^2 / 6 = 1.2 kg m^2"}
      min: {value: 0.1, source: assumed, why: "a lab choice"}
      max: {value: 10.0, source: assumed, why: "a lab choice"}
      gain: {value: 20.0, source: assumed, why: "paper 2 gives no Gamma_o; a lab choice"}
    bias_force:
      initial: {value: 0.0, source: assumed, why: "no known disturbance"}
      min: {value: -50.0, source: assumed, why: "a lab choice: a bias up to 50 N"}
      max: {value: 50.0, source: assumed, why: "a lab choice: a bias up to 50 N"}
      gain: {value: 500.0, source: assumed, why: "paper 2 gives no Gamma_o; a lab choice"}
    bias_moment:
      initial: {value: 0.0, source: assumed, why: "no known disturbance"}
      min: {value: -20.0, source: assumed, why: "a lab choice"}
      max: {value: 20.0, source: assumed, why: "a lab choice"}
      gain: {value: 100.0, source: assumed, why: "paper 2 gives no Gamma_o; a lab choice"}
distribution:
  mode: weighted
  weights: {value: [1.0], source: paper, ref: "Sec. 5, Q = diag{1, 1}, read as the identity of the stacked forces' size (one value: every robot's weight)"}
  squeeze: {value: 0.0, source: paper, ref: "Sec. 5, f_d = 0"}
bases:
  law: tracking
  look_ahead: {value: 0.5, source: assumed, why: "paper 2's platform point is the axle midpoint, where J_p is singular; the lab steers the point 0.5 m ahead (the arm base)"}
  k_pv: {value: 10.0, source: paper, ref: "Sec. 5, k_pv = 10"}
  k_bp: {value: 14.0, source: paper, ref: "Sec. 5, k_bp = 14"}
  consensus_gain: {value: 1.0, source: paper, ref: "eq. 61, which has no gain (1/s)"}
  pin_gain: {value: 1.0, source: assumed, why: "paper 2 has no pinned variant; 1/s, as the consensus gain"}
  pinned_robot: {value: 0, source: assumed, why: "a lab choice: robot 0 knows the reference velocity"}
  mix_weight: {value: 0.5, source: assumed, why: "a lab choice for law mix"}
communication:
  topology: ring
  adjacency: {value: [[0, 0, 1], [1, 0, 0], [0, 1, 0]], source: paper, ref: "Fig. 3, topology 1: L = [1 0 -1; -1 1 0; 0 -1 1], robot 1 hears robot 3, 2 hears 1, 3 hears 2 (the ring; used with topology custom)"}
  delay: {value: 0.2, source: paper, ref: "Sec. 5, T_d = 0.2 s"}
simulation:
  duration: {value: 15.0, source: paper, ref: "Figs. 4-9 (time axes 0 to 15 s)"}
  dt: {value: 0.005, source: assumed, why: "a lab choice: 200 Hz, the engines' step (the reference filter is stepped exactly, so tau_r = 5 ms needs no finer step)"}
  engine: lab
  compare_engine: pymunk
  substeps: {value: 5, source: assumed, why: "a lab choice: 1 ms pymunk steps, as the two-robot wing's"}
  live:
    dt: {value: 0.01, source: assumed, why: "measured (bench/team_transport.py): the 15 s run at 5 ms costs about 2.5 s of Python in the bundled runtime (Pyodide 0.17.1), at 10 ms about 1.2 s; at 20 ms the sampled loop is unstable (the torques grow 2.8-fold per step)"}
    duration: {value: 15.0, source: assumed, why: "the whole run, as the bake's"}
    engine: lab
    note: "measured on team_transport.yaml, the 10 ms step moves the payload's path by at most 4.4e-6 m against the 5 ms step and raises its largest tracking error from 8.9e-6 to 1.5e-5 m (six robots: 8.0e-6 m, and 1.1e-5 to 2.2e-5 m)"
