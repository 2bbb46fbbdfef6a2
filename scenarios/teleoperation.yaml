# yaml-language-server: $schema=scenario.schema.json
# Paper 2 (Ahmad, Pan and Shen 2020), the whole system: an operator drives a 2-link master arm; its hand's position
# travels T = 0.5 s to three mobile manipulators that carry a payload against an environment; they identify the
# environment online and send back its estimate (not its force), from which the master predicts the force the
# operator feels.  The team's sections are team_transport.yaml's.  The environment's damping on axis 2 is made
# passive (+30 instead of paper 2's -30, which makes the master's target model unstable whatever the delay:
# teleoperation_active.yaml); every other decision is listed in sources.html#teleoperation.
kind: teleoperation
title: "One master, three slaves, 0.5 s each way: the environment's estimate sent back, the force predicted at the master"
description: >-
  The operator pushes the master's hand with paper 2's sinusoidal force; the target impedance model, fed the force
  predicted from the slaves' delayed estimate of the environment, sets where the hand goes; the payload follows the
  hand, scaled 10 times, half a second later, pressing on a spring-damper environment the slaves identify online.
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
object_control:
  k_s1: {value: [50.0, 150.0], source: paper, ref: "Sec. 5, k_s1 = diag{50, 150}"}
  k_s1_heading: {value: 50.0, source: assumed, why: "paper 2's object does not turn; k_s1 as on its first axis"}
  K_d: {value: [250.0, 375.0], source: paper, ref: "Sec. 5, K_d = diag{250, 375}"}
  K_d_heading: {value: 60.0, source: assumed, why: "paper 2's object does not turn; at the start M_S = diag(13.1 kg, 13.1 kg, 3.33 kg m^2) (measured), so 60 N m s/rad gives the heading K_d / M_S = 18 1/s, as the first axis's 250 / 13.1 = 19 1/s"}
  robust_sigma: {value: 1000.0, source: assumed, why: "paper 2 gives no sigma_s; team_transport.yaml's 100 N m/s, measured here: with force reflection at T = 0.1 s the master's target oscillates and the slaves' robust gain h^2 / (4 sigma), which grows with the reference's acceleration, drives them unstable within 1 s, before the master's own loop shows the lesson; 1000 keeps them bounded (the default run's largest payload error 5.8e-4 m against 1.5e-4 m at 100)"}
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
master:
  preset: master-paper2
  start:
    q1: {value: -1.8325957145940461, source: assumed, why: "paper 2 gives no start posture; with the elbow at 120 degrees, the shoulder 105 degrees down puts the hand at (0.0707, -0.0707) m, half the 0.2 m reach, below and ahead of the shoulder, so the target's upward swing (the operator's force is upward for the first second) stays far from the stretched and folded postures"}
    q2: {value: 2.0943951023931957, source: assumed, why: "paper 2 gives no start posture; the elbow at 120 degrees (see q1)"}
  target:
    mass: {value: [2.0, 2.0], source: paper, ref: "Sec. 5, theta_d = [2, 0.4]: M_d = diag{2, 2}"}
    damping: {value: [0.4, 0.4], source: assumed, why: "paper 2 prints theta_d = [2, 0.4] and also C_d = 0; the lab reads the 0.4 as C_d = 0.4 I (sources.html#teleoperation)"}
    gravity: {value: [0.0, 0.0], source: assumed, why: "paper 2 prints G_d = [0, 2 x 9.8] N, a constant force on the 2 kg target: a free fall that carries it 0.19 m, nearly the master's whole 0.2 m reach, within 0.2 s; the lab drops it: the operator is not asked to hold a weight (sources.html#teleoperation)"}
  control:
    k_m1: {value: [150.0, 150.0], source: paper, ref: "Sec. 5, k_m1 = diag{150, 150}"}
    K_p: {value: [75.0, 37.5], source: paper, ref: "Sec. 5, K_p = diag{75, 37.5}"}
    substeps: {value: 1, source: assumed, why: "measured (bench/teleoperation.py, against a run at 1 ms): the master at the slaves' 5 ms has a peak tracking error of 7.8e-5 m (2.0e-5 m at 1 ms), its payload path within 1.5 mm and its end estimates within 0.63 N s/m of the 1 ms run's; five master substeps (1 ms) bring these to 2.0e-5 m, 0.24 mm and 0.017 at twice the run's cost; at 10 ms the master's adaptation loop (about 300 rad/s) diverges"}
    robust_sigma: {value: 2000.0, source: assumed, why: "paper 2 gives no sigma_m; measured: the regressor's norm is about 570 at the start posture (gravity through J^-T), so sigma_m = 10 makes the robust gain h^2 / (4 sigma_m) about 3.8e4 N s/m and the sampled loop diverges within 10 ms even at a 1 ms step; 2000 gives about 190, near K_p"}
    adaptation:
      initial: {value: [0.3, 0.15, 0.004, 0.1], source: assumed, why: "paper 2 gives no start estimate; about 70 % of the true [0.415, 0.2025, 0.005, 0.15]"}
      min: {value: [0.1, 0.05, 0.0, 0.0], source: assumed, why: "paper 2 gives no bounds; a quarter of the true values, and 0"}
      max: {value: [1.0, 0.5, 0.02, 0.5], source: assumed, why: "paper 2 gives no bounds; a few times the true values"}
      gain: {value: [2.0, 2.0, 4.0, 4.0], source: paper, ref: "Sec. 5, Gamma_m = diag{2, 2, 4, 4}"}
