"""The master arm's tracking error against the control step (lab issue 14): a convergence table for choosing dt.

The paper's master (params.master_preset("master-paper2")) under the master's adaptive robust law
(control.teleoperation.MasterController: Gamma_m = diag(2, 2, 4, 4), k_m1 = 150 /s, K_p = (75, 37.5) N s/m,
paper 2) tracks the target model (M_d = 2 kg, C_d = 0.4 N s/m, G_d = 0) driven by the paper's operator force
F_h = [0.5 sin(pi t), sin(pi t)] N for 15 s.  The target's force is eq. 36's prediction mode with T = 0 and converged
estimates of the default environment (B_e = [50, 30] N s/m, K_e = [50, 10] N/m, k_f = 0.1, k_m = 10): without it the
target leaves the arm's 0.2 m reach within a second (the arm goes singular at 0.645 s, measured at dt 5 ms).
The loop at each step t: F_h(t); the target's force at its state; x_md''(t) from it; the controller's torque;
the plant (RK4, torque and F_h held) and the target (step_with, RK4) advanced by dt.

Assumed (paper 2 does not state them; chosen here, the lead's to keep or change): theta_m's box
[0.2, 0.1, 0.0, 0.05] .. [0.8, 0.4, 0.02, 0.3] (about half to twice the true [0.415, 0.2025, 0.005, 0.15]),
theta_m_hat(0) "off" = [0.3, 0.15, 0.008, 0.1] (-28 %, -26 %, +60 %, -33 %), sigma_m = 100 N m/s (the robust gain
h^2 / (4 sigma) is then about 517 N s/m; a decade sweep at 5 ms: sigma 10 diverges, 30 to 1e5 run with the error
growing with sigma), the master's start q = (pi/4, pi/2) (x_m0 = (0, 0.141) m, the links at right angles).

Columns: the peak |e_m| = |x_m - x_md| [m] over the 15 s run (and over its last 10 s), for the corrected law from
the true estimate and from the off one, paper 2's printed sign (+phi_m s_m) from the off one, and the true
parameters held (Gamma_m = 0: no adaptation, the sampled loop's own error); "div @ t" where a run diverged (a
non-finite or singular step).  Wall time per step of the corrected law's run (CPython).

    .venv/bin/python bench/master_arm.py

Measured 2026-12 on the development container (CPython 3.11; wall times move with the shared cores' load):

    dt [ms] | true start          | off start           | printed, off        | Gamma = 0           | us/step
      0.5   | 1.88e-06 (1.67e-06) | 2.16e-05 (2.22e-06) | 7.42e-04 (1.19e-04) | 1.51e-07 (1.26e-07) |  84
      1     | 2.64e-06 (2.41e-06) | 2.18e-05 (2.98e-06) | 6.20e-04 (1.68e-04) | 2.99e-07 (2.48e-07) |  72
      2     | 5.57e-06 (4.06e-06) | 2.27e-05 (4.74e-06) | 7.56e-04 (1.68e-04) | 5.82e-07 (4.83e-07) |  80
      5     | 2.14e-05 (9.18e-06) | 5.24e-05 (3.79e-05) | 6.58e-04 (1.77e-04) | 1.34e-06 (1.11e-06) |  73
      10    | div @ 0.40 s        | div @ 1.42 s        | div @ 4.53 s        | 2.28e-06 (1.88e-06) |   -
    estimates inside the box at every step of every run (all three adaptive columns); the off start's final
    estimate: [0.3025, 0.2179, 0.008, 0.1385] at 0.5 ms, [0.4149, 0.4, 0.0, 0.1319] at 5 ms.
    sigma sweep at 5 ms (true start | off start): 10: div @ 0.29 s | div @ 1.90 s;  30: 1.24e-05 | 3.12e-05;
    100: 2.14e-05 | 5.24e-05;  1000: 7.76e-05 | 5.25e-05;  1e5: 7.73e-05 | 7.14e-05.
    The whole script: 19 s.

Reading: the corrected law stays within paper 2's "about 1e-5 m" at 5 ms from the true estimate (2.1e-5 m peak,
9.2e-6 m after 5 s) and within 5.3e-5 m from the off one, whose start transient (the wrong gravity estimate)
dominates at small dt; with Gamma_m = 0 the error is first order in dt (the torque held over a step while the
target's acceleration changes within it).  The estimates never converge to the truth (the 1 cm motion does not
excite all four parameters) and, at 5 ms, a2 drifts to its upper bound.  At 10 ms the law diverges, and with
Gamma_m = 0 it runs: the adaptation is what limits the step.  At the start pose ||phi_m|| = 696 (its a3 row, the
gravity column g c12 / L1 seen through J^-T, is 490 N per kg m^2 on each axis), so the loop
M_c s' = phi_m^T theta_tilde, theta_tilde' = -Gamma_m phi_m s rings at sqrt(eig(M_c^-1 phi_m^T Gamma_m phi_m)) =
308 rad/s: omega dt = 1.5 at 5 ms, 3.1 at 10 ms (an explicit step of an oscillator needs omega dt below about 2).
The same fast adaptation acts like an integral term on any force the model leaves out: with the law's -F_h removed
(measured, a scratch copy) the peak error at 1 ms rose only from 2.64e-6 to 3.36e-6 m, where the static estimate
1 N / ((K_p + h^2 / (4 sigma)) k_m1) is 1.1e-5 m; so theta_m_hat tracks the sampled loop's force errors, not only
the arm's parameters, and drifts (a2 to its bound at 5 ms).  The printed sign does not diverge up to 5 ms (the
projection holds the estimates in the box) but drives them to the box's faces and is 12 to 34 times worse than the
corrected law from the same start; at 10 ms it too diverges (4.5 s).
"""
from __future__ import annotations

