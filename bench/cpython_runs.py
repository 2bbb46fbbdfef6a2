"""CPython wall time of the lab's runs, as the build and the CLI do them.

    .venv/bin/python bench/cpython_runs.py [--repeat 5] [--only NAME]

For each case prints the median and spread of the simulation alone and of the whole
widget payload (run + scene + series, what the build bakes and the worker returns).
The cases are listed in CASES: (name, scenario file, overrides).  Offline CMAC training is
cached between runs of the same designer's setup (mmlab.sim.pretraining); the cache is cleared
before every sample, so "pretrained" figures include the training, except in the cases marked
"training cached" (what a page's second run of a changed disturbance costs).
"""
import argparse
import pathlib
import platform
import statistics

import numpy

from mmlab.scenarios import load_file
from mmlab.sim import pretraining
from mmlab.sim import run
from mmlab.worker import widget_payload
from timing import samples

SCENARIOS = pathlib.Path(__file__).resolve().parents[1] / "scenarios"
CASES = (
    ("base circle, chapter 1 default", "base_circle.yaml", {}),
    # issue 3's figure: 20 s of the MM under joint PD at a 1 ms step, reduced model
    ("MM joint PD, 20 s at 1 ms", "mm_pd_thesis.yaml", {"simulation.duration": 20.0, "simulation.dt": 0.001}),
    ("MM torque pulse, page default (both models)", "mm_torque_pulse.yaml", {}),
    # issue 4: the base circle (20 s) with the CMAC on, at the scenario's control rate
    ("base circle S8-1, 20 s, SMC + CMAC (pretrained)", "base_smc_cmac_circle.yaml", {"simulation.duration": 20.0}),
    ("base circle S8-1, 20 s, SMC + CMAC (cold start)", "base_smc_cmac_circle.yaml",
     {"simulation.duration": 20.0, "controller.cmac.pretraining": "none"}),
    ("base circle S8-1, 20 s, SMC alone", "base_smc_cmac_circle.yaml",
     {"simulation.duration": 20.0, "controller.feedforward": "none"}),
    # issue 4: MM Case I (20 s) with the CMAC on
    ("MM Case I, 20 s, SMC + CMAC (pretrained)", "mm_case1_smooth.yaml", {"simulation.duration": 20.0}),
    ("MM Case I, 20 s, SMC + CMAC (pretrained, training cached)", "mm_case1_smooth.yaml",
     {"simulation.duration": 20.0}),
    ("MM Case I, 20 s, SMC + CMAC (cold start)", "mm_case1_smooth.yaml",
     {"simulation.duration": 20.0, "controller.cmac.pretraining": "none"}),
)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--only", help="run only the cases whose name contains this text")
    args = parser.parse_args()
    print("CPython {} / NumPy {}".format(platform.python_version(), numpy.__version__))
    for name, file_name, overrides in CASES:
        if args.only and args.only not in name:
            continue
        scenario = load_file(SCENARIOS / file_name, overrides)
        steps = int(round(scenario.get("simulation.duration") / scenario.get("simulation.dt")))
        print("{} ({}, {} steps of {} s)".format(name, file_name, steps, scenario.get("simulation.dt")))
        cached = "training cached" in name
        if cached:
            run(scenario)  # trains once

        def fresh(function):
            def call():
                if not cached:
                    pretraining.clear()
                return function()
            return call

        for label, function in (("simulation", fresh(lambda: run(scenario))),
                                ("widget payload", fresh(lambda: widget_payload(scenario)))):
            times = samples(function, args.repeat)
            print("  {:<16} median {:.3f} s  (min {:.3f}, max {:.3f}, n={})".format(
                label, statistics.median(times), min(times), max(times), len(times)))


if __name__ == "__main__":
    main()
