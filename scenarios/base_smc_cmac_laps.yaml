# Thesis section 8.3: the base "commanded to repeat the operation" still converges. Three laps of
# the S8-1 circle from the offset start with a CMAC that starts empty and learns online, so the
# lap-by-lap error shows what it learned (claim C9).
extends: base_smc_cmac_circle_offset.yaml
title: "Repeated laps: the CMAC learning lap by lap"
description: >-
  Three laps of the 1 m circle from an offset start. The CMAC starts with zero weights and
  adapts online; the error of each lap is listed in the metrics.
changes:
  controller.cmac.pretraining: none
  simulation.duration: {value: 75.4, source: assumed, why: "a lab choice: three laps of 25.13 s (2 pi / 0.25 rad/s)"}
