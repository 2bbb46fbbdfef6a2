"""Per-step cost of the lab engine (lab issue 12): the NumPy reference path against the float twin, a 50 s run,
and what a coarser step costs in accuracy.

    .venv/bin/python bench/pair_lab_engine.py [--quick]
    node bench/pyodide_python.mjs bench/pair_lab_engine.py        (the bundled Pyodide 0.17.1, after a build;
                                                                  MMLAB_SITE=DIR for a site built elsewhere)

The default world (mmlab.sim.pymunk_world.default_config: two robots, dt = 5 ms, RK4) under bench/pymunk_world.py's
torque schedule (small torques whose sign flips every 5 s; as a function of time here, so that every step size
sees the same torques).  Prints the cost per step of both paths (the best of a few repeats, wall and process
time), the wall time of a 50 s run on the fast path, a fingerprint of a 2 s run (to compare the runtimes), and,
in CPython, the accuracy cost of dt = 10, 20 and 25 ms against the 5 ms run over 50 s: the largest distance
between the beam's centres at common times, the largest difference of its heading, and the largest difference of
the grasp wrenches averaged over the coarse step (the 5 ms run's step averages averaged over the same window).
In Pyodide it skips the accuracy runs (the same arithmetic as CPython's) and times the reference on 50 steps.
No assertions (timings are not tested; tests/core/test_kernel.py holds the two paths equal).

Measured 2026-05 on the development container (2 shared cores; the quietest of several runs, wall time):

    CPython 3.11, NumPy 2.4: per step 4.3 ms reference, 157 us fast (27.5x); a 50 s run (10000 steps) 1.49 s
        fast, 76 s reference (under load; 43 s of process time).
    Pyodide 0.17.1 (Python 3.8.2, NumPy 1.17.5): per step 14 ms reference, 570 us fast via step() (25x); a 50 s
        run() on the fast path 5.1 s at dt 5 ms, 2.6 s at 10 ms, 1.26 s at 20 ms, 1.01 s at 25 ms.  The 2 s
        fingerprint equals CPython's to 8e-14 (relative 7e-15).
    Accuracy against the 5 ms run (CPython), open loop under the schedule, first 10 s: dt 10 / 20 / 25 ms move
        the beam's centre by 3.4e-8 / 6.8e-7 / 1.8e-6 m and the wrenches by 2.3e-6 / 4.5e-5 / 1.2e-4 N (5 ms
        against 2.5 ms: 1.9e-9 m, 1.3e-7 N).  Over 50 s the open-loop run is chaotic (the passive elbows spin
        through their singularities, grasp forces spike to 1.4 kN): 5 ms and 2.5 ms end 5.7 m apart, so no
        step reproduces it.  With the arms held by joint PD (a stand-in closed loop, 50 s): 1.9e-4 / 5.6e-4 /
        7.4e-4 m and 1.1e-2 / 3.2e-2 / 4.2e-2 N (largest grasp force 0.79 N), 5 ms against 2.5 ms 9.8e-5 m and
        5.5e-3 N: there the differences grow about linearly with dt, the sampled (held) PD command's effect,
        not RK4's.
"""
import math
import os
import sys
import time

try:
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "py_core"))
except NameError:  # run as a string (bench/pyodide_python.mjs): py_core is on the path already
    pass

import numpy as np  # noqa: E402

from mmlab.sim.pair_lab_engine import LabPairWorld  # noqa: E402
from mmlab.sim.pymunk_world import default_config  # noqa: E402

DURATION = 50.0
_TAU = np.array([[0.3, 0.2, 0.02, -0.01], [0.25, 0.27, -0.01, 0.02]])  # bench/pymunk_world.py's
FLIP = 5.0  # s
IN_PYODIDE = sys.platform == "emscripten"
QUICK = "--quick" in sys.argv[1:]


def torques(dt, duration):
    """bench/pymunk_world.py's schedule at step dt: _TAU, its sign flipped every FLIP seconds (a table)."""
    steps = int(round(duration / dt))
    return np.array([_TAU * (1.0 if int(math.floor(i * dt / FLIP + 1e-9)) % 2 == 0 else -1.0) for i in range(steps)])


def config_at(dt):
    config = default_config()
    config["dt"] = dt
    return config


def per_step(fast, steps, repeats):
    """Best wall and process time per step [us] of ``steps`` steps via step(), over ``repeats`` fresh worlds."""
    table = torques(0.005, steps * 0.005)
    walls, cpus = [], []
    for _ in range(repeats):
        world = LabPairWorld(fast=fast)
        wall, cpu = time.perf_counter(), time.process_time()
        for i in range(steps):
            world.step(table[i])
        walls.append(time.perf_counter() - wall)
        cpus.append(time.process_time() - cpu)
    return min(walls) / steps * 1e6, min(cpus) / steps * 1e6


def held_arms(dt):
    """A stand-in for a closed loop (the page's controller is not this module's): the schedule's track torques,
    and joint PD holding each arm at its start (KP, KD), as a callable ``torques(t, state)``."""
    start = {}

    def control(t, state):
        i = int(round(t / dt))
        if "q" not in start:
            start["q"] = state["q"][:, 3:5].copy()
        tau = np.empty((2, 4))
        tau[:, :2] = _TAU[:, :2] * (1.0 if int(math.floor(i * dt / FLIP + 1e-9)) % 2 == 0 else -1.0)
        tau[:, 2:] = -KP * (state["q"][:, 3:5] - start["q"]) - KD * state["nu"][:, 2:4]
        return tau

    return control


