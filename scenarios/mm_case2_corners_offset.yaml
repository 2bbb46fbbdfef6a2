# S8-4 (height scaled into reach) from an offset start (sources.html#offset-starts).
extends: mm_case2_corners.yaml
title: "S8-4 from an offset start: the cornered path, starting off it"
description: >-
  As the scaled Case II, but the base starts 0.1 m behind and 0.1 m to the right, turned 0.2 rad.
changes:
  initial.q.x: {value: 2.5581, source: assumed, why: "an offset start shows convergence (sources.html#offset-starts): 0.1 m behind the Case II start"}
  initial.q.y: {value: 2.9, source: assumed, why: "an offset start shows convergence (sources.html#offset-starts): 0.1 m to the right"}
  initial.q.theta: {value: 0.2, source: assumed, why: "an offset start shows convergence (sources.html#offset-starts): turned 0.2 rad"}
