# yaml-language-server: $schema=scenario.schema.json
# The default team run with the naive distribution: every robot pushes the whole force command.
extends: team_transport.yaml
title: "Three robots carry a payload: every robot pushes the whole command"
description: >-
  As the default run, but without the weighted pseudo-inverse: every robot applies the whole force the
  object-level law asks for, and none is given its share of the moment. The team pushes three times what the law
  asked: watch the forces at the grasps from the first step.
changes:
  distribution.mode: naive
  # no comparison: the blow-up runs its own course in each engine within a few steps, and pymunk's reaches 1e10 m
  simulation.compare_engine: none