KP, KD = 20.0, 4.0  # N m/rad, N m s/rad: the arms held near their start (a lab choice for the stand-in loop)


def timed_run(dt, duration=DURATION, fast=True, closed=False):
    world = LabPairWorld(config_at(dt), fast=fast)
    wall, cpu = time.perf_counter(), time.process_time()
    out = world.run(held_arms(dt) if closed else torques(dt, duration), duration)
    return out, time.perf_counter() - wall, time.process_time() - cpu


def fingerprint():
    """The state after a 2 s run from a start velocity, to compare CPython and Pyodide digit for digit."""
    world = LabPairWorld()
    world.set_velocity(np.random.RandomState(7).uniform(-0.3, 0.3, 11))
    out = world.run(torques(0.005, 2.0), 2.0)
    values = list(out["beam"][-1]) + list(out["wrench_world"][-1].ravel()) + [out["energy"][-1]]
    return " ".join(repr(float(v)) for v in values)


def accuracy(reference, dt_ref, coarse, dt):
    """(max |beam centre difference| [m], max |heading difference| [rad], max |wrench difference| [N or N m],
    largest wrench [N]) at the coarse run's sample times."""
    ratio = int(round(dt / dt_ref))
    beam_ref = reference["beam"][::ratio]
    centre = np.hypot(*(coarse["beam"][:, :2] - beam_ref[:, :2]).T).max()
    heading = np.abs(coarse["beam"][:, 2] - beam_ref[:, 2]).max()
    wrench_ref = reference["wrench_world"][1:].reshape(-1, ratio, 2, 3).mean(axis=1)
    wrench = np.abs(coarse["wrench_world"][1:] - wrench_ref).max()
    return centre, heading, wrench, np.abs(reference["wrench_world"][1:, :, :2]).max()


def main():
    runtime = "Pyodide" if IN_PYODIDE else "CPython"
    print("lab engine ({} {}, NumPy {}), two robots, dt 5 ms, RK4".format(
        runtime, sys.version.split()[0], np.__version__))
    ref_steps = 50 if IN_PYODIDE or QUICK else 200
    slow = per_step(False, ref_steps, 3)
    fast = per_step(True, 1000 if not QUICK else 200, 5)
    if IN_PYODIDE:  # its process_time is not this run's CPU time
        print("  per step, step(): reference (NumPy) {:.0f} us wall, fast (floats) {:.0f} us wall: {:.1f}x".format(
            slow[0], fast[0], slow[0] / fast[0]))
    else:
        print("  per step, step(): reference (NumPy) {:.0f} us wall ({:.0f} us process), fast (floats) {:.0f} us "
              "wall ({:.0f} us process): {:.1f}x".format(slow[0], slow[1], fast[0], fast[1], slow[0] / fast[0]))
    for dt in (0.005, 0.01, 0.02, 0.025):
        _, wall, cpu = timed_run(dt)
        process = "" if IN_PYODIDE else " ({:.2f} s process)".format(cpu)
        print("  fast path, {:g} s run at dt {:g} ms ({} steps), run(): {:.2f} s wall{}, {:.0f} us per step".format(
            DURATION, dt * 1e3, int(round(DURATION / dt)), wall, process, wall / round(DURATION / dt) * 1e6))
    print("  fingerprint of a 2 s run (beam pose, wrenches, energy): " + fingerprint())
    if IN_PYODIDE or QUICK:
        return
    _, wall, cpu = timed_run(0.005, fast=False)
    print("  reference path, {:g} s run at dt 5 ms: {:.1f} s wall ({:.1f} s process)".format(DURATION, wall, cpu))
    for closed, label in ((False, "open loop, the torque schedule"),
                          (True, "tracks on the schedule, arms held by joint PD (a stand-in closed loop)")):
        reference = timed_run(0.005, closed=closed)[0]
        finer = timed_run(0.0025, closed=closed)[0]
        print("  accuracy, {} (the beam's centre travels up to {:.2f} m; largest grasp force {:.2f} N):".format(
            label, np.hypot(*(reference["beam"][:, :2] - reference["beam"][0, :2]).T).max(),
            np.abs(reference["wrench_world"][1:, :, :2]).max()))
        runs = [(dt, timed_run(dt, closed=closed)[0]) for dt in (0.01, 0.02, 0.025)]
        for horizon in (10.0, DURATION):
            def cut(out, dt):
                return {key: value[:int(round(horizon / dt)) + 1] for key, value in out.items()}

            rows = [(0.005, accuracy(cut(finer, 0.0025), 0.0025, cut(reference, 0.005), 0.005), "2.5 ms")]
            rows += [(dt, accuracy(cut(reference, 0.005), 0.005, cut(out, dt), dt), "5 ms") for dt, out in runs]
            for dt, (centre, heading, wrench, _), against in rows:
                print("    first {:g} s, dt {:g} ms against {}: beam centre {:.1e} m, heading {:.1e} rad, "
                      "wrench {:.1e} N".format(horizon, dt * 1e3, against, centre, heading, wrench))
        for dt, out in runs:
            print("    dt {:g} ms: max grasp residual {:.1e} m".format(
                dt * 1e3, np.abs(out["grasp_residual"][..., :2]).max()))


if __name__ in ("__main__", "builtins"):  # builtins: run as a string by bench/pyodide_python.mjs
    main()
