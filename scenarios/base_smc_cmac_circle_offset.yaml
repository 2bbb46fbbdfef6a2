# S8-1 from an offset start (sources.html#offset-starts): the thesis starts on the path, so its "convergence"
# shows only disturbance rejection; here the base starts behind, to the right and turned.
extends: base_smc_cmac_circle.yaml
title: "S8-1 from an offset start: the base on a circle, sliding mode with the CMAC"
description: >-
  As S8-1, but the base starts 0.2 m behind and 0.2 m to the right of the reference, turned
  0.3 rad to the left, and at rest.
changes:
  initial_offset.along: {value: -0.2, source: assumed, why: "the thesis starts on the path; an offset start shows convergence (sources.html#offset-starts)"}
  initial_offset.lateral: {value: -0.2, source: assumed, why: "the thesis starts on the path; an offset start shows convergence (sources.html#offset-starts)"}
  initial_offset.heading: {value: 0.3, source: assumed, why: "the thesis starts on the path; an offset start shows convergence (sources.html#offset-starts)"}