import math
import os
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "py_core"))

from mmlab.control import teleoperation as tele  # noqa: E402
from mmlab.model import master_arm as arm  # noqa: E402
from mmlab.params import master_preset  # noqa: E402
from mmlab.sim.master_arm import MasterPlant  # noqa: E402

PARAMS = master_preset("master-paper2")
LOWER = (0.2, 0.1, 0.0, 0.05)
UPPER = (0.8, 0.4, 0.02, 0.3)
OFF = (0.3, 0.15, 0.008, 0.1)
GAMMA = (2.0, 2.0, 4.0, 4.0)
K_M1 = (150.0, 150.0)
K_P = (75.0, 37.5)
SIGMA = 100.0
Q0 = (math.pi / 4, math.pi / 2)
THETA_E = (50.0, 30.0, 50.0, 10.0, 0.0, 0.0)
K_F, K_M = 0.1, 10.0
DURATION = 15.0


def track(dt, initial=None, printed_sign=False, gamma=GAMMA, sigma=SIGMA, duration=DURATION):
    """One run; returns dict(peak, late (after 5 s), inside (estimates in the box at every step), estimate,
    diverged (time or None), seconds)."""
    plant = MasterPlant(PARAMS, Q0, dt)
    x0, _ = plant.end_effector()
    target = tele.TargetModel((2.0, 2.0), (0.4, 0.4), (0.0, 0.0), x0)
    control = tele.MasterController(PARAMS, LOWER, UPPER, gamma, K_M1, K_P, sigma, initial=initial,
                                    printed_sign=printed_sign)
    peak, late, inside = 0.0, 0.0, True
    start = time.perf_counter()
    for k in range(int(round(duration / dt))):
        t = k * dt
        f_h = tele.human_force(t)

        def force_of_state(x, v):
            f_e = tele.predicted_force(THETA_E, (x[0] - x0[0], x[1] - x0[1]), v, K_M)
            return (f_h[0] - K_F * f_e[0], f_h[1] - K_F * f_e[1])

        a_md = target.acceleration_for(force_of_state(target.position, target.velocity))
        try:
            command = control.command(plant.q, plant.qd, target.position, target.velocity, a_md, f_h, dt)
            plant.step(command.torque, f_h)
        except (ValueError, OverflowError):
            return dict(diverged=t, peak=math.inf, late=math.inf, inside=inside, estimate=None, seconds=None)
        error = math.hypot(*command.error)
        if not error < 1.0:
            return dict(diverged=t, peak=math.inf, late=math.inf, inside=inside, estimate=None, seconds=None)
        inside = inside and all(lo <= v <= hi for v, lo, hi in zip(command.estimate, LOWER, UPPER))
        peak = max(peak, error)
        if t >= 5.0:
            late = max(late, error)
        target.step_with(force_of_state, dt)
    seconds = time.perf_counter() - start
    return dict(diverged=None, peak=peak, late=late, inside=inside, estimate=command.estimate,
                seconds=seconds / int(round(duration / dt)))


def cell(result):
    if result["diverged"] is not None:
        return "div @ {:.2f} s".format(result["diverged"]).ljust(19)
    return "{:.2e} ({:.2e})".format(result["peak"], result["late"])


def main():
    print("true parameters", [round(v, 6) for v in arm.true_parameters(PARAMS)], "box", LOWER, UPPER, "off", OFF,
          "sigma", SIGMA)
    print("dt [ms] | true start          | off start           | printed, off        | Gamma = 0           | us/step"
          " | estimates in box | off start's final estimate")
    for dt in (0.0005, 0.001, 0.002, 0.005, 0.01):
        true_start = track(dt)
        off = track(dt, OFF)
        printed = track(dt, OFF, printed_sign=True)
        fixed = track(dt, gamma=(0.0, 0.0, 0.0, 0.0))
        wall = "-" if true_start["seconds"] is None else "{:.0f}".format(1e6 * true_start["seconds"])
        boxed = all(r["inside"] for r in (true_start, off, printed))
        final = None if off["estimate"] is None else [round(v, 4) for v in off["estimate"]]
        print("  {:<5g} | {} | {} | {} | {} | {:>7} | {} | {}".format(1000 * dt, cell(true_start), cell(off),
                                                                      cell(printed), cell(fixed), wall, boxed, final))
    print("sigma sweep at 5 ms (true start, off start):")
    for sigma in (10.0, 30.0, 100.0, 1000.0, 1e5):
        print("  sigma {:<7g} {} | {}".format(sigma, cell(track(0.005, sigma=sigma)), cell(track(0.005, OFF,
                                                                                             sigma=sigma))))


if __name__ == "__main__":
    main()
