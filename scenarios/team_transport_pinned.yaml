# yaml-language-server: $schema=scenario.schema.json
# Delayed velocity consensus with robot 0 pinned to the reference velocity.
extends: team_transport.yaml
title: "Three robots carry a payload: consensus pinned to the reference"
description: >-
  As the consensus run, but robot 0 also knows the payload's reference velocity and is pulled towards it; the ring
  then carries that velocity to the others.
changes:
  bases.law: pinned
