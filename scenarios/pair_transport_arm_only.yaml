# yaml-language-server: $schema=scenario.schema.json
# A baseline for the thesis's split (section 6.3): the follower's base held, its arm alone complies.
extends: pair_transport.yaml
title: "Baseline: the follower complies with its arm only"
description: >-
  The default run with the follower's base held (v_ref = omega_ref = 0): its arm alone takes the admittance's
  twist, by damped least squares, until it stretches out.
changes:
  follower.redundancy: arm_only
