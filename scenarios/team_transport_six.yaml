# yaml-language-server: $schema=scenario.schema.json
# Six robots round a larger plate.
extends: team_transport.yaml
title: "Six robots carry a payload"
description: >-
  As the default run with six robots, 60 degrees apart round a 2 m plate; the same laws, the grasp map now 3 x 12
  with a 9-dimensional null space of internal forces.
changes:
  team.count: {value: 6, source: assumed, why: "the lab's largest team (paper 2 uses 3)"}
  team.grasp_radius: {value: 0.9, source: assumed, why: "a lab choice: the six arm bases stand 2.9 m from the centre, 2.9 m apart"}
  payload.side: {value: 2.0, source: assumed, why: "a lab choice: a 2 m plate reaches the six grasps"}
