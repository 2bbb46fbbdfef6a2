"""The teleoperation kind (lab issue 14): the step's convergence, and the 15 s run's wall time.

    .venv/bin/python bench/teleoperation.py [--quick]           (--quick: timing only, no convergence table)
    .venv/bin/python bench/teleoperation.py --emit /tmp/tele_bench.py    (a copy with the scenario inside)
    node lab/build/build.mjs --out /tmp/site-tele
    MMLAB_SITE=/tmp/site-tele node bench/pyodide_python.mjs /tmp/tele_bench.py      (the bundled Pyodide 0.17.1)

**Convergence** (CPython only): scenarios/teleoperation.yaml (1 master, 3 slaves, T = 0.5 s, 15 s) at slave steps
dt of 1, 2, 5 and 10 ms, the master at dt or at dt / 5; for each, the peak master and payload tracking errors, the
estimates at the end, the prediction's lead (axis 2) and how far the payload's path and the end estimates are from
the finest run's.  Paper 2 recommends a step of at most 0.5 ms for its 5 ms filters; the lab steps both of them
exactly (H_r and H_f with a first-order hold), so the step is set by the loops, not by the filters.
**Timing**: the default run, and at the page's live step, best of three (one in Pyodide).
Prints figures; no assertions (timings are not tested).
"""
import json
import os
import sys
import time

try:
    HERE = os.path.dirname(os.path.abspath(__file__))
    sys.path.insert(0, os.path.join(HERE, "..", "py_core"))
except NameError:  # run as a string (bench/pyodide_python.mjs): py_core is on the path already
    HERE = None

IN_PYODIDE = sys.platform == "emscripten"
QUICK = "--quick" in sys.argv[1:]
SCENARIO_RAW = None  # set in an --emit copy: the scenario file's contents
NAME = "teleoperation.yaml"


def scenario_raw():
    if SCENARIO_RAW is not None:
        return SCENARIO_RAW
    from mmlab.scenarios.load import read_yaml
    return read_yaml(os.path.join(HERE, "..", "scenarios", NAME))


def values(**overrides):
    from mmlab.scenarios.load import from_dict
    changes = {"simulation.compare_engine": "none"}
    changes.update({key.replace("__", "."): value for key, value in overrides.items()})
    return from_dict(scenario_raw(), NAME, changes).values


def best(function, repeats):
    times, result = [], None
    for _ in range(repeats):
        start = time.perf_counter()
        result = function()
        times.append(time.perf_counter() - start)
    return min(times), result


def convergence():
    import numpy as np
    from mmlab.sim import teleoperation as sim
    runs = []
    for dt in (0.001, 0.002, 0.005, 0.01):
        for substeps in (1, 5):
            v = values(simulation__dt=dt, master__control__substeps=substeps)
            start = time.perf_counter()
            rec, reason, _ = sim.simulate(v, "lab")
            wall = time.perf_counter() - start
            runs.append((dt, substeps, rec, reason, wall, v))
    fine = runs[0][2]
    print("slave dt | master dt | wall | peak |e_m| | peak |e_o| | B1 K1 B2 K2 at 15 s | lead 2 | path vs 1 ms | "
          "estimates vs 1 ms")
    for dt, substeps, rec, reason, wall, v in runs:
        m = sim.teleoperation_metrics(rec, reason, "lab", v)
        every = int(round(dt / 0.001))
        k = min(len(rec["t"]), len(fine["t"][::every]))
        path = float(np.max(np.abs(rec["payload"][:k, :2] - fine["payload"][::every][:k, :2])))
        est = float(np.max(np.abs(rec["environment_estimate"][-1] - fine["environment_estimate"][-1])))
        print("{:.0f} ms | {:.1f} ms | {:.2f} s | {:.3g} m | {:.3g} m | {} | {} s | {:.2g} m | {:.2g}{}".format(
            dt * 1e3, dt / substeps * 1e3, wall, m["master_error_max"], m["object_error_max"],
            " ".join("{:.2f}".format(rec["environment_estimate"][-1, i]) for i in (0, 2, 1, 3)),
            m.get("prediction_lead_2"), path, est, "; " + reason if reason else ""))


def timing():
    from mmlab.sim import teleoperation as sim
    repeats = 1 if IN_PYODIDE else 3
    v = values()
    live = v["simulation"].get("live")
    cases = [("default", v)]
    if live is not None:
        cases.append(("live", values(simulation__dt=live["dt"], simulation__duration=live["duration"])))
    for name, case in cases:
        steps = int(round(case["simulation"]["duration"] / case["simulation"]["dt"]))
        wall, (rec, reason, _) = best(lambda: sim.simulate(case, "lab"), repeats)
        print("{} run: {:g} s at dt {:g} ms ({} steps, master every {:g} ms): {:.2f} s ({:.0f} us per step){}".format(
            name, case["simulation"]["duration"], case["simulation"]["dt"] * 1e3, steps,
            case["simulation"]["dt"] * 1e3 / case["master"]["control"]["substeps"], wall, wall / steps * 1e6,
            "; " + reason if reason else ""))


def main():
    import platform
    print("teleoperation bench ({} {})".format("Pyodide" if IN_PYODIDE else "CPython", platform.python_version()))
    timing()
    if not (QUICK or IN_PYODIDE):
        convergence()


def emit(path):
    text = open(os.path.abspath(__file__)).read()
    text = text.replace("SCENARIO_RAW = None  # set in an --emit copy", "SCENARIO_RAW = json.loads({!r})  # set in an "
                        "--emit copy".format(json.dumps(scenario_raw())), 1)
    with open(path, "w") as handle:
        handle.write(text)
    print("wrote " + path)


if __name__ in ("__main__", "builtins"):
    if "--emit" in sys.argv[1:] and not IN_PYODIDE:
        emit(sys.argv[sys.argv.index("--emit") + 1])
    else:
        main()
