# yaml-language-server: $schema=scenario.schema.json
# The contact of contact_estimation.yaml, poorly excited: axis 1 moves along one small sine only, and the motion
# stops at 5 s.  Paper 2's estimator as there; the run lasts long enough to watch forgetting wind the unexcited
# covariance up to its cap (sources.html#teleoperation).
extends: contact_estimation.yaml
title: "Identifying a contact online: a poor excitation that stops at 5 s, and the covariance winds up"
description: >-
  Axis 1 moves along one 1 cm sine and everything stops at 5 s: axis 1's damping and stiffness creep and stay far
  from the truth, while axis 2, richly excited, converges as before; once nothing moves, forgetting grows the
  covariance by e every 50 s until its largest eigenvalue reaches the cap and stops there.
changes:
  excitation.axis_1.amplitude: {value: 0.01, source: assumed, why: "a lab choice: a tenth of the rich run's 0.1 m, so axis 1's displacement (1 cm) and velocity (1.9 cm/s) excite K1 and B1 little"}
  excitation.axis_1.amplitude2: {value: 0.0, source: assumed, why: "a lab choice: one frequency only on axis 1"}
  excitation.stop_time: {value: 5.0, source: assumed, why: "a lab choice: the motion stops at 5 s; after it there is nothing to learn and forgetting winds the covariance up"}
  simulation.duration: {value: 120.0, source: assumed, why: "measured on this file: axis 1's lambda_max(Gamma) is 912 when the motion stops and, growing by e every 1 / alpha = 50 s, passes the cap 5000 at 90.9 s; 120 s shows it held there"}
  simulation.dt: {value: 0.02, source: assumed, why: "measured on this file: the 120 s run costs 1.7 s of CPython at 5 ms and 0.5 s at 20 ms, 3.2 s at 20 ms in the page's bundled Pyodide 0.17.1; at 20 ms the estimates stay within 0.7 (B2, in the first second) and 0.15 (B1, K1) of the 5 ms run's and the cap is passed at 90.9 s instead of 90.6 s (dt < nu = 0.1 keeps Gamma positive definite)"}
