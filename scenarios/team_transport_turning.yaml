# yaml-language-server: $schema=scenario.schema.json
# The default team run with the payload's heading swaying too: the moment row of the grasp map at work.
extends: team_transport.yaml
title: "Three robots carry a payload that turns"
description: >-
  As the default run, but the payload's heading sways by 0.1 rad with the path: every robot now also pushes its
  share of the moment, across its radius, so the robots' forces are no longer alike.
changes:
  reference.heading_amplitude: {value: 0.1, source: assumed, why: "paper 2's object does not turn; 0.1 rad (6 degrees) with the sideways sway exercises the moment row of the lab's grasp map"}
