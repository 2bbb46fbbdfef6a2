# S8-3 from an offset start (sources.html#offset-starts): the robot starts 10 cm behind and 10 cm to the right of where
# the thesis's start puts it, turned 0.2 rad, so the end effector must first converge onto the curve.
extends: mm_case1_smooth.yaml
title: "S8-3 from an offset start: the end effector converging onto the smooth curve"
description: >-
  As Case I, but the base starts 0.1 m behind and 0.1 m to the right, turned 0.2 rad: the end
  effector begins about 0.15 m from the reference and converges onto it.
changes:
  initial.q.x: {value: 0.5581, source: assumed, why: "an offset start shows convergence (sources.html#offset-starts): 0.1 m behind the Case I start"}
  initial.q.y: {value: 0.4, source: assumed, why: "an offset start shows convergence (sources.html#offset-starts): 0.1 m to the right"}
  initial.q.theta: {value: 0.2, source: assumed, why: "an offset start shows convergence (sources.html#offset-starts): turned 0.2 rad"}
