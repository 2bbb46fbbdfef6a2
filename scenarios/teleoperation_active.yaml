# yaml-language-server: $schema=scenario.schema.json
# The default teleoperation run with paper 2's printed environment: B_e = [50, -30], a negative damping on axis 2.
extends: teleoperation.yaml
title: "Paper 2's environment as printed: a negative damping on axis 2 drives the master's target away"
description: >-
  As the default run, with the environment's damping on axis 2 at paper 2's -30 N s/m. An environment with negative
  damping gives energy to whatever touches it; the master's target model, which feels the predicted force without
  delay, inherits the negative damping and runs away whatever the delay.
changes:
  environment.damping: {value: [50.0, -30.0], source: paper, ref: "Sec. 5, B_e = [50, -30] (printed)"}
  simulation.compare_engine: none
