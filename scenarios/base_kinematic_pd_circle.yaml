# The kinematic-only baseline (not in the thesis, which promises a comparison but shows none,
# digest G18/C17): the same backstepping command tracked by a PD loop on the velocity error,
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
      K1: {value: 2.0, source: assumed, why: "the same kinematic gains as S8-1 (digest 5.4)"}
      K2: {value: 4.0, source: assumed, why: "the same kinematic gains as S8-1 (digest 5.4)"}
      K3: {value: 4.0, source: assumed, why: "the same kinematic gains as S8-1 (digest 5.4)"}
    kp:
      v: {value: 250.0, source: assumed, why: "a lab choice: the sliding-mode run's K_s, for a like-for-like comparison"}
      omega: {value: 17.0, source: assumed, why: "a lab choice: the sliding-mode run's K_s"}
    kd:
      v: {value: 5.0, source: assumed, why: "a lab choice: a little damping of the velocity error's rate"}
      omega: {value: 0.3, source: assumed, why: "a lab choice: a little damping of the velocity error's rate"}
    torque_limit: {value: 20.0, source: assumed, why: "the same limit as S8-1"}
