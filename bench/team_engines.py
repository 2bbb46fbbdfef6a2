"""Per-step cost of the pin-grasp teams (lab issue 13) in both planar engines, in CPython: the lab engine's fast
path (plain floats) and its NumPy reference, and pymunk.

    .venv/bin/python bench/team_engines.py [--quick]

The worlds are tests/core/team_worlds.py's: N = 3 and N = 6 robots of preset planar-thesis evenly round a 1 m
square plate, facing its centre, elbows bent, each end effector pinned to the plate (dt 5 ms; pymunk 5 substeps of
1 ms, 10 iterations), under that module's time-varying torques (PRESET_TORQUES).  Prints, per world, the best wall
and process time per step over a few fresh worlds via step() (the lab engine's paths and pymunk's), the fast path's
run() of 15 s (the page's live re-run of 3 robots), and for comparison the pair (the default world, two rigid
grasps).  No assertions (timings are not tested; tests/core/test_kernel.py holds the two lab paths equal).

Measured on the development container (2 shared cores, other helpers' jobs running, load about 2.8; the
quietest of four runs; wall time per step via step(), process time in brackets):

    pair (2 rigid):  lab fast 184 us (154), lab reference 3.9 ms (3.9 ms), pymunk 467 us (466)
    3 pins:          lab fast 194 us (193), lab reference 4.8 ms (4.7 ms), pymunk 651 us (651)
    6 pins:          lab fast 314 us (314), lab reference 7.0 ms (7.0 ms), pymunk 1.18 ms (1.17 ms)
    run() of 15 s (3000 steps) on the fast path: 3 pins 0.54 s (179 us per step), 6 pins 0.98 s (326 us)

(Over 15 s the open-loop torques wind the elbows through their singularities, so the run is a timing only: its
largest pin residual, printed, is 2.3e-7 m for 3 pins and 7e-8 m for 6, against 2e-11 m over the tests' 3 s.)
"""
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "py_core"))
sys.path.insert(0, os.path.join(HERE, "..", "tests", "core"))

import numpy as np  # noqa: E402

from mmlab.sim.pair_lab_engine import LabPairWorld  # noqa: E402
from mmlab.sim.pymunk_world import PymunkPairWorld, default_config, pymunk_available  # noqa: E402
from team_worlds import PRESET_TORQUES, ring_config, torque_table  # noqa: E402

QUICK = "--quick" in sys.argv[1:]
LIVE = 15.0  # s: the page's live re-run of the team


def per_step(make, table, repeats):
    """Best wall and process time per step [us] of len(table) steps via step(), over ``repeats`` fresh worlds."""
    walls, cpus = [], []
    for _ in range(repeats):
        world = make()
        wall, cpu = time.perf_counter(), time.process_time()
        for tau in table:
            world.step(tau)
        walls.append(time.perf_counter() - wall)
        cpus.append(time.process_time() - cpu)
    return min(walls) / len(table) * 1e6, min(cpus) / len(table) * 1e6


def pair_table(steps):
    tau = np.array([[0.3, 0.2, 0.02, -0.01], [0.25, 0.27, -0.01, 0.02]])  # bench/pair_lab_engine.py's
    return np.repeat(tau[None], steps, axis=0)


def main():
    print("team engines (CPython {}, NumPy {}), dt 5 ms; per step via step(), wall (process)".format(
        sys.version.split()[0], np.__version__))
    fast_steps, slow_steps, repeats = (200, 40, 2) if QUICK else (1000, 150, 3)
    worlds = [("pair (2 rigid)", default_config(), pair_table)]
    for n in (3, 6):
        config = ring_config(n)
        worlds.append(("{} pins".format(n), config,
                       lambda steps, n=n, dt=config["dt"]: torque_table(n, steps * dt, dt, **PRESET_TORQUES)))
    for label, config, make_table in worlds:
        cells = []
        for name, make, steps in (("lab fast", lambda: LabPairWorld(config), fast_steps),
                                  ("lab reference", lambda: LabPairWorld(config, fast=False), slow_steps),
                                  ("pymunk", lambda: PymunkPairWorld(config), slow_steps * 2)):
            if name == "pymunk" and not pymunk_available():
                cells.append("pymunk not installed")
                continue
            wall, cpu = per_step(make, make_table(steps), repeats)
            cells.append("{} {:.0f} us ({:.0f})".format(name, wall, cpu))
        print("  {:15s} ".format(label + ":") + ", ".join(cells))
    for label, config, make_table in worlds[1:]:
        steps = int(round(LIVE / config["dt"]))
        table = make_table(steps)
        world = LabPairWorld(config)
        wall = time.perf_counter()
        out = world.run(table, LIVE)
        wall = time.perf_counter() - wall
        print("  {}: run() of {:g} s ({} steps) on the fast path: {:.2f} s wall, {:.0f} us per step (largest pin "
              "residual {:.1e} m)".format(label, LIVE, steps, wall, wall / steps * 1e6,
                                          np.abs(out["grasp_residual"]).max()))


if __name__ == "__main__":
    main()
