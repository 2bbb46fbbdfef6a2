# yaml-language-server: $schema=scenario.schema.json
# The default team run with a skewed weight matrix Q: robot 2 weighted three times as heavily carries a third as much.
extends: team_transport.yaml
title: "Three robots carry a payload: a skewed Q shifts the load"
description: >-
  A straight carry (no sway) with robot 2's weight in Q at 3: the weighted pseudo-inverse gives it a third of
  robot 1's share of the force along the path, and the payload's path does not change.
changes:
  distribution.weights: {value: [1.0, 1.0, 3.0], source: assumed, why: "a lab choice: robot 2 weighted three times, so its share of a force is 1/3 of each other robot's (paper 2 uses Q = I)"}
  reference.amplitude: {value: 0.0, source: assumed, why: "a straight carry, so that each robot's share is set by the weights alone (with a sway, the moment balance of the skewed shares moves force between the axes)"}
