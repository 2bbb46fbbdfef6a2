"""Wall time of a 50 s run of the pymunk engine's world (lab issue 12) in CPython, at the default step.

    .venv/bin/python bench/pymunk_world.py

Prints one line per run; no assertions (timings are not tested).
"""
import os
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "py_core"))

import numpy as np  # noqa: E402

from mmlab.sim.pymunk_world import PymunkPairWorld, default_config  # noqa: E402

DURATION = 50.0
# small torques whose sign flips every 5 s, so that the passive arms and the beam keep moderate speeds
_TAU = np.array([[0.3, 0.2, 0.02, -0.01], [0.25, 0.27, -0.01, 0.02]])
_STEPS_PER_FLIP = 1000
TORQUES = np.array([_TAU * (1.0 if (i // _STEPS_PER_FLIP) % 2 == 0 else -1.0) for i in range(10000)])


def main():
    config = default_config()
    assert abs(config["dt"] * _STEPS_PER_FLIP - 5.0) < 1e-12 and len(TORQUES) * config["dt"] >= DURATION
    world = PymunkPairWorld(config)
    start = time.perf_counter()
    out = world.run(TORQUES, DURATION)
    wall = time.perf_counter() - start
    print("pymunk world, {:g} s run: dt {:g} s x {} substeps, {} solver iterations, {} robots: {:.2f} s wall "
          "({:.0f} us per step); max |slip| {:.1e} m/s, max |slip_step| {:.1e} m/s, max grasp residual {:.1e} m".format(
              DURATION, config["dt"], config["substeps"], config["iterations"], world.n, wall,
              wall / (len(out["t"]) - 1) * 1e6, np.nanmax(np.abs(out["slip"])), np.nanmax(np.abs(out["slip_step"])),
              np.abs(out["grasp_residual"][..., :2]).max()))


if __name__ == "__main__":
    main()
