# yaml-language-server: $schema=scenario.schema.json
# The rich run of contact_estimation.yaml with a noisy force sensor: the forgetting factor alpha keeps the
# estimator's gain up, so it converges faster, and passes more of the noise into the estimate
# (sources.html#teleoperation).
extends: contact_estimation.yaml
title: "Identifying a contact online: a noisy force sensor, and what forgetting trades"
description: >-
  The rich run with 2 N of sensor noise: with paper 2's alpha = 0.02 1/s the estimates average the noise well
  but the stiffnesses are still creeping at 15 s; a larger alpha converges faster and leaves a noisier estimate.
changes:
  sensor.noise: {value: 2.0, source: assumed, why: "a lab choice: 2 N, a tenth of the rich run's peak force (about 20 N on axis 1), a poor but plausible wrist sensor"}
  sensor.seed: {value: 1, source: assumed, why: "a lab choice: one fixed noise record (change it to see another)"}
