# yaml-language-server: $schema=scenario.schema.json
# A baseline for the thesis's split (section 6.3): the follower's arm held, its base alone complies.
extends: pair_transport.yaml
title: "Baseline: the follower complies with its base only"
description: >-
  The default run with the follower's arm joints held (dq_ref = 0): its base alone moves the end effector, as
  a look-ahead point, and the end effector's angle follows the heading.
changes:
  follower.redundancy: base_only
