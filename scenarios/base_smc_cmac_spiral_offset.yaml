# S8-2 from an offset start (sources.html#offset-starts).
extends: base_smc_cmac_spiral.yaml
title: "S8-2 from an offset start: the base on a spiral, sliding mode with the CMAC"
description: >-
  As S8-2, but the base starts 0.2 m behind and 0.2 m to the right of the reference, turned
  0.3 rad to the left, and at rest.
changes:
  initial_offset.along: {value: -0.2, source: assumed, why: "the thesis starts on the path; an offset start shows convergence (sources.html#offset-starts)"}
  initial_offset.lateral: {value: -0.2, source: assumed, why: "the thesis starts on the path; an offset start shows convergence (sources.html#offset-starts)"}
  initial_offset.heading: {value: 0.3, source: assumed, why: "the thesis starts on the path; an offset start shows convergence (sources.html#offset-starts)"}
