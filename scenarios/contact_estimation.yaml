# yaml-language-server: $schema=scenario.schema.json
# Paper 2 (Ahmad, Pan and Shen 2020), its environment estimator on its own: one contact is moved along a prescribed
# motion and the estimator (bounded recursive least squares with forgetting, eqs. 29-34 with the corrected sign)
# identifies it online.  The environment and the estimator are paper 2's (Sec. 5); the motion is the lab's: two
# sines per axis, a rich excitation (sources.html#teleoperation).
kind: contact_estimation
title: "Identifying a contact online: a rich excitation, paper 2's estimator"
description: >-
  The contact is moved along two sines per axis, up to 0.15 m from its rest point; from paper 2's start estimate
  the estimator finds the environment's damping and stiffness on both axes within a few seconds, the constant
  force held at zero by its bounds.
environment:
  damping: {value: [50.0, -30.0], source: paper, ref: "Sec. 5, B_e = [50, -30] N s/m (axis 2 active: B < 0)"}
  stiffness: {value: [50.0, 10.0], source: paper, ref: "Sec. 5, K_e = [50, 10] N/m"}
  offset: {value: [0.0, 0.0], source: paper, ref: "Sec. 5, C_e = [0, 0] N"}
excitation:
  axis_1:
    amplitude: {value: 0.1, source: assumed, why: "a lab choice: 0.1 m, of the size of the payload motion in paper 2's Fig. 7"}
    frequency: {value: 0.3, source: assumed, why: "a lab choice: at 0.3 Hz the velocity (2 pi f a = 0.19 m/s) and the displacement excite B and K alike (2 pi f near 1 1/s)"}
    amplitude2: {value: 0.05, source: assumed, why: "a lab choice: a second, smaller sine makes the excitation rich (persistently exciting for [B, K, C])"}
    frequency2: {value: 0.69, source: assumed, why: "a lab choice: 2.3 times the first frequency, not a multiple of it, so the sum never repeats within the run"}
    offset: {value: 0.0, source: assumed, why: "a lab choice: the contact oscillates about its rest point"}
  axis_2:
    amplitude: {value: 0.1, source: assumed, why: "a lab choice: as axis 1"}
    frequency: {value: 0.35, source: assumed, why: "a lab choice: near axis 1's but not equal, so the two axes' records differ"}
    amplitude2: {value: 0.05, source: assumed, why: "a lab choice: as axis 1"}
    frequency2: {value: 0.805, source: assumed, why: "a lab choice: 2.3 times the first frequency, as axis 1"}
    offset: {value: 0.0, source: assumed, why: "a lab choice: the contact oscillates about its rest point"}
  stop_time: {value: 600.0, source: assumed, why: "a lab choice: the motion never stops in this run (contact_estimation_poor.yaml stops it)"}
sensor:
  noise: {value: 0.0, source: assumed, why: "a perfect sensor: convergence alone (contact_estimation_noisy.yaml adds noise)"}
  seed: {value: 1, source: assumed, why: "a lab choice (no noise here; the same seed in the noisy variant)"}
estimator:
  initial: {value: [80.0, 0.0, 80.0, 3.0, 0.0, 0.0], source: paper, ref: "Sec. 5, theta_e_hat(0) = [80, 0, 80, 3, 0, 0] (the order B1, B2, K1, K2, C1, C2 inferred from the bounds)"}
  min: {value: [0.0, -40.0, 0.0, 0.0, 0.0, 0.0], source: paper, ref: "Sec. 5, theta_e_min = [0, -40, 0, 0, 0, 0]"}
  max: {value: [100.0, 100.0, 80.0, 80.0, 0.0, 0.0], source: paper, ref: "Sec. 5, theta_e_max = [100, 100, 80, 80, 0, 0]"}
  covariance0: {value: 1000.0, source: assumed, why: "paper 2 gives no Gamma_e(0); measured on this file: 100 leaves K1, K2 outside 5 % at 15 s, 1000 brings every B and K within 5 % by 4 s, 5000 (the cap) freezes Gamma at the first step"}
  forgetting: {value: 0.02, source: paper, ref: "Sec. 5, alpha = 0.02"}
  nu: {value: 0.1, source: paper, ref: "Sec. 5, nu = 0.1"}
  cap: {value: 5000.0, source: paper, ref: "Sec. 5, zeta_M = 5000"}
  filter_time_constant: {value: 0.005, source: paper, ref: "Sec. 5, gamma_f = 0.005 s"}
simulation:
  duration: {value: 15.0, source: paper, ref: "Figs. 4-9 (time axes 0 to 15 s)"}
  dt: {value: 0.005, source: assumed, why: "a lab choice: the teleoperation loop's 5 ms control period, one force sample per step"}
