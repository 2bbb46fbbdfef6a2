# yaml-language-server: $schema=scenario.schema.json
# The default pair_transport run, with the leader's reference turning left after 20 s (issue 12's turning variant).
extends: pair_transport.yaml
title: "Leader and follower carry a beam: the leader turns"
description: >-
  As the default run, but after 20 s the leader's reference turns left at 0.02 rad/s, an arc of 2.5 m radius;
  the follower has to turn with it, from what its wrist feels alone.
changes:
  leader.turn_rate: {value: 0.02, source: assumed, why: "the thesis gives none; 0.02 rad/s, an arc of 2.5 m radius at 5 cm/s, 0.6 rad over the last 30 s"}
  leader.turn_start: {value: 20.0, source: assumed, why: "a lab choice: straight for the first 20 s, as the default run"}
  simulation.live.duration: {value: 30.0, source: assumed, why: "the default's 20 s would end where the turn begins; 30 s shows its first 10 s (0.2 rad), at about 2.1 s of Python in the bundled runtime (measured: bench/pair_transport.py)"}
  simulation.live.note: "measured on pair_transport_turn.yaml over its first 30 s, the 10 ms step moves the beam's path by at most 0.079 mm and the follower's |dF| by 0.053 N RMS against the 5 ms step (both in the lab engine)"
