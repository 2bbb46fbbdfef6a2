"""CPython wall time of the default scenario (the first chapter's widget).

    .venv/bin/python bench/cpython_default.py [--repeat 5]

Prints the median and spread of: the closed-loop run alone, and the whole widget
payload (run + scene + series) as the build bakes it.
"""
import argparse
import pathlib
import platform
import statistics
import time

import numpy

from mmlab.scenarios import load_file
from mmlab.sim.runner import run
from mmlab.viz.page import widget_payload

SCENARIO = pathlib.Path(__file__).resolve().parents[1] / "scenarios" / "base_circle.yaml"


def timed(function, repeat):
    samples = []
    for _ in range(repeat):
        started = time.perf_counter()
        function()
        samples.append(time.perf_counter() - started)
    return samples


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    scenario = load_file(SCENARIO)
    steps = int(round(scenario.get("simulation.duration") / scenario.get("simulation.dt")))
    print("CPython {} / NumPy {}: {} ({} steps of {} s)".format(
        platform.python_version(), numpy.__version__, SCENARIO.name, steps, scenario.get("simulation.dt")))
    for label, function in (("closed-loop run", lambda: run(scenario)),
                            ("widget payload", lambda: widget_payload(scenario, ["controller.gains.K1"]))):
        samples = timed(function, args.repeat)
        print("  {:<16} median {:.3f} s  (min {:.3f}, max {:.3f}, n={})".format(
            label, statistics.median(samples), min(samples), max(samples), len(samples)))


if __name__ == "__main__":
    main()
