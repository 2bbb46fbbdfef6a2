# yaml-language-server: $schema=scenario.schema.json
# The default team run with a squeeze f_d: an internal force that holds the payload without moving it.
extends: team_transport.yaml
title: "Three robots carry a payload: a 20 N squeeze"
description: >-
  As the default run, but every robot also pushes 20 N towards the grasps' centroid: an internal force in the null
  space of the grasp map, which changes the forces at the grasps and not the payload's path.
changes:
  distribution.squeeze: {value: 20.0, source: assumed, why: "a lab choice: 20 N per grasp, well above the forces that move the 5 kg payload (below 1 N); paper 2 uses f_d = 0"}
