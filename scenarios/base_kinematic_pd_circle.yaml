# The kinematic-only baseline (not in the thesis, which promises a comparison but shows none,
# sources.html#baselines): the same backstepping command tracked by a PD loop on the velocity error,
# with no model and no learning, on the S8-1 circle with its disturbances and heavier robot.
extends: base_smc_cmac_circle.yaml
title: "Baseline: kinematic backstepping with a PD velocity loop"
description: >-
  The S8-1 run with the torque loop replaced by a PD on the velocity error: what the kinematic
  law alone achieves when the robot has mass, friction and disturbances.
changes:
  controller:
    type: kinematic_pd
    gains:
      K1: {value: 2.0, source: assumed, why: "the same kinematic gains as S8-1 (sources.html#kanayama-law)"}
      K2: {value: 4.0, source: assumed, why: "the same kinematic gains as S8-1 (sources.html#kanayama-law)"}
      K3: {value: 4.0, source: assumed, why: "the same kinematic gains as S8-1 (sources.html#kanayama-law)"}
    kp:
      v: {value: 250.0, source: assumed, why: "a lab choice: the sliding-mode run's K_s, for a like-for-like comparison"}
      omega: {value: 17.0, source: assumed, why: "a lab choice: the sliding-mode run's K_s"}
    kd:
      v: {value: 5.0, source: assumed, why: "a lab choice: a little damping of the velocity error's rate"}
      omega: {value: 0.3, source: assumed, why: "a lab choice: a little damping of the velocity error's rate"}
    torque_limit: {value: 20.0, source: assumed, why: "the same limit as S8-1"}
  disturbance:
    angular_frequency: {value: 2.0, source: assumed, why: "the same disturbance as S8-1, for a like-for-like comparison (sources.html#disturbances)"}
    amplitude:
      tau_R: {value: 0.5, source: assumed, why: "the same disturbance as S8-1, for a like-for-like comparison (sources.html#disturbances)"}
      tau_L: {value: 0.5, source: assumed, why: "the same disturbance as S8-1, for a like-for-like comparison (sources.html#disturbances)"}
    phase:
      tau_R: {value: 0.0, source: assumed, why: "the same disturbance as S8-1: the right track's sine is the time reference (sources.html#disturbances)"}
      tau_L: {value: 0.7854, source: assumed, why: "the same disturbance as S8-1, pi/4: the tracks an eighth of a period apart push the base and turn it (sources.html#disturbances)"}