human:
  amplitude: {value: 0.3, source: assumed, why: "paper 2's F_h = [0.5 sin(pi t), sin(pi t)] N is A = 1; measured: with it the target model, which feels only the start estimates' weak K_2 = 3 N/m until the first estimate arrives, swings the hand 0.16 m up within 1 s (80 % of the reach) and the payload 1.6 m, faster than the bases can back away; A = 0.3 keeps the hand within 6 cm"}
  frequency: {value: 0.5, source: paper, ref: "Sec. 5, sin(pi t): 0.5 Hz"}
channel:
  delay: {value: 0.5, source: paper, ref: "Sec. 5, T = 0.5 s (constant; the same each way)"}
  feedback: prediction
  position_scale: {value: 10.0, source: paper, ref: "Sec. 5, k_m = 10"}
  force_scale: {value: 0.1, source: paper, ref: "Sec. 5, k_f = 0.1"}
  filter_time_constant: {value: 0.005, source: paper, ref: "Sec. 5, tau_r of H_r(s) = 1/(tau_r s + 1)^2"}
environment:
  damping: {value: [50.0, 30.0], source: assumed, why: "paper 2's B_e = [50, -30]: axis 2 made passive (+30), since a negative damping makes the master's target model unstable whatever the delay (teleoperation_active.yaml keeps -30)"}
  stiffness: {value: [50.0, 10.0], source: paper, ref: "Sec. 5, K_e = [50, 10]"}
  offset: {value: [0.0, 0.0], source: paper, ref: "Sec. 5, C_e = [0, 0]"}
estimator:
  initial: {value: [80.0, 0.0, 80.0, 3.0, 0.0, 0.0], source: paper, ref: "Sec. 5, theta_e(0) = [80, 0, 80, 3, 0, 0], read in the order [B1, B2, K1, K2, C1, C2] (sources.html#teleoperation)"}
  min: {value: [0.0, -40.0, 0.0, 0.0, 0.0, 0.0], source: paper, ref: "Sec. 5, theta_emin"}
  max: {value: [100.0, 100.0, 80.0, 80.0, 0.0, 0.0], source: paper, ref: "Sec. 5, theta_emax"}
  covariance: {value: 1000.0, source: assumed, why: "paper 2 gives no Gamma_e(0); measured on this run: with 100 I the axis-2 estimates take 2 s to come within 5 % and B_1 ends at 72 N s/m; with 1000 I, B_2 within 5 % from 1.1 s, K_2 from 1.7 s, B_1 ends at 55 (true 50); with 5000 I (the cap) B_2 only from 4.9 s"}
  forgetting: {value: 0.02, source: paper, ref: "Sec. 5, alpha = 0.02"}
  normalisation: {value: 0.1, source: paper, ref: "Sec. 5, nu = 0.1"}
  cap: {value: 5000.0, source: paper, ref: "Sec. 5, zeta_M = 5000 (printed zeta_m)"}
  filter_time_constant: {value: 0.005, source: paper, ref: "Sec. 5, gamma_f = 0.005 s"}
simulation:
  duration: {value: 15.0, source: paper, ref: "Figs. 4-9 (time axes 0 to 15 s)"}
  dt: {value: 0.005, source: assumed, why: "a lab choice: 200 Hz, the engines' step (the reference filter is stepped exactly, so tau_r = 5 ms needs no finer step)"}
  engine: lab
  compare_engine: pymunk
  substeps: {value: 5, source: assumed, why: "a lab choice: 1 ms pymunk steps, as the two-robot wing's"}
