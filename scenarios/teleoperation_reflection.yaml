# yaml-language-server: $schema=scenario.schema.json
# The default teleoperation run with classical force reflection: the slaves send back the measured force, which the
# operator feels T late, in place of the estimate from which the master predicts it.
extends: teleoperation.yaml
title: "One master, three slaves, 0.5 s each way: the measured force reflected back, felt 0.5 s late"
description: >-
  As the default run, but the slaves send the force they measure and the master's target model feels it when it
  arrives. The environment's damping and stiffness now act on the target a whole round trip (2 T = 1 s) late.
changes:
  channel.feedback: reflection
  simulation.compare_engine: none
