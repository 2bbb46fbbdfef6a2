# yaml-language-server: $schema=scenario.schema.json
# The default team run with the bases on delayed velocity consensus (paper 2 eq. 61) instead of tracking.
extends: team_transport.yaml
title: "Three robots carry a payload: the bases agree on a velocity over a delayed ring"
description: >-
  As the default run, but every base steers its look-ahead point by what it hears of its neighbour's velocity,
  0.2 s late, over paper 2's directed ring; no base knows where the formation should be.
changes:
  bases.law: consensus
