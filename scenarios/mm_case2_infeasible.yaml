# S8-4 as the thesis states it: the start (3, 3, 3) m is 2 m above what the arm can reach (sources.html#case-ii-reach).
# The controller does "its best effort" (claim C14): the run must stay bounded (no NaN, torques at their
# limits at most, CMAC weights bounded), not accurate.
extends: mm_case2_corners.yaml
title: "S8-4, Case II as printed: the path starts 2 m out of reach"
description: >-
  The same square at the thesis's height of 3 m, which the arm cannot reach: the end effector
  stays at the top of its reach and the horizontal motion goes on.
changes:
  reference.start.z: {value: 3.0, source: thesis, ref: "section 8.5 Case II: the end effector starts at (x=3, y=3, z=3)"}
